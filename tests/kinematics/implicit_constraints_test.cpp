// Implicit loop-closure constraints h(q) = 0, J = dh/dq, Jdot qd, B = -J2^-1 J1 and the passive
// rates of the implicit form (seed 2.3.4).
//
// Oracles: central finite differences of constraint_residual for J; finite differences of
// J(q + t qd) qd for Jdot qd; the identity J1 + J2 B = 0; finite differences of the passive
// trajectory q2(t), obtained by Newton (newton_passive) along q1(t) = q1 + t qd1 + t^2/2 qdd1,
// for qd2 and qdd2. Every robot file is covered, plus a generated spatial 7R loop (6 equations,
// not planar) so that the spatial residual and Jacobian are exercised too.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/math/span.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

const char* const kSpatial = "generated:spatial7r";

/// Every robot file and fixture, then the generated spatial 7R loop (spatial_7r_yaml()).
std::vector<std::string> model_list() {
  std::vector<std::string> v = robot_files();
  v.push_back(kSpatial);
  return v;
}

class ImplicitRobot : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == kSpatial) {
      model_ = load_model_from_string(spatial_7r_yaml(), "spatial7r.yaml");
    } else {
      const std::string path = source_path(GetParam());
      ASSERT_TRUE(file_exists(GetParam()));
      model_ = load_model(path);
    }
    if (model_.loops.empty()) GTEST_SKIP() << "open chain";
  }

  /// Closed configurations on the reference's assembly mode, reached by our own continuation
  /// (steps <= 0.05 with Newton, independent of assemble()'s branch bookkeeping). Samples that
  /// cannot be reached are skipped; at least half must succeed.
  std::vector<std::vector<double>> closed_samples(int n, unsigned seed) const {
    std::mt19937_64 rng(seed);
    std::vector<std::vector<double>> out{model_.q_ref};
    int failed = 0;
    // the generated spatial chain has no limits; within 1 rad of its reference it stays
    // assemblable with sigma_min(J2) / sigma_max(J2) > 0.1 (checked when the geometry was chosen)
    const double near = GetParam() == kSpatial ? 1.0 : 0;
    const int n1 = model_.n_active;
    for (int k = 1; k < n; ++k) {
      const std::vector<double> target = sample_q1(model_, rng, near);
      double dist = 0;
      for (int i = 0; i < n1; ++i) dist = std::max(dist, std::abs(target[i] - model_.q_ref[i]));
      const int steps = std::max(1, static_cast<int>(std::ceil(dist / 0.05)));
      std::vector<double> q = model_.q_ref;
      try {
        for (int s = 1; s <= steps; ++s) {
          q = newton_passive(model_, path_point(model_.q_ref, target, s, steps), q);
        }
        out.push_back(q);
      } catch (const NumericalError&) {
        ++failed;
      }
    }
    EXPECT_LE(failed, n / 2) << "too few closed samples";
    return out;
  }

  /// Any configuration (not closed): q_ref + uniform(-0.5, 0.5) per coordinate (rad or m scaled
  /// by 0.2). Keeps the planar rotation residual well inside (-pi, pi), where atan2 is smooth.
  std::vector<double> open_sample(std::mt19937_64& rng) const {
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    std::vector<double> q = model_.q_ref;
    for (int i = 0; i < model_.n(); ++i) q[i] += model_.is_revolute(i) ? u(rng) : 0.2 * u(rng);
    return q;
  }

  Model model_;
};

TEST_P(ImplicitRobot, ResidualVanishesAtReference) {
  const Eigen::VectorXd h = constraint_residual(model_, model_.q_ref);
  ASSERT_EQ(h.size(), model_.n_constraint_eq);
  EXPECT_LT(max_abs(h), 1e-12) << "h(q_ref) = " << h.transpose();
}

// The generic (CoordState) residual and the double convenience overload agree bit for bit.
TEST_P(ImplicitRobot, ResidualOverloadsAgree) {
  std::mt19937_64 rng(31);
  const std::vector<double> q = open_sample(rng);
  const auto a = constraint_residual(model_, state_from_coordinates(model_, q));
  const Eigen::VectorXd b = constraint_residual(model_, q);
  ASSERT_EQ(static_cast<Eigen::Index>(a.size()), b.size());
  for (Eigen::Index i = 0; i < b.size(); ++i) EXPECT_EQ(a[static_cast<size_t>(i)], b[i]);
}

/// Central differences of h: error ~ step^2/6 |h'''| (1e-12) + eps |h| / step (~1e-10 for |h| of
/// a few m); 1e-7 relative to max(1, |J|) leaves three orders of margin yet detects any wrong
/// entry, sign or column.
Eigen::MatrixXd fd_jacobian(const Model& m, const std::vector<double>& q) {
  const double step = 1e-6;
  Eigen::MatrixXd J(m.n_constraint_eq, m.n());
  for (int c = 0; c < m.n(); ++c) {
    std::vector<double> qp = q, qm = q;
    qp[c] += step;
    qm[c] -= step;
    J.col(c) = (constraint_residual(m, qp) - constraint_residual(m, qm)) / (2 * step);
  }
  return J;
}

TEST_P(ImplicitRobot, JacobianMatchesFiniteDifferencesAtClosedConfigurations) {
  double worst = 0;
  for (const auto& q : closed_samples(30, 32)) {
    const Eigen::MatrixXd J = constraint_jacobian(model_, q);
    const Eigen::MatrixXd F = fd_jacobian(model_, q);
    const double err = max_abs(J - F), scale = std::max(1.0, max_abs(F));
    worst = std::max(worst, err / scale);
    ASSERT_LT(err, 1e-7 * scale) << "analytic J:\n" << J << "\nfinite differences:\n" << F;
  }
  RecordProperty("max_rel_error", fmt::format("{:.3g}", worst));
  std::printf("[ J vs FD, closed ] %s: max rel error %.3g\n", GetParam().c_str(), worst);
}

TEST_P(ImplicitRobot, JacobianMatchesFiniteDifferencesAwayFromClosure) {
  std::mt19937_64 rng(33);
  double worst = 0;
  for (int k = 0; k < 30; ++k) {
    const std::vector<double> q = open_sample(rng);
    const Eigen::VectorXd h = constraint_residual(model_, q);
    EXPECT_GT(max_abs(h), 1e-3) << "sample " << k << " is (nearly) closed; not testing what it should";
    const Eigen::MatrixXd J = constraint_jacobian(model_, q);
    const Eigen::MatrixXd F = fd_jacobian(model_, q);
    const double err = max_abs(J - F), scale = std::max(1.0, max_abs(F));
    worst = std::max(worst, err / scale);
    ASSERT_LT(err, 1e-7 * scale) << "h = " << h.transpose() << "\nanalytic J:\n" << J << "\nfinite differences:\n" << F;
  }
  std::printf("[ J vs FD, open   ] %s: max rel error %.3g\n", GetParam().c_str(), worst);
}

/// Jdot qd = d/dt (J(q + t qd) qd) at t = 0, by central differences (same error budget as J).
TEST_P(ImplicitRobot, BiasMatchesFiniteDifferenceOfJacobianTimesRate) {
  std::mt19937_64 rng(34);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int k = 0; k < 30; ++k) {
    const std::vector<double> q = open_sample(rng);
    std::vector<double> qd(q.size());
    for (double& x : qd) x = u(rng);
    const Eigen::Map<const Eigen::VectorXd> qdv(qd.data(), static_cast<Eigen::Index>(qd.size()));
    const double t = 1e-6;
    std::vector<double> qp = q, qm = q;
    for (size_t i = 0; i < q.size(); ++i) {
      qp[i] += t * qd[i];
      qm[i] -= t * qd[i];
    }
    const Eigen::VectorXd F = (constraint_jacobian(model_, qp) - constraint_jacobian(model_, qm)) * qdv / (2 * t);
    const Eigen::VectorXd b = constraint_bias(model_, q, qd);
    const double err = max_abs(b - F), scale = std::max(1.0, max_abs(F));
    worst = std::max(worst, err / scale);
    ASSERT_LT(err, 1e-7 * scale) << "constraint_bias: " << b.transpose() << "\nfinite differences: " << F.transpose();
  }
  std::printf("[ Jdot qd vs FD   ] %s: max rel error %.3g\n", GetParam().c_str(), worst);
}

TEST_P(ImplicitRobot, PassiveJacobianIdentity) {
  double worst = 0;
  int singular = 0;
  for (const auto& q : closed_samples(50, 35)) {
    ImplicitRates r;
    try {
      r = implicit_rates(model_, q);
    } catch (const NumericalError&) {
      ++singular;  // at a singular pose (e.g. a parallelogram's change point): B does not exist
      continue;
    }
    ASSERT_EQ(r.J1.cols(), model_.n_active);
    ASSERT_EQ(r.J2.cols(), model_.n_passive);
    ASSERT_EQ(r.B.rows(), model_.n_passive);
    ASSERT_EQ(r.B.cols(), model_.n_active);
    // J1 + J2 B = 0: the solve is backward stable, residual ~ eps |J2| |B|; with O(1-10) entries
    // that is ~1e-14, and 1e-12 (relative to max(1, |J1|)) is the double-identity tolerance
    const double err = max_abs(r.J1 + r.J2 * r.B), scale = std::max(1.0, max_abs(r.J1));
    worst = std::max(worst, err / scale);
    ASSERT_LT(err, 1e-12 * scale) << "J1 + J2 B =\n" << r.J1 + r.J2 * r.B << "\nB =\n" << r.B;
    // the blocks are the columns of the full Jacobian
    const Eigen::MatrixXd J = constraint_jacobian(model_, q);
    EXPECT_EQ(max_abs(J.leftCols(model_.n_active) - r.J1), 0.0);
    EXPECT_EQ(max_abs(J.rightCols(model_.n_passive) - r.J2), 0.0);
  }
  EXPECT_LE(singular, 2);
  std::printf("[ J1 + J2 B       ] %s: max rel residual %.3g\n", GetParam().c_str(), worst);
}

/// qd2 and qdd2 from implicit_rates against the passive trajectory solved by Newton:
/// q2(t) = newton_passive(q1 + t qd1 + t^2/2 qdd1). Richardson-extrapolated central differences
/// with t = 1e-3 and 2e-3: truncation O(t^4 |q2^(5)|) ~ 1e-11 for well-conditioned poses but
/// larger near a workspace boundary (3e-9 measured on tests/data/mpl800_dc_domain.yaml, whose
/// limit q2 = -0.5 is close to where its four-bar stops closing), rounding ~ 10 eps / t^2 ~ 1e-9
/// (Newton solutions are accurate to ~1e-15); tolerances 1e-7 (qd2) and 1e-6 (qdd2) relative to
/// max(1, |value|) still catch any error in B or Bdot qd1, which would show at O(1e-3) or more.
TEST_P(ImplicitRobot, RatesMatchFiniteDifferencesOfNewtonTrajectory) {
  std::mt19937_64 rng(36);
  std::uniform_real_distribution<double> u(-1, 1);
  const int n1 = model_.n_active, n2 = model_.n_passive;
  double worst1 = 0, worst2 = 0;
  int tested = 0;
  for (const auto& q : closed_samples(15, 37)) {
    Eigen::VectorXd qd1(n1), qdd1(n1);
    for (int i = 0; i < n1; ++i) {
      qd1[i] = u(rng);
      qdd1[i] = u(rng);
    }
    const ImplicitRates r = implicit_rates(model_, q, as_span(qd1), as_span(qdd1));
    ASSERT_EQ(r.qd2.size(), n2);
    ASSERT_EQ(r.qdd2.size(), n2);
    auto q2_at = [&](double t) {
      std::vector<double> q1(static_cast<size_t>(n1));
      for (int i = 0; i < n1; ++i) q1[i] = q[i] + t * qd1[i] + 0.5 * t * t * qdd1[i];
      std::vector<double> start = q;
      for (int i = 0; i < n2; ++i) start[n1 + i] += t * r.qd2[i];  // predictor: stays on the branch
      NewtonReport rep;
      const std::vector<double> s = newton_passive(model_, q1, start, &rep);
      EXPECT_LT(rep.residual, 1e-12);
      return Eigen::Map<const Eigen::VectorXd>(s.data() + n1, n2).eval();
    };
    const Eigen::VectorXd x0 = q2_at(0);
    const double t = 1e-3;
    const Eigen::VectorXd xp = q2_at(t), xm = q2_at(-t), xp2 = q2_at(2 * t), xm2 = q2_at(-2 * t);
    const Eigen::VectorXd d1 = (4 * (xp - xm) / (2 * t) - (xp2 - xm2) / (4 * t)) / 3;
    const Eigen::VectorXd d2 = (4 * (xp - 2 * x0 + xm) / (t * t) - (xp2 - 2 * x0 + xm2) / (4 * t * t)) / 3;
    const double e1 = max_abs(r.qd2 - d1) / std::max(1.0, max_abs(d1));
    const double e2 = max_abs(r.qdd2 - d2) / std::max(1.0, max_abs(d2));
    worst1 = std::max(worst1, e1);
    worst2 = std::max(worst2, e2);
    ASSERT_LT(e1, 1e-7) << "implicit qd2: " << r.qd2.transpose() << "\nfinite differences: " << d1.transpose();
    ASSERT_LT(e2, 1e-6) << "implicit qdd2: " << r.qdd2.transpose() << "\nfinite differences: " << d2.transpose();
    // qdd2 = B qdd1 + Bdot qd1 (the documented split)
    EXPECT_LT(max_abs(r.qdd2 - (r.B * qdd1 + r.bias)), 1e-12 * std::max(1.0, max_abs(r.qdd2)));
    ++tested;
  }
  EXPECT_GT(tested, 0);
  std::printf("[ rates vs FD     ] %s: max rel error qd2 %.3g, qdd2 %.3g\n", GetParam().c_str(), worst1, worst2);
}

INSTANTIATE_TEST_SUITE_P(Robots, ImplicitRobot, testing::ValuesIn(model_list()), param_name);

// ---------------------------------------------------------------------------------------------

TEST(ImplicitConstraintsSpatial, GeneratedLoopIsSpatialWithSixEquations) {
  const Model m = load_model_from_string(spatial_7r_yaml(), "spatial7r.yaml");
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_FALSE(m.loops[0].planar);
  EXPECT_EQ(m.loops[0].n_eq, 6);
  EXPECT_EQ(m.n_active, 1);
  EXPECT_EQ(m.n_passive, 6);
  EXPECT_EQ(m.constraint_rank, 6);
  EXPECT_FALSE(m.has_explicit);
  // well away from singular poses, so the finite-difference budgets above hold
  const auto sv = Eigen::JacobiSVD<Eigen::MatrixXd>(constraint_jacobian(m, m.q_ref).rightCols(6)).singularValues();
  EXPECT_GT(sv(5) / sv(0), 0.1) << sv.transpose();
}

// Four-bar closed form: at a closed configuration, h's position rows are the components of the
// gap between the two copies of C, and the rotation row is the angle sum around the loop.
TEST(ImplicitConstraintsFourBar, ResidualIsTheGapAtPivotC) {
  const Model m = load_model(source_path("robots/fourbar.yaml"));
  const Loop& L = m.loops.at(0);
  ASSERT_TRUE(L.planar);
  std::vector<double> q = m.q_ref;
  q[2] += 0.01;  // rotate the rocker DC by 0.01 rad: C on the rocker moves by DC * 0.01 tangentially
  const double eta0 = m.q_ref[2], DC = 4.0;
  const Eigen::VectorXd h = constraint_residual(m, q);
  const double gx = DC * (std::cos(eta0 + 0.01) - std::cos(eta0)), gy = DC * (std::sin(eta0 + 0.01) - std::sin(eta0));
  // gap in the plane, expressed along e1, e2 of the loop
  const double h0 = L.e1.x * gx + L.e1.y * gy, h1 = L.e2.x * gx + L.e2.y * gy;
  EXPECT_NEAR(h[0], h0, 1e-12);
  EXPECT_NEAR(h[1], h1, 1e-12);
  // frame 5 (rocker) turned by +0.01 relative to frame 4: rotation residual 0.01 up to the sign of n
  EXPECT_NEAR(std::abs(h[2]), 0.01, 1e-12);
}

}  // namespace
