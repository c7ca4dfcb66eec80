// Springs in the dynamics. Oracles: central differences (Richardson-extrapolated) of the
// potential V(q), in the open tree and along the closed chain (q2 = q2(q1) by the loop solution);
// the same model without its springs (tau = tau_without + W^T dV/dq); the laws' closed forms
// (F(reference_length) = force, -dV/dl = F); the gas spring's volume error.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/springs.hpp"
#include "loopdyn/model/spring_law.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using loopdyn::test::param_name;
using loopdyn::test::sample_q1;
using loopdyn::test::source_path;
using loopdyn::test::uniform;

/// d/dx f at 0 by central differences with Richardson extrapolation (error O(h^4)).
template <class F>
double derivative(F&& f, double h) {
  auto central = [&](double s) { return (f(s) - f(-s)) / (2 * s); };
  return (4 * central(h / 2) - central(h)) / 3;
}

/// The model without its springs and the matching parameter vector.
std::pair<Model, Eigen::VectorXd> without_springs(const Model& m, const Eigen::VectorXd& X) {
  Model bare = m;
  bare.springs.clear();
  return {bare, X.head(standard_parameter_count(bare))};
}

class Springs : public loopdyn::test::RobotFileTest {};

TEST_P(Springs, TreeGradientMatchesCentralDifferencesOfThePotential) {
  const Model& m = model_;
  ASSERT_FALSE(m.springs.empty());
  const Eigen::VectorXd X = standard_parameters(m).values;
  std::mt19937_64 rng(5);
  double worst = 0;
  for (int it = 0; it < 30; ++it) {
    // any tree configuration (the loops need not close for V(q)): a closed one, perturbed
    const auto q1 = sample_q1(m, rng);
    const std::vector<double> z(q1.size(), 0.0);
    std::vector<double> q = closed_state(m, q1, z, z, KinematicsMethod::IC).q;
    const auto dq = uniform(q.size(), 0.05, rng);
    for (size_t i = 0; i < q.size(); ++i) q[i] += dq[i];
    const Eigen::VectorXd tau_s = spring_tree_regressor(m, q) * X.tail(spring_parameter_total(m));
    for (int i = 0; i < m.n(); ++i) {
      const double fd = derivative(
          [&](double s) {
            std::vector<double> qs = q;
            qs[static_cast<size_t>(i)] += s;
            return spring_potential(m, X, qs);
          },
          1e-3);
      worst = std::max(worst, std::abs(fd - tau_s[i]) / (1 + tau_s.cwiseAbs().maxCoeff()));
    }
  }
  std::printf("[ %s ] max |dV/dq - central differences| / (1 + max|dV/dq|) = %.2e\n", GetParam().c_str(), worst);
  EXPECT_LT(worst, 1e-9);
}

TEST_P(Springs, ClosedChainGradientMatchesCentralDifferencesAlongTheLoops) {
  const Model& m = model_;
  const Eigen::VectorXd X = standard_parameters(m).values;
  const KinematicsMethod km = m.has_explicit ? KinematicsMethod::TE : KinematicsMethod::IC;
  std::mt19937_64 rng(6);
  double worst = 0;
  for (int it = 0; it < 20; ++it) {
    const auto q1 = sample_q1(m, rng, 0.6);
    const std::vector<double> z(q1.size(), 0.0);
    const ClosedState s = closed_state(m, q1, z, z, km);
    const Eigen::VectorXd g_s = dynamics_terms(m, X, s, z).springs;
    for (int k = 0; k < m.n_active; ++k) {
      // V along the closed chain: q2 from the loop solution at q1 + t e_k
      const double fd = derivative(
          [&](double t) {
            std::vector<double> q1t = q1;
            q1t[static_cast<size_t>(k)] += t;
            return spring_potential(m, X, closed_state(m, q1t, z, z, km, s.q).q);
          },
          1e-3);
      worst = std::max(worst, std::abs(fd - g_s[k]) / (1 + g_s.cwiseAbs().maxCoeff()));
    }
  }
  std::printf("[ %s ] max |W' dV/dq - d/dq1 V(q(q1))| / (1 + max) = %.2e\n", GetParam().c_str(), worst);
  EXPECT_LT(worst, 1e-9);
}

TEST_P(Springs, InverseDynamicsIsWithoutSpringsPlusTheProjectedGradient) {
  const Model& m = model_;
  const Eigen::VectorXd X = standard_parameters(m).values;
  const auto [bare, Xbare] = without_springs(m, X);
  std::mt19937_64 rng(7);
  double worst = 0, worst_fd = 0;
  for (int it = 0; it < 20; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 1.0, rng);
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    const Eigen::VectorXd diff = inverse_dynamics(m, X, s, qd1, qdd1) - inverse_dynamics(bare, Xbare, s, qd1, qdd1);
    // dV/dq by central differences in the tree coordinates, projected by W
    Eigen::VectorXd dV(m.n());
    for (int i = 0; i < m.n(); ++i)
      dV[i] = derivative(
          [&](double t) {
            std::vector<double> qs = s.q;
            qs[static_cast<size_t>(i)] += t;
            return spring_potential(m, X, qs);
          },
          1e-3);
    const Eigen::VectorXd projected = s.W.transpose() * dV;
    worst_fd = std::max(worst_fd, (diff - projected).cwiseAbs().maxCoeff() / (1 + projected.cwiseAbs().maxCoeff()));
    // and the terms: g of the two models differs by the springs' part, M and c not at all
    const DynamicsTerms a = dynamics_terms(m, X, s, qd1), b = dynamics_terms(bare, Xbare, s, qd1);
    worst = std::max({worst, (a.g - b.g - a.springs).cwiseAbs().maxCoeff() / (1 + a.g.cwiseAbs().maxCoeff()),
                      (a.M - b.M).cwiseAbs().maxCoeff(), (a.c - b.c).cwiseAbs().maxCoeff(),
                      (diff - a.springs).cwiseAbs().maxCoeff() / (1 + diff.cwiseAbs().maxCoeff())});
  }
  EXPECT_LT(worst_fd, 1e-9);
  EXPECT_LT(worst, 1e-12);
}

TEST_P(Springs, RegressorColumnsReproduceTheSpringForcesForAnyParameters) {
  const Model& m = model_;
  const Eigen::VectorXd X0 = standard_parameters(m).values;
  const int ns = spring_parameter_total(m), p = standard_parameter_count(m);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> nrm(0.0, 1.0);
  for (int it = 0; it < 20; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 1.0, rng);
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    Eigen::VectorXd X = X0;
    for (int k = p - ns; k < p; ++k) X[k] *= 1 + 0.3 * nrm(rng);  // other springs, same geometry
    const Eigen::MatrixXd Y = regressor(m, s, qd1, qdd1);
    const Eigen::VectorXd tau = inverse_dynamics(m, X, s, qd1, qdd1);
    EXPECT_LT((Y * X - tau).cwiseAbs().maxCoeff(), 1e-12 * (1 + tau.cwiseAbs().maxCoeff()));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Springs,
                         testing::Values("tests/data/lifting_fourbar_springs.yaml", "robots/kr700pa_balanced.yaml"),
                         param_name);

// robots/kr700pa_balanced.yaml: its gas spring's force is the least-squares optimum for its
// geometry (the RMS of the gravity torque of axis 2 over a 17 x 9 grid of q2, q3 within the limits
// is minimal), as the file's comment says, and it removes most of that torque.
TEST(SpringsKr700, TheBalancersForceMinimisesTheGravityTorqueOfAxis2) {
  const Model m = load_model(source_path("robots/kr700pa_balanced.yaml"));
  ASSERT_EQ(m.springs.size(), 1u);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const auto [bare, Xbare] = without_springs(m, X);
  const Eigen::Index F = X.size() - 1;  // F_balancer, the last standard parameter
  const auto& l2 = *m.limits[1];
  const auto& l3 = *m.limits[2];
  double cg = 0, cc = 0, before = 0, after = 0, max_before = 0, max_after = 0;
  std::vector<std::pair<double, double>> samples;  // (g2 without springs, spring column)
  for (int i = 0; i < 17; ++i)
    for (int k = 0; k < 9; ++k) {
      const std::vector<double> q1{0, l2[0] + (l2[1] - l2[0]) * i / 16, l3[0] + (l3[1] - l3[0]) * k / 8, 0}, z(4, 0.0);
      const ClosedState s = closed_state(m, q1, z, z, KinematicsMethod::TE);
      const double g = dynamics_terms(bare, Xbare, s, z).g[1], c = regressor(m, s, z, z)(1, F);
      samples.emplace_back(g, c);
      cg += c * g;
      cc += c * c;
      const double with = dynamics_terms(m, X, s, z).g[1];
      before += g * g;
      after += with * with;
      max_before = std::max(max_before, std::abs(g));
      max_after = std::max(max_after, std::abs(with));
    }
  const double optimum = -cg / cc, n = static_cast<double>(samples.size());
  std::printf("F0 = %.0f N, least-squares optimum %.1f N; gravity torque of axis 2: RMS %.1f -> %.1f N m, "
              "max %.1f -> %.1f N m\n",
              X[F], optimum, std::sqrt(before / n), std::sqrt(after / n), max_before, max_after);
  EXPECT_NEAR(X[F], optimum, 0.005 * optimum);  // rounded to 3 digits
  EXPECT_LT(std::sqrt(after / before), 0.15);
  EXPECT_LT(max_after, 0.25 * max_before);
}

// The laws: F(reference_length) = force, and -dV/dl = F (central differences of the closed-form
// potential) for the linear law and gas springs with exponents 1 (logarithm) and 1.3.
TEST(SpringLaw, ForceIsMinusTheDerivativeOfThePotential) {
  Spring lin;
  lin.name = "coil";
  lin.stiffness = 2000;
  lin.free_length = 0.3;
  Spring gas;
  gas.name = "hydro";
  gas.law = Spring::Law::Gas;
  gas.force = 3e4;
  gas.reference_length = 0.9;
  gas.area = 3e-3;
  gas.volume = 1e-3;
  for (double n : {1.0, 1.3}) {
    gas.exponent = n;
    EXPECT_NEAR(gas_force_shape(gas, 0.9), 1.0, 1e-15);
    EXPECT_NEAR(spring_potential_coefficients(gas, 0.9)[0], 0.0, 1e-15);  // V = 0 at reference_length
    for (double l : {0.7, 0.9, 1.2}) {
      // by hand: (volume / (volume - area (reference_length - l)))^n
      EXPECT_NEAR(gas_force_shape(gas, l), std::pow(1e-3 / (1e-3 - 3e-3 * (0.9 - l)), n), 1e-13);
      const double fd = derivative([&](double t) { return spring_potential_coefficients(gas, l + t)[0]; }, 1e-4);
      EXPECT_NEAR(fd, spring_force_coefficients(gas, l)[0], 1e-9);
    }
  }
  for (double l : {0.1, 0.3, 0.8}) {
    auto V = [&](double t) {  // 1/2 k (l - l0)^2 from the per-parameter form and its constant
      const auto c = spring_potential_coefficients(lin, l + t);
      return c[0] * 2000 + c[1] * 600 + 0.5 * 2000 * 0.09;
    };
    EXPECT_NEAR(V(0), 0.5 * 2000 * (l - 0.3) * (l - 0.3), 1e-12);
    const auto f = spring_force_coefficients(lin, l);
    // V is quadratic: the extrapolated difference is exact up to rounding (eps |V| / h ~ 1e-10)
    EXPECT_NEAR(derivative(V, 1e-3), f[0] * 2000 + f[1] * 600, 1e-9 * (1 + std::abs(f[0] * 2000 + f[1] * 600)));
  }
}

// A pose that leaves a gas spring no volume is a NumericalError naming the spring, never NaN.
TEST(SpringLaw, GasSpringWithoutVolumeIsANumericalError) {
  const Model m0 = load_model(source_path("tests/data/lifting_fourbar_springs.yaml"));
  Model m = m0;
  Spring& gas = m.springs[1];
  ASSERT_EQ(gas.law, Spring::Law::Gas);
  // the volume runs out 1 mm below the reference length
  gas.reference_length = gas.length_ref + 1e-3 + gas.volume / gas.area;
  const std::vector<double> q1(m.q_ref.begin(), m.q_ref.begin() + m.n_active), z(q1.size(), 0.0);
  const ClosedState s = closed_state(m, q1, z, z, KinematicsMethod::TE);
  const Eigen::VectorXd X = standard_parameters(m).values;
  for (const auto& call :
       std::vector<std::function<void()>>{[&] { inverse_dynamics(m, X, s, z, z); }, [&] { regressor(m, s, z, z); },
                                          [&] { dynamics_terms(m, X, s, z); }, [&] { energy(m, X, s.q, s.qd); }}) {
    try {
      call();
      ADD_FAILURE() << "no error";
    } catch (const NumericalError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("gas spring 'hydro'"), std::string::npos) << msg;
      EXPECT_NE(msg.find("no gas volume is left"), std::string::npos) << msg;
      EXPECT_EQ(msg.find("nan"), std::string::npos) << msg;
    }
  }
  // the file's own gas spring at the same pose has volume left
  EXPECT_NO_THROW(inverse_dynamics(m0, standard_parameters(m0).values, s, z, z));
}

}  // namespace
