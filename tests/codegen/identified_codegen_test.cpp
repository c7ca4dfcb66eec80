// Nothing lost between identify and the PLC (issue 21, item 4): for every method, identify --out
// writes ID_identified.yaml, and `loopdyn codegen` of that description has a slot for every
// identified term: its xb order is ID_xb's, and its generated feedforward with ID_xb (and the
// recording's load as the payload input where the robot carried one) reproduces identify's model
// on the validation recording. Independent check: identify's model is the identification
// regressor (the library's) times the identified values of the JSON output, plus the torques of
// the known load from the standard regressor; the generated program is evaluated in double.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "codegen/library_check.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/identification/parametrization.hpp"
#include "loopdyn/identification/recording.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

namespace fs = std::filesystem;

struct Case {
  std::string robot, var, viscous, coulomb;
};

/// An excitation CSV of a one-coordinate robot (as loopdyn excite writes): q = pi/2 + sum of
/// a sin(2 pi f t + phase) with its exact qd, qdd, at 100 Hz for `seconds`.
void write_motion(const fs::path& file, const std::string& var, double seconds,
                  const std::vector<std::array<double, 3>>& terms) {
  std::ofstream out(file);
  out << "t," << var << ",qd_" << var << ",qdd_" << var << "\n";
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
    const double t = i / 100.0;
    double q = M_PI / 2, qd = 0, qdd = 0;
    for (const auto& [a, f, phase] : terms) {
      const double w = 2 * M_PI * f;
      q += a * std::sin(w * t + phase);
      qd += a * w * std::cos(w * t + phase);
      qdd -= a * w * w * std::sin(w * t + phase);
    }
    out << fmt::format("{:.17g},{:.17g},{:.17g},{:.17g}\n", t, q, qd, qdd);
  }
}

/// The base parameters of ID_xb.h: "  VALUE, /* [k] NAME */" per entry.
std::vector<std::pair<std::string, double>> read_xb_header(const fs::path& file) {
  std::vector<std::pair<std::string, double>> xb;
  const std::regex line(R"(^\s*([-+0-9.eE]+),? /\* \[(\d+)\] (\S+) \*/)");
  std::istringstream in(slurp(file));
  for (std::string l; std::getline(in, l);)
    if (std::smatch m; std::regex_search(l, m, line)) xb.emplace_back(m[3].str(), std::stod(m[1].str()));
  return xb;
}

/// Per sample of an excitation CSV (loopdyn excite): q, qd, qdd of the active coordinates.
std::vector<std::vector<double>> excitation_rows(const fs::path& file, const Model& model) {
  std::istringstream in(slurp(file));
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(l);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::vector<double> v;
    for (const char* prefix : {"", "qd_", "qdd_"})
      for (int k = 0; k < model.n_active; ++k) {
        const std::string name = prefix + model.coord_name[static_cast<size_t>(k)];
        const auto it = std::find(header.begin(), header.end(), name);
        EXPECT_NE(it, header.end()) << name;
        if (it == header.end()) return {};
        v.push_back(std::stod(cells[static_cast<size_t>(it - header.begin())]));
      }
    rows.push_back(v);
  }
  return rows;
}

class IdentifiedCodegen : public testing::TestWithParam<std::string> {
 protected:
  static fs::path dir() {
    static const fs::path d = process_temp_dir("identified_codegen");
    return d;
  }
  /// Training and validation recordings of `c` (simulated with friction and noise), once.
  static void record(const Case& c, const fs::path& d) {
    if (fs::exists(d / "val.csv")) return;
    fs::create_directories(d);
    const std::string rob = "'" + source_path("robots/" + c.robot + ".yaml") + "'";
    // two motions of the one active coordinate about the reference (within both robots' limits)
    write_motion(d / "exc.csv", c.var, 4.0, {{0.6, 0.5, 0.0}, {0.3, 1.3, 0.4}, {0.1, 2.9, 1.0}});
    write_motion(d / "valexc.csv", c.var, 2.0, {{0.5, 0.7, 0.3}, {0.25, 1.9, 1.1}});
    const std::string f = " --noise 0.005 --viscous " + c.viscous + " --coulomb " + c.coulomb;
    ASSERT_EQ(
        run_cli("simulate " + rob + " '" + (d / "exc.csv").string() + "' --out '" + (d / "rec.csv").string() + "'" + f,
                d)
            .code,
        0);
    ASSERT_EQ(run_cli("simulate " + rob + " '" + (d / "valexc.csv").string() + "' --out '" + (d / "val.csv").string() +
                          "'" + f + " --seed 2",
                      d)
                  .code,
              0);
  }
};

// parallelogram: no drives (the identified friction needs a drive with friction only) and no
// payload; lifting_fourbar: a drive with a rotor inertia and a 20 kg payload (the known load).
const std::vector<Case> kCases = {{"parallelogram", "phi", "3", "5"}, {"lifting_fourbar", "phi", "3", "5"}};

TEST_P(IdentifiedCodegen, EveryMethodReachesTheGeneratedFeedforward) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.robot + " " + GetParam());
    const fs::path d = dir() / c.robot;
    record(c, d);
    const fs::path out = d / ("out_" + GetParam());
    const CliRun r = run_cli("identify '" + source_path("robots/" + c.robot + ".yaml") + "' '" +
                                 (d / "rec.csv").string() + "' --validate '" + (d / "val.csv").string() +
                                 "' --method " + GetParam() + " --accept-poor --json --out '" + out.string() + "'",
                             d);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["payload_included"], false);
    const Model model = load_model(source_path("robots/" + c.robot + ".yaml"));
    const BaseParameterSet base = symbolic_base_parameters(model, GravityCase::File);
    const IdentifiedParameters p = identified_parameters(model, base, FrictionTerms{});
    ASSERT_EQ(static_cast<int>(j["parameters"].size()), p.size());
    Eigen::VectorXd theta(p.size());
    for (int k = 0; k < p.size(); ++k) {
      ASSERT_EQ(j["parameters"][static_cast<size_t>(k)]["name"], p.names[static_cast<size_t>(k)]);
      theta[k] = j["parameters"][static_cast<size_t>(k)]["value"].get<double>();
    }
    // the identified description and its generated code (the payload as an input where there is one)
    const fs::path yaml = out / (c.robot + "_identified.yaml");
    ASSERT_TRUE(fs::exists(yaml));
    const std::string text = slurp(yaml);
    EXPECT_NE(text.find("payload_included: false"), std::string::npos);
    const Model identified = load_model(yaml.string());
    codegen::CodegenOptions o;
    o.payload_input = model.payload.has_value();
    const codegen::GeneratedCode g = codegen::generate_code(identified, o);
    const auto xb = read_xb_header(out / (c.robot + "_xb.h"));
    ASSERT_EQ(xb.size(), g.base.parameters.size());
    std::vector<double> xb_values;
    for (size_t k = 0; k < xb.size(); ++k) {
      EXPECT_EQ(xb[k].first, g.base.parameters[k].name) << k;
      xb_values.push_back(xb[k].second);
    }
    EXPECT_NE(slurp(out / (c.robot + "_xb.h")).find("payload_included: false"), std::string::npos);
    EXPECT_NE(slurp(out / (c.robot + "_xb.st")).find("payload_included: false"), std::string::npos);
    // every coordinate's identified friction is in xb: a drive of its own where the file had none
    for (int k = 0; k < model.n_active; ++k)
      for (const char* kind : {"FV", "FC"}) {
        const std::string name = fmt::format("{}{}", kind, k + 1);
        EXPECT_TRUE(std::any_of(xb.begin(), xb.end(), [&](const auto& e) { return e.first == name; })) << name;
      }
    for (const Drive& dr : identified.drives)
      if (std::none_of(model.drives.begin(), model.drives.end(), [&](const Drive& m) { return m.coord == dr.coord; }))
        EXPECT_FALSE(dr.has_rotor_inertia) << "a rotor inertia invented for " << dr.coord;
    // the generated feedforward on the validation recording against identify's model
    const codegen::Program& ff = g.program("feedforward");
    // the states of the validation recording: its excitation (q, qd, qdd exact; simulate adds the torques)
    const std::vector<std::vector<double>> rows = excitation_rows(d / "valexc.csv", model);
    std::vector<double> payload;
    int body = -1;
    if (model.payload) {
      payload.assign(model.payload->standard.begin(), model.payload->standard.end());
      for (size_t b = 0; b < model.bodies.size(); ++b)
        if (model.bodies[b].frame == model.payload->frame) body = static_cast<int>(b);
      ASSERT_GE(body, 0);
    }
    double worst = 0;
    int states = 0;
    const auto n1 = static_cast<size_t>(model.n_active);
    for (size_t i = 0; i < rows.size(); i += 3) {
      const std::vector<double>& v = rows[i];
      const std::vector<double> q1(v.begin(), v.begin() + n1), qd1(v.begin() + n1, v.begin() + 2 * n1),
          qdd1(v.begin() + 2 * n1, v.end());
      const ClosedState s = closed_state(model, q1, qd1, qdd1, KinematicsMethod::TE);
      const Eigen::MatrixXd Y = regressor(model, s, qd1, qdd1);
      Eigen::VectorXd predicted = identification_columns(model, p, Y, qd1) * theta;
      if (body >= 0) predicted += Y.middleCols(10 * body, 10) * Eigen::Map<const Eigen::VectorXd>(payload.data(), 10);
      std::vector<std::vector<double>> in = {q1, qd1, qdd1, xb_values};
      if (model.payload) in.push_back(payload);
      const codegen::CheckedResult got = codegen::evaluate_checked(ff, in);
      ASSERT_EQ(got.status, codegen::Status::Valid);
      worst = std::max(worst, rel_err(got.outputs[0], predicted, 1e-6 * theta.cwiseAbs().maxCoeff()));
      ++states;
    }
    EXPECT_GT(states, 50);  // every third sample of the 2 s validation at 100 Hz
    // 1e-9: the description carries the values with 17 digits; the base parameters sum them
    EXPECT_LT(worst, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, IdentifiedCodegen, testing::Values("ols", "wls", "consistent"));

// A term without a place is named and nothing is written: the friction offsets have none (said
// before the recording is read).
TEST(IdentifiedCodegenRefusals, OffsetsHaveNoPlace) {
  const fs::path d = process_temp_dir("identified_codegen_offset");
  const CliRun r =
      run_cli("identify '" + source_path("robots/lifting_fourbar.yaml") + "' '" + (d / "rec.csv").string() +
                  "' --friction viscous,coulomb,offset --out '" + (d / "out").string() + "'",
              d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("offset"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "lifting_fourbar_xb.h"));
}

// Issue 21 (4), acceptance: the payload round trip on the KR 700 PA type. Recorded with a known
// 630 kg box on the flange (the description's payload), identified (the box moved to the torque
// side: xb of the robot alone), then the generated feedforward of ID_identified.yaml with the same box
// as its run-time payload input reproduces a validation recording with the box to its noise (1 %).
// Before, xb held the box already and the round trip gave +60 % on axis 2; the same mistake made
// on purpose (identify told the robot carried nothing) is shown to be far off.
TEST(PayloadRoundTrip, TheIdentifiedRobotWithTheBoxAsInputReproducesTheRecording) {
  const fs::path d = process_temp_dir("payload_round_trip");
  fs::create_directories(d);
  std::string text = slurp(source_path("robots/kr700pa.yaml"));
  text += "\npayload: {frame: 5, mass: 630, com: [0.05, -0.1, 0.4], inertia_com: {xx: 52, yy: 94, zz: 109}}\n";
  std::ofstream(d / "kr700pa_box.yaml") << text;
  const Model model = load_model((d / "kr700pa_box.yaml").string());
  ASSERT_TRUE(model.payload);
  // four sums of sines about the middle of the limits (q2, q3 in [0.785, 1.571]), at 100 Hz
  const auto motion = [&](const fs::path& file, double seconds, double shift) {
    std::ofstream out(file);
    out << "t,q1,q2,q3,q4,qd_q1,qd_q2,qd_q3,qd_q4,qdd_q1,qdd_q2,qdd_q3,qdd_q4\n";
    const double centre[4] = {0, 1.178, 1.178, 0}, amp[4] = {0.8, 0.22, 0.22, 1.0};
    for (int i = 0; i <= static_cast<int>(seconds * 100); ++i) {
      const double t = i / 100.0;
      double v[12];
      for (int j = 0; j < 4; ++j) {
        double q = centre[j], qd = 0, qdd = 0;
        for (int h = 1; h <= 3; ++h) {
          const double w = 2 * M_PI * (0.11 * (j + 1) + 0.23 * h + shift), a = amp[j] / (h * 1.9), ph = 0.7 * h + j;
          q += a * std::sin(w * t + ph);
          qd += a * w * std::cos(w * t + ph);
          qdd -= a * w * w * std::sin(w * t + ph);
        }
        v[j] = q;
        v[4 + j] = qd;
        v[8 + j] = qdd;
      }
      out << fmt::format("{:.17g}", t);
      for (double x : v) out << fmt::format(",{:.17g}", x);
      out << "\n";
    }
  };
  motion(d / "exc.csv", 12, 0);
  motion(d / "valexc.csv", 4, 0.05);
  const auto at = [&](const std::string& name) {
    return "'" + (d / name).string() + "'";
  };  // (run_cli's cwd: the sources)
  const std::string rob = at("kr700pa_box.yaml");
  const std::string noise = " --noise 0.01 --viscous 40,55,70,85 --coulomb 60,80,100,120";
  ASSERT_EQ(run_cli("simulate " + rob + " " + at("exc.csv") + " --out " + at("rec.csv") + noise, d).code, 0);
  ASSERT_EQ(
      run_cli("simulate " + rob + " " + at("valexc.csv") + " --out " + at("val.csv") + " --seed 3" + noise, d).code, 0);
  // the feedforward of each identification's description, with the box as the payload input, on val.csv
  const Recording val = read_recording(model, (d / "val.csv").string());
  const std::vector<std::vector<double>> rows = excitation_rows(d / "valexc.csv", model);
  ASSERT_EQ(static_cast<Eigen::Index>(rows.size()), val.samples());
  const std::vector<double> box(model.payload->standard.begin(), model.payload->standard.end());
  const auto errors = [&](const std::string& recording, const std::string& out) {
    const CliRun r = run_cli("identify " + rob + " " + at(recording) + " --out " + at(out) + " --accept-poor", d);
    EXPECT_EQ(r.code, 0) << r.err;
    const Model identified = load_model((d / out / "kr700pa_box_identified.yaml").string());
    // the description's payload stays in the identified description (codegen without
    // --payload-input builds it in); xb is the robot's alone (payload_included: false)
    EXPECT_TRUE(identified.payload);
    EXPECT_NE(slurp(d / out / "kr700pa_box_xb.h").find("payload_included: false"), std::string::npos);
    codegen::CodegenOptions o;
    o.payload_input = true;
    o.payload_frame = 5;
    const codegen::GeneratedCode g = codegen::generate_code(identified, o);
    std::vector<double> xb;
    for (const auto& [name, value] : read_xb_header(d / out / "kr700pa_box_xb.h")) xb.push_back(value);
    EXPECT_EQ(xb.size(), g.base.parameters.size());
    Eigen::VectorXd se = Eigen::VectorXd::Zero(4), st = se;
    for (size_t i = 0; i < rows.size(); ++i) {
      const std::vector<double>& v = rows[i];
      const std::vector<double> q1(v.begin(), v.begin() + 4), qd1(v.begin() + 4, v.begin() + 8),
          qdd1(v.begin() + 8, v.end());
      const codegen::CheckedResult got = codegen::evaluate_checked(g.program("feedforward"), {q1, qd1, qdd1, xb, box});
      EXPECT_EQ(got.status, codegen::Status::Valid);
      for (int j = 0; j < 4; ++j) {
        const double e = got.outputs[0][static_cast<size_t>(j)] - val.tau(static_cast<Eigen::Index>(i), j);
        se[j] += e * e;
        st[j] += val.tau(static_cast<Eigen::Index>(i), j) * val.tau(static_cast<Eigen::Index>(i), j);
      }
    }
    return Eigen::VectorXd(se.cwiseQuotient(st).cwiseSqrt());
  };
  const Eigen::VectorXd known = errors("rec.csv", "known"), ignored = errors("rec.csv:none", "ignored");
  std::cout << "[   info   ] relative RMS error on val.csv with the box known: " << known.transpose()
            << "; told it carried nothing: " << ignored.transpose() << "\n";
  // the noise is 1 % of each joint's RMS, the friction at the reversals a little more
  for (int j = 0; j < 4; ++j) EXPECT_LT(known[j], 0.02) << j;
  EXPECT_GT(ignored.maxCoeff(), 0.2);  // the box twice in the torques
}

}  // namespace
}  // namespace loopdyn::test
