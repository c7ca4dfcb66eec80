// The emitted Octave text of every program, read independently of the emitter by
// tests/support/octave_reader.hpp (nothing from src/codegen except the public emit_octave /
// evaluate), interpreted and compared with codegen::evaluate; the comparison is shown to see a
// changed operator. The Structured Text: st_text_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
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
