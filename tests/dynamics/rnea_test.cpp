// Open-tree inverse dynamics (RNEA) and its regressor: hand-derived closed forms for simple
// chains, and the identity Y_o X == tau_o between the two code paths.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/rnea.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using loopdyn::test::file_exists;
using loopdyn::test::param_name;
using loopdyn::test::robot_files;
using loopdyn::test::source_path;

std::vector<double> random_vector(size_t n, std::mt19937_64& rng, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

Eigen::VectorXd tau_of(const Model& m, const std::vector<double>& X, const std::vector<double>& q,
                       const std::vector<double>& qd, const std::vector<double>& qdd) {
  const auto t = tree_rnea(m, X, state_from_coordinates(m, q), qd, qdd, m.gravity);
  return Eigen::Map<const Eigen::VectorXd>(t.data(), static_cast<Eigen::Index>(t.size()));
}

TEST(Rnea, PendulumHandDerived) {
  // one revolute joint about z0, gravity -y: tau = ZZ qdd + g (MX cos q - MY sin q)
  const Model m = load_model_from_string(R"(loopdyn: 1
gravity: [0, -9.81, 0]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q}
bodies:
  - {frame: 1, standard: [0.3, 0.01, -0.02, 0.4, 0.03, 2.5, 1.2, -0.4, 0.2, 3.0]}
)");
  for (double q : {-2.0, -0.3, 0.0, 0.7, 2.9}) {
    const double qd = 0.8, qdd = -1.3;
    const Eigen::VectorXd t =
        tau_of(m, std::vector<double>(m.bodies[0].standard.begin(), m.bodies[0].standard.end()), {q}, {qd}, {qdd});
    const double expected = 2.5 * qdd + 9.81 * (1.2 * std::cos(q) - (-0.4) * std::sin(q));
    EXPECT_NEAR(t[0], expected, 1e-12 * std::abs(expected) + 1e-13) << "q = " << q;
  }
}

TEST(Rnea, VerticalSliderHandDerived) {
  // prismatic along z0 under gravity -z: f = M (qdd + g), independent of the first moments
  const Model m = load_model_from_string(R"(loopdyn: 1
frames:
  - {id: 1, pred: 0, joint: prismatic, active: true, var: s}
bodies:
  - {frame: 1, mass: 12, com: [0.1, 0.2, -0.3], inertia_com: {xx: 1, yy: 2, zz: 1.5}}
)");
  const auto& X = m.bodies[0].standard;
  const Eigen::VectorXd t = tau_of(m, std::vector<double>(X.begin(), X.end()), {0.4}, {2.0}, {0.5});
  EXPECT_NEAR(t[0], 12 * (0.5 + 9.81), 1e-12);
}

TEST(Rnea, TwoLinkPlanarArmHandDerived) {
  // classical two-link planar arm (point masses at the link ends), gravity -y:
  // M11 = m1 l1^2 + m2 (l1^2 + l2^2 + 2 l1 l2 c2), M12 = m2 (l2^2 + l1 l2 c2), M22 = m2 l2^2,
  // h = m2 l1 l2 s2; c1 = -h (2 qd1 qd2 + qd2^2), c2 = h qd1^2;
  // g1 = (m1 + m2) g l1 cos q1 + m2 g l2 cos(q1 + q2), g2 = m2 g l2 cos(q1 + q2)
  const double m1 = 3, m2 = 2, l1 = 0.8, l2 = 0.6, g = 9.81;
  const Model m = load_model_from_string(fmt::format(R"(loopdyn: 1
gravity: [0, -{}, 0]
frames:
  - {{id: 1, pred: 0, joint: revolute, active: true, var: q1}}
  - {{id: 2, pred: 1, joint: revolute, active: true, var: q2, a: {}}}
bodies:
  - {{frame: 1, mass: {}, com: [{}, 0, 0]}}
  - {{frame: 2, mass: {}, com: [{}, 0, 0]}}
)",
                                                     g, l1, m1, l1, m2, l2));
  const ParameterSet P = standard_parameters(m);
  const std::vector<double> X(P.values.data(), P.values.data() + P.values.size());
  std::mt19937_64 rng(7);
  for (int it = 0; it < 50; ++it) {
    const auto q = random_vector(2, rng, 3), qd = random_vector(2, rng, 2), qdd = random_vector(2, rng, 2);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]), h = m2 * l1 * l2 * s2;
    const double M11 = m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2 * l1 * l2 * c2), M12 = m2 * (l2 * l2 + l1 * l2 * c2),
                 M22 = m2 * l2 * l2;
    const double t1 = M11 * qdd[0] + M12 * qdd[1] - h * (2 * qd[0] * qd[1] + qd[1] * qd[1]) +
                      (m1 + m2) * g * l1 * std::cos(q[0]) + m2 * g * l2 * std::cos(q[0] + q[1]);
    const double t2 = M12 * qdd[0] + M22 * qdd[1] + h * qd[0] * qd[0] + m2 * g * l2 * std::cos(q[0] + q[1]);
    const Eigen::VectorXd t = tau_of(m, X, q, qd, qdd);
    EXPECT_NEAR(t[0], t1, 1e-12 * (1 + std::abs(t1)));
    EXPECT_NEAR(t[1], t2, 1e-12 * (1 + std::abs(t2)));
  }
}

class RneaRobot : public testing::TestWithParam<std::string> {};

TEST_P(RneaRobot, RegressorTimesParametersIsRnea) {
  ASSERT_TRUE(file_exists(GetParam()));
  const Model m = load_model(source_path(GetParam()));
  const size_t n = static_cast<size_t>(m.n()), p = 10 * m.bodies.size();
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int it = 0; it < 200; ++it) {
    const auto X = random_vector(p, rng, 5);  // any parameters, physical or not: the identity is linear
    const auto q = random_vector(n, rng, 3), qd = random_vector(n, rng, 2), qdd = random_vector(n, rng, 2);
    const Eigen::VectorXd t = tau_of(m, X, q, qd, qdd);
    const auto Y = tree_regressor(m, state_from_coordinates(m, q), qd, qdd, m.gravity);
    for (size_t i = 0; i < n; ++i) {
      double y = 0;
      for (size_t k = 0; k < p; ++k) y += Y[i][k] * X[k];
      worst = std::max(worst, std::abs(y - t[static_cast<Eigen::Index>(i)]) / (1 + t.norm()));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST_P(RneaRobot, TreeMassMatrixSymmetricAndVelocityTermsQuadratic) {
  ASSERT_TRUE(file_exists(GetParam()));
  const Model m = load_model(source_path(GetParam()));
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(5);
  for (int it = 0; it < 50; ++it) {
    const auto q = random_vector(static_cast<size_t>(m.n()), rng, 3),
               qd = random_vector(static_cast<size_t>(m.n()), rng, 2);
    const TreeTerms t = tree_terms(m, P.values, q, qd);
    EXPECT_LT((t.M - t.M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1 + t.M.cwiseAbs().maxCoeff()));
    std::vector<double> qd2 = qd;
    for (double& x : qd2) x *= 2;
    const TreeTerms t2 = tree_terms(m, P.values, q, qd2);
    EXPECT_LT((t2.c - 4 * t.c).norm(), 1e-11 * (1 + t2.c.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, RneaRobot, testing::ValuesIn(robot_files()), param_name);

}  // namespace
