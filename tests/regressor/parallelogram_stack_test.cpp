// The generated stack of N parallelograms (tests/support/parallelogram_stack.hpp), N = 1..4: its
// structure (N active, 3N passive coordinates, N parallelogram loops solved by their identities),
// its kinematics (TE, DE, IC and the circle plans agree with each other and with the hand-derived
// identities rho_k = pi - phi_k, eta_k = xi_k = phi_k), its base parameters (3N by the numeric rank
// with a clear gap, the same by the symbolic regrouping; the header derives 3N from the equivalent
// planar N-link chain), and its closed-chain inverse dynamics (IC and TE agree).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "support/parallelogram_stack.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using loopdyn::test::coord_diff;
using loopdyn::test::max_coord_diff;
using loopdyn::test::parallelogram_stack_yaml;
using loopdyn::test::sample_q1;
using loopdyn::test::show;
using loopdyn::test::uniform;

constexpr int kPoses = 50;  // random poses per stack and check

TEST(ParallelogramStackText, IsDeterministicAndRejectsBadSizes) {
  EXPECT_EQ(parallelogram_stack_yaml(3), parallelogram_stack_yaml(3));
  EXPECT_NE(parallelogram_stack_yaml(3), parallelogram_stack_yaml(4));
  EXPECT_NO_THROW(parallelogram_stack_yaml(loopdyn::test::kMaxParallelogramStages));
  for (int bad : {0, -1, loopdyn::test::kMaxParallelogramStages + 1}) {
    try {
      parallelogram_stack_yaml(bad);
      ADD_FAILURE() << bad << " stages accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fmt::format("{} stages requested; give 1 to", bad)), std::string::npos)
          << e.what();
    }
  }
}

/// The stack of N = GetParam() stages (its parallelograms have both plans: identities and circle
/// intersection, which codegen also traces).
class ParallelogramStack : public testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    n_ = GetParam();
    const std::string text = parallelogram_stack_yaml(n_);
    const std::string file = fmt::format("parallelogram_stack_{}.yaml", n_);
    model_ = load_model_from_string(text, file);
  }
  int n_ = 0;
  Model model_;
};

TEST_P(ParallelogramStack, HasNParallelogramLoopsSolvedByIdentities) {
  const Model& m = model_;
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  EXPECT_EQ(m.n_active, n_);
  EXPECT_EQ(m.n_passive, 3 * n_);
  EXPECT_EQ(m.bodies.size(), static_cast<size_t>(3 * n_));
  ASSERT_EQ(m.loops.size(), static_cast<size_t>(n_));
  EXPECT_TRUE(m.has_explicit);
  EXPECT_EQ(m.passive_rank, 3 * n_);
  for (const Loop& loop : m.loops) {
    const std::string which = fmt::format("loop {}", loop.index + 1);
    EXPECT_TRUE(loop.planar) << which;
    EXPECT_EQ(loop.cls, LoopClass::Parallelogram) << which;
    EXPECT_EQ(loop.plan.kind, ExplicitPlan::Kind::Parallelogram) << which;
    // stage k's loop: its crank phi_k is the only known coordinate of the identities
    ASSERT_EQ(loop.plan.known_coords.size(), 1u) << which;
    EXPECT_EQ(loop.plan.known_coords[0], loop.index) << which;
    EXPECT_EQ(loop.plan.unknown_coords.size(), 3u) << which;
  }
  // the same loops by circle intersection, for the cross-check
  EXPECT_EQ(explicit_form_problem(m, ExplicitOptions{false}), "");
  for (const Loop& loop : m.loops) EXPECT_EQ(loop.circle_plan.kind, ExplicitPlan::Kind::CircleCircle);
}

TEST_P(ParallelogramStack, TeDeIcAndCirclesAgreeWithTheIdentities) {
  const Model& m = model_;
  std::mt19937_64 rng(700 + n_);
  double worst = 0;
  for (int it = 0; it < kPoses; ++it) {
    const std::vector<double> q1 = sample_q1(m, rng);
    const std::string where = "q1 = " + show(q1);
    const ExplicitSolution te = explicit_solution(m, q1, ExplicitMode::TE);
    const ExplicitSolution de = explicit_solution(m, q1, ExplicitMode::DE);
    const ExplicitSolution circles = explicit_solution(m, q1, ExplicitMode::TE, ExplicitOptions{false});
    const std::vector<double> ic = assemble(m, q1);  // Newton, continued from the reference
    // hand-derived: the parallel mode of stage k, q2 = (rho_k, eta_k, xi_k) per stage
    std::vector<double> expected = q1;
    for (int k = 0; k < n_; ++k)
      for (double v : {M_PI - q1[k], q1[k], q1[k]}) expected.push_back(v);
    for (const auto& [name, q] :
         {std::pair{"TE", &te.q}, std::pair{"DE", &de.q}, std::pair{"circles", &circles.q}, std::pair{"IC", &ic}}) {
      const double e = max_coord_diff(m, *q, expected);
      worst = std::max(worst, e);
      ASSERT_LT(e, 1e-10) << name << " at " << where << "\n"
                          << name << " " << show(*q) << "\nexpected " << show(expected);
    }
    for (int i = 0; i < m.n(); ++i) ASSERT_LT(std::abs(coord_diff(m, i, te.q[i], de.q[i])), 1e-12) << where;
  }
  std::printf("[ stack %d ] TE/DE/IC/circles against the identities: max %.3g over %d poses\n", n_, worst, kPoses);
}

TEST_P(ParallelogramStack, HasThreeBaseParametersPerStage) {
  const Model& m = model_;
  const NumericBase num = numeric_base_parameters(m);
  EXPECT_EQ(num.standard, 30 * n_);
  EXPECT_EQ(num.rank, 3 * n_);
  EXPECT_TRUE(num.clear) << "gap " << num.gap;
  EXPECT_GE(num.gap, 1e6);
  EXPECT_TRUE(num.warnings.empty()) << num.warnings.front();
  const BaseParameterSet sym = symbolic_base_parameters(m);
  EXPECT_TRUE(sym.agree);
  EXPECT_EQ(sym.base, 3 * n_);
  EXPECT_EQ(sym.parameters.size(), static_cast<size_t>(3 * n_));
  EXPECT_LT(sym.torque_check, 1e-10);
}

TEST_P(ParallelogramStack, InverseDynamicsByIcAndTeAgree) {
  const Model& m = model_;
  const Eigen::VectorXd X = standard_parameters(m).values;
  std::mt19937_64 rng(900 + n_);
  double worst = 0;
  for (int it = 0; it < kPoses; ++it) {
    const std::vector<double> q1 = sample_q1(m, rng);
    const std::vector<double> qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 2.0, rng);
    const Eigen::VectorXd ic = inverse_dynamics(m, X, closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC), qd1, qdd1);
    const Eigen::VectorXd te = inverse_dynamics(m, X, closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE), qd1, qdd1);
    const double e = (ic - te).cwiseAbs().maxCoeff() / te.cwiseAbs().maxCoeff();
    worst = std::max(worst, e);
    ASSERT_LT(e, 1e-10) << "q1 = " << show(q1) << "\nIC " << show(ic) << "\nTE " << show(te);
  }
  std::printf("[ stack %d ] inverse dynamics IC against TE: max relative %.3g over %d states\n", n_, worst, kPoses);
}

INSTANTIATE_TEST_SUITE_P(Stages, ParallelogramStack, testing::Range(1, 5),
                         [](const testing::TestParamInfo<int>& info) { return fmt::format("N{}", info.param); });

}  // namespace
