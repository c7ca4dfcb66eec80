// The command-line tool as a user runs it: help, JSON output, and every failure path with its
// exit code (2 input error, 1 numerical failure) and message.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "loopdyn/model/version.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::test::slurp;

using loopdyn::test::CliRun;

fs::path temp_dir() { return loopdyn::test::process_temp_dir("loopdyn_cli_test"); }

CliRun run(const std::string& args) { return loopdyn::test::run_cli(args, temp_dir()); }

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir() / name;
  std::ofstream(p) << text;
  return p;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// The charts' data a report page embeds (tools/chart_page.hpp), parsed.
nlohmann::json embedded_charts(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"loopdyn-charts\">";
  const size_t a = page.find(open), b = page.find("</script>", a);
  return a == std::string::npos ? nlohmann::json()
                                : nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

double rms(const nlohmann::json& values) {
  double s = 0;
  for (const auto& v : values) s += v.get<double>() * v.get<double>();
  return values.empty() ? 0 : std::sqrt(s / static_cast<double>(values.size()));
}

TEST(Cli, HelpForEveryCommand) {
  for (const char* c :
       {"--help", "check --help", "kinematics --help", "trajectory --help", "codegen --help", "compare --help",
        "excite --help", "simulate --help", "identify --help", "view --help", "export --help"}) {
    const CliRun r = run(c);
    EXPECT_EQ(r.code, 0) << c << "\n" << r.err;
    EXPECT_TRUE(contains(r.out, "--json") || std::string(c) == "--help" || std::string(c) == "simulate --help")
        << c << "\n"
        << r.out;
  }
  EXPECT_TRUE(contains(run("--help").out, "kinematics"));
}

TEST(Cli, NoCommandOrUnknownFlagIsAnInputError) {
  CliRun r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "error:")) << r.err;
  r = run("check robots/kr700pa.yaml --bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--bogus")) << r.err;
  r = run("kinematics robots/kr700pa.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--q")) << r.err;
  // a mistyped command names the closest one
  r = run("chek robots/kr700pa.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "error: unknown command 'chek'; did you mean 'check'? The commands: check, kinematics"))
      << r.err;
  r = run("frobnicate");
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(contains(r.err, "did you mean")) << r.err;
  EXPECT_EQ(run("--version").code, 0);
}

// The options' validators (tools/cli_common.cpp) answer with one line that names the option,
// the value and what to use, exit code 2; TE/DE without an explicit form names the loop.
TEST(Cli, BadOptionValuesAreOneLineInputErrors) {
  const std::string out = " --out '" + (temp_dir() / "validators").string() + "'";
  const struct {
    std::string args, message;
  } cases[] = {
      {"kinematics robots/kr700pa.yaml --q 0,1.2,1.3,0 --method xyz",
       "error: --method: 'xyz' is not a method; use te, de or ic"},
      {"trajectory robots/kr700pa.yaml --to 0,1,1,0 --steps 0", "error: --steps: must be at least 1, got 0"},
      {"trajectory robots/kr700pa.yaml --to 0,1,1,0 --duration -2",
       "error: --duration: must be a positive number of seconds, got -2"},
      {"base-params robots/kr700pa.yaml --gravity sideways",
       "error: --gravity: 'sideways' is not a gravity case; use file or general"},
      {"base-params robots/kr700pa.yaml --method guess",
       "error: --method: 'guess' is not a reduction; use numeric, symbolic or both"},
      {"codegen robots/kr700pa.yaml --lang java" + out,
       "error: --lang: 'java' is not a target; use c, st, octave, plcopen or all"},
      {"codegen robots/kr700pa.yaml --loops circles,ellipses" + out, "error: --loops: 'ellipses' is not a formulation"},
      {"compare robots/kr700pa.yaml --samples 0", "error: --samples 0: need at least 1"},
      {"compare robots/kr700pa.yaml --samples 2000000", "error: --samples 2000000: at most 1000000"},
      {"compare robots/kr700pa.yaml --noise -0.5", "error: --noise must not be negative"},
      {"compare robots/kr700pa.yaml --payload-mass -5", "error: --payload-mass must not be negative"},
      {"kinematics tests/data/bennett.yaml --q 0.3 --method te",
       "error: --method te/de: no explicit form: loop 1 (frame 5 closes frame 0): a spatial loop"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << "\n" << r.out;
  }
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out, std::string("loopdyn ") + loopdyn::version() + "\n");
}

TEST(Cli, CheckDescribesTheKr700) {
  const CliRun r = run("check robots/kr700pa.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "parallelogram")) << r.out;
  EXPECT_TRUE(contains(r.out, "loop 2 (frame 12 closes frame 10)")) << r.out;
  EXPECT_TRUE(contains(r.out, "4 degrees of freedom for 4 active coordinates: ok")) << r.out;
  EXPECT_TRUE(contains(r.out, "0, 0, pi/2, T1A, 0, 0, 0")) << r.out;  // expressions as files write them
  EXPECT_FALSE(contains(r.out, "Pi")) << r.out;
  const CliRun j = run("check robots/kr700pa.yaml --json");
  ASSERT_EQ(j.code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["loops"].size(), 2u);
  EXPECT_EQ(doc["loops"][0]["type"], "parallelogram");
  EXPECT_EQ(doc["loops"][0]["equations"], 3);
  EXPECT_EQ(doc["mobility"]["dof"], 4);
  EXPECT_TRUE(doc["mobility"]["ok"].get<bool>());
  EXPECT_EQ(doc["active"].size(), 4u);
  EXPECT_EQ(doc["passive"].size(), 6u);
}

TEST(Cli, KinematicsJsonMethodsAgree) {
  const std::string base =
      "kinematics robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --qd 0.5,0.2,-0.3,1 --qdd 0,0.1,0.2,0 --json";
  nlohmann::json te, de, ic;
  for (auto [m, doc] : {std::pair<const char*, nlohmann::json*>{"te", &te}, {"de", &de}, {"ic", &ic}}) {
    const CliRun r = run(base + " --method " + m);
    ASSERT_EQ(r.code, 0) << m << "\n" << r.err;
    *doc = nlohmann::json::parse(r.out);
  }
  for (const char* key : {"active", "passive", "passive_d", "passive_dd", "residual", "frames"})
    EXPECT_TRUE(te.contains(key)) << key;
  EXPECT_EQ(te["method"], "te");
  EXPECT_EQ(te["passive"].size(), 6u);
  EXPECT_EQ(te["frames"]["12"].size(), 16u);
  EXPECT_LT(te["residual"].get<double>(), 1e-12);
  for (const char* key : {"passive", "passive_d", "passive_dd"})
    for (auto& [name, v] : te[key].items()) {
      EXPECT_NEAR(v.get<double>(), de[key][name].get<double>(), 1e-10) << key << " " << name;
      EXPECT_NEAR(v.get<double>(), ic[key][name].get<double>(), 1e-10) << key << " " << name;
    }
  // parallelogram identity of loop A-B-C-D: the rod DC stays parallel to the link arm AB
  EXPECT_NEAR(te["passive"]["eta16"].get<double>(), 1.2, 1e-12);
}

TEST(Cli, WrongVectorLengthNanAndBadMethod) {
  CliRun r = run("kinematics robots/kr700pa.yaml --q 1,2,3");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "error: --q: expected 4 values, got 3")) << r.err;
  r = run("kinematics robots/kr700pa.yaml --q 0,nan,1.2,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "NaN")) << r.err;
  r = run("kinematics robots/kr700pa.yaml --q 0,1.2,1.3,0 --qd 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "error: --qd: expected 4 values, got 2")) << r.err;
  r = run("kinematics robots/kr700pa.yaml --q 0,1.2,1.3,0 --method xyz");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--method")) << r.err;
  r = run("kinematics robots/kr700pa.yaml --q 0,pi/2,pi/2,0 --json");
  EXPECT_EQ(r.code, 0) << r.err;  // expressions are accepted
}

TEST(Cli, MissingAndMalformedFiles) {
  CliRun r = run("check /nonexistent/robot.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "cannot open")) << r.err;
  const fs::path bad = write_file("bad.yaml", "loopdyn: 1\nframes: [ {id: 1, pred: 0\n");
  r = run("check '" + bad.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, bad.string() + ":")) << r.err;
  EXPECT_TRUE(contains(r.err, "malformed YAML")) << r.err;
  const fs::path unknown =
      write_file("unknown.yaml", "loopdyn: 1\nframes:\n  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, "
                                 "lenght: 2}\n");
  r = run("check '" + unknown.string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, unknown.string() + ":3:")) << r.err;
  EXPECT_TRUE(contains(r.err, "unknown key 'lenght'")) << r.err;
}

TEST(Cli, PoseOutsideTheWorkspaceIsANumericalFailure) {
  // a four-bar whose coupler cannot reach: |BD| = 6.49 > BC + DC = 6.2 at phi = 3
  const fs::path f = write_file("reach.yaml", R"(loopdyn: 1
name: short four-bar
constants: {AB: 2, AD: 4.5, BC: 3, DC: 3.2}
)" + loopdyn::test::kFourBarFrames + R"(reference: {q: [0], passive: {rho: -1.9113404, eta: 2.0579641, xi: 0.8277118}}
)");
  const CliRun ok = run("check '" + f.string() + "' --json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  for (const char* m : {"te", "ic"}) {
    const CliRun r = run("kinematics '" + f.string() + "' --q 3.0 --method " + m);
    EXPECT_EQ(r.code, 1) << m << "\n" << r.out << r.err;
    EXPECT_TRUE(contains(r.err, "loop 1")) << m << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, "cannot close")) << m << "\n" << r.err;
  }
}

TEST(Cli, FiveBarWithTwoActiveJointsIsExplicit) {
  // a planar five-bar driven at both ground pivots: three unknowns, circle-circle intersection
  const fs::path f = write_file("five.yaml", R"(loopdyn: 1
name: five-bar
constants: {L: 1}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: revolute, active: false, var: p2, a: L}
  - {id: 3, pred: 2, joint: revolute, active: false, var: p3, a: L}
  - {id: 4, pred: 0, joint: revolute, active: true, var: q4, a: 1.5}
  - {id: 5, pred: 4, joint: revolute, active: false, var: p5, a: L}
  - {id: 6, pred: 3, joint: fixed, a: L, closes: 5}
reference: {q: [1.2, 1.9], passive: {p2: -0.0311221, p3: -2.3027352, p5: -3.0338573}}
)");
  const CliRun c = run("check '" + f.string() + "'");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(contains(c.out, "circle-circle")) << c.out;
  const CliRun te = run("kinematics '" + f.string() + "' --q 1.1,2.0 --method te --json");
  const CliRun ic = run("kinematics '" + f.string() + "' --q 1.1,2.0 --method ic --json");
  ASSERT_EQ(te.code, 0) << te.err;
  ASSERT_EQ(ic.code, 0) << ic.err;
  const auto a = nlohmann::json::parse(te.out), b = nlohmann::json::parse(ic.out);
  for (auto& [name, v] : a["passive"].items())
    EXPECT_NEAR(v.get<double>(), b["passive"][name].get<double>(), 1e-10) << name;
}

TEST(Cli, TrajectoryJson) {
  const CliRun r = run("trajectory robots/kr700pa.yaml --from 0,1.2,1.3,0 --to 1.57,0.9,1.0,1.0 --steps 4 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["points"].size(), 5u);
  EXPECT_NEAR(doc["points"][4]["active"]["q2"].get<double>(), 0.9, 1e-12);
  EXPECT_NEAR(doc["points"][0]["passive_d"]["eta16"].get<double>(), 0.0, 1e-12);  // rest at the start
  for (const auto& p : doc["points"]) EXPECT_LT(p["residual"].get<double>(), 1e-12);
  const CliRun bad = run("trajectory robots/kr700pa.yaml --to 1,1,1 --steps 4");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "error: --to: expected 4 values, got 3")) << bad.err;
}

}  // namespace

namespace {

TEST(CliDynamics, InvdynJsonAgreesAcrossMethodsAndTermsAddUp) {
  const std::string base =
      "invdyn robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --qd 0.5,0.2,-0.3,1 --qdd 0,0.1,0.2,0 --json";
  nlohmann::json te, ic;
  for (auto [m, doc] : {std::pair<const char*, nlohmann::json*>{"te", &te}, {"ic", &ic}}) {
    const CliRun r = run(base + " --terms --method " + m);
    ASSERT_EQ(r.code, 0) << m << "\n" << r.err;
    *doc = nlohmann::json::parse(r.out);
  }
  ASSERT_EQ(te["tau"].size(), 4u);
  const std::vector<double> qdd{0, 0.1, 0.2, 0};
  for (size_t i = 0; i < 4; ++i) {
    const double t = te["tau"][i].get<double>();
    EXPECT_NEAR(t, ic["tau"][i].get<double>(), 1e-9 * (1 + std::abs(t)));
    double Mq = 0;
    for (size_t k = 0; k < 4; ++k) Mq += te["M"][i][k].get<double>() * qdd[k];
    EXPECT_NEAR(Mq + te["c"][i].get<double>() + te["g"][i].get<double>(), t, 1e-9 * (1 + std::abs(t)));
  }
}

TEST(CliDynamics, RegressorJsonReproducesInvdyn) {
  const std::string state = " --q 0.3,1.2,1.3,0.5 --qd 0.5,0.2,-0.3,1 --qdd 0,0.1,0.2,0 --json";
  const CliRun r = run("regressor robots/kr700pa.yaml" + state);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["rows"], 4);
  ASSERT_EQ(doc["cols"], 80);
  ASSERT_EQ(doc["parameter_names"].size(), 80u);
  EXPECT_EQ(doc["parameter_names"][0], "XX1");
  EXPECT_EQ(doc["parameter_names"][79], "M8");
  const CliRun t = run("invdyn robots/kr700pa.yaml" + state);
  ASSERT_EQ(t.code, 0) << t.err;
  const auto tau = nlohmann::json::parse(t.out)["tau"];
  for (int i = 0; i < 4; ++i) {
    double y = 0;
    for (int k = 0; k < 80; ++k) y += doc["Y"][i * 80 + k].get<double>() * doc["parameters"][k].get<double>();
    EXPECT_NEAR(y, tau[i].get<double>(), 1e-9 * (1 + std::abs(y)));
  }
}

TEST(CliDynamics, DrivesAddParameterNamesAndBadInputIsReported) {
  const fs::path f = write_file("drive.yaml", slurp(fs::path(LOOPDYN_SOURCE_DIR) / "robots/fourbar.yaml") +
                                                  "drives: [{coord: phi, gear_ratio: 40, rotor_inertia: 0.003, "
                                                  "viscous: 2, coulomb: 5}]\n");
  const CliRun r = run("regressor '" + f.string() + "' --q 1 --qd 0.5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto names = nlohmann::json::parse(r.out)["parameter_names"];
  EXPECT_EQ(names[names.size() - 2], "FV1");
  const fs::path bad = write_file("drive_bad.yaml", slurp(fs::path(LOOPDYN_SOURCE_DIR) / "robots/fourbar.yaml") +
                                                        "drives: [{coord: rho, viscous: 2}]\n");
  const CliRun b = run("invdyn '" + bad.string() + "' --q 1");
  EXPECT_EQ(b.code, 2);
  EXPECT_TRUE(contains(b.err, "'rho' is no active coordinate")) << b.err;
  const CliRun n = run("invdyn robots/kr700pa.yaml --q 0,1.2,1.3,0 --qdd 1,2");
  EXPECT_EQ(n.code, 2);
  EXPECT_TRUE(contains(n.err, "error: --qdd: expected 4 values, got 2")) << n.err;
}

TEST(CliDynamics, TrajectoryWithTorques) {
  const CliRun r =
      run("trajectory robots/kr700pa.yaml --from 0,1.2,1.3,0 --to 1.57,0.9,1.0,1.0 --steps 4 --torques --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["points"][2]["tau"].size(), 4u);
  // at rest at both ends: only gravity, nothing about the vertical column axis
  EXPECT_NEAR(doc["points"][0]["tau"][0].get<double>(), 0.0, 1e-9);
}

}  // namespace

namespace {

TEST(CliDynamics, SerialRobotWithoutLoops) {
  // no loops: no passive coordinates, empty constraint residual (regression: --torques crashed)
  const fs::path f = write_file("serial.yaml", R"(loopdyn: 1
gravity: [0, -9.81, 0]
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: revolute, active: true, var: q2, a: 0.8}
bodies:
  - {frame: 1, mass: 3, com: [0.4, 0, 0]}
  - {frame: 2, mass: 2, com: [0.3, 0, 0]}
)");
  const CliRun t = run("trajectory '" + f.string() + "' --from 0,0 --to 1,1 --steps 2 --torques --json");
  ASSERT_EQ(t.code, 0) << t.err;
  const auto doc = nlohmann::json::parse(t.out);
  // at rest at the start (q = 0, arm horizontal): tau1 = g (m1 l1/2-ish) = 9.81 (3*0.4 + 2*(0.8+0.3))
  EXPECT_NEAR(doc["points"][0]["tau"][0].get<double>(), 9.81 * (3 * 0.4 + 2 * 1.1), 1e-9);
  EXPECT_EQ(doc["points"][0]["residual"].get<double>(), 0.0);
  const CliRun c = run("check '" + f.string() + "'");
  EXPECT_EQ(c.code, 0) << c.err;
}

}  // namespace

namespace {

TEST(CliBaseParams, JsonKeysCountsAndGravityCases) {
  const CliRun r = run("base-params robots/kr700pa.yaml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  for (const char* k : {"standard", "base", "numeric_rank", "singular_value_gap", "agree", "parameters"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_EQ(d["standard"], 80);
  EXPECT_EQ(d["base"], 22);
  EXPECT_EQ(d["numeric_rank"], 22);
  EXPECT_TRUE(d["agree"].get<bool>());
  ASSERT_EQ(d["parameters"].size(), 22u);
  for (const auto& p : d["parameters"])
    for (const char* k : {"name", "expression", "value"}) EXPECT_TRUE(p.contains(k)) << k;
  const CliRun g = run("base-params robots/kr700pa.yaml --gravity general --json");
  ASSERT_EQ(g.code, 0) << g.err;
  EXPECT_EQ(nlohmann::json::parse(g.out)["base"], 24);
  const CliRun n = run("base-params robots/kr700pa.yaml --method numeric --json");
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_EQ(nlohmann::json::parse(n.out)["base"], 22);
}

TEST(CliBaseParams, FourBarTableAndExpressions) {
  const CliRun r = run("base-params robots/fourbar.yaml");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "30 standard -> 8 base parameters")) << r.out;
  for (const char* n : {"ZZR1", "MXR1", "MY1", "ZZR2", "MXR2", "MY2", "ZZR3", "MY3"})
    EXPECT_TRUE(contains(r.out, n)) << n;
  // the rocker's first moment regrouped through the cut joint (GiNaC orders factors freely)
  EXPECT_TRUE(contains(r.out, "DC*MX3") || contains(r.out, "MX3*DC")) << r.out;
}

TEST(CliBaseParams, BadOptionsAndNearlyDegenerateGeometry) {
  CliRun r = run("base-params robots/kr700pa.yaml --gravity sideways");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--gravity")) << r.err;
  r = run("base-params robots/kr700pa.yaml --method guess");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "--method")) << r.err;
  r = run("base-params robots/kr700pa_table.yaml");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "NOT CLEAR")) << r.out;
  EXPECT_TRUE(contains(r.err, "tolerance-dependent")) << r.err;
}

// ---------------------------------------------------------------------------------------------
// loopdyn codegen

TEST(CliCodegen, StFilesJsonOpsAndRegenerationIsIdentical) {
  const fs::path dir = temp_dir() / "gen_st";
  fs::remove_all(dir);
  const CliRun r = run("codegen robots/kr700pa.yaml --lang st --out '" + dir.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_EQ(d["id"], "kr700pa");
  EXPECT_EQ(d["base"], 22);
  for (const char* fn : {"feedforward", "regressor", "mass", "coriolis", "gravity", "passive", "base_parameters"})
    for (const char* k : {"add", "mul", "div", "fcn"}) EXPECT_TRUE(d["ops"][fn].contains(k)) << fn << " " << k;
  const auto& ff = d["ops"]["feedforward"];
  EXPECT_LE(ff["add"].get<int>() + ff["mul"].get<int>(), 600);  // the issue's goal for this robot
  ASSERT_EQ(d["files"].size(), 8u);                             // the 7 blocks and kr700pa_types.st
  const fs::path fb = dir / "kr700pa_feedforward.st";
  ASSERT_TRUE(fs::exists(fb));
  const std::string first = slurp(fb);
  EXPECT_TRUE(contains(first, "FUNCTION_BLOCK FB_KR700PA_FEEDFORWARD")) << first.substr(0, 400);
  EXPECT_TRUE(contains(first, "xb : T_KR700PA_XB;"));  // declared in kr700pa_types.st
  // the same command again: loopdyn's own files are regenerated, byte for byte the same
  const CliRun again = run("codegen robots/kr700pa.yaml --lang st --out '" + dir.string() + "'");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(slurp(fb), first);
  EXPECT_TRUE(contains(again.out, "feedforward")) << again.out;
}

TEST(CliCodegen, NeverOverwritesAFileItDidNotWrite) {
  const fs::path dir = temp_dir() / "gen_foreign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string mine = "my own notes, not generated\n";
  std::ofstream(dir / "robot_gravity.c") << mine;
  const std::string cmd = "codegen robots/kr700pa.yaml --name robot --out '" + dir.string() + "'";
  const CliRun r = run(cmd);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(contains(r.err, "robot_gravity.c")) << r.err;
  EXPECT_TRUE(contains(r.err, "not generated by loopdyn")) << r.err;
  EXPECT_EQ(slurp(dir / "robot_gravity.c"), mine);
  EXPECT_FALSE(fs::exists(dir / "robot_feedforward.c")) << "nothing may be written when one file is refused";
  const CliRun f = run(cmd + " --force");
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(contains(slurp(dir / "robot_gravity.c"), "Generated by loopdyn"));
}

TEST(CliCodegen, BadOptionsAreInputErrors) {
  const fs::path dir = temp_dir() / "gen_bad";
  const std::string out = " --out '" + dir.string() + "'";
  const struct {
    std::string args, message;
  } cases[] = {
      {"codegen robots/kr700pa.yaml --lang java" + out, "--lang"},
      {"codegen robots/kr700pa.yaml --name 9lives" + out, "start with a letter"},
      {"codegen robots/kr700pa.yaml --name a__b" + out, "__"},
      {"codegen robots/kr700pa.yaml --lang octave --real32" + out, "--real32"},
      {"codegen robots/fourbar.yaml --loops identities" + out, "not a parallelogram"},
      {"codegen robots/kr700pa.yaml --loops circles,implicit,circles" + out, "3 formulations"},
      {"codegen robots/kr700pa.yaml --loops ellipses" + out, "ellipses"},
      {"codegen tests/data/bennett.yaml" + out, "explicit solution"},
      {"codegen robots/kr700pa.yaml", "--out"},
      {"codegen robots/kr700pa.yaml --out robots/kr700pa.yaml", "not a directory"},
      {"codegen robots/kr700pa.yaml --out /proc/loopdyn_cannot_be_here", "writable directory"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "kr700pa_feedforward.c"));
}

TEST(CliCodegen, FormulationsByLoopAndDefaultName) {
  const fs::path dir = temp_dir() / "gen_loops";
  fs::remove_all(dir);
  const CliRun r = run("codegen robots/kr700pa.yaml --loops circles --lang octave --json --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  for (const auto& l : d["loops"]) EXPECT_EQ(l["method"], "circles");
  EXPECT_TRUE(fs::exists(dir / "kr700pa_feedforward.m"));
  bool found = false;
  for (const auto& v : d["variants"])
    if (v["name"] == "identities") {
      found = true;
      EXPECT_LT(v["feedforward"]["mul"].get<int>(), d["ops"]["feedforward"]["mul"].get<int>());
    }
  EXPECT_TRUE(found) << r.out;
}

// ---------------------------------------------------------------------------------------------
// loopdyn compare

TEST(CliCompare, JsonKeysReportAndReproducibility) {
  const fs::path dir = temp_dir() / "compare_report";
  fs::remove_all(dir);
  const std::string cmd = "compare robots/kr700pa.yaml --variants full,massless-rods --samples 20 --no-timing "
                          "--payload-mass 630 --json";
  const CliRun r = run(cmd + " --report '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  ASSERT_EQ(d["variants"].size(), 2u);
  for (const auto& v : d["variants"])
    for (const char* k :
         {"name", "base", "ops", "rms_error", "max_error", "sensitivity_median", "sensitivity_p95", "condition"})
      EXPECT_TRUE(v.contains(k)) << k;
  EXPECT_EQ(d["variants"][0]["name"], "full");
  EXPECT_EQ(d["variants"][0]["base"], 22);
  EXPECT_EQ(d["variants"][1]["base"], 20);
  EXPECT_EQ(d["variants"][0]["rms_error"].size(), 4u);
  // one self-contained page; its error charts are the model errors the study reports
  EXPECT_FALSE(fs::exists(dir / "sensitivity.svg"));
  const nlohmann::json charts = embedded_charts(slurp(dir / "index.html"));
  ASSERT_EQ(charts.size(), 10u);  // torque and error per joint, sensitivity, cost
  for (size_t j = 0; j < 4; ++j) {
    const nlohmann::json& e = charts[2 * j + 1];
    ASSERT_EQ(e["id"], fmt::format("error{}", j + 1));
    ASSERT_EQ(e["series"].size(), 1u);
    EXPECT_EQ(e["series"][0]["label"], "massless-rods");
    const double want = d["variants"][1]["rms_error"][j];
    EXPECT_NEAR(rms(e["series"][0]["y"]), want, 1e-5 * want) << j;
  }
  // the same seed gives the same numbers
  const auto again = nlohmann::json::parse(run(cmd).out);
  EXPECT_EQ(again["variants"][1]["sensitivity_median"], d["variants"][1]["sensitivity_median"]);
  const auto other = nlohmann::json::parse(run(cmd + " --seed 2").out);
  EXPECT_NE(other["variants"][1]["sensitivity_median"], d["variants"][1]["sensitivity_median"]);
}

TEST(CliCompare, TableAndBadInput) {
  const CliRun t = run("compare robots/kr700pa.yaml --variants full,thin-plates --samples 10 --no-timing");
  ASSERT_EQ(t.code, 0) << t.err;
  for (const char* k : {"thin-plates", "sens med", "base parameters:", "MR6"}) EXPECT_TRUE(contains(t.out, k)) << k;
  const struct {
    std::string args, message;
  } cases[] = {
      {"compare robots/kr700pa.yaml --variants ellipsoids --samples 5", "not a variant"},
      {"compare robots/kr700pa.yaml --variants com-on-axis --samples 5", "no body declares"},
      {"compare robots/kr700pa.yaml --variants full,com-on-axis --samples 5", "or --assume FRAME:com_on_axis"},
      {"compare robots/kr700pa.yaml --samples 0", "--samples"},
      {"compare robots/kr700pa.yaml --noise -1 --samples 5", "--noise"},
      {"compare robots/kr700pa.yaml --assume 42:symmetric --samples 5", "no body on frame"},
      {"compare robots/kr700pa.yaml --assume 3:thin_plate --samples 5", "need dimensions"},
      {"compare robots/kr700pa.yaml --assume symmetric --samples 5", "FRAME:"},
      {"compare robots/lifting_fourbar.yaml --payload-mass 5 --samples 5", "already has a payload"},
      {"compare tests/data/bennett.yaml --samples 5", "explicit solution"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(contains(r.err, c.message)) << c.args << "\n" << r.err;
  }
  const fs::path dir = temp_dir() / "compare_foreign";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "index.html") << "<p>mine</p>\n";
  const CliRun f =
      run("compare robots/kr700pa.yaml --variants full --samples 5 --no-timing --report '" + dir.string() + "'");
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_EQ(slurp(dir / "index.html"), "<p>mine</p>\n");
}

// Springs: `check` lists them with their length at the reference; `invdyn --terms` shows their
// part of g (g = gravity of the robot without springs + springs, checked against the file without
// its spring, robots/kr700pa.yaml); code generation refuses them (exit 2) instead of dropping them.
TEST(Cli, Springs) {
  const CliRun c = run("check robots/kr700pa_balanced.yaml");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_TRUE(contains(c.out, "springs: 1")) << c.out;
  EXPECT_TRUE(contains(c.out, "balancer     from frame 1 [-0.5, 0.35, -0.75] to frame 2 [0, -0.2, -0.35], length "))
      << c.out;
  const nlohmann::json cj = nlohmann::json::parse(run("check robots/kr700pa_balanced.yaml --json").out);
  ASSERT_EQ(cj["springs"].size(), 1u);
  EXPECT_EQ(cj["springs"][0]["law"], "gas");
  EXPECT_GT(cj["springs"][0]["length_at_reference"].get<double>(), 1.2);
  const std::string state = " --q 0.3,1.0,1.3,0.5 --terms --json";
  const CliRun with = run("invdyn robots/kr700pa_balanced.yaml" + state),
               without = run("invdyn robots/kr700pa.yaml" + state);
  ASSERT_EQ(with.code, 0) << with.err;
  const nlohmann::json a = nlohmann::json::parse(with.out), b = nlohmann::json::parse(without.out);
  EXPECT_FALSE(b.contains("springs"));
  for (size_t i = 0; i < 4; ++i) {
    const double g = a["g"][i], g0 = b["g"][i], sp = a["springs"][i];
    EXPECT_NEAR(g, g0 + sp, 1e-9 * (1 + std::abs(g0)));
    EXPECT_NEAR(a["tau"][i].get<double>(), b["tau"][i].get<double>() + sp, 1e-9 * (1 + std::abs(g0)));
    if (i != 1) EXPECT_LT(std::abs(sp), 1e-9 * std::abs(a["springs"][1].get<double>())) << "only axis 2 carries it";
  }
  EXPECT_LT(a["springs"][1].get<double>(), 0);  // it holds the arm up: less torque for axis 2
  const CliRun text = run("invdyn robots/kr700pa_balanced.yaml --q 0.3,1.0,1.3,0.5 --terms");
  EXPECT_TRUE(contains(text.out, "g: gravity and springs")) << text.out;
  // the generated code includes the spring: the balancer's F0 is one more base parameter
  const CliRun cg =
      run("codegen robots/kr700pa_balanced.yaml --lang c --json --out " + (temp_dir() / "springs_gen").string());
  ASSERT_EQ(cg.code, 0) << cg.err;
  const nlohmann::json gj = nlohmann::json::parse(cg.out);
  EXPECT_EQ(gj["base"], 23);
  bool f0 = false;
  for (const auto& n : gj["base_parameters"]) f0 = f0 || n.get<std::string>().find("F_balancer") != std::string::npos;
  EXPECT_TRUE(f0) << cg.out;
  EXPECT_TRUE(contains(slurp(temp_dir() / "springs_gen" / "kr700pa_balanced_gravity.h"), "gravity and spring forces"));
}

}  // namespace

// The commissioning loop on the command line: excite -> simulate -> identify --validate --out, the
// JSON keys of the issue, the xb files, the identified description accepted by check, and the
// errors a user meets (a missing column named with FILE:LINE, a file not written by loopdyn).
TEST(CliIdentify, ExciteSimulateIdentifyAndFiles) {
  const fs::path dir = temp_dir() / "ident";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string exc = (dir / "exc.csv").string(), val = (dir / "val.csv").string();
  const CliRun e = run("excite robots/lifting_fourbar.yaml --out '" + exc +
                       "' --duration 8 --harmonics 4 --sample-rate 200 --starts 1 --json");
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json ej = nlohmann::json::parse(e.out);
  for (const char* key : {"condition", "log_det"}) EXPECT_TRUE(ej.contains(key)) << key;
  ASSERT_EQ(run("excite robots/lifting_fourbar.yaml --out '" + val +
                "' --duration 6 --harmonics 3 --sample-rate 200 "
                "--starts 1 --seed 4")
                .code,
            0);
  const std::string rec = (dir / "rec.csv").string(), recv = (dir / "recv.csv").string();
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml '" + exc + "' --out '" + rec +
                "' --noise 0.005 --viscous 3 --coulomb 5")
                .code,
            0);
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml '" + val + "' --out '" + recv +
                "' --noise 0.005 --viscous 3 --coulomb 5 --seed 2")
                .code,
            0);
  const std::string out = (dir / "id").string();
  const fs::path report = dir / "report";
  std::ofstream((fs::create_directories(report), report / "torque_phi.svg"))
      << "<!-- Generated by loopdyn 0.9 identify (the report option); regenerate instead of editing. -->\n<svg/>\n";
  const CliRun i = run("identify robots/lifting_fourbar.yaml '" + rec + "' --method consistent --validate '" + recv +
                       "' --out '" + out + "' --report '" + report.string() + "' --json");
  ASSERT_EQ(i.code, 0) << i.err;
  const nlohmann::json j = nlohmann::json::parse(i.out);
  for (const char* key :
       {"method", "parameters", "condition", "cutoff_hz", "samples_used", "residual_rms", "validation", "standard"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "consistent");
  // the report: one page whose residual charts are the reported residuals; an older report's plot
  // is left in place and named in a note
  const nlohmann::json charts = embedded_charts(slurp(report / "index.html"));
  ASSERT_EQ(charts.size(), 5u);  // training, residual, validation, validation residual of the one joint; %sigma
  ASSERT_EQ(charts[1]["id"], "residual1");
  EXPECT_NEAR(rms(charts[1]["series"][0]["y"]), j["residual_rms"][0].get<double>(),
              1e-4 * j["residual_rms"][0].get<double>());
  EXPECT_EQ(charts[2]["series"][0]["y"].size(), charts[2]["t"].size());
  EXPECT_TRUE(fs::exists(report / "torque_phi.svg"));
  EXPECT_TRUE(contains(i.err, "torque_phi.svg")) << i.err;
  for (const auto& p : j["parameters"])
    for (const char* key : {"name", "value", "std_rel", "file_value"}) EXPECT_TRUE(p.contains(key)) << key;
  for (const auto& r : j["validation"]["rms_relative"]) EXPECT_LT(r.get<double>(), 0.05);
  EXPECT_TRUE(fs::exists(fs::path(out) / "lifting_fourbar_xb.h"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "lifting_fourbar_xb.st"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "lifting_fourbar_identified.json"));
  const fs::path yaml = fs::path(out) / "lifting_fourbar_identified.yaml";
  ASSERT_TRUE(fs::exists(yaml));
  const CliRun c = run("check '" + yaml.string() + "'");
  EXPECT_EQ(c.code, 0) << c.err;
  // a second run rewrites loopdyn's own files; a foreign file is refused
  EXPECT_EQ(run("identify robots/lifting_fourbar.yaml '" + rec + "' --out '" + out + "'").code, 0);
  std::ofstream(fs::path(out) / "lifting_fourbar_xb.h") << "my header\n";
  const CliRun f = run("identify robots/lifting_fourbar.yaml '" + rec + "' --out '" + out + "'");
  EXPECT_EQ(f.code, 2);
  EXPECT_EQ(slurp(fs::path(out) / "lifting_fourbar_xb.h"), "my header\n");
  // a recording too short for its parameters: an input error naming the file
  {
    std::ifstream in(rec);
    std::ofstream out(dir / "short.csv");
    std::string line;
    for (int i = 0; i < 40 && std::getline(in, line); ++i) out << line << "\n";
  }
  const CliRun s = run("identify robots/lifting_fourbar.yaml '" + (dir / "short.csv").string() + "'");
  EXPECT_EQ(s.code, 2) << s.out;
  EXPECT_TRUE(contains(s.err, "short.csv")) << s.err;
  EXPECT_FALSE(contains(s.out + s.err, "nan")) << s.out << s.err;
  // a recording without a torque column
  const fs::path bad = write_file("no_tau.csv", "t,phi\n0,0.1\n0.01,0.1\n");
  const CliRun b = run("identify robots/lifting_fourbar.yaml '" + bad.string() + "'");
  EXPECT_EQ(b.code, 2);
  EXPECT_TRUE(contains(b.err, "no_tau.csv:1")) << b.err;
  EXPECT_TRUE(contains(b.err, "tau_")) << b.err;
}

// --lang plcopen: one project ID.xml that validates against the TC6-XML 2.01 schema; with
// SOURCE_DATE_EPOCH a regeneration is byte-identical (its creationDateTime fixed).
TEST(CliCodegen, PayloadInputWritesTheBoxBlockAndReportsTheCost) {
  const fs::path dir = temp_dir() / "payload";
  fs::remove_all(dir);
  const CliRun r = run("codegen robots/kr700pa.yaml --payload-input --json --name pl --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["payload_frame"], 5);
  const int with = j["ops"]["feedforward"]["add"].get<int>() + j["ops"]["feedforward"]["mul"].get<int>();
  const int without =
      j["feedforward_without_payload"]["add"].get<int>() + j["feedforward_without_payload"]["mul"].get<int>();
  EXPECT_GT(with, without);
  const std::string h = slurp(dir / "pl_feedforward.h");
  EXPECT_TRUE(contains(h, "int pl_feedforward(const double q[], const double qd[], const double qdd[], const double "
                          "xb[], const double payload[], double tau[]);"))
      << h;
  EXPECT_TRUE(contains(h, "Payload input: payload[10] about the origin of frame 5"));
  EXPECT_TRUE(fs::exists(dir / "pl_payload_box.c"));
  EXPECT_EQ(run("codegen robots/kr700pa.yaml --payload-frame 3 --out '" + dir.string() + "'").code, 2);
  const CliRun bad = run("codegen robots/kr700pa.yaml --payload-input --payload-frame 40 --out '" + dir.string() + "'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "the payload frame 40 does not exist")) << bad.err;
}

TEST(CliCodegen, VariantAgreesWithBaseParamsVariant) {
  const fs::path dir = temp_dir() / "variant";
  fs::remove_all(dir);
  const CliRun b = run("base-params robots/kr700pa.yaml --variant massless-rods --json");
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json bj = nlohmann::json::parse(b.out);
  const CliRun c =
      run("codegen robots/kr700pa.yaml --variant massless-rods --lang st --json --out '" + dir.string() + "'");
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json cj = nlohmann::json::parse(c.out);
  ASSERT_EQ(bj["parameters"].size(), cj["base_parameters"].size());
  EXPECT_EQ(bj["base"], cj["base"]);
  EXPECT_TRUE(bj["agree"].get<bool>());
  for (size_t k = 0; k < bj["parameters"].size(); ++k) {
    EXPECT_EQ(bj["parameters"][k]["name"], cj["base_parameters"][k]["name"]);
    EXPECT_EQ(bj["parameters"][k]["value"], cj["base_parameters"][k]["value"]);
  }
  // fewer base parameters than the full model, fewer operations
  const CliRun full = run("base-params robots/kr700pa.yaml --json");
  EXPECT_LT(bj["base"].get<int>(), nlohmann::json::parse(full.out)["base"].get<int>());
  const std::string st = slurp(dir / "kr700pa_feedforward.st");
  EXPECT_TRUE(contains(st, "simplified model 'massless-rods'"));
  EXPECT_TRUE(fs::exists(dir / "kr700pa_xb.st"));
  // unknown variants, --assume without --variant
  const CliRun u = run("codegen robots/kr700pa.yaml --variant thin-wires --out '" + dir.string() + "'");
  EXPECT_EQ(u.code, 2);
  EXPECT_EQ(run("base-params robots/kr700pa.yaml --assume 6:massless_rod").code, 2);
  EXPECT_EQ(run("base-params robots/kr700pa.yaml --variant massless-rods --gravity general").code, 2);
}

TEST(CliCheck, LimitsOutsideALoopsWorkspace) {
  // the MPL800 type with domain.md's DC: loop A-B-C-D cannot close for q2 < -0.5587; the file's
  // q2 range [-0.5, 0.262] stays inside, a copy with domain.md's range [-0.785, 0.262] does not
  const fs::path f = temp_dir() / "dc_wide.yaml";
  std::string text = slurp(fs::path(LOOPDYN_SOURCE_DIR) / "tests/data/mpl800_dc_domain.yaml");
  const size_t at = text.find("q2: [-0.5, 0.262]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "q2: [-0.785, 0.262]");
  std::ofstream(f) << text;
  const CliRun ok = run("check tests/data/mpl800_dc_domain.yaml --json");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const nlohmann::json okj = nlohmann::json::parse(ok.out);
  for (const auto& w : okj["warnings"]) EXPECT_FALSE(contains(w.get<std::string>(), "workspace")) << w;
  const CliRun wide = run("check '" + f.string() + "' --json");
  ASSERT_EQ(wide.code, 0) << wide.err;
  bool found = false;
  const nlohmann::json wj = nlohmann::json::parse(wide.out);
  for (const auto& w : wj["warnings"])
    found = found || contains(w.get<std::string>(), "the limits [-0.785, 0.262] of q2 reach outside the workspace of "
                                                    "loop 1 (frame 14 closes frame 11): it closes only for q2 in "
                                                    "[-0.558654, 0.262]");
  EXPECT_TRUE(found) << wide.out;
}

TEST(CliDynamics, NearADeadPointEveryMethodWarnsAlike) {
  // 1e-13 rad from the dead point q2* = -0.55865395895533 of the file above: s(q) ~ 5e-8
  for (const char* m : {"te", "de", "ic"}) {
    const CliRun r = run(std::string("invdyn tests/data/mpl800_dc_domain.yaml --q 0,-0.5586539589552269,0,0 --qd "
                                     "0,0.1,0,0 --json --method ") +
                         m);
    ASSERT_EQ(r.code, 0) << m << ": " << r.err;
    bool warned = false;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    for (const auto& w : j["warnings"]) warned = warned || contains(w.get<std::string>(), "near a singular pose");
    EXPECT_TRUE(warned) << m << ": " << r.out;
  }
  // beyond it the loop cannot close: exit 1 for every method
  for (const char* m : {"te", "de", "ic"})
    EXPECT_EQ(run(std::string("invdyn tests/data/mpl800_dc_domain.yaml --q 0,-0.56,0,0 --method ") + m).code, 1) << m;
}

TEST(Cli, JsonErrorsOnStdout) {
  // an input error with a place, one without, a numerical failure: the same exit codes, the error
  // also on stdout as JSON
  const CliRun malformed = run("check tests/data/bad/malformed.yaml --json");
  EXPECT_EQ(malformed.code, 2);
  const nlohmann::json a = nlohmann::json::parse(malformed.out)["error"];
  EXPECT_EQ(a["file"], "tests/data/bad/malformed.yaml");
  EXPECT_EQ(a["line"], 5);
  EXPECT_EQ(a["column"], 7);
  EXPECT_EQ(a["kind"], "input");
  EXPECT_TRUE(contains(a["message"].get<std::string>(), "malformed YAML")) << a;
  EXPECT_TRUE(contains(malformed.err, "tests/data/bad/malformed.yaml:5:7: error: malformed YAML")) << malformed.err;
  const CliRun missing = run("check no_such_robot.yaml --json");
  EXPECT_EQ(missing.code, 2);
  const nlohmann::json b = nlohmann::json::parse(missing.out)["error"];
  EXPECT_FALSE(b.contains("line"));
  EXPECT_EQ(b["file"], "no_such_robot.yaml") << b;
  EXPECT_TRUE(contains(b["message"].get<std::string>(), "cannot open the file")) << b;
  const CliRun outside = run("invdyn tests/data/mpl800_dc_domain.yaml --q 0,-0.6,0,0 --json");
  EXPECT_EQ(outside.code, 1);
  const nlohmann::json c = nlohmann::json::parse(outside.out)["error"];
  EXPECT_EQ(c["kind"], "numeric");
  EXPECT_TRUE(contains(c["message"].get<std::string>(), "cannot close here")) << c;
  const CliRun option = run("simulate robots/kr700pa.yaml --noise nan --out x.csv --json");
  EXPECT_EQ(option.code, 2);
  EXPECT_EQ(nlohmann::json::parse(option.out)["error"]["message"], "--noise: must be a finite number, got nan");
  // without --json stdout stays empty
  EXPECT_TRUE(run("check no_such_robot.yaml").out.empty());
}

TEST(Cli, EmptyPathsNamesAndNegativeSeedsAreRefused) {
  const std::string dir = (temp_dir() / "refused").string();
  const CliRun out = run("codegen robots/kr700pa.yaml --out ''");
  EXPECT_EQ(out.code, 2);
  EXPECT_TRUE(contains(out.err, "--out: must not be empty")) << out.err;
  const CliRun name = run("codegen robots/kr700pa.yaml --out '" + dir + "' --name ''");
  EXPECT_EQ(name.code, 2);
  EXPECT_TRUE(contains(name.err, "--name: must not be empty")) << name.err;
  EXPECT_FALSE(fs::exists(dir));
  for (const char* cmd : {"excite robots/kr700pa.yaml --out x.csv --seed -1",
                          "simulate robots/kr700pa.yaml --out x.csv "
                          "--seed 1.5",
                          "compare robots/kr700pa.yaml --seed 99999999999999999999999"}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_TRUE(contains(r.err, "--seed: must be an integer from 0 to 18446744073709551615")) << cmd << ": " << r.err;
  }
  const CliRun inf = run("compare robots/kr700pa.yaml --noise inf");
  EXPECT_EQ(inf.code, 2);
  EXPECT_TRUE(contains(inf.err, "--noise: must be a finite number, got inf")) << inf.err;
}

TEST(CliBaseParams, AssumptionNamesInBothSpellings) {
  // the variant name and the file's key, '-' and '_' alike, print the same set under its variant name
  const CliRun a = run("base-params robots/kr700pa.yaml --variant massless-rods --json");
  const CliRun b = run("base-params robots/kr700pa.yaml --variant massless_rod --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["variant"], "massless-rods");
  EXPECT_EQ(ja["parameters"], jb["parameters"]);
  // --assume takes both spellings of its kind
  const CliRun c = run("base-params robots/kr700pa.yaml --variant com-on-axis --assume 6:com-on-axis=x --json");
  const CliRun d = run("base-params robots/kr700pa.yaml --variant com_on_axis --assume 6:com_on_axis=x --json");
  ASSERT_EQ(c.code, 0) << c.err;
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["parameters"], nlohmann::json::parse(d.out)["parameters"]);
  EXPECT_EQ(run("base-params robots/kr700pa.yaml --variant massless-wires").code, 2);
}

TEST(CliCodegen, CHeadersNumberXbFromZero) {
  const fs::path dir = temp_dir() / "xb0";
  fs::remove_all(dir);
  ASSERT_EQ(run("codegen robots/fourbar.yaml --lang all --out '" + dir.string() + "'").code, 0);
  const std::string h = slurp(dir / "fourbar_feedforward.h"), st = slurp(dir / "fourbar_feedforward.st");
  EXPECT_TRUE(contains(h, "/*   xb[0] ZZR1 (standard column ZZ1) */")) << h;
  EXPECT_FALSE(contains(h, "xb[8] "));  // 8 base parameters: xb[0] ... xb[7]
  EXPECT_TRUE(contains(st, "(*   xb[1] ZZR1 (standard column ZZ1) *)")) << st;
}

TEST(CliCodegen, PlcopenProject) {
  const fs::path dir = temp_dir() / "plcopen";
  fs::remove_all(dir);
  const std::string cmd = "codegen robots/kr700pa.yaml --lang plcopen --name pal --out '" + dir.string() + "'";
  const CliRun r = run(cmd);
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path xml = dir / "pal.xml";
  ASSERT_TRUE(fs::exists(xml));
  EXPECT_FALSE(fs::exists(dir / "pal_feedforward.st"));
  const std::string text = slurp(xml);
  EXPECT_TRUE(contains(text, "FB_PAL_FEEDFORWARD"));
  EXPECT_TRUE(contains(text, "T_PAL_XB"));
  const std::string lint = "xmllint --noout --schema '" + std::string(LOOPDYN_SOURCE_DIR) +
                           "/tests/data/plcopen/tc6_xml_v201.xsd' '" + xml.string() + "' >/dev/null 2>&1";
  EXPECT_EQ(std::system(lint.c_str()), 0);
  ASSERT_EQ(run("--version").code, 0);
  const CliRun a = run(cmd);  // loopdyn's own file is rewritten
  EXPECT_EQ(a.code, 0) << a.err;
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  ASSERT_EQ(run(cmd).code, 0);
  const std::string first = slurp(xml);
  ASSERT_EQ(run(cmd).code, 0);
  unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(slurp(xml), first);
  EXPECT_TRUE(contains(first, "creationDateTime=\"2023-11-14T22:13:20\""));
}

namespace {

TEST(Cli, OneSpellingOfTheLoopsOptionAndTheReductionOption) {
  // --loops circles is the older --circles: the same numbers; both at once are refused
  const CliRun a = run("kinematics robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --loops circles --json");
  const CliRun b = run("kinematics robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --circles --json");
  const CliRun c = run("kinematics robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --loops identities --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(a.out, b.out);
  const nlohmann::json ja = nlohmann::json::parse(a.out), jc = nlohmann::json::parse(c.out);
  const nlohmann::json pa = ja["passive"], pc = jc["passive"];
  ASSERT_EQ(pa.size(), 6u) << a.out;
  for (const auto& [name, v] : pa.items()) EXPECT_NEAR(v.get<double>(), pc[name].get<double>(), 1e-12) << name;
  const CliRun both = run("kinematics robots/kr700pa.yaml --q 0.3,1.2,1.3,0.5 --loops identities --circles");
  EXPECT_EQ(both.code, 2);
  EXPECT_TRUE(contains(both.err, "excludes")) << both.err;
  const CliRun bad = run("check robots/kr700pa.yaml --loops implicit");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(contains(bad.err, "use identities or circles")) << bad.err;
  // base-params: --reduction, and the older --method, give the same JSON
  const CliRun r = run("base-params robots/fourbar.yaml --reduction numeric --json");
  const CliRun m = run("base-params robots/fourbar.yaml --method numeric --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, m.out);
  EXPECT_EQ(nlohmann::json::parse(r.out)["reduction"], "numeric");
  EXPECT_TRUE(contains(run("base-params --help").out, "--reduction"));
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_TRUE(contains(v.out, loopdyn::version())) << v.out;
}

TEST(CliCheck, PluralsAndExpressionsAsFilesWriteThem) {
  const CliRun f = run("check robots/fourbar.yaml");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(contains(f.out, "-> 1 degree of freedom for 1 active coordinate: ok")) << f.out;
  EXPECT_TRUE(contains(f.out, "3 passive coordinates (rank J2 = 3)")) << f.out;
  // the KR 700 PA's plural and its frame table in file syntax: Cli.CheckDescribesTheKr700
  // base-parameter expressions: no sin(-x), no pi/2 shifts left in trigonometric arguments, no ^(-1)
  const CliRun b = run("base-params robots/mpl800.yaml");
  ASSERT_EQ(b.code, 0) << b.err;
  for (const char* s : {"sin(-", "cos(-", "1/2*Pi", "Pi", "^(-1)"}) EXPECT_FALSE(contains(b.out, s)) << s;
  for (const std::string& line : loopdyn::test::lines(b.out)) EXPECT_LE(line.size(), 330u) << line;
}

TEST(CliCheck, DiagnosesThatNameTheCause) {
  const std::string fourbar = slurp(fs::path(LOOPDYN_SOURCE_DIR) / "robots/fourbar.yaml");
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string s = fourbar;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  // two active joints in a one-degree-of-freedom four-bar
  std::string over = edited("active: false, var: eta", "active: true, var: eta");
  over = over.replace(
      over.find("reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675,"),
      std::string("reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675,").size(),
      "reference: {q: [1.5707963267948966, 2.0686823675], passive: {rho: 2.0999374560,");
  const CliRun o = run("check '" + write_file("over.yaml", over).string() + "'");
  EXPECT_EQ(o.code, 2);
  EXPECT_TRUE(contains(o.err, "is over-actuated")) << o.err;
  EXPECT_TRUE(contains(o.err, "1 degree of freedom, but 2 of its joints are active")) << o.err;
  EXPECT_FALSE(contains(o.err, "workspace")) << o.err;
  // a mass far beyond any robot: which body and which parameter, not an overflow later
  const CliRun m = run("base-params '" + write_file("heavy.yaml", edited("mass: 40,", "mass: 1e308,")).string() + "'");
  EXPECT_EQ(m.code, 2);
  EXPECT_TRUE(contains(m.err, "body 'crank AB' (frame 1)")) << m.err;
  EXPECT_FALSE(contains(m.err, "internal error")) << m.err;
  // lengths in millimetres: all of them (the loop still closes: a warning), one of them (it cannot: the
  // error says which length looks wrong)
  std::string in_mm = fourbar;
  for (const char* c : {"AB: 2\n", "AD: 4.5\n", "BC: 3\n", "DC: 4\n"}) {
    const std::string key = std::string(c).substr(0, 4), value = std::string(c).substr(4);
    const size_t at = in_mm.find(c);
    ASSERT_NE(at, std::string::npos) << c;
    in_mm.replace(at, std::string(c).size(), key + std::to_string(std::stod(value) * 1000) + "\n");
  }
  const CliRun all_mm = run("check '" + write_file("all_mm.yaml", in_mm).string() + "'");
  EXPECT_EQ(all_mm.code, 0) << all_mm.err;
  EXPECT_TRUE(contains(all_mm.out + all_mm.err, "a = 2000 m; lengths are in metres")) << all_mm.out << all_mm.err;
  const CliRun one_mm = run("check '" + write_file("one_mm.yaml", edited("AB: 2\n", "AB: 2000\n")).string() + "'");
  EXPECT_EQ(one_mm.code, 2);
  EXPECT_TRUE(contains(one_mm.err, "cannot close")) << one_mm.err;
  EXPECT_TRUE(contains(one_mm.err, "a = 2000 m")) << one_mm.err;
  EXPECT_TRUE(contains(one_mm.err, "millimetres")) << one_mm.err;
  // expression errors in the file's terms, not GiNaC's
  const struct {
    std::string expression, message;
  } cases[] = {{"1/(AD-AD)", "divides by zero"},
               {"log(0)", "hits a pole"},
               {"pi^pi^pi", "a chain of powers"},
               {"0^0", "is undefined"}};
  for (const auto& c : cases) {
    const CliRun r =
        run("check '" + write_file("expr.yaml", edited("a: AD}", "a: '" + c.expression + "'}")).string() + "'");
    EXPECT_EQ(r.code, 2) << c.expression;
    EXPECT_TRUE(contains(r.err, c.message)) << c.expression << ": " << r.err;
    for (const char* g : {"power::", "make_binop", "eval()"}) EXPECT_FALSE(contains(r.err, g)) << r.err;
  }
}

TEST(CliCompare, TableInSignificantDigitsAndSkippedTimings) {
  const CliRun t = run("compare robots/kr700pa.yaml --variants full,massless-rods --samples 10 --no-timing");
  ASSERT_EQ(t.code, 0) << t.err;
  std::string full_row;
  for (const std::string& line : loopdyn::test::lines(t.out))
    if (line.rfind("  full ", 0) == 0 && full_row.empty()) full_row = line;
  ASSERT_FALSE(full_row.empty()) << t.out;
  EXPECT_TRUE(contains(full_row, " - ")) << full_row;  // no timing: '-', not 0
  EXPECT_FALSE(contains(full_row, "0.000%")) << full_row;
}

}  // namespace

namespace {

TEST(CliCheck, AReferenceNearADeadPointIsWarnedAbout) {
  // 7e-12 rad from the dead point q2* = -0.5586539589553269 of tests/data/mpl800_dc_domain.yaml, with the
  // passive values loopdyn closes there; the file's own reference (q = 0) is far from it: no warning
  const std::string q = "0,-0.5586539589553199,0,0";
  const CliRun k = run("kinematics tests/data/mpl800_dc_domain.yaml --q=" + q + " --json");
  ASSERT_EQ(k.code, 0) << k.err;
  std::string passive;
  const nlohmann::json closed = nlohmann::json::parse(k.out)["passive"];
  for (const auto& [name, v] : closed.items())
    passive += fmt::format("{}{}: {:.17g}", passive.empty() ? "" : ", ", name, v.get<double>());
  std::string text = slurp(fs::path(LOOPDYN_SOURCE_DIR) / "tests/data/mpl800_dc_domain.yaml");
  const size_t from = text.find("reference:"), to = text.find("limits:");
  ASSERT_TRUE(from != std::string::npos && to != std::string::npos);
  text.replace(from, to - from, "reference: {q: [" + q + "], passive: {" + passive + "}}\n");
  const CliRun near = run("check '" + write_file("near_dead_point.yaml", text).string() + "' --json");
  ASSERT_EQ(near.code, 0) << near.err;
  bool warned = false;
  const nlohmann::json near_json = nlohmann::json::parse(near.out);
  for (const auto& w : near_json["warnings"])
    warned = warned || contains(w.get<std::string>(), "the reference is near a singular pose of loop");
  EXPECT_TRUE(warned) << near.out;
  const CliRun far = run("check tests/data/mpl800_dc_domain.yaml --json");
  ASSERT_EQ(far.code, 0) << far.err;
  EXPECT_FALSE(contains(far.out, "the reference is near a singular pose")) << far.out;
}

}  // namespace

namespace {

/// The README's examples: every ```sh block of one `build/loopdyn ...` command followed by a ```text
/// block is run, and the text block must be its output. A line "  ..." in the block stands for any
/// number of output lines; every other line must equal an output line (trailing blanks ignored), in
/// order, consecutive between the "..." lines. `bash scripts/readme_examples.sh` prints the current
/// output of every example, to paste when an output changes on purpose.
TEST(Readme, ExamplesShowTodaysOutput) {
#ifdef LOOPDYN_SANITIZED
  // the examples show digits at the level of rounding (max|h| 6.7e-16, a singular-value gap), which
  // another compiler and optimisation level round differently: checked in the Release build only
  GTEST_SKIP() << "README examples are checked in the Release build";
#endif
  const std::vector<std::string> readme = loopdyn::test::lines(slurp(fs::path(LOOPDYN_SOURCE_DIR) / "README.md"));
  auto trimmed = [](std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
    return s;
  };
  int checked = 0;
  for (size_t i = 0; i + 4 < readme.size(); ++i) {
    if (readme[i] != "```sh" || readme[i + 1].rfind("build/loopdyn ", 0) != 0 || readme[i + 2] != "```") continue;
    size_t t = i + 3;
    while (t < readme.size() && readme[t].empty()) ++t;
    if (t >= readme.size() || readme[t] != "```text") continue;
    std::vector<std::string> expected;
    for (size_t k = t + 1; k < readme.size() && readme[k] != "```"; ++k) expected.push_back(trimmed(readme[k]));
    std::string args = readme[i + 1].substr(std::string("build/loopdyn ").size());
    const fs::path out_dir = temp_dir() / ("readme" + std::to_string(checked));
    fs::remove_all(out_dir);
    if (const size_t at = args.find("--out "); at != std::string::npos) {  // into a fresh directory
      const size_t end = args.find(' ', at + 6);
      args.replace(at + 6, end == std::string::npos ? std::string::npos : end - at - 6, "'" + out_dir.string() + "'");
    }
    const CliRun r = run(args);
    ASSERT_EQ(r.code, 0) << readme[i + 1] << "\n" << r.err;
    std::vector<std::string> got;
    for (const std::string& l : loopdyn::test::lines(r.out)) got.push_back(trimmed(l));
    size_t at = 0;
    bool gap = false;
    for (const std::string& e : expected) {
      if (e == "  ..." || e == "...") {
        gap = true;
        continue;
      }
      size_t k = at;
      if (gap)
        while (k < got.size() && got[k] != e) ++k;
      ASSERT_TRUE(k < got.size() && got[k] == e)
          << "README.md, the example " << readme[i + 1] << ": the line\n  '" << e << "'\nis not "
          << (gap ? "in" : "the next line of") << " today's output (bash scripts/readme_examples.sh prints it):\n"
          << r.out;
      at = k + 1;
      gap = false;
    }
    ++checked;
  }
  EXPECT_GE(checked, 5) << "README.md: fewer command/output examples than expected (did their format change?)";
}

}  // namespace

namespace {

TEST(CliBaseParams, ALargeChainIsRefusedWithItsCost) {
  // 101 bodies (1010 standard parameters): loading and check take a moment, the base parameters (and
  // the code generation, which needs them) are refused with the size and the estimated cost
  std::string text = "loopdyn: 1\nname: chain\nframes:\n";
  for (int i = 1; i <= 101; ++i)
    text += fmt::format("  - {{id: {}, pred: {}, joint: revolute, active: true, var: q{}, a: 0.1, alpha: {}}}\n", i,
                        i - 1, i, i % 2 ? "pi/2" : "0");
  text += "bodies:\n";
  for (int i = 1; i <= 101; ++i) text += fmt::format("  - {{frame: {}, mass: 1, com: [0.05, 0, 0]}}\n", i);
  const std::string file = write_file("chain101.yaml", text).string();
  EXPECT_EQ(run("check '" + file + "'").code, 0);
  for (const std::string& cmd : {"base-params '" + file + "'",
                                 "codegen '" + file + "' --out '" + (temp_dir() / "chain101_code").string() + "'"}) {
    const CliRun r = run(cmd);
    EXPECT_EQ(r.code, 2) << cmd;
    EXPECT_TRUE(contains(r.err, "1010 standard parameters (101 bodies)")) << r.err;
    EXPECT_TRUE(contains(r.err, "up to 1000 standard parameters")) << r.err;
  }
}

}  // namespace

namespace {

// loopdyn view, every path of the command once (its own suite is tests/view/view_test.cpp): the page
// and the sketch along a move of the MPL800 type (three loops), in the sanitized build too.
TEST(CliView, WritesThePageAndTheSketchAlongAMove) {
  const fs::path dir = temp_dir() / "view";
  const CliRun r = run("view robots/mpl800.yaml --out '" + dir.string() + "' --svg '" + (dir / "mpl800.svg").string() +
                       "' --to=0.5,-0.3,0.1,1 --steps 6 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("samples").get<int>(), 7);
  const std::string page = slurp(dir / "mpl800.html");
  EXPECT_TRUE(contains(page, "Generated by loopdyn"));
  EXPECT_TRUE(contains(page, "THREE.OrbitControls"));  // three.js and its controls inlined
  EXPECT_FALSE(contains(page, "src=\"http"));          // nothing loaded from the network
  EXPECT_TRUE(contains(slurp(dir / "mpl800.svg"), "cut 14 \u2261 11"));
}

}  // namespace

namespace {

TEST(CliExport, WritesAMujocoModelAndNeverOverwritesAForeignFile) {
  const fs::path dir = temp_dir() / "export";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string xml = (dir / "kr700pa.xml").string();
  const CliRun r = run("export robots/kr700pa.yaml --format mjcf --out '" + xml + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "qpos: q1 q2 q3 xi34 q4 eta27 xi78 eta16")) << r.out;
  EXPECT_TRUE(contains(r.out, "not in qpos): eta79 xi410")) << r.out;
  const std::string text = slurp(xml);
  EXPECT_EQ(text.rfind("<!-- Generated by loopdyn", 0), 0u) << text.substr(0, 100);
  EXPECT_TRUE(contains(text, "<connect name=\"loop1\"")) << text;
  EXPECT_TRUE(contains(text, "<key name=\"reference\"")) << text;
  // again over its own file; JSON
  const CliRun j = run("export robots/kr700pa_balanced.yaml --format mjcf --out '" + xml + "' --json");
  ASSERT_EQ(j.code, 0) << j.err;
  const auto doc = nlohmann::json::parse(j.out);
  EXPECT_EQ(doc["qpos"].size(), 8u);
  EXPECT_EQ(doc["folded"], nlohmann::json::array({"eta79", "xi410"}));
  ASSERT_EQ(doc["warnings"].size(), 1u);
  EXPECT_TRUE(contains(doc["warnings"][0].get<std::string>(), "gas spring 'balancer' is left out"));
  // a file loopdyn did not write stays, unless --force
  const std::string mine = "<mujoco><!-- my model --></mujoco>\n";
  std::ofstream(dir / "mine.xml") << mine;
  const std::string cmd = "export robots/fourbar.yaml --format mjcf --out '" + (dir / "mine.xml").string() + "'";
  const CliRun refused = run(cmd);
  EXPECT_EQ(refused.code, 2);
  EXPECT_TRUE(contains(refused.err, "mine.xml")) << refused.err;
  EXPECT_TRUE(contains(refused.err, "not generated by loopdyn")) << refused.err;
  EXPECT_EQ(slurp(dir / "mine.xml"), mine);
  EXPECT_EQ(run(cmd + " --force").code, 0);
  EXPECT_TRUE(contains(slurp(dir / "mine.xml"), "Generated by loopdyn"));
}

TEST(CliExport, BadFormatMissingOutAndBadValuesAreInputErrors) {
  const std::string out = (temp_dir() / "x.xml").string();
  const CliRun format = run("export robots/fourbar.yaml --format urdf --out '" + out + "'");
  EXPECT_EQ(format.code, 2);
  EXPECT_TRUE(contains(format.err, "'urdf' is not a format; use mjcf")) << format.err;
  const CliRun no_format = run("export robots/fourbar.yaml --out '" + out + "'");
  EXPECT_EQ(no_format.code, 2);
  EXPECT_TRUE(contains(no_format.err, "--format")) << no_format.err;
  const CliRun no_out = run("export robots/fourbar.yaml --format mjcf");
  EXPECT_EQ(no_out.code, 2);
  EXPECT_TRUE(contains(no_out.err, "--out")) << no_out.err;
  const CliRun step = run("export robots/fourbar.yaml --format mjcf --out '" + out + "' --timestep -1");
  EXPECT_EQ(step.code, 2);
  EXPECT_TRUE(contains(step.err, "--timestep")) << step.err;
  const CliRun integrator = run("export robots/fourbar.yaml --format mjcf --out '" + out + "' --integrator Verlet");
  EXPECT_EQ(integrator.code, 2);
  EXPECT_TRUE(contains(integrator.err, "'Verlet' is not a MuJoCo integrator")) << integrator.err;
  const CliRun missing = run("export robots/none.yaml --format mjcf --out '" + out + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
