// The identification parametrization: Phi theta equals the library's closed-chain inverse dynamics
// with the file's parameters (base values from the symbolic regrouping, friction from the drives),
// and the identified values map back onto the generated feedforward's xb.

#include "loopdyn/identification/parametrization.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "loopdyn/regressor/symbolic_base.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

class Parametrization : public RobotFileTest {};

// theta with the file's values (friction of coordinates without a drive: 0) reproduces the
// inverse dynamics at random states, for every subset of friction terms that contains the drives'.
TEST_P(Parametrization, ReproducesTheInverseDynamics) {
  const Model& m = model_;
  if (!m.has_explicit) GTEST_SKIP() << "no explicit form";
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  for (const FrictionTerms f : {FrictionTerms{true, true, false}, FrictionTerms{true, true, true}}) {
    const IdentifiedParameters p = identified_parameters(m, base, f);
    ASSERT_EQ(p.friction_begin + f.count() * m.n_active, p.size());
    Eigen::VectorXd theta(p.size());
    for (int j = 0; j < p.size(); ++j) {
      const double v = p.file_values[static_cast<size_t>(j)];
      theta[j] = std::isnan(v) ? 0.0 : v;
    }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 30; ++k) {
      const std::vector<double> q1 = sample_q1(m, rng, 0.3);
      std::vector<double> qd1(q1.size()), qdd1(q1.size());
      for (size_t i = 0; i < q1.size(); ++i) {
        qd1[i] = u(rng);
        qdd1[i] = u(rng);
      }
      const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE);
      const Eigen::VectorXd tau = inverse_dynamics(m, X, s, qd1, qdd1);
      const Eigen::VectorXd fit = identification_regressor(m, p, s, qd1, qdd1) * theta;
      EXPECT_LT((fit - tau).norm(), 1e-10 * std::max(1.0, tau.norm())) << GetParam() << " " << show(q1);
    }
  }
}

// The friction names follow the regressor's drive names (suffix: active coordinate, 1-based), a
// drive's FV / FC leave the base list, and feedforward_base_values puts the file's values back.
TEST(ParametrizationLifting, NamesAndFeedforwardValues) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const IdentifiedParameters p = identified_parameters(m, base, FrictionTerms{true, true, true});
  ASSERT_EQ(p.names.size(), p.base.size() + 3);
  EXPECT_EQ(p.names[static_cast<size_t>(p.friction_begin)], "FV1");
  EXPECT_EQ(p.names[static_cast<size_t>(p.friction_begin) + 1], "FC1");
  EXPECT_EQ(p.names[static_cast<size_t>(p.friction_begin) + 2], "FO1");
  EXPECT_EQ(p.file_values[static_cast<size_t>(p.friction_begin)], m.drives[0].viscous);
  EXPECT_EQ(p.file_values[static_cast<size_t>(p.friction_begin) + 2], 0.0);
  for (size_t i = 0; i < p.base.size(); ++i)
    EXPECT_NE(base.parameters[static_cast<size_t>(p.base[i])].name.rfind("F", 0), 0u) << p.names[i];
  Eigen::VectorXd theta(p.size());
  for (int j = 0; j < p.size(); ++j) theta[j] = p.file_values[static_cast<size_t>(j)];
  const std::vector<double> xb = feedforward_base_values(m, base, p, theta);
  ASSERT_EQ(xb.size(), base.parameters.size());
  for (size_t j = 0; j < xb.size(); ++j) EXPECT_NEAR(xb[j], base.parameters[j].value, 1e-12) << base.parameters[j].name;
  // a term not identified keeps the file's value
  const IdentifiedParameters v = identified_parameters(m, base, FrictionTerms{true, false, false});
  Eigen::VectorXd tv(v.size());
  for (int j = 0; j < v.size(); ++j) tv[j] = v.file_values[static_cast<size_t>(j)];
  tv[v.friction_begin] = 7.5;
  const std::vector<double> xv = feedforward_base_values(m, base, v, tv);
  for (size_t j = 0; j < xv.size(); ++j) {
    if (base.parameters[j].name.rfind("FV", 0) == 0) EXPECT_EQ(xv[j], 7.5);
    else if (base.parameters[j].name.rfind("FC", 0) == 0) EXPECT_EQ(xv[j], m.drives[0].coulomb);
  }
}

// theta empty (no base parameters, no friction terms asked for) is an input error naming the file;
// friction terms alone are a valid parametrization.
TEST(ParametrizationDegenerate, EmptyThetaIsRefused) {
  const Model m = load_model_from_string(R"(loopdyn: 1
name: pendulum on a fixed stand
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 0, joint: fixed, a: 0.5}
bodies:
  - {frame: 2, mass: 3, com: [0.1, 0, 0]}
reference: {q: [0]}
)",
                                         "stand.yaml");
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  ASSERT_TRUE(base.parameters.empty());
  try {
    (void)identified_parameters(m, base, FrictionTerms{false, false, false});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("stand.yaml: error: nothing to identify"), std::string::npos) << e.what();
  }
  const IdentifiedParameters f = identified_parameters(m, base, FrictionTerms{true, false, true});
  EXPECT_EQ(f.names, (std::vector<std::string>{"FV1", "FO1"}));
  EXPECT_EQ(f.friction_begin, 0);
}

INSTANTIATE_TEST_SUITE_P(Robots, Parametrization, testing::ValuesIn(robot_files()), param_name);

}  // namespace
}  // namespace loopdyn::test
