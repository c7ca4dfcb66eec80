// The command line on degenerate models and hostile options of the model, code generation and
// excitation commands (issue 20): no crash, no runaway, a clear input error (exit 2) naming the
// place and the fix, or a valid result where one exists.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::test::CliRun;
using loopdyn::test::slurp;

fs::path temp_dir() { return loopdyn::test::process_temp_dir("loopdyn_model_robustness_test"); }

CliRun run(const std::string& args) { return loopdyn::test::run_cli(args, temp_dir()); }

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// A description text without the top-level sections `keys` (each a "key:" line and the indented
/// lines that continue it).
std::string without_sections(const std::string& text, const std::vector<std::string>& keys) {
  std::string out;
  bool skipping = false;
  for (const std::string& line : loopdyn::test::lines(text)) {
    bool starts = false;
    for (const std::string& k : keys) starts = starts || line.rfind(k + ":", 0) == 0;
    if (starts) {
      skipping = true;
      continue;
    }
    if (skipping && !line.empty() && line[0] == ' ') continue;
    skipping = false;
    out += line + "\n";
  }
  return out;
}

/// The lifting four-bar without inertial parameters: no bodies, drives, payload or springs.
fs::path no_inertia_robot() {
  static const fs::path p =
      write_file("no_inertia.yaml", without_sections(slurp(loopdyn::test::source_path("robots/lifting_fourbar.yaml")),
                                                     {"bodies", "drives", "payload", "springs"}));
  return p;
}

/// The lifting four-bar geometry with its only body on a frame fixed to the base: 10 standard
/// parameters, none of which acts on the torques (0 base parameters).
fs::path idle_body_robot() {
  std::string text = without_sections(slurp(loopdyn::test::source_path("robots/lifting_fourbar.yaml")),
                                      {"bodies", "drives", "payload", "springs"});
  const std::string closing = "  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}\n";
  const size_t at = text.find(closing);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + closing.size(), "  - {id: 6, pred: 0, joint: fixed, a: 0.1}\nbodies:\n"
                                   "  - {frame: 6, name: stand, mass: 6, com: [0.12, 0.0, 0.02]}\n");
  static const fs::path p = write_file("idle_body.yaml", text);
  return p;
}

/// A recording of the lifting four-bar's coordinate phi with a torque column (any torques: the
/// commands below refuse the model before they use them).
fs::path small_recording() {
  std::string csv = "t,phi,tau_phi\n";
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;
    csv += fmt::format("{},{},{}\n", t, 0.5 * std::sin(2 * t), 3 * std::cos(2 * t));
  }
  static const fs::path p = write_file("small_recording.csv", csv);
  return p;
}

// ---------------------------------------------------------------------------------------------
// Item 1: a robot without inertial parameters, or with none that acts (0 base parameters)

TEST(NoInertialParameters, BaseParamsIsAnEmptyValidResult) {
  for (const fs::path& robot : {no_inertia_robot(), idle_body_robot()}) {
    const CliRun r = run("base-params " + q(robot) + " --json");
    ASSERT_EQ(r.code, 0) << robot << "\n" << r.err << r.out;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["base"], 0);
    EXPECT_EQ(j["numeric_rank"], 0);
    EXPECT_TRUE(j["agree"].get<bool>());
    EXPECT_TRUE(j["parameters"].empty());
    EXPECT_EQ(j["standard"], robot == no_inertia_robot() ? 0 : 10);
    const CliRun t = run("base-params " + q(robot) + " --reduction numeric");
    EXPECT_EQ(t.code, 0) << t.err;
    EXPECT_TRUE(contains(t.out, "-> 0 base parameters")) << t.out;
  }
}

TEST(NoInertialParameters, CodegenCompareIdentifyExciteRefuseWithTheFix) {
  const std::string rec = q(small_recording());
  for (const fs::path& robot : {no_inertia_robot(), idle_body_robot()}) {
    const bool none = robot == no_inertia_robot();
    const std::string what = none ? "the robot has no inertial parameters" : "0 base parameters";
    const std::string fix = none ? "add 'bodies:'" : "put the bodies on";
    const std::string out = q(temp_dir() / "no_inertia_out");
    for (const std::string& c :
         {"codegen " + q(robot) + " --out " + out, "codegen " + q(robot) + " --out " + out + " --variant full",
          "compare " + q(robot) + " --samples 5", "identify " + q(robot) + " " + rec + " --friction none",
          "excite " + q(robot) + " --out " + q(temp_dir() / "no_inertia.csv") + " --friction none"}) {
      const CliRun r = run(c);
      EXPECT_EQ(r.code, 2) << c << "\n" << r.err << r.out;
      EXPECT_TRUE(contains(r.err, robot.filename().string() + ": error:")) << c << "\n" << r.err;
      EXPECT_TRUE(contains(r.err, what)) << c << "\n" << r.err;
      EXPECT_TRUE(contains(r.err, fix) || contains(r.err, "friction terms")) << c << "\n" << r.err;
      EXPECT_FALSE(contains(r.err, "internal error")) << c << "\n" << r.err;
    }
    EXPECT_FALSE(fs::exists(temp_dir() / "no_inertia_out"));
    EXPECT_FALSE(fs::exists(temp_dir() / "no_inertia.csv"));
  }
}

TEST(NoInertialParameters, FrictionAloneIsIdentified) {
  // theta = (FV1, FC1): a valid, if small, problem; the excitation designs for it
  const fs::path csv = temp_dir() / "friction_only.csv";
  const CliRun e = run("excite " + q(no_inertia_robot()) + " --out " + q(csv) +
                       " --starts 1 --max-evaluations 20 --duration 4 --json");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(nlohmann::json::parse(e.out)["parameters"], nlohmann::json({"FV1", "FC1"}));
}

TEST(DegenerateSizes, SerialRobotWithoutLoopsHasNoPassiveFunction) {
  const fs::path robot = write_file("serial2r.yaml", R"(loopdyn: 1
name: serial 2R
gravity: [0, -9.81, 0]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: revolute, active: true, var: q2, a: 0.5}
bodies:
  - {frame: 1, name: l1, mass: 6, com: [0.2, 0.0, 0.0]}
  - {frame: 2, name: l2, mass: 3, com: [0.2, 0.0, 0.0]}
reference: {q: [0.1, 0.2]}
limits: {q1: [-3, 3], q2: [-2, 2]}
)");
  const fs::path out = temp_dir() / "serial_code";
  const CliRun r = run("codegen " + q(robot) + " --lang all --out " + q(out) + " --name s2r");
  ASSERT_EQ(r.code, 0) << r.err;
  // no zero-length array anywhere (ARRAY[1..0] is no IEC 61131-3 type, q2[0] no C array)
  for (const auto& e : fs::directory_iterator(out)) {
    const std::string text = slurp(e.path());
    EXPECT_FALSE(contains(text, "1..0]")) << e.path();
    EXPECT_FALSE(contains(text, "q2[0]")) << e.path();
  }
  EXPECT_FALSE(fs::exists(out / "s2r_passive.c"));
  EXPECT_FALSE(fs::exists(out / "s2r_passive.st"));
  EXPECT_TRUE(fs::exists(out / "s2r_feedforward.st"));
}

TEST(DegenerateSizes, NoActiveCoordinateIsRefusedAtLoad) {
  const fs::path robot = write_file("no_active.yaml", R"(loopdyn: 1
name: no active
frames:
  - {id: 1, pred: 0, joint: revolute, var: q1}
bodies:
  - {frame: 1, name: l1, mass: 6, com: [0.2, 0.0, 0.0]}
)");
  for (const char* c : {"check", "base-params", "codegen --out x"}) {
    const CliRun r = run(fmt::format("{} {}", c, q(robot)));
    EXPECT_EQ(r.code, 2) << c;
    EXPECT_TRUE(contains(r.err, "no_active.yaml:4:5: error: no frame is 'active: true'")) << r.err;
  }
}

// ---------------------------------------------------------------------------------------------
// Item 6: the output sample rate does not enter the optimisation; absurd rates, periods and
// sample counts stop at once with the limit

TEST(ExciteRates, AbsurdRatesPeriodsAndHarmonicsNameTheOptionAndTheLimit) {
  const std::string robot = "robots/lifting_fourbar.yaml";
  const std::string out = q(temp_dir() / "absurd.csv");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--sample-rate 1e9", "--sample-rate: must be at most 1000000 Hz"},
      {"--sample-rate 2e6 --duration 1", "--sample-rate: must be at most 1000000 Hz"},
      {"--sample-rate 1e6", "--sample-rate 1e+06 Hz over the period of 10 s (the default --duration) gives 1e+07 "
                            "samples, more than 2000000"},
      {"--sample-rate 1e6 --duration 3", "--sample-rate 1e+06 Hz over the period of 3 s (--duration) gives 3e+06 "
                                         "samples, more than 2000000"},
      {"--duration 1e300", "--duration: must be at most 3600 seconds"},
      {"--base-frequency 1e-9", "--base-frequency 1e-09 Hz gives a period of 1e+09 s, longer than 3600 s"},
      {"--harmonics 100000", "--harmonics: must be at most 100"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run("excite " + robot + " --out " + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(temp_dir() / "absurd.csv"));
}

// ---------------------------------------------------------------------------------------------
// Item 16: a useless excitation says so (exit 1, nothing written) unless --max-condition accepts it

TEST(ExciteCondition, AUselessDesignIsAnErrorNamingTheWeakDirection) {
  const fs::path csv = temp_dir() / "useless.csv";
  const std::string base =
      "excite robots/lifting_fourbar.yaml --out " + q(csv) + " --starts 1 --max-evaluations 30 --velocity-limit 1e-4";
  const CliRun r = run(base);
  EXPECT_EQ(r.code, 1) << r.err << r.out;
  EXPECT_TRUE(contains(r.err, "above --max-condition 1e+06")) << r.err;
  EXPECT_TRUE(contains(r.err, "its weakest direction combines MY")) << r.err;
  EXPECT_TRUE(contains(r.err, "nothing was written")) << r.err;
  EXPECT_FALSE(fs::exists(csv));
  const CliRun kept = run(base + " --max-condition 1e17 --json");
  ASSERT_EQ(kept.code, 0) << kept.err;
  const nlohmann::json j = nlohmann::json::parse(kept.out);
  EXPECT_GT(j["condition"].get<double>(), 1e6);
  EXPECT_TRUE(contains(j["weakest"].get<std::string>(), "MY")) << j["weakest"];
  EXPECT_TRUE(fs::exists(csv));
  EXPECT_EQ(run(base + " --max-condition 0.5").code, 2);
}

// ---------------------------------------------------------------------------------------------
// Item 11: codegen and identify never leave an xb beside code of another parameter set

/// The "Parameter set: MODEL; xb = [...]" line of a generated file ("" when it has none).
std::string set_line(const fs::path& file) {
  for (const std::string& line : loopdyn::test::lines(slurp(file))) {
    const size_t at = line.find("Parameter set: ");
    if (at != std::string::npos) return line.substr(at, line.find(']', at) + 1 - at);
  }
  return "";
}

/// The names of the regular files in `dir`, sorted.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

/// A recording of the lifting four-bar simulated along a short excitation (made once per process).
fs::path lifting_recording() {
  static const fs::path rec = [] {
    const fs::path motion = temp_dir() / "lf_motion.csv", out = temp_dir() / "lf_rec.csv";
    EXPECT_EQ(run("excite robots/lifting_fourbar.yaml --out " + q(motion) +
                  " --duration 4 --sample-rate 200 "
                  "--starts 1 --max-evaluations 40")
                  .code,
              0);
    EXPECT_EQ(run("simulate robots/lifting_fourbar.yaml " + q(motion) + " --out " + q(out)).code, 0);
    return out;
  }();
  return rec;
}

const std::string kLifting = "robots/lifting_fourbar.yaml";
const std::string kRods = " --variant massless-rods --assume 2:massless_rod";

TEST(ParameterSets, EveryGeneratedFileNamesItsVariantAndXbOrder) {
  const fs::path dir = temp_dir() / "sets_named";
  fs::remove_all(dir);
  const CliRun full = run("codegen " + kLifting + " --lang all --out " + q(dir) + " --name lf --json");
  ASSERT_EQ(full.code, 0) << full.err;
  const nlohmann::json j = nlohmann::json::parse(full.out);
  std::string names;
  for (const auto& n : j["base_parameters"]) names += (names.empty() ? "" : ", ") + n.get<std::string>();
  const std::string expected = "Parameter set: full model; xb = [" + names + "]";
  EXPECT_EQ(j["parameter_set"]["model"], "full model");
  for (const std::string& f : listing(dir)) {
    if (f.size() > 2 && f.substr(f.size() - 2) == ".c") continue;  // a C source is its header's
    EXPECT_EQ(set_line(dir / f), expected) << f;
  }
  const fs::path vdir = temp_dir() / "sets_named_variant";
  fs::remove_all(vdir);
  const CliRun v = run("codegen " + kLifting + kRods + " --lang all --out " + q(vdir) + " --name lf --json");
  ASSERT_EQ(v.code, 0) << v.err;
  const nlohmann::json vj = nlohmann::json::parse(v.out);
  std::string vnames;
  for (const auto& n : vj["base_parameters"]) vnames += (vnames.empty() ? "" : ", ") + n["name"].get<std::string>();
  for (const char* f : {"lf_feedforward.h", "lf_feedforward.st", "lf_feedforward.m", "lf_xb.h", "lf_xb.st", "lf.xml"})
    EXPECT_EQ(set_line(vdir / f), "Parameter set: variant massless-rods; xb = [" + vnames + "]") << f;
  EXPECT_NE(names, vnames);
}

// codegen --variant then identify into the same --out and --name: identify's full-model xb would
// sit beside the variant's feedforward; refused, the directory unchanged.
TEST(ParameterSets, IdentifyRefusesADirectoryWithCodeOfAnotherSet) {
  const fs::path dir = temp_dir() / "sets_variant_identify";
  fs::remove_all(dir);
  ASSERT_EQ(run("codegen " + kLifting + kRods + " --out " + q(dir) + " --name kr").code, 0);
  const std::vector<std::string> before = listing(dir);
  const std::string xb = slurp(dir / "kr_xb.h");
  const CliRun r = run("identify " + kLifting + " " + q(lifting_recording()) + " --out " + q(dir) + " --name kr");
  EXPECT_EQ(r.code, 2) << r.err << r.out;
  EXPECT_TRUE(contains(r.err, "kr_feedforward.c")) << r.err;
  EXPECT_TRUE(contains(r.err, "another parameter set (variant massless-rods")) << r.err;
  EXPECT_TRUE(contains(r.err, "than identify writes (full model")) << r.err;
  EXPECT_EQ(listing(dir), before);
  EXPECT_EQ(slurp(dir / "kr_xb.h"), xb);
  // another --name is fine
  EXPECT_EQ(run("identify " + kLifting + " " + q(lifting_recording()) + " --out " + q(dir) + " --name kr_full").code,
            0);
}

// identify then codegen --variant: the identified values would be overwritten by the variant's
// file values and no longer fit; refused. codegen of the full model keeps them (the same set).
TEST(ParameterSets, CodegenKeepsIdentifiedValuesOfItsSetAndRefusesToReplaceThem) {
  const fs::path dir = temp_dir() / "sets_identify_codegen";
  fs::remove_all(dir);
  ASSERT_EQ(run("identify " + kLifting + " " + q(lifting_recording()) + " --out " + q(dir) + " --name kr").code, 0);
  const std::string identified = slurp(dir / "kr_xb.h");
  EXPECT_TRUE(contains(identified, "Parameter set: full model; xb = [")) << identified;
  const CliRun v = run("codegen " + kLifting + kRods + " --out " + q(dir) + " --name kr");
  EXPECT_EQ(v.code, 2) << v.err << v.out;
  EXPECT_TRUE(contains(v.err, "identified by loopdyn identify")) << v.err;
  EXPECT_TRUE(contains(v.err, "would be replaced by the description's values")) << v.err;
  EXPECT_FALSE(fs::exists(dir / "kr_feedforward.c"));
  const CliRun full = run("codegen " + kLifting + " --lang all --out " + q(dir) + " --name kr --json");
  ASSERT_EQ(full.code, 0) << full.err;
  EXPECT_TRUE(nlohmann::json::parse(full.out)["removed"].empty());
  EXPECT_EQ(slurp(dir / "kr_xb.h"), identified);
  // and identify again into the full model's code
  EXPECT_EQ(run("identify " + kLifting + " " + q(lifting_recording()) + " --out " + q(dir) + " --name kr").code, 0);
}

// A variant codegen into a directory with the full set (and back): codegen's own files of the other
// set that the run does not rewrite are removed and listed, so every file of the ID is of one set.
TEST(ParameterSets, CodegenRemovesItsStaleFilesOfAnotherSet) {
  const fs::path dir = temp_dir() / "sets_stale";
  fs::remove_all(dir);
  ASSERT_EQ(run("codegen " + kLifting + " --lang all --out " + q(dir) + " --name kr").code, 0);
  std::ofstream(dir / "kr_notes.txt") << "the user's file\n";  // not loopdyn's: never touched
  const CliRun v = run("codegen " + kLifting + kRods + " --lang c --out " + q(dir) + " --name kr --json");
  ASSERT_EQ(v.code, 0) << v.err;
  const nlohmann::json vj = nlohmann::json::parse(v.out);
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"kr_feedforward.c", "kr_feedforward.h", "kr_notes.txt", "kr_xb.h"}));
  EXPECT_EQ(vj["removed"].size(), 28u) << vj["removed"];  // 30 files of the full model less the 2 rewritten
  const CliRun t = run("codegen " + kLifting + " --lang st --out " + q(dir) + " --name kr");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(contains(t.out, "removed 3 stale files of an earlier codegen of 'kr' with another parameter set "
                              "(variant massless-rods, "))
      << t.out;
  for (const std::string& f : listing(dir)) EXPECT_TRUE(f == "kr_notes.txt" || f.substr(f.size() - 3) == ".st") << f;
  EXPECT_EQ(slurp(dir / "kr_notes.txt"), "the user's file\n");
}

// ---------------------------------------------------------------------------------------------
// Items 15 and 16 (simulate): too few samples, negative friction, a resolution coarser than the
// motion are input errors naming the place; quantised positions never print as -0

/// A motion of phi (t, phi): `samples` samples of 0.02 sin(2 t) (small values of both signs).
fs::path small_motion(int samples, const std::string& name) {
  std::string csv = "t,phi\n";
  for (int k = 0; k < samples; ++k) csv += fmt::format("{},{}\n", 0.01 * k, 0.02 * std::sin(2 * 0.01 * k));
  return write_file(name, csv);
}

TEST(SimulateInputs, TooFewSamplesNegativeFrictionAndCoarseResolutionAreInputErrors) {
  const std::string out = " --out " + q(temp_dir() / "sim_bad.csv");
  for (int n : {2, 3}) {
    const fs::path m = small_motion(n, fmt::format("motion{}.csv", n));
    const CliRun r = run("simulate " + kLifting + " " + q(m) + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, fmt::format("motion{}.csv: error: {} samples", n, n))) << r.err;
    EXPECT_TRUE(contains(r.err, "at least 4 samples")) << r.err;
    EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  }
  // with the rates given nothing is differentiated: 2 samples do
  const fs::path rated = write_file("motion_rated.csv", "t,phi,qd_phi,qdd_phi\n0,0,0,0\n0.01,0.001,0.1,1\n");
  EXPECT_EQ(run("simulate " + kLifting + " " + q(rated) + " --out " + q(temp_dir() / "sim_rated.csv")).code, 0);
  const fs::path motion = small_motion(200, "motion200.csv");
  for (const auto& [args, message] :
       {std::pair{"--viscous=-5", "--viscous: value 1 (phi) is -5: friction coefficients must not be negative"},
        std::pair{"--coulomb=-0.5", "--coulomb: value 1 (phi) is -0.5"},
        std::pair{"--quantize 10", "--quantize 10: the position resolution 10 is not below the range"},
        std::pair{"--quantize 0.04",
                  "the position resolution 0.04 is not below the range 0.0348707 of coordinate 1"}}) {
    const CliRun r = run("simulate " + kLifting + " " + q(motion) + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(temp_dir() / "sim_bad.csv"));
  EXPECT_EQ(run("simulate " + kLifting + " " + q(motion) + out + " --offset=-2 --quantize 0.001").code, 0);
}

TEST(SimulateInputs, QuantisedPositionsNeverPrintMinusZero) {
  const fs::path motion = small_motion(200, "motion_zero.csv"), rec = temp_dir() / "sim_zero.csv";
  ASSERT_EQ(run("simulate " + kLifting + " " + q(motion) + " --out " + q(rec) + " --quantize 0.01").code, 0);
  int zeros = 0;
  for (const std::string& line : loopdyn::test::lines(slurp(rec))) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    const std::string phi = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    EXPECT_NE(phi, "-0") << line;
    zeros += phi == "0";
  }
  EXPECT_GT(zeros, 10);  // the small negative positions round to 0, not -0
}

// ---------------------------------------------------------------------------------------------
// Item 15: rates of absurd size overflow; that is an input error naming the option, not a
// "singular pose" (which stays a numerical failure where the pose is singular)

TEST(Overflow, AbsurdRatesNameTheOptionAndArePoseIndependent) {
  const std::string kr = "robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"invdyn " + kr + " --qd 1e200,0,0,0", "error: --qd: the torques overflow"},
      {"invdyn " + kr + " --qd 1e200,0,0,0 --method ic", "error: --qd: the accelerations overflow"},
      {"invdyn " + kr + " --qd 1e200,0,0,0 --method de", "error: --qd: the torques overflow"},
      {"invdyn " + kr + " --qdd 1e308,0,0,0", "error: --qdd: the torques overflow"},
      {"invdyn " + kr + " --qd 1e154,0,0,0 --qdd 1e308,0,0,0 --terms", "error: --qd and --qdd:"},
      {"regressor " + kr + " --qd 0,1e160,0,0", "error: --qd: the accelerations overflow"},
      {"kinematics " + kr + " --qd 1e200,0,0,0 --qdd 1e300,0,0,0 --method ic",
       "error: --qd: the passive rates overflow"},
      {"trajectory robots/kr700pa.yaml --to 1.57,0.9,1.0,1.0 --duration 1e-200 --torques",
       "error: --duration 1e-200: a move of 1.57 in that time has accelerations beyond the double range"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args + " --json");
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << args << "\n" << r.err;
    EXPECT_FALSE(contains(r.err, "singular pose")) << args << "\n" << r.err;
    if (args.rfind("trajectory", 0) != 0) EXPECT_TRUE(contains(r.err, "the pose is not singular")) << r.err;
    EXPECT_TRUE(contains(r.out, "\"kind\": \"input\"")) << r.out;
  }
  // a singular pose stays a numerical failure
  const CliRun sing = run("invdyn robots/parallelogram.yaml --q 0 --qd 1");
  EXPECT_EQ(sing.code, 1) << sing.err;
  EXPECT_TRUE(contains(sing.err, "singular pose")) << sing.err;
}

// ---------------------------------------------------------------------------------------------
// Item 15: --payload-frame names the frames that can carry a payload (not CLI11's "Value 0 not in
// range 0.000000 to 1797693...")

TEST(PayloadFrame, AFrameThatCannotCarryAPayloadListsThoseThatCan) {
  const std::string base = "codegen " + kLifting + " --out " + q(temp_dir() / "payload_frame") + " --payload-input";
  const std::string carriers =
      "a payload sits on a frame that moves: 1 (crank AB), 2 (coupler BC), 3 (rocker DC), 4, 5";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0", "error: --payload-frame: the payload frame 0 is the base, which does not move; " + carriers},
      {"9", "error: --payload-frame: the payload frame 9 does not exist (frames are 0..5); " + carriers},
      {"-3", "error: --payload-frame: '-3' is no frame id"},
      {"1.5", "error: --payload-frame: '1.5' is no frame id"},
  };
  for (const auto& [value, message] : cases) {
    const CliRun r = run(base + " --payload-frame=" + value);
    EXPECT_EQ(r.code, 2) << value << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << value << "\n" << r.err;
    EXPECT_FALSE(contains(r.err, "not in range")) << r.err;
  }
  // a frame fixed to the base moves nothing
  const CliRun fixed = run("codegen " + q(idle_body_robot()) + " --out " + q(temp_dir() / "payload_frame") +
                           " --payload-input --payload-frame 6");
  EXPECT_EQ(fixed.code, 2) << fixed.err;
  EXPECT_TRUE(contains(fixed.err, "the payload frame 6 is fixed to the base: a payload there never moves"))
      << fixed.err;
  EXPECT_FALSE(fs::exists(temp_dir() / "payload_frame"));
  EXPECT_EQ(run(base + " --payload-frame 3").code, 0);
}

// Integer options beyond int or written as decimals say so (CLI11 said "Could not convert: --starts =
// 99999999999").
TEST(IntegerOptions, OutOfRangeOrNotIntegersNameTheOptionAndTheRange) {
  const std::string excite = "excite " + kLifting + " --out " + q(temp_dir() / "int_options.csv");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {excite + " --starts 99999999999", "error: --starts: must be at most 2147483647"},
      {excite + " --starts 1e3", "error: --starts: must be an integer (at least 1), got '1e3'"},
      {excite + " --criterion-samples 2.5", "error: --criterion-samples: must be an integer (at least 2), got '2.5'"},
      {excite + " --harmonics 0", "error: --harmonics: must be at least 2, got 0"},
      {"trajectory " + kLifting + " --to 1 --steps 5000000000", "error: --steps: must be at most 20000"},
      {"trajectory " + kLifting + " --to 1 --steps 1e3", "error: --steps: must be an integer (at least 1), got '1e3'"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << args << "\n" << r.err;
    EXPECT_FALSE(contains(r.err, "Could not convert")) << r.err;
  }
}

// ---------------------------------------------------------------------------------------------
// Item 16: an --assume declaration that the chosen variant(s) do not apply is refused, not ignored

TEST(AssumeOption, ADeclarationTheVariantDoesNotApplyIsRefused) {
  const std::string kr = "robots/kr700pa.yaml";
  const std::string out = " --out " + q(temp_dir() / "assume_ignored");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"codegen " + kr + out + " --variant full --assume 3:symmetric",
       "error: --assume '3:symmetric': the variant 'full' does not apply 'symmetric' assumptions, so the declaration "
       "would change nothing; name the kind in the variant (e.g. --variant symmetric)"},
      {"base-params " + kr + " --variant massless-rods --assume 3:symmetric",
       "the variant 'massless-rods' does not apply 'symmetric' assumptions"},
      {"base-params " + kr + " --variant full --assume 2:point_mass,3:symmetric",
       "--assume '2:point_mass': the variant 'full' does not apply 'point_mass' assumptions"},
      {"compare " + kr + " --variants massless-rods,thin-plates --assume 3:com_on_axis=z --samples 5",
       "the variants 'massless-rods', 'thin-plates' do not apply 'com_on_axis' assumptions"},
      {"compare " + kr + " --variants massless-rods --assume 3:com_on_axis=z --samples 5",
       "name the kind in the variant (e.g. --variants com-on-axis)"},
  };
  for (const auto& [args, message] : cases) {
    const CliRun r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, message)) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(temp_dir() / "assume_ignored"));
  // applied: the declaration changes the variant's base parameters (frame 6 declares no symmetry in the file)
  const CliRun sym = run("base-params " + kr + " --variant symmetric --assume 6:symmetric --json");
  ASSERT_EQ(sym.code, 0) << sym.err;
  const CliRun without = run("base-params " + kr + " --variant symmetric --json");
  ASSERT_EQ(without.code, 0) << without.err;
  EXPECT_LT(nlohmann::json::parse(sym.out)["base"].get<int>(), nlohmann::json::parse(without.out)["base"].get<int>());
}

// ---------------------------------------------------------------------------------------------
// Item 16 (check): limits past a loop's workspace at a corner of the limits box, and a gas spring
// that runs out of stroke within the limits, are named with the pose and where it lies

const std::string kFiveBarHead = R"(loopdyn: 1
name: five-bar
gravity: [0, -9.81, 0]
constants: {AB: 1, AE: 1, ED: 1, BC: 1.3, DC: 1.3}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: th1}
  - {id: 2, pred: 1, joint: revolute, active: false, var: r1, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: true, var: th2, a: AE}
  - {id: 4, pred: 3, joint: revolute, active: false, var: r2, a: ED}
  - {id: 5, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 6, pred: 4, joint: fixed, a: DC, closes: 5}
bodies:
  - {frame: 1, name: left crank, mass: 2, com: [0.5, 0, 0]}
  - {frame: 3, name: right crank, mass: 2, com: [0.5, 0, 0]}
reference: {q: [1.9, 1.2], passive: {r1: -1.043077741423, r2: 1.067750293985, xi: 1.410828035409}}
)";

TEST(CheckLimitsBox, NamesTheCornerOutsideTheWorkspaceAndTheSpringOutOfStroke) {
  const fs::path five = write_file("fivebar_box.yaml", kFiveBarHead + "limits: {th1: [1.1, 2.7], th2: [0.4, 2.0]}\n");
  const CliRun r = run("check " + q(five) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string box;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& w : j["warnings"])
    if (contains(w.get<std::string>(), "limits box")) box = w.get<std::string>();
  EXPECT_TRUE(contains(box, "the limits box reaches outside the workspace of loop 1 (frame 6 closes frame 5): it does "
                            "not close at "))
      << r.out;
  EXPECT_TRUE(contains(box, "th2 = 0.4 (lower limit)")) << box;
  // a gas spring whose stroke ends inside the limits (at phi = -pi/2 of the lifting four-bar)
  std::string text = slurp(loopdyn::test::source_path(kLifting));
  text.replace(text.find("reference:"), 0,
               "springs:\n  - {name: hydro, from: {frame: 0, point: [0, -0.5, 0]}, to: {frame: 1, point: [AB, 0, 0]}, "
               "law: gas, force: 300, reference_length: 0.75, area: 1.0e-3, volume: 0.4e-3}\n");
  const fs::path gas = write_file("gas_within.yaml", text);
  const CliRun g = run("check " + q(gas));
  EXPECT_EQ(g.code, 2) << g.out;
  EXPECT_TRUE(contains(g.err, "gas_within.yaml:")) << g.err;
  EXPECT_TRUE(contains(g.err, "gas spring 'hydro' has no gas volume left at phi = -1.5")) << g.err;
  EXPECT_TRUE(contains(g.err, "or narrow the limits")) << g.err;
}

}  // namespace
