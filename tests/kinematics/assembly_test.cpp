// Assembly (implicit form, "IC"): Newton on h(q1, q2) = 0 and continuation along a path.
//
// Oracles: the residual itself (re-evaluated here), the reference configuration, the explicit
// solution by circle intersection / parallelogram identities (a second implementation) along
// paths, and hand-derived four-bar geometry for the workspace boundary.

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
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

// this file's messages print 15 significant digits (hides test::show)
std::string show(const std::vector<double>& v) { return test::show(v, 15); }

class AssemblyRobot : public loopdyn::test::RobotFileTest {
 protected:
  void SetUp() override {
    RobotFileTest::SetUp();
    if (HasFatalFailure() || IsSkipped()) return;
    if (model_.loops.empty()) GTEST_SKIP() << "open chain";
  }
};

TEST_P(AssemblyRobot, NewtonFromReferenceConverges) {
  const Model& m = model_;
  NewtonReport rep;
  const std::vector<double> q = newton_passive(m, active_part(m, m.q_ref), m.q_ref, &rep);
  EXPECT_LT(rep.residual, 1e-12);
  EXPECT_LT(max_abs(constraint_residual(m, q)), 1e-12);
  EXPECT_LT(max_coord_diff(m, q, m.q_ref), 1e-12) << show(q) << " vs reference " << show(m.q_ref);
}

TEST_P(AssemblyRobot, NewtonFromPerturbedStartsReturnsToReference) {
  const Model& m = model_;
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  double worst = 0;
  for (int k = 0; k < 20; ++k) {
    std::vector<double> start = m.q_ref;
    for (int i = m.n_active; i < m.n(); ++i) start[i] += m.is_revolute(i) ? u(rng) : 0.2 * u(rng);
    NewtonReport rep;
    const std::vector<double> q = newton_passive(m, active_part(m, m.q_ref), start, &rep);
    ASSERT_LT(rep.residual, 1e-12) << "from " << show(start);
    // re-evaluated independently of the report
    ASSERT_LT(max_abs(constraint_residual(m, q)), 1e-12) << "from " << show(start);
    // the solution is the reference: cond(J2) * 1e-15 at most
    worst = std::max(worst, max_coord_diff(m, q, m.q_ref));
    ASSERT_LT(max_coord_diff(m, q, m.q_ref), 1e-10) << show(q) << " vs reference " << show(m.q_ref);
    EXPECT_LT(rep.iterations, 20);
  }
  std::printf("[ Newton perturbed ] %s: max deviation from q_ref %.3g\n", GetParam().c_str(), worst);
}

TEST_P(AssemblyRobot, NewtonAtRandomActiveValuesFromPerturbedSolution) {
  const Model& m = model_;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1e-2, 1e-2);
  for (int k = 0; k < 50; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng);
    std::vector<double> q;
    try {
      q = assemble(m, q1);
    } catch (const NumericalError&) {
      continue;  // paths through singular poses are tested below
    }
    std::vector<double> start = q;
    for (int i = m.n_active; i < m.n(); ++i) start[i] += u(rng);
    NewtonReport rep;
    const std::vector<double> r = newton_passive(m, q1, start, &rep);
    ASSERT_LT(rep.residual, 1e-12);
    ASSERT_LT(max_coord_diff(m, r, q), 1e-9) << show(r) << " vs " << show(q);
  }
}

// Along straight paths inside the limits, a mechanism without singular poses keeps the sign of
// det(J2) (its assembly mode). A path that crosses a singular pose must be reported by assemble(),
// never followed silently.
TEST_P(AssemblyRobot, PassiveJacobianSignConstantInsideLimits) {
  const Model& m = model_;
  if (m.n_constraint_eq != m.n_passive) GTEST_SKIP() << "J2 is not square (redundant equations)";
  const int sign0 = passive_jacobian_sign(m, m.q_ref);
  ASSERT_NE(sign0, 0) << "reference is singular";
  std::mt19937_64 rng(43);
  for (int path = 0; path < 6; ++path) {
    std::vector<double> a(static_cast<size_t>(m.n_active)), b(a.size());
    for (int i = 0; i < m.n_active; ++i) {
      const auto bd = bounds(m, i);
      std::uniform_real_distribution<double> u(bd[0], bd[1]);
      a[i] = u(rng);
      b[i] = u(rng);
    }
    // get onto the path's start by continuation from the reference, then walk the path
    std::vector<double> q;
    try {
      q = assemble(m, a);
    } catch (const NumericalError& e) {
      ADD_FAILURE() << "cannot reach " << show(a) << " inside the limits from the reference: " << e.what();
      continue;
    }
    ASSERT_EQ(passive_jacobian_sign(m, q), sign0) << "at " << show(q);
    const int N = 60;
    for (int k = 1; k <= N; ++k) {
      const std::vector<double> q1 = path_point(a, b, k, N);
      try {
        q = assemble(m, q1, q);
      } catch (const NumericalError& e) {
        ADD_FAILURE() << "path " << show(a) << " -> " << show(b) << " inside the limits fails at " << show(q1) << ": "
                      << e.what();
        break;
      }
      ASSERT_EQ(passive_jacobian_sign(m, q), sign0) << "at " << show(q) << " on path " << path;
    }
  }
}

// Continuation keeps the reference's assembly mode: compared with the explicit solution, whose
// branch is fixed at the reference, at every step (angles modulo 2 pi).
TEST_P(AssemblyRobot, ContinuationStaysOnExplicitBranch) {
  const Model& m = model_;
  if (!m.has_explicit) GTEST_SKIP() << "no explicit form";
  std::mt19937_64 rng(44);
  double worst = 0;
  for (int path = 0; path < 4; ++path) {
    const std::vector<double> b = sample_q1(m, rng);
    std::vector<double> q = m.q_ref;
    const std::vector<double> a = active_part(m, q);
    const int N = 40;
    for (int k = 1; k <= N; ++k) {
      const std::vector<double> q1 = path_point(a, b, k, N);
      try {
        q = assemble(m, q1, q);
      } catch (const NumericalError& e) {
        // a reported branch change is acceptable here (tested above); a silent one is not
        break;
      }
      const ExplicitSolution te = explicit_solution(m, q1, ExplicitMode::TE);
      worst = std::max(worst, max_coord_diff(m, q, te.q));
      ASSERT_LT(max_coord_diff(m, q, te.q), 1e-9) << "IC " << show(q) << "\nTE " << show(te.q);
    }
  }
  std::printf("[ IC path vs TE   ] %s: max difference %.3g\n", GetParam().c_str(), worst);
}

INSTANTIATE_TEST_SUITE_P(Robots, AssemblyRobot, testing::ValuesIn(robot_files()), param_name);

// ---------------------------------------------------------------------------------------------
// Four-bar specifics

// The crank-rocker of robots/fourbar.yaml turns fully: one call to assemble() over the whole
// crank range and step-by-step continuation both stay on the rocker branch of the explicit form.
TEST(AssemblyFourBar, RockerStaysOnItsBranchOverAFullCrankTurn) {
  const Model m = load_model(source_path("robots/fourbar.yaml"));
  ASSERT_TRUE(m.has_explicit);
  std::vector<double> q = m.q_ref;
  const double phi0 = m.q_ref[0];
  const int sign0 = passive_jacobian_sign(m, m.q_ref);
  for (int k = 1; k <= 180; ++k) {
    const double phi = phi0 + 2 * M_PI * k / 180.0;
    q = assemble(m, std::vector<double>{phi}, q);
    const ExplicitSolution te = explicit_solution(m, std::vector<double>{phi}, ExplicitMode::TE);
    ASSERT_LT(max_coord_diff(m, q, te.q), 1e-10) << "phi = " << phi << "\nIC " << show(q) << "\nTE " << show(te.q);
    ASSERT_EQ(passive_jacobian_sign(m, q), sign0) << "phi = " << phi;
  }
  // after a full turn the rocker is back where it started (no branch change): eta and xi return,
  // rho has wound by -2 pi (the coupler turns back relative to the crank)
  EXPECT_NEAR(q[2], m.q_ref[2], 1e-10);
  EXPECT_NEAR(q[3], m.q_ref[3], 1e-10);
  EXPECT_NEAR(std::remainder(q[1] - m.q_ref[1], 2 * M_PI), 0, 1e-10);
  // one call across a long range
  const std::vector<double> far = assemble(m, std::vector<double>{-3.0});
  const ExplicitSolution te = explicit_solution(m, std::vector<double>{-3.0}, ExplicitMode::TE);
  EXPECT_LT(max_coord_diff(m, far, te.q), 1e-10) << "IC " << show(far) << "\nTE " << show(te.q);
}

/// The hand-solved rocker angle of the four-bar with ground AD on x, crank AB at phi:
/// C is the upper intersection of the circles about B (radius BC) and D (radius DC).
struct FourBarPose {
  double rho, eta, xi;
};
FourBarPose solve_fourbar(double AB, double AD, double BC, double DC, double phi) {
  const double Bx = AB * std::cos(phi), By = AB * std::sin(phi), Dx = AD, Dy = 0;
  const double dx = Dx - Bx, dy = Dy - By, L = std::hypot(dx, dy);
  const double a = (BC * BC - DC * DC + L * L) / (2 * L), hgt = std::sqrt(BC * BC - a * a);
  // the intersection to the left of B -> D (counter-clockwise): the upper one for phi = pi/2
  const double Cx = Bx + a * dx / L - hgt * dy / L, Cy = By + a * dy / L + hgt * dx / L;
  FourBarPose p;
  const double th2 = std::atan2(Cy - By, Cx - Bx);  // = phi + rho + pi
  p.rho = std::remainder(th2 - phi - M_PI, 2 * M_PI);
  p.eta = std::atan2(Cy - Dy, Cx - Dx);
  p.xi = std::remainder(p.eta - th2, 2 * M_PI);
  return p;
}

/// robots/fourbar.yaml with its lengths replaced and a matching reference at phi = pi/2.
std::string fourbar_with(double AB, double AD, double BC, double DC) {
  const FourBarPose p = solve_fourbar(AB, AD, BC, DC, M_PI / 2);
  return fmt::format(R"(loopdyn: 1
name: four-bar l = ({AD}, {AB}, {BC}, {DC})
gravity: [0, -9.81, 0]
constants: {{AB: {AB}, AD: {AD}, BC: {BC}, DC: {DC}}}
frames:
  - {{id: 1, pred: 0, joint: revolute, active: true, var: phi}}
  - {{id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}}
  - {{id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}}
  - {{id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}}
  - {{id: 5, pred: 3, joint: fixed, a: DC, closes: 4}}
reference: {{q: [1.5707963267948966], passive: {{rho: {rho:.17g}, eta: {eta:.17g}, xi: {xi:.17g}}}}}
)",
                     fmt::arg("AB", AB), fmt::arg("AD", AD), fmt::arg("BC", BC), fmt::arg("DC", DC),
                     fmt::arg("rho", p.rho), fmt::arg("eta", p.eta), fmt::arg("xi", p.xi));
}

TEST(AssemblyFourBar, HandSolvedGeometryMatchesNewton) {
  // the oracle above reproduces the shipped reference of robots/fourbar.yaml (to its 10 digits)
  const Model ref = load_model(source_path("robots/fourbar.yaml"));
  const FourBarPose p = solve_fourbar(2, 4.5, 3, 4, M_PI / 2);
  EXPECT_NEAR(p.rho, ref.q_ref[1], 1e-12);
  EXPECT_NEAR(p.eta, ref.q_ref[2], 1e-12);
  EXPECT_NEAR(p.xi, ref.q_ref[3], 1e-12);
  const Model m = load_model_from_string(fourbar_with(2, 5, 3, 3.5), "nongrashof.yaml");
  EXPECT_EQ(m.loops.at(0).grashof, GrashofClass::NonGrashof) << m.loops[0].grashof_detail;
  for (double phi : {-2.2, -1.0, 0.0, 1.0, 2.0, 2.25}) {
    const std::vector<double> q = assemble(m, std::vector<double>{phi});
    const FourBarPose h = solve_fourbar(2, 5, 3, 3.5, phi);
    EXPECT_NEAR(std::remainder(q[1] - h.rho, 2 * M_PI), 0, 1e-10) << "phi = " << phi;
    EXPECT_NEAR(std::remainder(q[2] - h.eta, 2 * M_PI), 0, 1e-10) << "phi = " << phi;
    EXPECT_NEAR(std::remainder(q[3] - h.xi, 2 * M_PI), 0, 1e-10) << "phi = " << phi;
  }
}

// Non-Grashof four-bar l = (AD, AB, BC, DC) = (5, 2, 3, 3.5) (docs/domain.md): the circles about
// B and D intersect only while |BD| <= BC + DC = 6.5, i.e. 29 - 20 cos(phi) <= 42.25,
// cos(phi) >= -0.6625, |phi| <= 2.29495. At phi = pi, |BD| = 7 > 6.5: no assembly exists.
TEST(AssemblyFourBar, PoseOutsideWorkspaceThrowsNamingTheLoop) {
  const Model m = load_model_from_string(fourbar_with(2, 5, 3, 3.5), "nongrashof.yaml");
  const double phi_max = std::acos(-0.6625);
  ASSERT_NEAR(phi_max, 2.29495, 1e-5);
  for (double phi : {M_PI, 2.5, phi_max + 0.02, -2.6}) {
    try {
      newton_passive(m, std::vector<double>{phi}, m.q_ref);
      ADD_FAILURE() << "newton_passive closed the loop at phi = " << phi << ", outside the workspace";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("loop 1 (frame 5 closes frame 4)"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot close"), std::string::npos) << e.what();
    }
    try {
      assemble(m, std::vector<double>{phi});
      ADD_FAILURE() << "assemble closed the loop at phi = " << phi << ", outside the workspace";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("loop 1"), std::string::npos) << e.what();
    }
    try {
      explicit_solution(m, std::vector<double>{phi}, ExplicitMode::TE);
      ADD_FAILURE() << "TE closed the loop at phi = " << phi << ", outside the workspace";
    } catch (const NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("loop 1 (frame 5 closes frame 4)"), std::string::npos) << e.what();
    }
  }
  // just inside the workspace it closes, by both methods
  const std::vector<double> q = assemble(m, std::vector<double>{phi_max - 0.02});
  const ExplicitSolution te = explicit_solution(m, std::vector<double>{phi_max - 0.02}, ExplicitMode::TE);
  EXPECT_LT(max_coord_diff(m, q, te.q), 1e-9) << show(q) << " vs " << show(te.q);
}

// The parallelogram has change points at phi = 0 and phi = pi (all pivots collinear) where the
// crossed anti-parallelogram branches off. Continuation across phi = 0 must either report it
// (NumericalError) or stay on the parallel branch (rho = pi - phi, eta = xi = phi); it must not
// silently return the crossed mode.
TEST(AssemblyParallelogram, ChangePointIsReportedOrPassedOnTheParallelBranch) {
  const std::string path = source_path("robots/parallelogram.yaml");
  ASSERT_TRUE(file_exists("robots/parallelogram.yaml"));
  const Model m = load_model(path);
  for (double step : {0.05, 0.013, 0.1}) {
    for (double target : {-0.5, -1.5707963267948966, -0.02}) {
      std::vector<double> q;
      try {
        q = assemble(m, std::vector<double>{target}, {}, step);
      } catch (const NumericalError& e) {
        EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
        continue;
      }
      EXPECT_NEAR(std::remainder(q[1] - (M_PI - target), 2 * M_PI), 0, 1e-9) << "step " << step << ": " << show(q);
      EXPECT_NEAR(std::remainder(q[2] - target, 2 * M_PI), 0, 1e-9) << "step " << step << ": " << show(q);
      EXPECT_NEAR(std::remainder(q[3] - target, 2 * M_PI), 0, 1e-9) << "step " << step << ": " << show(q);
    }
  }
}

TEST(AssemblyParallelogram, DetJ2VanishesAtTheChangePoint) {
  const std::string path = source_path("robots/parallelogram.yaml");
  ASSERT_TRUE(file_exists("robots/parallelogram.yaml"));
  const Model m = load_model(path);
  // exactly at phi = 0 on the parallel branch J2 is singular: implicit rates must refuse
  const std::vector<double> q0 = {0.0, M_PI, 0.0, 0.0};
  EXPECT_LT(max_abs(constraint_residual(m, q0)), 1e-15);
  EXPECT_THROW(implicit_rates(m, q0), NumericalError);  // sigma_min(J2) ~ 6e-17
  // passive_jacobian_sign is documented to return 0 "when J2 is ... singular"; here J2 is
  // singular to rounding (det ~ 6e-17, sigma_min / sigma_max ~ 3e-17), yet a sign is returned
  const Eigen::MatrixXd J2 = constraint_jacobian(m, q0).rightCols(m.n_passive);
  EXPECT_EQ(passive_jacobian_sign(m, q0), 0)
      << "BUG (src/kinematics/assembly.cpp, passive_jacobian_sign): det(J2) = " << J2.determinant()
      << " at a singular pose is taken at face value (no tolerance), so the sign of rounding noise is returned";
  // and the sign differs on the two sides
  const std::vector<double> qp = {0.1, M_PI - 0.1, 0.1, 0.1}, qm = {-0.1, M_PI + 0.1, -0.1, -0.1};
  EXPECT_EQ(passive_jacobian_sign(m, qp), -passive_jacobian_sign(m, qm));
}

// Bennett linkage (tests/data/bennett.yaml): a spatial overconstrained 4R loop with the closed
// form theta3 = -theta1, theta4 = -theta2, tan(theta1/2) tan(theta2/2) = sqrt(3)
// (sin((alpha2 + alpha1)/2) / sin((alpha2 - alpha1)/2) with alpha1 = pi/6, alpha2 = pi/2).
TEST(AssemblyBennett, NewtonMatchesBennettClosedForm) {
  const std::string path = source_path("tests/data/bennett.yaml");
  ASSERT_TRUE(file_exists("tests/data/bennett.yaml"));
  const Model m = load_model(path);
  ASSERT_EQ(m.n_active, 1);
  ASSERT_EQ(m.n_passive, 3);
  ASSERT_FALSE(m.loops.at(0).planar);
  const double k = std::sin((M_PI / 2 + M_PI / 6) / 2) / std::sin((M_PI / 2 - M_PI / 6) / 2);
  ASSERT_NEAR(k, std::sqrt(3.0), 1e-15);
  auto check = [&](const std::vector<double>& q, double th1) {
    EXPECT_LT(max_abs(constraint_residual(m, q)), 1e-12);
    EXPECT_NEAR(std::remainder(q[2] + th1, 2 * M_PI), 0, 1e-10) << "theta3 = -theta1 at " << show(q);
    EXPECT_NEAR(std::remainder(q[3] + q[1], 2 * M_PI), 0, 1e-10) << "theta4 = -theta2 at " << show(q);
    // tan(t1/2) tan(t2/2) = k  <=>  sin(t1/2) sin(t2/2) = k cos(t1/2) cos(t2/2) (no poles)
    EXPECT_NEAR(std::sin(th1 / 2) * std::sin(q[1] / 2) - k * std::cos(th1 / 2) * std::cos(q[1] / 2), 0, 1e-10)
        << show(q);
  };
  // a full turn of theta1 in both directions, step by step; J2 (6 x 3) keeps full rank well away
  // from singular (sigma_3 / sigma_1 >= 0.109 measured): the mechanism has no singular pose
  double worst = 1;
  for (double dir : {1.0, -1.0}) {
    std::vector<double> q = m.q_ref;
    for (int s = 1; s <= 126; ++s) {
      const double th1 = m.q_ref[0] + dir * 0.05 * s;
      q = assemble(m, std::vector<double>{th1}, q);
      check(q, th1);
      const auto sv = Eigen::JacobiSVD<Eigen::MatrixXd>(constraint_jacobian(m, q).rightCols(3)).singularValues();
      worst = std::min(worst, sv(2) / sv(0));
    }
  }
  EXPECT_GT(worst, 0.1);
}

// The file states that theta1 turns fully without a singular pose; one call to assemble() from
// the reference must therefore reach any theta1 (its internal continuation takes the steps).
TEST(AssemblyBennett, AssembleInOneCallReachesTheWholeRange) {
  const std::string path = source_path("tests/data/bennett.yaml");
  ASSERT_TRUE(file_exists("tests/data/bennett.yaml"));
  const Model m = load_model(path);
  for (double th1 : {3.0, 2.0, 1.0, 0.0, -0.5, -1.0, -2.0, -3.0}) {
    try {
      const std::vector<double> q = assemble(m, std::vector<double>{th1});
      EXPECT_NEAR(std::remainder(q[2] + th1, 2 * M_PI), 0, 1e-10) << show(q);
      EXPECT_LT(max_abs(constraint_residual(m, q)), 1e-12);
    } catch (const NumericalError& e) {
      ADD_FAILURE() << "BUG (src/kinematics/assembly.cpp, assemble: for redundant equations the basis P = "
                       "range_basis(q_from) is fixed for the whole path, and det(P^T J2) changes sign once the "
                       "range of J2 has turned far enough, without any singular pose): assemble(theta1 = "
                    << th1 << ") from the reference: " << e.what();
    }
  }
}

TEST(AssemblyOpenChain, NewtonIsIdentityWithoutPassiveCoordinates) {
  const Model m = load_model_from_string(R"(loopdyn: 1
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, a: 1}
  - {id: 2, pred: 1, joint: prismatic, active: true, var: s2, alpha: pi/2}
)",
                                         "open.yaml");
  EXPECT_EQ(m.n_passive, 0);
  EXPECT_EQ(passive_jacobian_sign(m, m.q_ref), 0);
  const std::vector<double> q = newton_passive(m, std::vector<double>{0.4, 0.2}, m.q_ref);
  EXPECT_EQ(q, (std::vector<double>{0.4, 0.2}));
  EXPECT_EQ(assemble(m, std::vector<double>{0.7, -0.1}), (std::vector<double>{0.7, -0.1}));
}

}  // namespace
