// Explicit loop closure (seed 2.3.3): trigonometric elimination (TE), direct elimination (DE)
// and the implicit form (IC, Newton) must describe the same mechanism.
//
// Oracles: a second and third implementation (DE angles, Newton on h = 0), the residual h at the
// TE solution, the identity J1 + J2 B = 0, the implicit rates B qd1 and B qdd1 + Bdot qd1 against
// the exact jets of the explicit formulas, the circle-intersection form of the same parallelogram
// loops (ExplicitOptions::parallelogram_identities = false: Loop::circle_plan), and hand geometry of the KR 700 PA type
// (its loops are parallelograms: eta16 = q2, the flange axis stays vertical).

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
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/math/span.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

/// Smallest singular value of J2 relative to the largest (distance from a singular pose).
double j2_conditioning(const Model& m, const std::vector<double>& q) {
  const Eigen::MatrixXd J2 = constraint_jacobian(m, q).rightCols(m.n_passive);
  const auto sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J2).singularValues();
  return sv(sv.size() - 1) / sv(0);
}

struct Agreement {
  double te_de = 0, te_ic = 0, h_te = 0, jb = 0, qd = 0, qdd = 0;
  int samples = 0, outside = 0, near_singular = 0;
};

class ExplicitRobot : public loopdyn::test::RobotFileTest {
 protected:
  void SetUp() override {
    RobotFileTest::SetUp();
    if (HasFatalFailure() || IsSkipped()) return;
    if (model_.loops.empty()) GTEST_SKIP() << "open chain";
    if (!model_.has_explicit) GTEST_SKIP() << "no explicit form";
  }
};

TEST_P(ExplicitRobot, ReproducesReference) {
  const Model& m = model_;
  const std::vector<double> q1 = active_part(m, m.q_ref);
  for (ExplicitMode mode : {ExplicitMode::TE, ExplicitMode::DE}) {
    const ExplicitSolution s = explicit_solution(m, q1, mode);
    // at the reference the hint is the reference itself, so no 2 pi ambiguity either
    for (int i = 0; i < m.n(); ++i) EXPECT_NEAR(s.q[i], m.q_ref[i], 1e-12) << m.coord_name[i];
  }
}

// >= 1000 random active values within the limits: TE, DE and IC agree; h(TE) = 0; J1 + J2 B = 0;
// jets of the explicit formulas equal the implicit rates.
TEST_P(ExplicitRobot, TeDeAndImplicitAgreeAtRandomPoses) {
  const Model& m = model_;
  const int n1 = m.n_active, n2 = m.n_passive;
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> u(-1, 1), pert(-1e-3, 1e-3);
  Agreement a;
  const bool all_limits = std::all_of(m.limits.begin(), m.limits.end(), [](const auto& l) { return l.has_value(); });
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng);
    std::vector<double> qd1(static_cast<size_t>(n1)), qdd1(static_cast<size_t>(n1));
    for (int i = 0; i < n1; ++i) {
      qd1[i] = u(rng);
      qdd1[i] = u(rng);
    }
    ExplicitSolution te, de;
    try {
      te = explicit_solution(m, q1, qd1, qdd1, ExplicitMode::TE);
    } catch (const NumericalError& e) {
      // no assembly here: then Newton must not find one either
      ++a.outside;
      EXPECT_THROW(newton_passive(m, q1, m.q_ref), NumericalError) << "TE says " << e.what() << " at " << show(q1);
      continue;
    }
    de = explicit_solution(m, q1, qd1, qdd1, ExplicitMode::DE);
    ++a.samples;
    const std::string where = "q1 = " + show(q1);

    // TE vs DE: same formulas, angle by atan2 of (c, s) in both; agree to rounding
    a.te_de = std::max(a.te_de, max_coord_diff(m, te.q, de.q));
    ASSERT_LT(max_coord_diff(m, te.q, de.q), 1e-12) << where << "\nTE " << show(te.q) << "\nDE " << show(de.q);
    for (int i = 0; i < m.n(); ++i) {
      ASSERT_NEAR(te.qd[i], de.qd[i], 1e-12 * std::max(1.0, std::abs(te.qd[i]))) << where;
      ASSERT_NEAR(te.qdd[i], de.qdd[i], 1e-12 * std::max(1.0, std::abs(te.qdd[i]))) << where;
    }

    // h at the TE solution, from the (c, s) state itself and from the angles
    const CoordState<double> st = solve_explicit(m, q1, ExplicitMode::TE);
    const auto h_cs = constraint_residual(m, st);
    const Eigen::VectorXd h_q = constraint_residual(m, te.q);
    double h = max_abs(h_q);
    for (double x : h_cs) h = std::max(h, std::abs(x));
    a.h_te = std::max(a.h_te, h);
    ASSERT_LT(h, 1e-12) << where << "\nh = " << h_q.transpose();

    // near a singular pose (possible inside the limits of a parallelogram: its change points)
    // the two assembly modes are closer than the Newton perturbation and J2 is ill-conditioned:
    // the IC comparisons below are then not meaningful and are counted instead
    const double cond = j2_conditioning(m, te.q);
    if (cond < 1e-3) {
      ++a.near_singular;
      continue;
    }

    // IC: Newton from the TE solution perturbed by 1e-3 converges back to it
    std::vector<double> start = te.q;
    for (int i = n1; i < m.n(); ++i) start[i] += pert(rng);
    NewtonReport rep;
    const std::vector<double> ic = newton_passive(m, q1, start, &rep);
    ASSERT_LT(rep.residual, 1e-12) << where;
    a.te_ic = std::max(a.te_ic, max_coord_diff(m, te.q, ic));
    // both solve h = 0 to ~1e-16; their difference is that times cond(J2) <= 1e3 here
    ASSERT_LT(max_coord_diff(m, te.q, ic), 1e-11) << where << "\nTE " << show(te.q) << "\nIC " << show(ic);

    // implicit form at the TE solution
    const Eigen::Map<const Eigen::VectorXd> qd1v(qd1.data(), n1), qdd1v(qdd1.data(), n1);
    const Eigen::VectorXd qd1e = qd1v, qdd1e = qdd1v;
    const ImplicitRates r = implicit_rates(m, te.q, as_span(qd1e), as_span(qdd1e));
    const double jb = max_abs(r.J1 + r.J2 * r.B) / std::max(1.0, max_abs(r.J1));
    a.jb = std::max(a.jb, jb);
    ASSERT_LT(jb, 1e-12) << where << "\nJ1 + J2 B =\n" << r.J1 + r.J2 * r.B;
    // exact jets of the explicit formulas vs B qd1 and B qdd1 + Bdot qd1: both exact, the
    // difference is rounding amplified by cond(J2)
    const Eigen::VectorXd qd2 = Eigen::Map<const Eigen::VectorXd>(te.qd.data() + n1, n2);
    const Eigen::VectorXd qdd2 = Eigen::Map<const Eigen::VectorXd>(te.qdd.data() + n1, n2);
    const double eqd = max_abs(qd2 - r.qd2) / std::max(1.0, max_abs(r.qd2));
    const double eqdd = max_abs(qdd2 - r.qdd2) / std::max(1.0, max_abs(r.qdd2));
    a.qd = std::max(a.qd, eqd);
    a.qdd = std::max(a.qdd, eqdd);
    ASSERT_LT(eqd, 1e-10) << where << "\nTE jets qd2 " << show(qd2) << "\nimplicit qd2 " << show(r.qd2);
    ASSERT_LT(eqdd, 1e-10) << where << "\nTE jets qdd2 " << show(qdd2) << "\nimplicit qdd2 " << show(r.qdd2);
    // the active part of the jets is the input
    for (int i = 0; i < n1; ++i) {
      ASSERT_EQ(te.q[i], q1[i]);
      ASSERT_EQ(te.qd[i], qd1[i]);
      ASSERT_EQ(te.qdd[i], qdd1[i]);
    }
  }
  std::printf("[ TE/DE/IC ] %s: %d samples (%d outside the workspace, %d near singular): max |TE-DE| %.3g, "
              "|TE-IC| %.3g, |h(TE)| %.3g, |J1+J2B| %.3g, qd2 rel %.3g, qdd2 rel %.3g\n",
              GetParam().c_str(), a.samples, a.outside, a.near_singular, a.te_de, a.te_ic, a.h_te, a.jb, a.qd, a.qdd);
  EXPECT_GE(a.samples - a.near_singular, 900) << "too few usable samples";
  if (all_limits) {
    EXPECT_EQ(a.outside, 0) << "the limits of " << GetParam() << " admit poses where a loop cannot close";
  }
}

// IC by continuation from the reference (assemble) reaches the TE solution: the explicit branch
// is the reference's assembly mode.
TEST_P(ExplicitRobot, AssembleFromReferenceReachesTeSolution) {
  const Model& m = model_;
  std::mt19937_64 rng(52);
  int tested = 0;
  for (int k = 0; k < 50; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng);
    std::vector<double> ic;
    try {
      ic = assemble(m, q1);
    } catch (const NumericalError&) {
      continue;  // continuation through a singular pose is reported; covered in assembly_test
    }
    const ExplicitSolution te = explicit_solution(m, q1, ExplicitMode::TE);
    ASSERT_LT(max_coord_diff(m, te.q, ic), 1e-10)
        << "q1 = " << show(q1) << "\nTE " << show(te.q) << "\nIC " << show(ic);
    ++tested;
  }
  EXPECT_GE(tested, 25);
}

// solve_explicit (header): "in DE mode x is the angle, unwrapped towards `hint`"; TE carries
// (c, s) of the same angles. With a hint 2 pi away from the reference, DE must follow the hint,
// and explicit_solution in TE and DE mode must return the same representative.
TEST_P(ExplicitRobot, DeUnwrapsTowardsHintAndTeCarriesCosSin) {
  const Model& m = model_;
  const std::vector<double> q1 = active_part(m, m.q_ref);
  std::vector<double> hint = m.q_ref;
  for (int i = m.n_active; i < m.n(); ++i)
    if (m.is_revolute(i)) hint[i] += 2 * M_PI * (i % 2 ? 1 : -1);
  const CoordState<double> de = solve_explicit(m, q1, ExplicitMode::DE, hint);
  const CoordState<double> te = solve_explicit(m, q1, ExplicitMode::TE);
  const ExplicitSolution se = explicit_solution(m, q1, ExplicitMode::DE, {}, hint);
  const ExplicitSolution st = explicit_solution(m, q1, ExplicitMode::TE, {}, hint);
  for (int i = m.n_active; i < m.n(); ++i) {
    if (!m.is_revolute(i)) {
      EXPECT_NEAR(de[i].x, te[i].x, 1e-12) << m.coord_name[i];
      continue;
    }
    EXPECT_NEAR(te[i].c, std::cos(m.q_ref[i]), 1e-12) << m.coord_name[i];
    EXPECT_NEAR(te[i].s, std::sin(m.q_ref[i]), 1e-12) << m.coord_name[i];
    EXPECT_NEAR(te[i].c * te[i].c + te[i].s * te[i].s, 1.0, 1e-12) << m.coord_name[i];
    EXPECT_NEAR(st.q[i], hint[i], 1e-9) << "TE angle of " << m.coord_name[i] << " not unwrapped towards the hint";
    int loop = -1;
    for (const Loop& L : m.loops)
      if (std::find(L.solves.begin(), L.solves.end(), i) != L.solves.end()) loop = L.index;
    const bool para = loop >= 0 && m.loops[loop].plan.kind == ExplicitPlan::Kind::Parallelogram;
    EXPECT_NEAR(de[i].x, hint[i], 1e-9)
        << (para ? "BUG (include/loopdyn/kinematics/explicit_constraints.hpp, solve_explicit: the parallelogram "
                   "branch 'continue's before the DE unwrap): "
                 : "")
        << "DE angle of " << m.coord_name[i] << " (loop " << loop + 1 << ") ignores the hint";
    EXPECT_NEAR(se.q[i], st.q[i], 1e-9) << "explicit_solution DE vs TE for " << m.coord_name[i]
                                        << " with the same hint";
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ExplicitRobot, testing::ValuesIn(robot_files()), param_name);

// ---------------------------------------------------------------------------------------------
// KR 700 PA type: parallelogram identities against circle intersection and hand geometry

class Kr700Type : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    path_ = source_path(GetParam());
    ASSERT_TRUE(file_exists(GetParam()));
    model_ = load_model(path_);
  }
  std::string path_;
  Model model_;
};

// Removable 0/0 points of trigonometric elimination (one public implementation returns NaN at the
// zero pose q2 = pi/2 of the KR 700 PA type): the explicit solution must be finite and correct
// there, with the identities and with the circle-intersection form.
TEST_P(Kr700Type, ZeroPoseAndNeighboursAreFiniteAndCorrect) {
  const double h = M_PI / 2;
  const std::vector<std::vector<double>> poses = {
      {0, h, h, 0}, {0.3, h, 1.1, -0.4}, {-1.2, 0.9, h, 0.7}, {0, h, h, 0.5}, {2.0, 0.7854, 1.5708, 0}};
  const Model* m = &model_;
  for (const ExplicitOptions eo : {ExplicitOptions{true}, ExplicitOptions{false}}) {
    for (const auto& q1 : poses) {
      const std::vector<double> qd1 = {0.3, -0.7, 0.5, 0.2}, qdd1 = {-0.4, 0.6, 0.9, -0.1};
      for (ExplicitMode mode : {ExplicitMode::TE, ExplicitMode::DE}) {
        const ExplicitSolution s = explicit_solution(*m, q1, qd1, qdd1, mode, eo);
        for (int i = 0; i < m->n(); ++i) {
          ASSERT_TRUE(std::isfinite(s.q[i]) && std::isfinite(s.qd[i]) && std::isfinite(s.qdd[i]))
              << m->coord_name[i] << " at " << show(q1);
        }
        EXPECT_LT(max_abs(constraint_residual(*m, s.q)), 1e-12) << show(q1);
        const std::vector<double> ic = newton_passive(*m, q1, s.q);
        EXPECT_LT(max_coord_diff(*m, s.q, ic), 1e-12) << show(s.q) << " vs " << show(ic);
        const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(qd1.data(), 4);
        const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(qdd1.data(), 4);
        const ImplicitRates r = implicit_rates(*m, s.q, as_span(a), as_span(b));
        for (int i = 0; i < m->n_passive; ++i) {
          EXPECT_NEAR(s.qd[4 + i], r.qd2[i], 1e-10 * std::max(1.0, std::abs(r.qd2[i]))) << show(q1);
          EXPECT_NEAR(s.qdd[4 + i], r.qdd2[i], 1e-10 * std::max(1.0, std::abs(r.qdd2[i]))) << show(q1);
        }
      }
    }
  }
}

// The loops as parallelogram identities and as circle intersections are the same mechanism.
TEST_P(Kr700Type, ParallelogramIdentitiesEqualCircleIntersection) {
  const ExplicitOptions circles{false};
  ASSERT_TRUE(model_.has_explicit);
  ASSERT_EQ(explicit_form_problem(model_, circles), "");
  for (const Loop& L : model_.loops)
    EXPECT_EQ(L.plan.kind, ExplicitPlan::Kind::Parallelogram) << "loop " << L.index + 1;
  for (const Loop& L : model_.loops)
    EXPECT_EQ(L.circle_plan.kind, ExplicitPlan::Kind::CircleCircle) << "loop " << L.index + 1;
  for (const Loop& L : model_.loops) EXPECT_EQ(&explicit_plan(L, circles), &L.circle_plan);
  std::mt19937_64 rng(53);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0, worst_rate = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> q1 = sample_q1(model_, rng);
    const std::vector<double> qd1 = {u(rng), u(rng), u(rng), u(rng)}, qdd1 = {u(rng), u(rng), u(rng), u(rng)};
    const ExplicitSolution a = explicit_solution(model_, q1, qd1, qdd1, ExplicitMode::TE);
    const ExplicitSolution b = explicit_solution(model_, q1, qd1, qdd1, ExplicitMode::TE, circles);
    worst = std::max(worst, max_coord_diff(model_, a.q, b.q));
    ASSERT_LT(max_coord_diff(model_, a.q, b.q), 1e-12)
        << "q1 = " << show(q1) << "\nidentities " << show(a.q) << "\ncircles    " << show(b.q);
    for (int i = 0; i < model_.n(); ++i) {
      worst_rate = std::max({worst_rate, std::abs(a.qd[i] - b.qd[i]), std::abs(a.qdd[i] - b.qdd[i])});
      ASSERT_NEAR(a.qd[i], b.qd[i], 1e-12 * std::max(1.0, std::abs(a.qd[i]))) << model_.coord_name[i];
      ASSERT_NEAR(a.qdd[i], b.qdd[i], 1e-12 * std::max(1.0, std::abs(a.qdd[i]))) << model_.coord_name[i];
    }
  }
  std::printf("[ identities vs circles ] %s: max angle difference %.3g, rate difference %.3g\n", GetParam().c_str(),
              worst, worst_rate);
}

// Independent geometry: the link-arm parallelogram A-B-C-D keeps DC parallel to AB (eta16 = q2),
// the arm parallelogram keeps the wrist (frame 4 x axis) horizontal, so the flange axis z5 is
// vertical -- exactly for kr700pa.yaml (angles derived exactly), tilted by the rounding of the
// 4-digit table angles (about 8.5e-6 rad, docs/domain.md) for kr700pa_table.yaml.
TEST_P(Kr700Type, ParallelogramsKeepTheFlangeVertical) {
  const Model& m = model_;
  const bool table = GetParam().find("table") != std::string::npos;
  const int eta16 = m.coord_index("eta16");
  ASSERT_GE(eta16, 0);
  std::mt19937_64 rng(54);
  double tilt_min = 1, tilt_max = 0, worst_eta = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng);
    const ExplicitSolution s = explicit_solution(m, q1, ExplicitMode::TE);
    worst_eta = std::max(worst_eta, std::abs(std::remainder(s.q[eta16] - q1[1], 2 * M_PI)));
    const auto T = forward_kinematics(m, s.q);
    const Vec3<double> z5 = T[5].R.col(2), x4 = T[4].R.col(0);
    const double tilt = std::atan2(std::hypot(z5.x, z5.y), std::abs(z5.z));
    tilt_min = std::min(tilt_min, tilt);
    tilt_max = std::max(tilt_max, tilt);
    // x4 is the horizontal wrist direction exactly when z5 is vertical: their tilts are equal
    EXPECT_NEAR(std::abs(x4.z), std::sin(tilt), 1e-12) << show(q1);
  }
  EXPECT_LT(worst_eta, 1e-12) << "eta16 - q2";
  std::printf("[ flange tilt ] %s: %.3g .. %.3g rad, |eta16 - q2| <= %.3g\n", GetParam().c_str(), tilt_min, tilt_max,
              worst_eta);
  if (!table) {
    EXPECT_LT(tilt_max, 1e-12);
  } else {
    // the rounding of phi79 (3.7e-6) and phi410 (4.8e-6) adds up; the parallelograms keep it constant
    EXPECT_GT(tilt_min, 8.0e-6);
    EXPECT_LT(tilt_max, 9.0e-6);
    EXPECT_LT(tilt_max - tilt_min, 1e-9);
  }
}

std::vector<std::string> kr_files() {
  std::vector<std::string> v = {"robots/kr700pa.yaml", "robots/kr700pa_table.yaml"};
  return v;
}
INSTANTIATE_TEST_SUITE_P(Robots, Kr700Type, testing::ValuesIn(kr_files()), param_name);

// ---------------------------------------------------------------------------------------------
// No explicit form

void expect_no_explicit_form(const Model& m, const std::string& loop_text) {
  ASSERT_FALSE(m.has_explicit);
  const std::vector<double> q1 = active_part(m, m.q_ref);
  for (ExplicitMode mode : {ExplicitMode::TE, ExplicitMode::DE}) {
    try {
      solve_explicit(m, q1, mode);
      ADD_FAILURE() << "solve_explicit succeeded on a model without explicit form";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(loop_text), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("no explicit form"), std::string::npos) << e.what();
    }
    EXPECT_THROW(explicit_solution(m, q1, mode), InputError);
  }
}

TEST(ExplicitConstraints, SpatialLoopHasNoExplicitForm) {
  const Model m = load_model_from_string(spatial_7r_yaml(), "spatial7r.yaml");
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_FALSE(m.loops[0].planar);
  EXPECT_EQ(m.loops[0].plan.kind, ExplicitPlan::Kind::None);
  expect_no_explicit_form(m, "loop 1 (frame 8 closes frame 7)");
  EXPECT_NE(m.loops[0].plan.reason.find("spatial"), std::string::npos) << m.loops[0].plan.reason;
}

TEST(ExplicitConstraints, SpatialFixtureHasNoExplicitForm) {
  const std::string path = source_path("tests/data/bennett.yaml");
  ASSERT_TRUE(file_exists("tests/data/bennett.yaml"));
  const Model m = load_model(path);
  ASSERT_FALSE(m.loops.empty());
  const Loop& L = m.loops[0];
  expect_no_explicit_form(m, fmt::format("loop 1 (frame {} closes frame {})", L.closing, L.target));
}

}  // namespace
