// Identification from motor-side recordings of robots with a coupled drive (issue 21, item 2): the
// coupled wrist (motor 6 turns with joints 5 and 6) and the KR 700 PA type whose axis-3 motor turns
// with axis 2. A recording simulated as the drives measure it (motor angles of quantised motor
// encoders, motor torques with 1 % noise, the drives' friction), written on the motor side and read
// back through the reader's conversion, identifies the robot to within 1 % per joint on another
// motion (moving samples) when the coupling is declared. The same file read with a description that
// leaves the coupling out (the drive on its own coordinate only) converts to another motion and
// other joint forces, which no parameter set of that description explains: its validation error is
// several times larger (over 5 %) and the quality gate, with the 1 % as its bound, names it. The
// wrist's tool sits off the flange axis (tests/data/coupled_wrist.yaml), so that q6 moves a mass.
//
// Oracles: the validation error of the identified model against a recording of another motion
// (simulated by the description with the coupling, the truth); the description without the
// coupling differs from the fixture only by that key.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "loopdyn/identification/identify.hpp"
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "loopdyn/study/trajectories.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// A Fourier excitation of the model (the comparison study's, as tests/identification/identify_test.cpp).
Recording excitation(const Model& m, double hz, double period, std::uint64_t seed) {
  study::FourierOptions o;
  o.dt = 1 / hz;
  o.period = period;
  return motion_recording(study::fourier_excitation(m, seed, o));
}

/// What the drives of `m` log along `motion`: motor angles of a 16-bit motor encoder per turn (on the
/// motor shaft: 2 pi / 65536 of the motor angle), motor torques with 1 % noise of each motor's RMS,
/// the drives' friction of the description, and a viscous and Coulomb friction added on every axis;
/// written as a motor-side CSV file (the text).
std::string motor_side_file(const Model& m, const Recording& motion, std::uint64_t seed) {
  SimulationNoise n;
  n.motor_side = true;
  n.torque_noise = 0.01;
  n.quantization = 2 * M_PI / 65536;
  n.seed = seed;
  for (int k = 0; k < m.n_active; ++k) {
    n.viscous.push_back(2.0 + k);
    n.coulomb.push_back(3.0 + k);
  }
  const Recording r = simulate_recording(m, standard_parameters(m).values, motion, n);
  std::ostringstream out;
  write_recording_csv(m, r, out, RecordingColumns{false, true});
  return out.str();
}

struct Outcome {
  std::vector<double> moving;  ///< validation error per joint, RMS over the moving samples / measured RMS
  std::vector<std::string> problems;
};

/// Identifies `m` (WLS, default options) from the training file and validates it on the validation
/// file, both read (converted) with `m`'s drives.
Outcome identify_and_validate(const Model& m, const std::string& train, const std::string& valid) {
  const Recording tr = parse_recording_csv(m, train, "train.csv"), va = parse_recording_csv(m, valid, "valid.csv");
  EXPECT_TRUE(tr.motor_side);
  EXPECT_TRUE(va.motor_side);
  const IdentificationResult id = identify(m, symbolic_base_parameters(m, GravityCase::File), tr, {});
  const Validation v = validate(m, id, va);
  QualityGate gate;
  gate.max_validation_error = 0.01;  // the acceptance bound (the default gate: 20 %)
  return {v.errors.moving.rms_relative, quality_problems(m, id, &v, gate)};
}

/// The fixture `file` with and without `coupling` (its text in the drives: list), each identified
/// from the same two motor-side files (made by the fixture, the truth).
void check_fixture(const std::string& file, const std::string& coupling, double hz, double period) {
  const std::string text = slurp(source_path(file));
  ASSERT_NE(text.find(coupling), std::string::npos) << file;
  const Model coupled = load_model_from_string(text, file);
  const Model uncoupled = load_model_from_string(with(text, coupling, ""), file);
  ASSERT_TRUE(
      std::any_of(coupled.drives.begin(), coupled.drives.end(), [](const Drive& d) { return !d.coupling.empty(); }));
  ASSERT_TRUE(std::none_of(uncoupled.drives.begin(), uncoupled.drives.end(),
                           [](const Drive& d) { return !d.coupling.empty(); }));
  const std::string train = motor_side_file(coupled, excitation(coupled, hz, period, 3), 11);
  const std::string valid = motor_side_file(coupled, excitation(coupled, hz, period, 5), 12);
  const Outcome good = identify_and_validate(coupled, train, valid);
  const Outcome bad = identify_and_validate(uncoupled, train, valid);
  ASSERT_EQ(good.moving.size(), static_cast<size_t>(coupled.n_active));
  ASSERT_EQ(bad.moving.size(), good.moving.size());
  double worst_good = 0, worst_bad = 0;
  for (size_t j = 0; j < good.moving.size(); ++j) {
    std::printf("[   info   ] %s %s: validation error (moving) %.3f %% with the coupling, %.3f %% without\n",
                file.c_str(), coupled.coord_name[j].c_str(), 100 * good.moving[j], 100 * bad.moving[j]);
    EXPECT_LT(good.moving[j], 0.01) << file << " " << coupled.coord_name[j];
    worst_good = std::max(worst_good, good.moving[j]);
    worst_bad = std::max(worst_bad, bad.moving[j]);
  }
  EXPECT_TRUE(good.problems.empty()) << file << ": " << fmt::format("{}", fmt::join(good.problems, " | "));
  // without the coupling: measurably worse (beyond the 1 %, several times the coupled estimate's
  // worst), and the quality gate with the 1 % bound names the joint and the drive train
  EXPECT_GT(worst_bad, 4 * worst_good) << file;
  EXPECT_GT(worst_bad, 0.05) << file;
  ASSERT_FALSE(bad.problems.empty()) << file;
  EXPECT_TRUE(std::any_of(bad.problems.begin(), bad.problems.end(), [](const std::string& p) {
    return p.find("validation error") != std::string::npos && p.find("coupling") != std::string::npos;
  })) << fmt::format("{}", fmt::join(bad.problems, " | "));
}

TEST(CoupledDrive, TheCoupledWristIdentifiesFromItsMotorSide) {
  check_fixture("tests/data/coupled_wrist.yaml", ", coupling: {q5: 30}", 200, 10);
}

TEST(CoupledDrive, TheKr700paWithItsAxis3MotorOnTheColumnIdentifiesFromItsMotorSide) {
  check_fixture("tests/data/kr700pa_coupled_axis3.yaml", ", coupling: {q2: 200}", 200, 10);
}

}  // namespace
}  // namespace loopdyn::test
