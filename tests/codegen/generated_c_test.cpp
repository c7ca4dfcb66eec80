// The C that `loopdyn codegen --lang c` wrote at build time (tests/CMakeLists.txt), compiled as
// strict C99 (-pedantic -Werror) and linked here, against the numeric library at 1000 random
// states for every shipped robot: 1e-12 relative (library_check.hpp). The single-precision
// variant's error is measured and reported.
#include <gtest/gtest.h>

#include "loopdyn/codegen/generate.hpp"

#include <map>

#include "all_headers.h"
#include "codegen/library_check.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

struct GeneratedC {
  void (*feedforward)(const double*, const double*, const double*, const double*, double*);
  void (*regressor)(const double*, const double*, const double*, double*);
  void (*mass)(const double*, const double*, double*);
  void (*coriolis)(const double*, const double*, const double*, double*);
  void (*gravity)(const double*, const double*, double*);
  void (*passive)(const double*, const double*, const double*, double*, double*, double*);
  void (*base_parameters)(const double*, double*);
};

#define X(id, file)                                                                                         \
  {file, GeneratedC{id##_feedforward, id##_regressor, id##_mass, id##_coriolis, id##_gravity, id##_passive, \
                    id##_base_parameters}},
const std::map<std::string, GeneratedC> kGenerated = {LOOPDYN_GENERATED_ROBOTS};
#undef X

std::vector<std::string> generated_files() {
  std::vector<std::string> f;
  for (const auto& [file, fns] : kGenerated) f.push_back(file);
  return f;
}

/// Calls the compiled functions with the array sizes of the model.
Evaluate compiled(const Model& m, const BaseParameterSet& base, const GeneratedC& c) {
  const auto n1 = static_cast<size_t>(m.n_active), n2 = static_cast<size_t>(m.n_passive), nb = base.parameters.size();
  return [=](const std::string& fn, const std::vector<std::vector<double>>& in) -> std::vector<std::vector<double>> {
    if (fn == "feedforward") {
      std::vector<double> tau(n1);
      c.feedforward(in[0].data(), in[1].data(), in[2].data(), in[3].data(), tau.data());
      return {tau};
    }
    if (fn == "regressor") {
      std::vector<double> Y(n1 * nb);
      c.regressor(in[0].data(), in[1].data(), in[2].data(), Y.data());
      return {Y};
    }
    if (fn == "mass") {
      std::vector<double> M(n1 * n1);
      c.mass(in[0].data(), in[1].data(), M.data());
      return {M};
    }
    if (fn == "coriolis") {
      std::vector<double> v(n1);
      c.coriolis(in[0].data(), in[1].data(), in[2].data(), v.data());
      return {v};
    }
    if (fn == "gravity") {
      std::vector<double> g(n1);
      c.gravity(in[0].data(), in[1].data(), g.data());
      return {g};
    }
    if (fn == "passive") {
      std::vector<double> q2(n2), qd2(n2), qdd2(n2);
      c.passive(in[0].data(), in[1].data(), in[2].data(), q2.data(), qd2.data(), qdd2.data());
      return {q2, qd2, qdd2};
    }
    std::vector<double> xb(nb);
    c.base_parameters(in[0].data(), xb.data());
    return {xb};
  };
}

class GeneratedCTest : public RobotFileTest {};

TEST_P(GeneratedCTest, CompiledFunctionsEqualTheLibrary) {
  const BaseParameterSet base = symbolic_base_parameters(model_, GravityCase::File);
  check_against_library(model_, base, compiled(model_, base, kGenerated.at(GetParam())), GetParam() + " (compiled C)");
}

INSTANTIATE_TEST_SUITE_P(Robots, GeneratedCTest, testing::ValuesIn(generated_files()), param_name);

TEST(GeneratedCSinglePrecision, Kr700paFeedforwardError) {
  // Measured and reported. The bound: float's epsilon (6e-8) grown by the ~500 operations and
  // the cancellation between gravity and inertial terms; 1e-4 of the largest torque is what a
  // feedforward can use (the model's own parameter uncertainty is percent-level).
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const ParameterSet standard = standard_parameters(m);
  const Eigen::VectorXd xb = base_values(m, base, standard.values);
  std::vector<float> xbf(xb.data(), xb.data() + xb.size());
  std::mt19937_64 rng(7);
  double worst = 0, mean = 0;
  const int states = 1000;
  for (int k = 0; k < states; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng), qd1 = uniform(static_cast<size_t>(m.n_active), 1.0, rng),
                              qdd1 = uniform(static_cast<size_t>(m.n_active), 2.0, rng);
    const Eigen::VectorXd tau =
        inverse_dynamics(m, standard.values, closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE), qd1, qdd1);
    std::vector<float> qf(q1.begin(), q1.end()), qdf(qd1.begin(), qd1.end()), qddf(qdd1.begin(), qdd1.end()), tf(4);
    kr700pa_f32_feedforward(qf.data(), qdf.data(), qddf.data(), xbf.data(), tf.data());
    const double e = rel_err(std::vector<double>(tf.begin(), tf.end()), tau);
    worst = std::max(worst, e);
    mean += e / states;
  }
  std::printf("[ kr700pa --real32 ] feedforward relative error: mean %.2e, worst %.2e (1000 states)\n", mean, worst);
  EXPECT_LT(worst, 1e-4);
}

// codegen::evaluate_float, the single-precision interpreter behind the "Single precision" line of
// every generated file, against the compiled --real32 C (strict C99: no contraction): the same
// arithmetic, so the same floats up to the libm's sinf/cosf; and float32_error within the bound.
TEST(GeneratedCSinglePrecision, FloatInterpreterEqualsTheCompiledFloatCode) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd xb = base_values(m, base, standard_parameters(m).values);
  const codegen::GeneratedCode g = codegen::generate_code(m);
  const codegen::Program& p = g.program("feedforward");
  std::vector<float> xbf(xb.data(), xb.data() + xb.size());
  const std::vector<double> xbd(xbf.begin(), xbf.end());  // the same float values in both
  std::mt19937_64 rng(11);
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> q1 = sample_q1(m, rng), qd1 = uniform(static_cast<size_t>(m.n_active), 1.0, rng),
                              qdd1 = uniform(static_cast<size_t>(m.n_active), 2.0, rng);
    std::vector<float> qf(q1.begin(), q1.end()), qdf(qd1.begin(), qd1.end()), qddf(qdd1.begin(), qdd1.end()), tf(4);
    kr700pa_f32_feedforward(qf.data(), qdf.data(), qddf.data(), xbf.data(), tf.data());
    const std::vector<std::vector<double>> in = {std::vector<double>(qf.begin(), qf.end()),
                                                 std::vector<double>(qdf.begin(), qdf.end()),
                                                 std::vector<double>(qddf.begin(), qddf.end()), xbd};
    const std::vector<double> tau = codegen::evaluate_float(p, in)[0];
    double scale = 0;
    for (float t : tf) scale = std::max(scale, std::abs(static_cast<double>(t)));
    for (int j = 0; j < 4; ++j)
      worst = std::max(worst, std::abs(tau[static_cast<size_t>(j)] - tf[static_cast<size_t>(j)]) / scale);
  }
  std::printf("[ kr700pa --real32 ] float interpreter vs compiled float C: worst %.2e of the largest torque\n", worst);
  EXPECT_LE(worst, 1e-6);  // a few float roundings apart at most (sinf/cosf of another libm build)
  const codegen::InputSampler sample = [&](std::mt19937_64& r) {
    return std::vector<std::vector<double>>{sample_q1(m, r), uniform(static_cast<size_t>(m.n_active), 1.0, r),
                                            uniform(static_cast<size_t>(m.n_active), 2.0, r),
                                            std::vector<double>(xb.data(), xb.data() + xb.size())};
  };
  const codegen::PrecisionReport rep = codegen::float32_error(p, sample, 200, 3);
  EXPECT_EQ(rep.samples, 200);
  EXPECT_GT(rep.max_relative, 0);  // float differs from double somewhere
  EXPECT_LT(rep.max_relative, 1e-4);
  EXPECT_LE(rep.mean_relative, rep.max_relative);
}

}  // namespace
}  // namespace loopdyn::test
