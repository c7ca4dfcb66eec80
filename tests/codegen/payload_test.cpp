// The payload as a run-time input (CodegenOptions::payload_input): the generated feedforward,
// mass, coriolis and gravity with payload[10] against the numeric library on a model that carries
// that payload in its file data. Independent check: the library merges a payload into its body's
// standard parameters and runs the closed-chain RNEA in double; the program was traced once, with
// other values, and is evaluated here at random states and random payloads.
#include <gtest/gtest.h>

#include <random>

#include "codegen/library_check.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/model/inertia.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// A box load: mass, centre of mass and sides (the 10 standard parameters by Steiner).
std::vector<double> box_payload(double m, const Eigen::Vector3d& c, const Eigen::Vector3d& s) {
  Eigen::Matrix3d Jc = Eigen::Matrix3d::Zero();
  Jc(0, 0) = m * (s.y() * s.y() + s.z() * s.z()) / 12;
  Jc(1, 1) = m * (s.x() * s.x() + s.z() * s.z()) / 12;
  Jc(2, 2) = m * (s.x() * s.x() + s.y() * s.y()) / 12;
  const StandardParameters x = standard_from_com(m, c, Jc);
  return std::vector<double>(x.data(), x.data() + 10);
}

/// The model with `payload` on `frame` (replacing the file's).
Model with_payload(const Model& m, int frame, const std::vector<double>& payload) {
  Model r = codegen::without_payload(m, frame);
  Payload p;
  p.frame = frame;
  std::copy(payload.begin(), payload.end(), p.standard.begin());
  r.payload = p;
  return r;
}

class PayloadInput : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model_ = load_model(source_path(GetParam()));
    codegen::CodegenOptions o;
    o.payload_input = true;
    g_ = codegen::generate_code(model_, o);
    frame_ = g_.payload_frame;
  }
  Model model_;
  codegen::GeneratedCode g_;
  int frame_ = -1;
};

TEST_P(PayloadInput, TorquesEqualTheLibraryWithThatPayload) {
  ASSERT_GT(frame_, 0);
  ASSERT_EQ(g_.programs.size(), 8u);
  EXPECT_EQ(g_.programs.back().function, "payload_box");
  const codegen::Program& ff = g_.program("feedforward");
  ASSERT_EQ(ff.inputs.size(), 5u);
  EXPECT_EQ(ff.inputs[4].name, "payload");
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1, 1), mass(0, 800);
  double worst = 0;
  const auto n1 = static_cast<size_t>(model_.n_active);
  for (int k = 0; k < 200; ++k) {
    // zero, the file's (when it has one on that frame) and random box loads
    std::vector<double> pl(10, 0.0);
    if (k == 1 && model_.payload && model_.payload->frame == frame_)
      pl.assign(model_.payload->standard.begin(), model_.payload->standard.end());
    else if (k > 1)
      pl = box_payload(mass(rng), {0.2 * u(rng), 0.2 * u(rng), 0.5 * u(rng)},
                       {0.6 + 0.5 * u(rng), 0.6 + 0.5 * u(rng), 0.4 + 0.3 * u(rng)});
    const Model ref = with_payload(model_, frame_, pl);
    const std::vector<double> q1 = sample_q1(model_, rng), qd1 = uniform(n1, 1.0, rng), qdd1 = uniform(n1, 2.0, rng);
    const ClosedState s = closed_state(ref, q1, qd1, qdd1, KinematicsMethod::TE);
    const Eigen::VectorXd X = standard_parameters(ref).values;
    const Eigen::VectorXd tau = inverse_dynamics(ref, X, s, qd1, qdd1);
    const codegen::CheckedResult r = codegen::evaluate_checked(ff, {q1, qd1, qdd1, g_.base_values, pl});
    ASSERT_EQ(r.status, codegen::Status::Valid);
    const double e = rel_err(r.outputs[0], tau);
    worst = std::max(worst, e);
    ASSERT_LT(e, 1e-10) << "sample " << k;
    // M, c, g with the same payload
    const DynamicsTerms t = dynamics_terms(ref, X, s, qd1);
    EXPECT_LT(rel_err(codegen::evaluate(g_.program("mass"), {q1, g_.base_values, pl})[0], flat(t.M)), 1e-10);
    EXPECT_LT(rel_err(codegen::evaluate(g_.program("coriolis"), {q1, qd1, g_.base_values, pl})[0], t.c), 1e-10);
    EXPECT_LT(rel_err(codegen::evaluate(g_.program("gravity"), {q1, g_.base_values, pl})[0], t.g), 1e-10);
  }
  const codegen::OpCount with = codegen::count_ops(ff), without = g_.feedforward_without_payload;
  std::printf("[ payload input ] %s (frame %d): worst %.2e; feedforward %d add+mul with payload[10], %d without\n",
              GetParam().c_str(), frame_, worst, with.add_mul(), without.add_mul());
  EXPECT_GT(with.add_mul(), without.add_mul());  // the payload's terms cost something
  EXPECT_LT(with.add_mul(), 2 * without.add_mul());
}

TEST_P(PayloadInput, BaseParametersAreOfTheRobotWithoutThePayload) {
  const Model without = codegen::without_payload(model_, frame_);
  const BaseParameterSet b = symbolic_base_parameters(without, GravityCase::File);
  const Eigen::VectorXd xb = base_values(without, b, standard_parameters(without).values);
  ASSERT_EQ(static_cast<Eigen::Index>(g_.base_values.size()), xb.size());
  EXPECT_LT(rel_err(g_.base_values, xb), 1e-12);
}

TEST_P(PayloadInput, PayloadBoxGivesTheSteinerParameters) {
  const codegen::Program& box = g_.program("payload_box");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 50; ++k) {
    const double m = 500 * (1 + u(rng));
    const Eigen::Vector3d c{0.3 * u(rng), 0.3 * u(rng), 0.6 * u(rng)}, s{1 + u(rng) * 0.5, 1 + u(rng) * 0.5, 0.5};
    const std::vector<double> out = codegen::evaluate(box, {{m}, {c.x(), c.y(), c.z()}, {s.x(), s.y(), s.z()}})[0];
    const std::vector<double> ref = box_payload(m, c, s);
    EXPECT_LT(rel_err(out, Eigen::Map<const Eigen::VectorXd>(ref.data(), 10)), 1e-14);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, PayloadInput,
                         testing::Values("robots/kr700pa.yaml", "robots/mpl800.yaml", "robots/lifting_fourbar.yaml",
                                         "robots/fourbar.yaml"),
                         param_name);

TEST(PayloadInputFrame, DefaultsAndErrors) {
  const Model lifting = load_model(source_path("robots/lifting_fourbar.yaml"));
  ASSERT_TRUE(lifting.payload);
  codegen::CodegenOptions o;
  o.payload_input = true;
  EXPECT_EQ(codegen::payload_input_frame(lifting, o), lifting.payload->frame);  // the file's payload frame
  const Model kr = load_model(source_path("robots/kr700pa.yaml"));
  EXPECT_EQ(codegen::payload_input_frame(kr, o), kr.coord_frame[static_cast<size_t>(kr.n_active - 1)]);
  o.payload_frame = 99;
  EXPECT_THROW(codegen::payload_input_frame(kr, o), InputError);
  EXPECT_THROW(codegen::generate_code(kr, o), InputError);
}

}  // namespace
}  // namespace loopdyn::test
