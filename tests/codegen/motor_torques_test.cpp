// codegen --motor-torques (CodegenOptions::motor_torques, issue 21 item 2): the generated
// feedforward outputs the motor torques tau_m = G^-T tau1 of coupled drive trains. Independent
// check: the library's closed-chain inverse dynamics (with the drives' rotor inertias and friction)
// times the inverse transpose of motor_matrix, against every emitted language: the program
// evaluated, the Structured Text and the Octave text run by the test readers, the PLCopen body,
// and the C code compiled here by the C compiler of the build.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "codegen/library_check.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/drive_train.hpp"
#include "support/octave_reader.hpp"
#include "support/st_reader.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFixture = "tests/data/codegen/plc_coupled.yaml";

/// The C feedforward compiled with a main that reads q, qd, qdd, xb from stdin and prints tau_m.
fs::path compile_c(const codegen::Program& p, const codegen::EmitOptions& o, const fs::path& dir) {
  std::ofstream(dir / "mt_feedforward.h") << codegen::emit_c_header(p, o);
  std::ofstream(dir / "mt_feedforward.c") << codegen::emit_c_source(p, o);
  std::string main = "#include <stdio.h>\n#include \"mt_feedforward.h\"\nint main(void) {\n";
  int total = 0;
  for (const codegen::ArraySpec& a : p.inputs) {
    main += fmt::format("  double {}[{}];\n", a.name, a.size());
    total += a.size();
  }
  main += fmt::format("  double out[{}];\n  int i;\n", p.outputs[0].size());
  for (const codegen::ArraySpec& a : p.inputs)
    main += fmt::format("  for (i = 0; i < {}; ++i) if (scanf(\"%lf\", &{}[i]) != 1) return 9;\n", a.size(), a.name);
  std::string args;
  for (const codegen::ArraySpec& a : p.inputs) args += a.name + ", ";
  main += fmt::format("  if ({}_feedforward({}out) != 0) return 8;\n", o.id, args);
  main +=
      fmt::format("  for (i = 0; i < {}; ++i) printf(\"%.17g\\n\", out[i]);\n  return 0;\n}}\n", p.outputs[0].size());
  (void)total;
  std::ofstream(dir / "main.c") << main;
  const fs::path exe = dir / "mt";
  const std::string cmd =
      fmt::format("'{}' -std=c99 -O1 -o '{}' '{}' '{}' -lm 2>'{}'", LOOPDYN_TEST_CC, exe.string(),
                  (dir / "main.c").string(), (dir / "mt_feedforward.c").string(), (dir / "cc.err").string());
  EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(dir / "cc.err");
  return exe;
}

std::vector<double> run_c(const fs::path& exe, const std::vector<std::vector<double>>& in, const fs::path& dir) {
  {
    std::ofstream f(dir / "in.txt");
    for (const auto& a : in)
      for (double x : a) f << fmt::format("{:.17g}\n", x);
  }
  const std::string cmd =
      fmt::format("'{}' <'{}' >'{}'", exe.string(), (dir / "in.txt").string(), (dir / "out.txt").string());
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::vector<double> out;
  std::istringstream s(slurp(dir / "out.txt"));
  for (double x; s >> x;) out.push_back(x);
  return out;
}

TEST(MotorTorques, EveryLanguageEqualsTheLibraryOnCoupledDrives) {
  const Model model = load_model(source_path(kFixture));
  ASSERT_TRUE(has_motor_side(model));
  const Eigen::MatrixXd G = motor_matrix(model);
  ASSERT_NE(G(2, 1), 0.0) << "the fixture's q3 motor is coupled to q2";
  const Eigen::MatrixXd GinvT = G.inverse().transpose();
  codegen::CodegenOptions opt;
  opt.motor_torques = true;
  const codegen::GeneratedCode g = codegen::generate_code(model, opt);
  const codegen::Program& ff = g.program("feedforward");
  ASSERT_EQ(ff.outputs.size(), 1u);
  EXPECT_EQ(ff.outputs[0].name, "tau_m");
  codegen::EmitOptions o;
  o.id = "mt";
  Problems pst, poct;
  const std::string st = codegen::emit_st_types({ff}, o) + codegen::emit_st(ff, o);
  const Code st_code = check_st(st, ff, o, pst);
  ASSERT_TRUE(pst.empty()) << pst.str();
  const Code oct_code = read_octave(codegen::emit_octave(ff, o), ff, o, poct);
  ASSERT_TRUE(poct.empty()) << poct.str();
  // the PLCopen block's body is the ST block's body
  const std::string xml = codegen::emit_plcopen({ff}, {}, {}, o, "2026-01-01T00:00:00");
  const size_t c0 = xml.find("<![CDATA[\n") + 10, c1 = xml.find("]]>");
  const size_t b0 = st.rfind("END_VAR\n") + 8, b1 = st.find("END_FUNCTION_BLOCK");
  EXPECT_EQ(xml.substr(c0, c1 - c0), st.substr(b0, b1 - b0));
  EXPECT_NE(xml.find("<variable name=\"tau_m\">"), std::string::npos);
  const fs::path dir = process_temp_dir("motor_torques");
  const fs::path exe = compile_c(ff, o, dir);

  const ParameterSet standard = standard_parameters(model);
  std::mt19937_64 rng(21);
  double worst = 0;
  int states = 0;
  for (int k = 0; k < 40; ++k) {
    const std::vector<double> q1 = sample_q1(model, rng), qd1 = uniform(3, 1.5, rng), qdd1 = uniform(3, 3.0, rng);
    const ClosedState s = closed_state(model, q1, qd1, qdd1, KinematicsMethod::TE);
    const Eigen::VectorXd tau = inverse_dynamics(model, standard.values, s, qd1, qdd1);
    const Eigen::VectorXd tau_m = GinvT * tau;
    const std::vector<std::vector<double>> in = {q1, qd1, qdd1, g.base_values};
    // tau_m relative to its largest entry (an entry may pass through 0)
    const double floor = 1e-3 * tau_m.cwiseAbs().maxCoeff();
    worst = std::max(worst, rel_err(codegen::evaluate(ff, in)[0], tau_m, floor));
    worst = std::max(worst, rel_err(run(st_code, ff, in)[0], tau_m, floor));
    worst = std::max(worst, rel_err(run(oct_code, ff, in)[0], tau_m, floor));
    if (k < 5) worst = std::max(worst, rel_err(run_c(exe, in, dir), tau_m, floor));  // a process each: 5 states
    ++states;
  }
  EXPECT_EQ(states, 40);
  EXPECT_LT(worst, 1e-10);
}

// Without a drive on every active coordinate there are no motor torques: an input error naming
// the coordinates.
TEST(MotorTorques, RefusedWithoutADriveOnEveryCoordinate) {
  const Model model = load_model(source_path("robots/kr700pa.yaml"));
  codegen::CodegenOptions opt;
  opt.motor_torques = true;
  try {
    (void)codegen::generate_code(model, opt);
    FAIL() << "generated motor torques without drives";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q1, q2, q3, q4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drives:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace loopdyn::test
