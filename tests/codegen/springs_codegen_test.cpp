// Springs in the generated code (the general suites, generate_test.cpp and the text tests, check
// every function of the spring models against the library): the cost of the balancer on the
// KR 700 PA type, and the gas spring's stroke as a status (codegen::Status::SpringStroke) where
// the library refuses the pose.
#include <gtest/gtest.h>

#include "codegen/library_check.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/model/spring_law.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

TEST(CodegenSprings, TheBalancerCostsOnlyItsOwnTerms) {
  const Model balanced = load_model(source_path("robots/kr700pa_balanced.yaml"));
  Model bare = balanced;
  bare.springs.clear();
  const codegen::GeneratedCode a = codegen::generate_code(balanced), b = codegen::generate_code(bare);
  const int with = codegen::count_ops(a.program("feedforward")).add_mul();
  const int without = codegen::count_ops(b.program("feedforward")).add_mul();
  std::printf("[ kr700pa_balanced ] feedforward %d add+mul with the gas spring, %d without\n", with, without);
  EXPECT_GT(with, without);
  EXPECT_LT(with, without + 100);
  EXPECT_EQ(a.base.parameters.size(), b.base.parameters.size() + 1);  // F_balancer
}

TEST(CodegenSprings, AGasSpringBeyondItsStrokeIsAStatus) {
  // the fixture's gas spring with less gas: at poses where u(l) = volume - area (L - l) <= 0 the
  // library throws, the generated code returns SpringStroke (the file check at load is bypassed)
  const Model file = load_model(source_path("tests/data/lifting_fourbar_springs.yaml"));
  // the base parameters of the file (the same columns; sampling the short spring would throw)
  const BaseParameterSet base = symbolic_base_parameters(file, GravityCase::File);
  Model m = file;
  size_t gas = m.springs.size();
  for (size_t s = 0; s < m.springs.size(); ++s)
    if (m.springs[s].law == Spring::Law::Gas) gas = s;
  ASSERT_LT(gas, m.springs.size());
  Spring& sp = m.springs[gas];
  sp.volume = sp.area * (sp.reference_length - sp.length_ref) + 0.2 * sp.area;  // 0.2 m of stroke left at the reference
  codegen::CodegenOptions o;
  o.base = &base;
  const codegen::GeneratedCode g = codegen::generate_code(m, o);
  const codegen::Program& ff = g.program("feedforward");
  const Eigen::VectorXd X = standard_parameters(m).values;
  int refused = 0, valid = 0;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 400; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng), qd1 = uniform(1, 1.0, rng), qdd1 = uniform(1, 1.0, rng);
    const codegen::CheckedResult r = codegen::evaluate_checked(ff, {q1, qd1, qdd1, g.base_values});
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE);
    try {
      const Eigen::VectorXd tau = inverse_dynamics(m, X, s, qd1, qdd1);
      ASSERT_EQ(r.status, codegen::Status::Valid) << "q1 = " << q1[0];
      EXPECT_LT(rel_err(r.outputs[0], tau), 1e-10);
      ++valid;
    } catch (const NumericalError&) {
      EXPECT_EQ(r.status, codegen::Status::SpringStroke) << "q1 = " << q1[0];
      EXPECT_EQ(r.outputs[0], std::vector<double>(1, 0.0));
      ++refused;
    }
  }
  EXPECT_GT(valid, 20);
  EXPECT_GT(refused, 20);
}

}  // namespace
}  // namespace loopdyn::test
