// Long-run stability (label 'long', skipped by scripts/test.sh and CI; run with ctest -L long): 10 000
// random point-to-point moves (quintic, 16 steps each) within the limits of every shipped robot. Along
// them the explicit solution (TE), the implicit one (IC, Newton continued from the previous step) and
// the generated code (the passive and feedforward programs, interpreted by codegen::evaluate) must
// agree at every step: a branch flip of either solution would show as a jump between them, a singular
// pose inside the limits as an exception.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/parameters.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

constexpr int kMoves = 10000;
constexpr int kSteps = 16;

/// Difference of two coordinates; angles modulo 2 pi (TE and the generated code keep passive angles
/// within pi of the reference, IC continues them through a full turn of a crank).
double coordinate_difference(const Model& m, int c, double a, double b) {
  const double d = a - b;
  if (m.frames[m.coord_frame[c]].type != JointType::Revolute) return std::abs(d);
  return std::abs(std::atan2(std::sin(d), std::cos(d)));
}

class LongRun : public testing::TestWithParam<std::string> {};

TEST_P(LongRun, ExplicitImplicitAndGeneratedCodeAgreeAlongRandomMoves) {
  const Model m = load_model(source_path(GetParam()));
  if (m.loops.empty() || !explicit_form_problem(m).empty()) GTEST_SKIP() << "no loops or no explicit form";
  const codegen::GeneratedCode g = codegen::generate_code(m);
  const codegen::Program& passive = g.program("passive");
  const codegen::Program& feedforward = g.program("feedforward");
  const Eigen::VectorXd X = standard_parameters(m).values;
  const int n1 = m.n_active;
  std::mt19937_64 rng(20261218);
  std::vector<double> from(m.q_ref.begin(), m.q_ref.begin() + n1), q_ic = m.q_ref;
  double worst_q = 0, worst_rates = 0, worst_code_q = 0, worst_tau = 0;
  int failures = 0;
  for (int move = 0; move < kMoves && failures < 5; ++move) {
    const std::vector<double> to = sample_q1(m, rng);
    for (int step = 1; step <= kSteps; ++step) {
      const double s = static_cast<double>(step) / kSteps;  // quintic rest-to-rest over a unit time
      const double p = s * s * s * (10 - 15 * s + 6 * s * s), v = 30 * s * s * (1 - s) * (1 - s),
                   a = 60 * s * (1 - s) * (1 - 2 * s);
      std::vector<double> q1(n1), qd1(n1), qdd1(n1);
      for (int i = 0; i < n1; ++i) {
        const double d = to[i] - from[i];
        q1[i] = from[i] + d * p;
        qd1[i] = d * v;
        qdd1[i] = d * a;
      }
      const std::string where = fmt::format("move {} step {}: q1 = ({:.6g})", move, step, fmt::join(q1, ", "));
      try {
        const ClosedState te = closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE);
        const ClosedState ic = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC, q_ic);
        q_ic = ic.q;
        for (int c = 0; c < m.n(); ++c) {
          worst_q = std::max(worst_q, coordinate_difference(m, c, te.q[c], ic.q[c]));
          worst_rates = std::max({worst_rates, std::abs(te.qd[c] - ic.qd[c]) / std::max(1.0, std::abs(te.qd[c])),
                                  std::abs(te.qdd[c] - ic.qdd[c]) / std::max(1.0, std::abs(te.qdd[c]))});
        }
        const auto code = codegen::evaluate(passive, {q1, qd1, qdd1});
        for (int c = n1; c < m.n(); ++c)
          worst_code_q = std::max(worst_code_q, coordinate_difference(m, c, code[0][c - n1], te.q[c]));
        const Eigen::VectorXd tau = inverse_dynamics(m, X, te, qd1, qdd1);
        const auto tau_code = codegen::evaluate(feedforward, {q1, qd1, qdd1, g.base_values})[0];
        for (int i = 0; i < n1; ++i)
          worst_tau = std::max(worst_tau, std::abs(tau_code[i] - tau[i]) / std::max(1.0, tau.cwiseAbs().maxCoeff()));
      } catch (const NumericalError& e) {
        ADD_FAILURE() << where << ": " << e.what();
        ++failures;
      }
      if (worst_q > 1e-8 || worst_code_q > 1e-8) {
        ADD_FAILURE() << where << ": the solutions part (a branch flip?): TE-IC " << worst_q << ", code-TE "
                      << worst_code_q;
        ++failures;
        worst_q = worst_code_q = 0;
      }
    }
    from = to;
  }
  // Tolerances: Newton stops at a residual of about 1e-12 (positions agree to 1e-10 and better); the
  // rates follow from the positions through J2^-1, amplified by its condition within the limits; the
  // generated feedforward and the library evaluate the same dynamics in a different order (1e-10).
  EXPECT_LT(worst_q, 1e-8);
  EXPECT_LT(worst_rates, 1e-6);
  EXPECT_LT(worst_code_q, 1e-8);
  EXPECT_LT(worst_tau, 1e-10);
  std::cout << fmt::format("[ long run ] {}: {} moves x {} steps: |TE - IC| q {:.2g}, rates {:.2g}; code q {:.2g}, "
                           "tau {:.2g}\n",
                           GetParam(), kMoves, kSteps, worst_q, worst_rates, worst_code_q, worst_tau);
}

INSTANTIATE_TEST_SUITE_P(ShippedRobots, LongRun, testing::ValuesIn(robot_files(false)), param_name);

}  // namespace
}  // namespace loopdyn::test
