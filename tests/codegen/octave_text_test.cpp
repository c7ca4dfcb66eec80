// The emitted Octave text of every program, read independently of the emitter by
// tests/support/octave_reader.hpp (nothing from src/codegen except the public emit_octave /
// evaluate), interpreted and compared with codegen::evaluate; the comparison is shown to see a
// changed operator. The Structured Text: st_text_test.cpp.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "codegen/emitted_text.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "support/octave_reader.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

// ---------------------------------------------------------------------------------------------
// Per-robot tests

TEST_P(EmittedText, OctaveInterpreterMatchesEvaluate) {
  expect_interpreter_matches_evaluate(codegen::emit_octave, read_octave, 20240612, "Octave",
                                      "octave_worst_relative_error");
}

// The emitted files run in GNU Octave itself (octave-cli, Debian 'octave'; scripts/test.sh installs it
// and sets LOOPDYN_REQUIRE_OCTAVE=1, elsewhere the test is skipped without it): every program of the
// robot at 5 random input sets in one Octave session, each output printed with 17 digits and compared
// with codegen::evaluate (which the C and library tests compare with the library's dynamics).
TEST_P(EmittedText, RunsInOctaveAndMatchesEvaluate) {
  if (std::system("command -v octave-cli >/dev/null 2>&1") != 0) {
    if (std::getenv("LOOPDYN_REQUIRE_OCTAVE") != nullptr) FAIL() << "octave-cli not found (Debian package octave)";
    GTEST_SKIP() << "octave-cli not found (Debian package octave)";
  }
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("loopdyn_octave_{}_{}", ::getpid(), robot_id(GetParam()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const codegen::GeneratedCode& g = generated(GetParam());
  const codegen::EmitOptions o = options_for(GetParam(), false);
  std::mt19937_64 rng(20261218);
  struct Call {
    const codegen::Program* p;
    std::vector<std::vector<double>> ref;
  };
  std::vector<Call> calls;
  std::string script = "format long;\n";
  auto literal = [](const std::vector<double>& v, const codegen::ArraySpec& a) {
    std::string s = "reshape([";
    for (size_t k = 0; k < v.size(); ++k) s += fmt::format("{}{:.17g}", k ? ", " : "", v[k]);
    return s + fmt::format("], {}, {}).'", a.cols, a.rows);  // row-major values, as evaluate flattens
  };
  for (const codegen::Program& p : g.programs) {
    const std::string name = o.id + "_" + p.function;
    std::ofstream(dir / (name + ".m")) << codegen::emit_octave(p, o);
    for (int done = 0, tries = 0; done < 5 && tries < 100; ++tries) {
      const auto in = random_inputs(p, model_, rng);
      auto ref = codegen::evaluate(p, in);
      if (!all_finite(ref)) continue;
      ++done;
      std::string outs, args;
      for (size_t k = 0; k < p.outputs.size(); ++k) outs += fmt::format("{}o{}", k ? ", " : "", k);
      for (size_t k = 0; k < in.size(); ++k) args += (k ? ", " : "") + literal(in[k], p.inputs[k]);
      // an error or a warning of the call is printed on stdout as a line of its own (what Octave
      // itself prints on stderr differs between its versions, so it is not looked at)
      script += fmt::format("lastwarn('');\ntry\n  [{}] = {}({});\ncatch e\n  printf('ERROR {} %s\\n', e.message);\n"
                            "  exit(0);\nend\n",
                            outs, name, args, name);
      script += fmt::format("if ~isempty(lastwarn())\n  printf('WARNING {} %s\\n', lastwarn());\nend\n", name);
      for (size_t k = 0; k < p.outputs.size(); ++k) script += fmt::format("printf('%.17g\\n', o{}.');\n", k);
      calls.push_back({&p, std::move(ref)});
    }
  }
  script += "printf('DONE\\n');\n";
  std::ofstream(dir / "run_all.m") << script;
  const fs::path out = dir / "out.txt", err = dir / "err.txt";
  const std::string cmd =
      fmt::format("cd '{}' && octave-cli --no-gui --quiet --no-window-system --no-init-file run_all.m >'{}' 2>'{}'",
                  dir.string(), out.string(), err.string());
  // the verdict is the script's own output: every value, no ERROR or WARNING line, DONE at the end.
  // Octave's exit code and stderr are not (Octave 7.3 of Debian 12 prints "error: ignoring const
  // execution_exception& while preparing to exit" at every exit; other versions print other lines)
  (void)std::system(cmd.c_str());
  std::vector<std::string> printed = lines(slurp(out));
  ASSERT_FALSE(printed.empty()) << "Octave printed nothing; its stderr:\n" << slurp(err);
  for (const std::string& line : printed)
    EXPECT_TRUE(line.rfind("ERROR ", 0) != 0 && line.rfind("WARNING ", 0) != 0) << line;
  ASSERT_EQ(printed.back(), "DONE") << "the script did not run to its end; Octave's stderr:\n" << slurp(err);
  printed.pop_back();
  std::string values;
  for (const std::string& line : printed) values += line + "\n";
  std::istringstream text(values);
  double worst = 0;
  for (const Call& c : calls)
    for (size_t k = 0; k < c.ref.size(); ++k)
      for (size_t i = 0; i < c.ref[k].size(); ++i) {
        std::string word;
        ASSERT_TRUE(text >> word) << "Octave printed fewer values than expected; output:\n" << slurp(out);
        const double got = std::strtod(word.c_str(), nullptr), want = c.ref[k][i];
        const double e = std::abs(got - want) / std::max(1.0, std::abs(want));
        worst = std::max(worst, e);
        EXPECT_LE(e, kTol) << c.p->function << " " << c.p->outputs[k].name << "[" << i << "]: Octave " << word
                           << ", evaluate " << want;
      }
  std::string extra;
  EXPECT_FALSE(text >> extra) << "Octave printed more values than expected: " << extra;
  std::cout << fmt::format("[ worst    ] {} Octave (octave-cli) vs evaluate: {:.3g} over {} calls\n",
                           robot_id(GetParam()), worst, calls.size());
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Robots, EmittedText, testing::ValuesIn(robot_files()), param_name);

// ---------------------------------------------------------------------------------------------
// The interpreter's precedence on handwritten text, and a changed operator

TEST(OctaveTextInterpreters, StandardPrecedence) {
  const std::string m = R"(function [y] = t_prec(a)
  y = zeros(2, 3);
  t1 = -a(1) * a(2) - -2.0;
  y(1, 1) = a(1) + a(2) * 3.0 - 4.0 / a(2);
  y(1, 2) = t1;
  y(1, 3) = a(1) - a(2) - 1.0;
  y(2, 1) = 8.0 / a(2) / 2.0;
  y(2, 2) = atan2(a(1), a(2)) + sign(a(2)) * 1.5e-1;
  y(2, 3) = -(a(1) + a(2)) * 2.0;
end
)";
  // y(2, 2): atan2 and sign (outside the ST subset)
  const auto y22 = [](double a1, double a2) { return std::atan2(a1, a2) + (a2 > 0 ? 1.0 : -1.0) * 0.15; };
  expect_standard_precedence(m, read_octave, y22, "Octave");
}

TEST(OctaveTextInterpreters, InterpretersSeeAChangedOperator) {
  // The comparison with evaluate is not vacuous: one '+' turned into '-' (still valid text) is seen.
  expect_a_changed_operator_seen(codegen::emit_octave, read_octave,
                                 [](const std::string& text) { return text.find("zeros("); });
}

}  // namespace
}  // namespace loopdyn::test
