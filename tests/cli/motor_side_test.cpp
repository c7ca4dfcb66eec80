// Motor-side recordings on the command line (issue 21, item 2): `simulate --motor-side` writes what
// the drives measure (motor angles, motor torques, quantised motor encoders) and refuses a robot
// without a drive on every active coordinate; identify, identify --validate and view --trajectory
// read such a recording through the reader's conversion, so that they see the joint side.
//
// Oracles: the same motion simulated on the joint side (the motor side read back must give it), the
// fixture's drive train by hand (theta = 80 phi, -50 (q5 + pi/2), 30 (q6 + q5 + pi/2)), and the view
// page's own samples (the scene data it embeds) against the joint positions.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/study/trajectories.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

namespace fs = std::filesystem;

const char* const kWrist = "tests/data/coupled_wrist.yaml";

const fs::path& dir() {
  static const fs::path d = process_temp_dir("loopdyn_motor_side");
  return d;
}

CliRun run(const std::string& args) { return run_cli(args, dir()); }

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

const Model& wrist() {
  static const Model m = load_model(source_path(kWrist));
  return m;
}

/// A motion of the coupled wrist within its limits (t, phi, q5, q6), `seconds` at 200 Hz, written to
/// `name` in dir().
std::string wrist_motion(const std::string& name, double seconds = 3, double phase = 0) {
  std::ofstream out(dir() / name);
  out << "t,phi,q5,q6\n";
  const int n = static_cast<int>(std::lround(seconds * 200));
  for (int k = 0; k <= n; ++k) {
    const double t = 0.005 * k;
    const auto s = [&](double a, double f, double p) { return a * std::sin(2 * M_PI * f * t + p + phase); };
    out << fmt::format("{:.3f},{:.15g},{:.15g},{:.15g}\n", t, 1.57 + s(0.9, 0.4, 0.1) + s(0.3, 1.1, 2),
                       s(0.7, 0.55, 0.5) + s(0.3, 1.3, 1), s(1.2, 0.35, 1.5) + s(0.5, 0.9, 0.3));
  }
  return (dir() / name).string();
}

/// The columns of a CSV file written by loopdyn (comment lines skipped), by name.
std::map<std::string, std::vector<double>> columns(const fs::path& path) {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> cols;
  for (const std::string& line : lines(slurp(path))) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (header.empty()) header = f;
    else
      for (size_t j = 0; j < f.size(); ++j) cols[header[j]].push_back(std::stod(f[j]));
  }
  return cols;
}

double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

TEST(CliMotorSide, SimulateWritesTheMotorSideThatReadsBackAsTheJointSide) {
  const std::string motion = wrist_motion("motion.csv");
  const std::string joint = (dir() / "joint.csv").string(), motor = (dir() / "motor.csv").string();
  const std::string common =
      fmt::format("simulate {} '{}' --noise 0 --rates --viscous 1,0.5,0.3 --force", kWrist, motion);
  const CliRun j = run(common + " --out '" + joint + "'");
  ASSERT_EQ(j.code, 0) << j.err;
  const CliRun m = run(common + " --motor-side --out '" + motor + "'");
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_TRUE(contains(m.out, "simulated 601 samples")) << m.out;
  const std::vector<std::string> l = lines(slurp(motor));
  ASSERT_GE(l.size(), 5u);
  EXPECT_TRUE(contains(l[1], "motor encoder resolution 0")) << l[1];
  EXPECT_EQ(l[2], "# loopdyn recording: coupled wrist");
  EXPECT_EQ(
      l[4],
      "t,motor_phi,motor_q5,motor_q6,motor_qd_phi,motor_qd_q5,motor_qd_q6,motor_qdd_phi,motor_qdd_q5,motor_qdd_q6,"
      "motor_tau_phi,motor_tau_q5,motor_tau_q6");
  // the motor angles are the drives' (by hand from the file), and the file reads as the joint side
  const auto jc = columns(joint), mc = columns(motor);
  for (size_t k = 0; k < jc.at("t").size(); ++k) {
    const double phi = jc.at("phi")[k], q5 = jc.at("q5")[k], q6 = jc.at("q6")[k];
    ASSERT_NEAR(mc.at("motor_phi")[k], 80 * phi, 1e-12 * 300);
    ASSERT_NEAR(mc.at("motor_q5")[k], -50 * (q5 + M_PI / 2), 1e-12 * 300);
    ASSERT_NEAR(mc.at("motor_q6")[k], 30 * (q6 + q5 + M_PI / 2), 1e-12 * 300);
  }
  const Recording a = read_recording(wrist(), joint), b = read_recording(wrist(), motor);
  EXPECT_FALSE(a.motor_side);
  EXPECT_TRUE(b.motor_side);
  EXPECT_LT(rel_diff(b.q, a.q), 1e-12);
  EXPECT_LT(rel_diff(b.qd, a.qd), 1e-12);
  EXPECT_LT(rel_diff(b.qdd, a.qdd), 1e-12);
  EXPECT_LT(rel_diff(b.tau, a.tau), 1e-12);
}

TEST(CliMotorSide, QuantizeQuantisesTheMotorEncoders) {
  const std::string motion = wrist_motion("motion_q.csv", 1);
  const std::string motor = (dir() / "motor_q.csv").string(), joint = (dir() / "joint_q.csv").string();
  const double quantum = 2 * M_PI / 4096;  // a 12-bit motor encoder
  const std::string common =
      fmt::format("simulate {} '{}' --noise 0.01 --quantize {:.17g} --force", kWrist, motion, quantum);
  ASSERT_EQ(run(common + " --motor-side --out '" + motor + "'").code, 0);
  ASSERT_EQ(run(common + " --out '" + joint + "'").code, 0);
  const auto mc = columns(motor), jc = columns(joint);
  // motor side: every motor angle a multiple of the quantum (up to the rounding of G (G^-1 theta)),
  // the joint angles then are not; joint side: the joint angles are
  const auto off_grid = [&](double x) { return std::abs(x / quantum - std::round(x / quantum)); };
  double motor_off = 0, joint_of_motor_off = 0, joint_off = 0;
  const Recording back = read_recording(wrist(), motor);
  for (size_t k = 0; k < mc.at("t").size(); ++k) {
    for (const char* v : {"phi", "q5", "q6"}) {
      motor_off = std::max(motor_off, off_grid(mc.at(std::string("motor_") + v)[k]));
      joint_off = std::max(joint_off, off_grid(jc.at(v)[k]));
    }
    joint_of_motor_off = std::max(joint_of_motor_off, off_grid(back.q(static_cast<Eigen::Index>(k), 2)));
  }
  EXPECT_LT(motor_off, 1e-9);
  EXPECT_LT(joint_off, 1e-9);
  EXPECT_GT(joint_of_motor_off, 0.01);  // q6 = theta_6 / 30 - q5 - pi/2 is on no grid of the quantum
  // and the help says what is quantised
  const CliRun h = run("simulate --help");
  EXPECT_TRUE(contains(h.out, "--motor-side")) << h.out;
  EXPECT_TRUE(contains(h.out, "the resolution of the motor")) << h.out;
}

TEST(CliMotorSide, SimulateRefusesARobotWithoutADriveOnEveryCoordinate) {
  std::ofstream(dir() / "kr_motion.csv") << "t,q1,q2,q3,q4\n0,0,1.2,1.3,0\n0.01,0,1.2,1.3,0\n0.02,0,1.2,1.3,0\n"
                                            "0.03,0,1.2,1.3,0\n0.04,0,1.2,1.3,0\n";
  const std::string out = (dir() / "kr_motor.csv").string();
  const CliRun r =
      run("simulate robots/kr700pa.yaml '" + (dir() / "kr_motion.csv").string() + "' --motor-side --out '" + out + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "robots/kr700pa.yaml: error: --motor-side needs a drive on every active coordinate (the motor angles "
            "are G (q - zero) of all of them); q1, q2, q3, q4 have no drive: add their drives under drives: "
            "(gear_ratio, coupling, zero; docs/format.md#drives), or leave out --motor-side\n");
  EXPECT_FALSE(fs::exists(out));
}

/// The positions of the samples a view page embeds (its scene data: all coordinates per sample).
std::vector<std::vector<double>> page_positions(const fs::path& page) {
  const std::string text = slurp(page);
  const std::string open = "<script type=\"application/json\" id=\"scene-data\">";
  const size_t a = text.find(open);
  EXPECT_NE(a, std::string::npos);
  const size_t b = text.find("</script>", a);
  const nlohmann::json j = nlohmann::json::parse(text.substr(a + open.size(), b - a - open.size()));
  return j.at("q").get<std::vector<std::vector<double>>>();
}

TEST(CliMotorSide, ViewShowsTheConvertedMotion) {
  const std::string motion = wrist_motion("view_motion.csv", 1);
  fs::create_directories(dir() / "joint_side");
  fs::create_directories(dir() / "motor_side");
  const std::string joint = (dir() / "joint_side" / "rec.csv").string();
  const std::string motor = (dir() / "motor_side" / "rec.csv").string();
  ASSERT_EQ(run(fmt::format("simulate {} '{}' --noise 0 --force --out '{}'", kWrist, motion, joint)).code, 0);
  ASSERT_EQ(run(fmt::format("simulate {} '{}' --noise 0 --force --motor-side --out '{}'", kWrist, motion, motor)).code,
            0);
  const CliRun vj =
      run(fmt::format("view {} --trajectory '{}' --out '{}' --force", kWrist, joint, (dir() / "joint_side").string()));
  ASSERT_EQ(vj.code, 0) << vj.err;
  const CliRun vm =
      run(fmt::format("view {} --trajectory '{}' --out '{}' --force", kWrist, motor, (dir() / "motor_side").string()));
  ASSERT_EQ(vm.code, 0) << vm.err;
  EXPECT_TRUE(contains(vm.err, "converted from the motor side")) << vm.err;  // the reader's note
  const auto pj = page_positions(dir() / "joint_side" / "coupled_wrist.html");
  const auto pm = page_positions(dir() / "motor_side" / "coupled_wrist.html");
  const auto jc = columns(joint);
  ASSERT_EQ(pm.size(), pj.size());
  ASSERT_EQ(pm.size(), jc.at("t").size());
  for (size_t k = 0; k < pm.size(); ++k) {
    ASSERT_EQ(pm[k].size(), pj[k].size());
    // the page rounds to 1e-9: both pages alike, and the active ones the motion's joint positions
    for (size_t i = 0; i < pm[k].size(); ++i) ASSERT_NEAR(pm[k][i], pj[k][i], 2e-9) << k << " " << i;
    ASSERT_NEAR(pm[k][0], jc.at("phi")[k], 2e-9);
    ASSERT_NEAR(pm[k][1], jc.at("q5")[k], 2e-9);
    ASSERT_NEAR(pm[k][2], jc.at("q6")[k], 2e-9);
  }
}

TEST(CliMotorSide, IdentifyAndValidateReadTheMotorSide) {
  const std::string ex = wrist_motion("id_motion.csv", 6), va = wrist_motion("va_motion.csv", 4, 0.7);
  const auto sim = [&](const std::string& motion, const std::string& name, const std::string& more) {
    const std::string out = (dir() / name).string();
    const CliRun r =
        run(fmt::format("simulate {} '{}' --noise 0.005 --seed 3 --force --out '{}' {}", kWrist, motion, out, more));
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  };
  const std::string jr = sim(ex, "id_joint.csv", ""), jv = sim(va, "va_joint.csv", "");
  const std::string mr = sim(ex, "id_motor.csv", "--motor-side"), mv = sim(va, "va_motor.csv", "--motor-side");
  const CliRun j = run(fmt::format("identify {} '{}' --validate '{}' --json", kWrist, jr, jv));
  ASSERT_EQ(j.code, 0) << j.err;
  const CliRun m = run(fmt::format("identify {} '{}' --validate '{}' --json", kWrist, mr, mv));
  ASSERT_EQ(m.code, 0) << m.err;
  const nlohmann::json a = nlohmann::json::parse(j.out), b = nlohmann::json::parse(m.out);
  bool said = false;
  for (const auto& n : b["notes"]) said = said || contains(n.get<std::string>(), "converted from the motor side");
  EXPECT_TRUE(said) << b["notes"].dump();
  // the same recording on either side: the same estimate and validation (the motor side's noise is
  // on the motor torques, the same fraction of another RMS: close, not equal)
  ASSERT_EQ(a["validation"]["rms_relative"].size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const double ra = a["validation"]["rms_relative"][i].get<double>(),
                 rb = b["validation"]["rms_relative"][i].get<double>();
    EXPECT_LT(rb, 0.05) << i;
    EXPECT_NEAR(rb, ra, 0.5 * ra + 1e-3) << i;
  }
  // a recording that mixes the sides: an input error naming the file, also in --json
  std::string text = slurp(mr);
  text = with(text, "motor_q5,", "q5,");
  std::ofstream(dir() / "mixed.csv") << text;
  const CliRun x = run(fmt::format("identify {} '{}' --json", kWrist, (dir() / "mixed.csv").string()));
  EXPECT_EQ(x.code, 2);
  const nlohmann::json e = nlohmann::json::parse(x.out);
  EXPECT_TRUE(contains(e["error"]["message"].get<std::string>(), "the positions mix the joint side and the motor side"))
      << x.out;
  EXPECT_TRUE(contains(e["error"]["file"].get<std::string>(), "mixed.csv")) << x.out;
}

// --quantize on the motor side is the motor encoders' resolution: it is checked against the range
// of the motor angles (gear ratio times the joint's), and its error says so
TEST(CliMotorSide, QuantizeIsCheckedAgainstTheMotorAngles) {
  const std::string motion = wrist_motion("motion_big_q.csv", 1);
  const std::string out = (dir() / "big_q.csv").string();
  // 2 rad: above phi's joint range in this motion (0.70 rad) but below every motor's (80 x 0.70 rad and more)
  const CliRun ok =
      run(fmt::format("simulate {} '{}' --quantize 2 --motor-side --force --out '{}'", kWrist, motion, out));
  EXPECT_EQ(ok.code, 0) << ok.err;
  const CliRun joint = run(fmt::format("simulate {} '{}' --quantize 2 --force --out '{}'", kWrist, motion, out));
  EXPECT_EQ(joint.code, 2);
  EXPECT_TRUE(contains(joint.err, "the position resolution 2 is not below the range")) << joint.err;
  const CliRun big =
      run(fmt::format("simulate {} '{}' --quantize 1000 --motor-side --force --out '{}'", kWrist, motion, out));
  EXPECT_EQ(big.code, 2);
  EXPECT_TRUE(contains(big.err, "error: --quantize 1000: the motor encoder resolution 1000 is not below the range"))
      << big.err;
  EXPECT_TRUE(contains(big.err, "of the motor angle of 'phi'")) << big.err;
}

/// Issue 21 (2) acceptance on the command line: a motor-side recording of the fixture `file`
/// (simulate --motor-side: 1 % torque noise, a 16-bit motor encoder, friction added on every axis)
/// along a Fourier excitation of 10 s at `hz` (the comparison study's, as tests/identification/identify_test.cpp),
/// identified with --validate on another one: within 1 % per joint on the moving samples with the
/// coupling declared; the same files with the description without `coupling` give a validation
/// error several times larger, over 5 % (also tests/identification/coupled_drive_test.cpp).
/// With `with_text`, also the text output of the poor one (its per-joint validation rows).
void identify_round_trip(const std::string& file, const std::string& coupling, bool with_text, double hz) {
  const std::string stem = fs::path(file).stem().string();
  const std::string text = slurp(source_path(file));
  ASSERT_TRUE(contains(text, coupling)) << file;
  const Model m = load_model(source_path(file));
  const std::string uncoupled = (dir() / (stem + "_uncoupled.yaml")).string();
  std::ofstream(uncoupled) << with(text, coupling, "");
  const auto motion = [&](std::uint64_t seed) {
    study::FourierOptions o;
    o.dt = 1 / hz;
    o.period = 10;
    const std::string path = (dir() / fmt::format("{}_excitation_{}.csv", stem, seed)).string();
    std::ofstream out(path);
    write_recording_csv(m, motion_recording(study::fourier_excitation(m, seed, o)), out, true);
    return path;
  };
  std::string friction_v, friction_c;
  for (int k = 0; k < m.n_active; ++k) {
    friction_v += fmt::format("{}{}", k ? "," : "", 2 + k);
    friction_c += fmt::format("{}{}", k ? "," : "", 3 + k);
  }
  const auto simulate = [&](const std::string& mot, const std::string& name, int seed) {
    const std::string out = (dir() / name).string();
    const CliRun r = run(fmt::format("simulate {} '{}' --motor-side --noise 0.01 --quantize {:.17g} --viscous {} "
                                     "--coulomb {} --seed {} --force --out '{}'",
                                     file, mot, 2 * M_PI / 65536, friction_v, friction_c, seed, out));
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  };
  const std::string train = simulate(motion(3), stem + "_train_motor.csv", 11);
  const std::string valid = simulate(motion(5), stem + "_valid_motor.csv", 12);
  EXPECT_TRUE(contains(slurp(train), ",motor_tau_")) << train;
  const auto validation = [&](const std::string& robot) {
    const CliRun r = run(fmt::format("identify {} '{}' --validate '{}' --json", robot, train, valid));
    EXPECT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    return j.at("validation").at("moving").at("rms_relative").get<std::vector<double>>();
  };
  const std::vector<double> good = validation(file), bad = validation("'" + uncoupled + "'");
  ASSERT_EQ(good.size(), static_cast<size_t>(m.n_active));
  ASSERT_EQ(bad.size(), good.size());
  double worst_good = 0, worst_bad = 0;
  for (size_t j = 0; j < good.size(); ++j) {
    EXPECT_LT(good[j], 0.01) << file << " " << m.coord_name[j];
    worst_good = std::max(worst_good, good[j]);
    worst_bad = std::max(worst_bad, bad[j]);
  }
  EXPECT_GT(worst_bad, 4 * worst_good) << file;
  EXPECT_GT(worst_bad, 0.05) << file;
  std::printf("[   info   ] %s: worst validation error (moving) %.3f %% with the coupling, %.3f %% without\n",
              file.c_str(), 100 * worst_good, 100 * worst_bad);
  if (!with_text) return;
  // the text output shows the validation per joint
  const CliRun t = run(fmt::format("identify '{}' '{}' --validate '{}'", uncoupled, train, valid));
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(contains(t.out, "/ measured, moving")) << t.out;
}

TEST(CliMotorSide, TheCoupledWristIdentifiesFromSimulateMotorSide) {
  identify_round_trip(kWrist, ", coupling: {q5: 30}", true, 200);
}

TEST(CliMotorSide, TheKr700paCoupledAxis3IdentifiesFromSimulateMotorSide) {
  identify_round_trip("tests/data/kr700pa_coupled_axis3.yaml", ", coupling: {q2: 200}", false, 100);
}

}  // namespace
}  // namespace loopdyn::test
