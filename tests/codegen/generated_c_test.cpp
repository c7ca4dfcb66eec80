// The C that `loopdyn codegen --lang c` wrote at build time (tests/CMakeLists.txt), compiled as
// strict C99 (-pedantic -Werror) and linked here, against the numeric library at 1000 random
// states for every shipped robot: 1e-12 relative (library_check.hpp). The single-precision
// variant's error is measured and reported.
#include <gtest/gtest.h>

#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

#include <map>

#include "all_headers.h"
#include "codegen/library_check.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

struct GeneratedC {
  int (*feedforward)(const double*, const double*, const double*, const double*, double*);
  int (*regressor)(const double*, const double*, const double*, double*);
  int (*mass)(const double*, const double*, double*);
  int (*coriolis)(const double*, const double*, const double*, double*);
  int (*gravity)(const double*, const double*, double*);
  int (*passive)(const double*, const double*, const double*, double*, double*, double*);
  int (*base_parameters)(const double*, double*);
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

/// Throws unless the generated function returned 0 (the states of the library checks are valid).
void expect_valid(int status, const std::string& fn) {
  if (status != 0) throw std::runtime_error(fmt::format("generated {} returned status {}", fn, status));
}

/// Calls the compiled functions with the array sizes of the model.
Evaluate compiled(const Model& m, const BaseParameterSet& base, const GeneratedC& c) {
  const auto n1 = static_cast<size_t>(m.n_active), n2 = static_cast<size_t>(m.n_passive), nb = base.parameters.size();
  return [=](const std::string& fn, const std::vector<std::vector<double>>& in) -> std::vector<std::vector<double>> {
    if (fn == "feedforward") {
      std::vector<double> tau(n1);
      expect_valid(c.feedforward(in[0].data(), in[1].data(), in[2].data(), in[3].data(), tau.data()), "feedforward");
      return {tau};
    }
    if (fn == "regressor") {
      std::vector<double> Y(n1 * nb);
      expect_valid(c.regressor(in[0].data(), in[1].data(), in[2].data(), Y.data()), "regressor");
      return {Y};
    }
    if (fn == "mass") {
      std::vector<double> M(n1 * n1);
      expect_valid(c.mass(in[0].data(), in[1].data(), M.data()), "mass");
      return {M};
    }
    if (fn == "coriolis") {
      std::vector<double> v(n1);
      expect_valid(c.coriolis(in[0].data(), in[1].data(), in[2].data(), v.data()), "coriolis");
      return {v};
    }
    if (fn == "gravity") {
      std::vector<double> g(n1);
      expect_valid(c.gravity(in[0].data(), in[1].data(), g.data()), "gravity");
      return {g};
    }
    if (fn == "passive") {
      std::vector<double> q2(n2), qd2(n2), qdd2(n2);
      expect_valid(c.passive(in[0].data(), in[1].data(), in[2].data(), q2.data(), qd2.data(), qdd2.data()), "passive");
      return {q2, qd2, qdd2};
    }
    std::vector<double> xb(nb);
    expect_valid(c.base_parameters(in[0].data(), xb.data()), "base_parameters");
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

// The payload as a run-time input (--payload-input): the compiled feedforward with the payload
// of a box (formed by the compiled payload_box) against the library on the KR 700 PA type with
// that payload on its flange frame.
TEST(GeneratedCPayload, CompiledFeedforwardEqualsTheLibraryWithThatPayload) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  codegen::CodegenOptions o;
  o.payload_input = true;
  const int frame = codegen::payload_input_frame(m, o);
  Model without = codegen::without_payload(m, frame);
  const BaseParameterSet base = symbolic_base_parameters(without, GravityCase::File);
  const Eigen::VectorXd xb = base_values(without, base, standard_parameters(without).values);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const double mass = 400 + 300 * u(rng);
    const double com[3] = {0.1 * u(rng), 0.1 * u(rng), -0.4 + 0.2 * u(rng)}, box[3] = {1.2, 0.8, 0.6 + 0.2 * u(rng)};
    double pl[10];
    ASSERT_EQ(kr700pa_pl_payload_box(&mass, com, box, pl), 0);
    Model ref = without;
    Payload p;
    p.frame = frame;
    std::copy(pl, pl + 10, p.standard.begin());
    ref.payload = p;
    const std::vector<double> q1 = sample_q1(m, rng), qd1 = uniform(4, 1.0, rng), qdd1 = uniform(4, 2.0, rng);
    const Eigen::VectorXd tau = inverse_dynamics(ref, standard_parameters(ref).values,
                                                 closed_state(ref, q1, qd1, qdd1, KinematicsMethod::TE), qd1, qdd1);
    std::vector<double> t(4);
    ASSERT_EQ(kr700pa_pl_feedforward(q1.data(), qd1.data(), qdd1.data(), xb.data(), pl, t.data()), 0);
    worst = std::max(worst, rel_err(t, tau));
  }
  std::printf("[ kr700pa --payload-input ] compiled feedforward vs library: worst %.2e (300 states and loads)\n",
              worst);
  EXPECT_LT(worst, 1e-12);
  // a NaN in the payload is a non-finite input
  double pl[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, std::numeric_limits<double>::quiet_NaN()};
  const std::vector<double> q1(m.q_ref.begin(), m.q_ref.begin() + 4), z(4, 0.0);
  std::vector<double> t(4, -1.0);
  EXPECT_EQ(kr700pa_pl_feedforward(q1.data(), z.data(), z.data(), xb.data(), pl, t.data()),
            static_cast<int>(codegen::Status::NonFiniteInput));
  EXPECT_EQ(t, std::vector<double>(4, 0.0));
}

// The status of the generated C (codegen::Status) on the MPL800 type with the domain.md link
// length DC (tests/data/mpl800_dc_domain.yaml): loop A-B-C-D cannot close for q2 below a dead
// point q2* = -0.5587 (|BD| = BC + DC). The independent reference is the numeric library: the
// closed state exists (TE, no NumericalError) exactly where the code returns 0, and near q2* the
// library's singularity measure (smallest / largest singular value of J2) is what the bound is
// on. Outputs are 0 whenever the status is not 0.
class GeneratedStatus : public testing::Test {
 protected:
  void SetUp() override {
    m_ = load_model(source_path("tests/data/mpl800_dc_domain.yaml"));
    const BaseParameterSet base = symbolic_base_parameters(m_, GravityCase::File);
    const Eigen::VectorXd xb = base_values(m_, base, standard_parameters(m_).values);
    xb_.assign(xb.data(), xb.data() + xb.size());
    q_.assign(m_.q_ref.begin(), m_.q_ref.begin() + m_.n_active);
    qd_ = {0.3, -0.2, 0.1, 0.25};
    qdd_ = {0.5, 0.4, -0.3, 0.2};
  }
  int call(const std::vector<double>& q, const std::vector<double>& qd, std::vector<double>& tau) const {
    tau.assign(4, -1.0);
    return mpl800dc_feedforward(q.data(), qd.data(), qdd_.data(), xb_.data(), tau.data());
  }
  /// Whether the library closes the loops at q (TE, the same explicit plans).
  bool library_closes(const std::vector<double>& q) const {
    try {
      closed_state(m_, q, qd_, qdd_, KinematicsMethod::TE);
      return true;
    } catch (const NumericalError&) {
      return false;
    }
  }
  /// q2 where the loop stops closing, by bisection on the library's closure.
  double dead_point() const {
    std::vector<double> q = q_;
    double lo = -0.7, hi = -0.5;
    q[1] = lo;
    EXPECT_FALSE(library_closes(q));
    q[1] = hi;
    EXPECT_TRUE(library_closes(q));
    for (int k = 0; k < 200 && hi - lo > 0; ++k) {
      const double mid = 0.5 * (lo + hi);
      if (mid == lo || mid == hi) break;
      q[1] = mid;
      (library_closes(q) ? hi : lo) = mid;
    }
    return hi;
  }
  Model m_;
  std::vector<double> xb_, q_, qd_, qdd_;
};

TEST_F(GeneratedStatus, ValidWhereTheLibraryClosesTheLoopAndZeroOtherwise) {
  ASSERT_EQ(m_.n_active, 4);
  std::vector<double> tau;
  int valid = 0, no_closure = 0;
  for (int k = 0; k <= 120; ++k) {
    std::vector<double> q = q_;
    q[1] = -0.75 + 0.01 * k;  // across the dead point, to the upper limit 0.262
    if (q[1] > 0.262) break;
    const int st = call(q, qd_, tau);
    if (library_closes(q)) {
      EXPECT_EQ(st, 0) << "q2 = " << q[1];
      const Eigen::VectorXd ref = inverse_dynamics(m_, standard_parameters(m_).values,
                                                   closed_state(m_, q, qd_, qdd_, KinematicsMethod::TE), qd_, qdd_);
      EXPECT_LT(rel_err(tau, ref), 1e-10) << "q2 = " << q[1];
      ++valid;
    } else {
      EXPECT_EQ(st, static_cast<int>(codegen::Status::NoClosure)) << "q2 = " << q[1];
      EXPECT_EQ(tau, std::vector<double>(4, 0.0));
      ++no_closure;
    }
  }
  EXPECT_GT(valid, 50);
  EXPECT_GT(no_closure, 10);
}

TEST_F(GeneratedStatus, SingularWithinTheBoundOfTheDeadPoint) {
  const double qs = dead_point();
  EXPECT_NEAR(qs, -0.5587, 1e-3);
  std::vector<double> q = q_, tau;
  // sigma_min(J2) / sigma_max grows like sqrt(q2 - q2*): the bound 1e-6 on the discriminant's
  // root is crossed about 1e-12 rad from q2*, the single-precision bound 1e-3 about 1e-6 rad
  q[1] = qs + 1e-14;
  EXPECT_TRUE(library_closes(q));
  EXPECT_EQ(call(q, qd_, tau), static_cast<int>(codegen::Status::Singular));
  EXPECT_EQ(tau, std::vector<double>(4, 0.0));
  EXPECT_LT(singularity_measure(m_, explicit_solution(m_, q, ExplicitMode::TE).q), 1e-6);
  q[1] = qs + 1e-8;
  EXPECT_EQ(call(q, qd_, tau), 0);
  EXPECT_GT(singularity_measure(m_, explicit_solution(m_, q, ExplicitMode::TE).q), 1e-6);
  // single precision: the bound is 1e-3 on the root, so 1e-8 rad from q2* is singular there
  std::vector<float> qf(q.begin(), q.end()), qdf(qd_.begin(), qd_.end()), qddf(qdd_.begin(), qdd_.end()),
      xbf(xb_.begin(), xb_.end()), tf(4, -1.0f);
  qf[1] = static_cast<float>(qs + 1e-4);
  EXPECT_EQ(mpl800dc_f32_feedforward(qf.data(), qdf.data(), qddf.data(), xbf.data(), tf.data()), 0);
  qf[1] = std::nextafter(static_cast<float>(qs), 1.0f);
  const int st = mpl800dc_f32_feedforward(qf.data(), qdf.data(), qddf.data(), xbf.data(), tf.data());
  EXPECT_TRUE(st == static_cast<int>(codegen::Status::Singular) || st == static_cast<int>(codegen::Status::NoClosure))
      << st;
  EXPECT_EQ(tf, std::vector<float>(4, 0.0f));
}

TEST_F(GeneratedStatus, NonFiniteInputsAndResults) {
  std::vector<double> tau;
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    for (size_t i = 0; i < 4; ++i) {
      std::vector<double> q = q_;
      q[i] = bad;
      EXPECT_EQ(call(q, qd_, tau), static_cast<int>(codegen::Status::NonFiniteInput));
      EXPECT_EQ(tau, std::vector<double>(4, 0.0));
      std::vector<double> qd = qd_;
      qd[i] = bad;
      EXPECT_EQ(call(q_, qd, tau), static_cast<int>(codegen::Status::NonFiniteInput));
    }
    std::vector<double> xb = xb_;
    xb.back() = bad;
    tau.assign(4, -1.0);
    EXPECT_EQ(mpl800dc_feedforward(q_.data(), qd_.data(), qdd_.data(), xb.data(), tau.data()),
              static_cast<int>(codegen::Status::NonFiniteInput));
    EXPECT_EQ(tau, std::vector<double>(4, 0.0));
  }
  // finite inputs whose torques overflow: the velocity products reach inf
  EXPECT_EQ(call(q_, {1e200, 1e200, 1e200, 1e200}, tau), static_cast<int>(codegen::Status::NonFiniteResult));
  EXPECT_EQ(tau, std::vector<double>(4, 0.0));
  EXPECT_EQ(call(q_, qd_, tau), 0);  // and a valid call afterwards
}

// codegen::evaluate_checked, the interpreter with the generated checks, gives the compiled
// code's status and outputs (double and single precision) across the dead point.
TEST_F(GeneratedStatus, CheckedInterpreterEqualsTheCompiledCode) {
  const codegen::GeneratedCode g = codegen::generate_code(m_);
  const codegen::Program& p = g.program("feedforward");
  std::vector<float> xbf(xb_.begin(), xb_.end());
  const std::vector<double> xbd(xbf.begin(), xbf.end());
  const double qs = dead_point();
  std::vector<double> tau;
  int statuses[5] = {0, 0, 0, 0, 0};
  for (double d : {-0.1, -1e-3, -1e-9, -1e-15, 0.0, 1e-15, 1e-13, 1e-11, 1e-9, 1e-6, 1e-4, 1e-2, 0.5}) {
    std::vector<double> q = q_;
    q[1] = qs + d;
    const int st = call(q, qd_, tau);
    const codegen::CheckedResult r = codegen::evaluate_checked(p, {q, qd_, qdd_, xb_});
    EXPECT_EQ(st, static_cast<int>(r.status)) << "q2 - q2* = " << d;
    if (st == 0) EXPECT_LT(rel_err(tau, r.outputs[0]), 1e-12);
    else EXPECT_EQ(r.outputs[0], std::vector<double>(4, 0.0));
    ++statuses[st];
    std::vector<float> qf(q.begin(), q.end()), qdf(qd_.begin(), qd_.end()), qddf(qdd_.begin(), qdd_.end()), tf(4);
    const int stf = mpl800dc_f32_feedforward(qf.data(), qdf.data(), qddf.data(), xbf.data(), tf.data());
    const codegen::CheckedResult rf = codegen::evaluate_checked(
        p,
        {std::vector<double>(qf.begin(), qf.end()), std::vector<double>(qdf.begin(), qdf.end()),
         std::vector<double>(qddf.begin(), qddf.end()), xbd},
        true);
    EXPECT_EQ(stf, static_cast<int>(rf.status)) << "float, q2 - q2* = " << d;
  }
  EXPECT_GT(statuses[0], 0);
  EXPECT_GT(statuses[2], 0);
  EXPECT_GT(statuses[3], 0);
}

}  // namespace
}  // namespace loopdyn::test
