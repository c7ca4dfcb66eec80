// solve_point: the three methods at one point against each other and against the lower-level
// solvers they use.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/kinematics/solve_point.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

class SolvePoint : public RobotFileTest {};

// TE, DE and IC give the same passive coordinates, rates and accelerations (1e-10, the explicit
// form's jets against B = -J2^-1 J1), close the loops, and equal explicit_solution / assemble +
// implicit_rates called directly.
TEST_P(SolvePoint, MethodsAgreeAndEqualTheSolversTheyUse) {
  const Model& m = model_;
  if (!m.has_explicit || m.loops.empty()) GTEST_SKIP() << "no explicit form";
  std::mt19937_64 rng(91);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng, 0.3);
    std::vector<double> qd1(q1.size()), qdd1(q1.size());
    for (size_t i = 0; i < q1.size(); ++i) {
      qd1[i] = u(rng);
      qdd1[i] = u(rng);
    }
    const PointSolution te = solve_point(m, q1, qd1, qdd1, KinematicsMethod::TE);
    const PointSolution de = solve_point(m, q1, qd1, qdd1, KinematicsMethod::DE);
    const PointSolution ic = solve_point(m, q1, qd1, qdd1, KinematicsMethod::IC, {}, te.q);
    for (const PointSolution* p : {&te, &de, &ic}) {
      ASSERT_EQ(p->q.size(), static_cast<size_t>(m.n()));
      ASSERT_EQ(p->qd.size(), static_cast<size_t>(m.n()));
      ASSERT_EQ(p->qdd.size(), static_cast<size_t>(m.n()));
      EXPECT_LT(p->residual, 1e-10) << show(q1);
      for (int i = 0; i < m.n(); ++i) {
        EXPECT_LT(std::abs(coord_diff(m, i, p->q[i], te.q[i])), 1e-10) << m.coord_name[i];
        EXPECT_NEAR(p->qd[i], te.qd[i], 1e-10 * std::max(1.0, std::abs(te.qd[i]))) << m.coord_name[i];
        EXPECT_NEAR(p->qdd[i], te.qdd[i], 1e-9 * std::max(1.0, std::abs(te.qdd[i]))) << m.coord_name[i];
      }
    }
    const ExplicitSolution e = explicit_solution(m, q1, qd1, qdd1, ExplicitMode::TE);
    EXPECT_EQ(e.q, te.q);
    EXPECT_EQ(e.qd, te.qd);
    const std::vector<double> q = assemble(m, q1, te.q);
    const ImplicitRates r = implicit_rates(m, q, qd1, qdd1);
    EXPECT_EQ(ic.q, q);
    for (int i = 0; i < m.n_passive; ++i) EXPECT_EQ(ic.qd[static_cast<size_t>(m.n_active + i)], r.qd2[i]);
  }
}

// Without rates, no rates; with velocities only, no accelerations.
TEST_P(SolvePoint, RatesOnlyWhenGiven) {
  const Model& m = model_;
  const std::vector<double> q1(m.q_ref.begin(), m.q_ref.begin() + m.n_active), qd1(q1.size(), 0.3);
  for (KinematicsMethod km : {KinematicsMethod::TE, KinematicsMethod::IC}) {
    if (km != KinematicsMethod::IC && !m.has_explicit) continue;
    const PointSolution p = solve_point(m, q1, {}, {}, km);
    EXPECT_EQ(p.q.size(), static_cast<size_t>(m.n()));
    EXPECT_TRUE(p.qd.empty());
    EXPECT_TRUE(p.qdd.empty());
    const PointSolution v = solve_point(m, q1, qd1, {}, km);
    EXPECT_EQ(v.qd.size(), static_cast<size_t>(m.n()));
    EXPECT_TRUE(v.qdd.empty());
    for (int i = 0; i < m.n(); ++i) EXPECT_LT(std::abs(coord_diff(m, i, p.q[i], m.q_ref[i])), 1e-10);
  }
  EXPECT_EQ(default_method(m), m.has_explicit ? KinematicsMethod::TE : KinematicsMethod::IC);
}

INSTANTIATE_TEST_SUITE_P(Robots, SolvePoint, testing::ValuesIn(robot_files()), param_name);

}  // namespace
}  // namespace loopdyn::test
