// The emitted IEC 61131-3 Structured Text of every program, checked as text, independently of
// the emitter by the checker and reader of tests/support/st_reader.hpp (nothing from src/codegen
// except the public emit_st / evaluate):
//   1. the ST conforms to IEC 61131-3 (3rd edition), in LREAL and in REAL;
//   2. the LREAL ST body, interpreted, matches codegen::evaluate;
//   3. the checker fails (naming the line) on modified copies of a real emitted text.
// The Octave text: octave_text_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "codegen/emitted_text.hpp"
#include "codegen/library_check.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "support/st_reader.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

using codegen::ArraySpec;
using codegen::EmitOptions;
using codegen::GeneratedCode;
using codegen::Program;

/// The block as a project compiles it: its named array types (emit_st_types, <id>_types.st), then
/// the block.
std::string st_project(const Program& p, const EmitOptions& o) {
  return codegen::emit_st_types({p}, o) + codegen::emit_st(p, o);
}

// ---------------------------------------------------------------------------------------------
// Per-robot tests

TEST_P(EmittedText, StConformsToIec61131_3InLrealAndReal) {
  const GeneratedCode& g = generated(GetParam());
  ASSERT_EQ(g.programs.size(), 7u);
  for (const Program& p : g.programs)
    for (bool real32 : {false, true}) {
      const EmitOptions o = options_for(GetParam(), real32);
      const std::string text = st_project(p, o);
      Problems pr;
      const Code c = check_st(text, p, o, pr);
      EXPECT_TRUE(pr.empty()) << p.function << (real32 ? " (REAL)" : " (LREAL)") << ":\n" << pr.str();
      EXPECT_GT(c.statements, 0) << p.function;
      int elements = 0;
      for (const ArraySpec& a : p.outputs) elements += a.size();
      EXPECT_GE(c.statements, elements) << p.function;
    }
}

TEST_P(EmittedText, StInterpreterMatchesEvaluate) {
  expect_interpreter_matches_evaluate(st_project, check_st, 20240611, "ST", "st_worst_relative_error");
}

INSTANTIATE_TEST_SUITE_P(Robots, EmittedText, testing::ValuesIn(robot_files()), param_name);

// ---------------------------------------------------------------------------------------------
// The interpreter's precedence on handwritten text, and a changed operator

TEST(StTextInterpreters, StandardPrecedence) {
  const std::string st = R"((* precedence *)
TYPE
  T_T_VEC2 : ARRAY[1..2] OF LREAL;
  T_T_MAT2X3 : ARRAY[1..2, 1..3] OF LREAL;
END_TYPE
FUNCTION_BLOCK FB_T_PREC
VAR_INPUT
  a : T_T_VEC2;
END_VAR
VAR_OUTPUT
  y : T_T_MAT2X3;
  VALID : BOOL;
  STATUS : INT;
END_VAR
VAR_TEMP
  t1 : LREAL;
END_VAR
  t1 := -a[1] * a[2] - -2.0;
  y[1, 1] := a[1] + a[2] * 3.0 - 4.0 / a[2];
  y[1, 2] := t1;
  y[1, 3] := a[1] - a[2] - 1.0;
  y[2, 1] := 8.0 / a[2] / 2.0;
  IF a[1] > 0.0 AND a[2] < 0.0 THEN y[2, 2] := 1.0;
  ELSIF a[1] >= 0.0 THEN y[2, 2] := 2.0 + 1.0E-1 * 3.0;
  ELSE y[2, 2] := SQRT(ABS(a[1])) + ATAN(a[2]) * COS(a[1]) - SIN(a[2]);
  END_IF;
  y[2, 3] := -(a[1] + a[2]) * 2.0;
  STATUS := 0;
  VALID := TRUE;
END_FUNCTION_BLOCK
)";
  // y[2, 2]: the IF
  const auto y22 = [](double a1, double a2) {
    return (a1 > 0 && a2 < 0) ? 1.0
           : a1 >= 0          ? 2.0 + 0.1 * 3.0
                              : std::sqrt(std::fabs(a1)) + std::atan(a2) * std::cos(a1) - std::sin(a2);
  };
  expect_standard_precedence(st, check_st, y22, "ST");
}

/// Where the body starts (after the last END_VAR line).
size_t body_start(const std::string& text) {
  const size_t at = text.rfind("END_VAR\n");
  EXPECT_NE(at, std::string::npos);
  return at + 8;
}

TEST(StTextInterpreters, InterpretersSeeAChangedOperator) {
  // The comparison with evaluate is not vacuous: one '+' turned into '-' (still valid text) is seen.
  expect_a_changed_operator_seen(st_project, check_st, body_start);
}

// ---------------------------------------------------------------------------------------------
// The checker fails, naming the line, on modified copies of a real emitted text

/// text.find(what, from), throwing (a test failure) when it is not there.
size_t find(const std::string& text, const std::string& what, size_t from = 0) {
  const size_t at = text.find(what, from);
  if (at == std::string::npos) throw std::runtime_error("test bug: '" + what + "' not in the emitted text");
  return at;
}

/// The first real literal of the body not followed by an exponent ("4.5", "0.5", ...).
size_t first_body_literal(const std::string& text, size_t* length) {
  for (size_t i = body_start(text); i + 2 < text.size(); ++i) {
    if (!is_digit(text[i]) || (i > 0 && (is_letter(text[i - 1]) || is_digit(text[i - 1]) || text[i - 1] == '.')))
      continue;
    size_t j = i;
    while (is_digit(text[j])) ++j;
    if (text[j] != '.' || !is_digit(text[j + 1])) continue;
    ++j;
    while (is_digit(text[j])) ++j;
    if (text[j] == 'E' || text[j] == 'e') continue;
    *length = j - i;
    return i;
  }
  ADD_FAILURE() << "no real literal in the body";
  return std::string::npos;
}

class StCheckerFails : public testing::Test {
 protected:
  static constexpr const char* kRobot = "robots/kr700pa.yaml";
  void SetUp() override {
    p_ = &generated(kRobot).program("feedforward");
    o_ = options_for(kRobot, false);
    text_ = st_project(*p_, o_);
    Problems pr;
    check_st(text_, *p_, o_, pr);
    ASSERT_TRUE(pr.empty()) << "the unmodified text must pass:\n" << pr.str();
  }
  /// text_ with [pos, pos + len) replaced; the line of pos.
  std::pair<std::string, int> edit(size_t pos, size_t len, const std::string& with) const {
    EXPECT_NE(pos, std::string::npos);
    std::string t = text_;
    t.replace(pos, len, with);
    return {t, line_at(text_, pos)};
  }
  /// Checks `text` and expects a problem on `line` mentioning `part`.
  void expect_problem(const std::string& text, int line, const std::string& part, const Program* p = nullptr,
                      const EmitOptions* o = nullptr) const {
    Problems pr;
    check_st(text, p ? *p : *p_, o ? *o : o_, pr);
    EXPECT_FALSE(pr.empty()) << "the checker accepted a modified text (expected '" << part << "' on line " << line
                             << ")";
    EXPECT_TRUE(pr.has(line, part)) << "expected a problem on line " << line << " mentioning '" << part << "', got:\n"
                                    << pr.str();
  }
  const Program* p_ = nullptr;
  EmitOptions o_;
  std::string text_;
};

TEST_F(StCheckerFails, OnAtan2) {
  const auto [t, line] = edit(find(text_, "SIN(", body_start(text_)), 4, "ATAN2(");
  expect_problem(t, line, "'ATAN2' is not a standard function");
}

TEST_F(StCheckerFails, OnATemporaryMissingFromVarTemp) {
  const size_t temp = find(text_, "VAR_TEMP");
  const std::string t = edit(find(text_, " t5,", temp), 4, "").first;
  const int use = line_at(text_, find(text_, "\n  t5 := ", body_start(text_)) + 1);
  expect_problem(t, use, "undeclared identifier 't5'");
}

TEST_F(StCheckerFails, OnAWrongArrayDimension) {
  const std::string decl = "T_KR700PA_VEC4 : ARRAY[1..4]";
  const auto [t, line] = edit(find(text_, decl), decl.size(), "T_KR700PA_VEC4 : ARRAY[1..3]");
  expect_problem(t, line_at(text_, find(text_, "q : T_KR700PA_VEC4")),
                 "declared ARRAY[1..3], the program's array is 4 x 1: expected ARRAY[1..4]");
  // and every use of q[4] is now out of range
  const int use = line_at(text_, find(text_, "q[4]", body_start(text_)));
  expect_problem(t, use, "index 4 of 'q' out of range [1..3]");
}

TEST_F(StCheckerFails, OnAMalformedRealLiteral) {
  size_t len = 0;
  const size_t at = first_body_literal(text_, &len);
  const std::string lit = text_.substr(at, len);
  for (const std::string& bad :
       {lit + "E", lit + "E+", std::string("1e-05"), std::string(".5"), lit.substr(0, lit.find('.') + 1)}) {
    SCOPED_TRACE(lit + " -> " + bad);
    const auto [t, line] = edit(at, len, bad);
    expect_problem(t, line, "malformed real literal '" + bad + "'");
  }
}

TEST_F(StCheckerFails, OnAnIntegerLiteralOutsideAnIndex) {
  size_t len = 0;
  const size_t at = first_body_literal(text_, &len);
  const std::string lit = text_.substr(at, len);
  const auto [t, line] = edit(at, len, lit.substr(0, lit.find('.')));
  expect_problem(t, line, "integer literal " + lit.substr(0, lit.find('.')) + " outside an array index");
}

TEST_F(StCheckerFails, OnAnIndexOutOfRange) {
  const auto [t, line] = edit(find(text_, "qd[1]", body_start(text_)), 5, "qd[5]");
  expect_problem(t, line, "index 5 of 'qd' out of range [1..4]");
  const auto [t0, line0] = edit(find(text_, "qd[1]", body_start(text_)), 5, "qd[0]");
  expect_problem(t0, line0, "index 0 of 'qd' out of range [1..4]");
  const auto [t2, line2] = edit(find(text_, "qd[1]", body_start(text_)), 5, "qd[1, 1]");
  expect_problem(t2, line2, "'qd' needs 1 indices, 2 given");
  const auto [t3, line3] = edit(find(text_, "qd[1]", body_start(text_)), 5, "qd[1.0]");
  expect_problem(t3, line3, "index of 'qd' is not an integer literal");
}

TEST_F(StCheckerFails, OnBadIdentifiersAndKeywords) {
  const size_t temp = find(text_, "VAR_TEMP\n") + 9;
  const int line = line_at(text_, temp);
  expect_problem(edit(temp, 0, "  bad__name : LREAL;\n").first, line, "contains \"__\"");
  expect_problem(edit(temp, 0, "  trailing_ : LREAL;\n").first, line, "ends with '_'");
  expect_problem(edit(temp, 0, "  _ok1, 9lives : LREAL;\n").first, line,
                 "'9lives' is neither a number nor an identifier");
  expect_problem(edit(temp, 0, "  TIME : LREAL;\n").first, line, "'TIME' is a keyword");
  expect_problem(edit(temp, 0, "  Sin : LREAL;\n").first, line, "'Sin' shadows a standard function");
  expect_problem(edit(temp, 0, "  T5 : LREAL;\n").first, line_at(text_, find(text_, " t5,", temp)) + 1,
                 "'t5' declared twice (identifiers are case-insensitive");
  expect_problem(edit(temp, 0, "  unused : LREAL;\n").first, line, "'unused' is declared but never assigned");
}

TEST_F(StCheckerFails, OnAssignmentRules) {
  const size_t end = find(text_, "END_FUNCTION_BLOCK");
  const int end_line = line_at(text_, end);
  expect_problem(edit(end, 0, "  q[1] := 0.0;\n").first, end_line, "input 'q' is assigned");
  expect_problem(edit(end, 0, "  tau[1] := 1.0;\n").first, end_line, "'tau' assigned twice");
  expect_problem(edit(end, 0, "  t1 := 0.0;\n").first, end_line, "'t1' assigned twice");
  // an output element never assigned
  std::string no_tau4 = text_;  // without its value and its initial 0.0
  for (size_t at; (at = no_tau4.find("\n  tau[4] := ")) != std::string::npos;)
    no_tau4.erase(at + 1, no_tau4.find('\n', at + 1) - at);
  expect_problem(no_tau4, line_at(text_, find(text_, "tau : T_KR700PA_VEC4")),
                 "output element tau[4] (row-major index) is never assigned");
  // a temporary read before it is assigned
  const size_t first = body_start(text_);
  const auto [t, line] = edit(first, 0, "  tx := t1;\n");
  const size_t temp = find(t, "VAR_TEMP\n") + 9;
  std::string t2 = t;
  t2.insert(temp, "  tx : LREAL;\n");
  expect_problem(t2, line + 1, "temporary 't1' is read before it is assigned");
}

TEST_F(StCheckerFails, OnStructure) {
  // nested comment opener, unterminated comment
  expect_problem(edit(0, 3, "(* (* ").first, 1, "'(*' inside a comment");
  expect_problem(text_ + "(* open\n", line_at(text_, text_.size()), "unterminated comment");
  // name of the block
  const size_t fb = find(text_, "FB_KR700PA_FEEDFORWARD");
  expect_problem(edit(fb, 22, "FB_kr700pa_FEEDFORWARD").first, line_at(text_, fb),
                 "function block named 'FB_kr700pa_FEEDFORWARD', expected 'FB_KR700PA_FEEDFORWARD'");
  // missing END_VAR
  const size_t ev = find(text_, "END_VAR\nVAR_OUTPUT");
  expect_problem(edit(ev, 8, "").first, line_at(text_, ev), "missing END_VAR");
  // missing ';'
  const size_t semi = find(text_, ";\n", body_start(text_));
  expect_problem(edit(semi, 1, "").first, line_at(text_, semi) + 1, "';' missing at the end of the statement");
  // non-standard operator characters, VAR sections in the wrong order
  expect_problem(edit(semi, 0, " # 2.0").first, line_at(text_, semi), "unexpected character '#'");
  const size_t in = find(text_, "VAR_INPUT");
  expect_problem(edit(in, 9, "VAR_IN_OUT").first, line_at(text_, in), "VAR_IN_OUT section not expected");
  // an anonymous ARRAY in the interface (a caller's named type does not match it), a type used
  // before (or without) its declaration
  const size_t q = find(text_, "q : T_KR700PA_VEC4");
  expect_problem(edit(q, 18, "q : ARRAY[1..4] OF LREAL").first, line_at(text_, q),
                 "anonymous ARRAY type in the interface");
  const std::string fb_only = codegen::emit_st(*p_, o_);
  expect_problem(fb_only, line_at(fb_only, find(fb_only, "q : T_KR700PA_VEC4")),
                 "type 'T_KR700PA_VEC4' is not declared before its use");
}

// A one-element array is a scalar (IEC 61131-3 code indexes no ARRAY[1..1]); the one-coordinate
// lifting four-bar's q, qd, qdd and tau.
TEST(StScalars, OneElementArraysAreScalars) {
  const std::string robot = "robots/lifting_fourbar.yaml";
  const Program& p = generated(robot).program("feedforward");
  const EmitOptions o = options_for(robot, false);
  const std::string text = st_project(p, o);
  EXPECT_EQ(text.find("ARRAY[1..1]"), std::string::npos) << text;
  EXPECT_NE(text.find("  q : LREAL;"), std::string::npos) << text;
  EXPECT_EQ(text.find("q[1]", text.find("FUNCTION_BLOCK")), std::string::npos);  // (the comments may name it)
  Problems pr;
  check_st(text, p, o, pr);
  EXPECT_TRUE(pr.empty()) << pr.str();
}

TEST_F(StCheckerFails, OnLrealInRealText) {
  const EmitOptions o32 = options_for(kRobot, true);
  const std::string t32 = st_project(*p_, o32);
  Problems ok;
  check_st(t32, *p_, o32, ok);
  ASSERT_TRUE(ok.empty()) << ok.str();
  const size_t at = find(t32, "OF REAL;");
  std::string t = t32;
  t.replace(at, 8, "OF LREAL;");
  expect_problem(t, line_at(t32, at), "element type LREAL, expected REAL", p_, &o32);
  // and the LREAL text checked as REAL fails on every declaration
  expect_problem(text_, line_at(text_, find(text_, "T_KR700PA_VEC4 : ARRAY")), "element type LREAL, expected REAL", p_,
                 &o32);
}

// ---------------------------------------------------------------------------------------------
// The status outputs (codegen::Status), run as a PLC runs a block: one instance whose memory
// persists between calls, zero-initialised, ENO TRUE on entry

class StStatus : public testing::Test {
 protected:
  void SetUp() override {
    m_ = load_model(source_path("tests/data/mpl800_dc_domain.yaml"));
    g_ = codegen::generate_code(m_);
    p_ = &g_.program("feedforward");
    o_.id = "mpl800dc";
    text_ = st_project(*p_, o_);
    Problems pr;
    code_ = check_st(text_, *p_, o_, pr);
    ASSERT_TRUE(pr.empty()) << pr.str();
    for (bool real32 : {true}) {  // the REAL text conforms too
      codegen::EmitOptions o = o_;
      o.real32 = real32;
      Problems pr32;
      check_st(st_project(*p_, o), *p_, o, pr32);
      EXPECT_TRUE(pr32.empty()) << pr32.str();
    }
    xb_ = g_.base_values;
    q_.assign(m_.q_ref.begin(), m_.q_ref.begin() + m_.n_active);
  }
  std::vector<std::vector<double>> inputs(double q2, double qd1 = 0.3) const {
    std::vector<double> q = q_;
    q[1] = q2;
    return {q, {qd1, -0.2, 0.1, 0.25}, {0.5, 0.4, -0.3, 0.2}, xb_};
  }
  Model m_;
  codegen::GeneratedCode g_;
  const Program* p_ = nullptr;
  EmitOptions o_;
  std::string text_;
  Code code_;
  std::vector<double> xb_, q_;
};

TEST_F(StStatus, BlockStatusEqualsTheCheckedInterpreter) {
  std::vector<double> memory;  // one instance for all calls
  int seen[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k <= 100; ++k) {
    const double q2 = -0.7 + 0.0096 * k;
    for (double qd1 : {0.3, std::numeric_limits<double>::quiet_NaN(), 1e200}) {
      const auto in = inputs(q2, qd1);
      const BlockResult b = run_block(code_, *p_, in, &memory);
      const codegen::CheckedResult r = codegen::evaluate_checked(*p_, in);
      ASSERT_EQ(b.status, static_cast<int>(r.status)) << "q2 = " << q2 << ", qd1 = " << qd1;
      EXPECT_EQ(b.valid, r.status == codegen::Status::Valid);
      EXPECT_EQ(b.eno, b.valid);
      if (b.valid) EXPECT_LT(rel_err(b.outputs[0], r.outputs[0]), 1e-12);
      else EXPECT_EQ(b.outputs[0], std::vector<double>(4, 0.0)) << "status " << b.status;
      ++seen[b.status];
    }
  }
  for (int st : {0, 1, 2, 4}) EXPECT_GT(seen[st], 0) << "status " << st << " never seen";
}

TEST_F(StStatus, AnInvalidCallAfterAValidOneClearsTheOutputs) {
  std::vector<double> memory;
  const BlockResult ok = run_block(code_, *p_, inputs(0.0), &memory);
  ASSERT_TRUE(ok.valid);
  EXPECT_NE(ok.outputs[0], std::vector<double>(4, 0.0));
  const BlockResult bad = run_block(code_, *p_, inputs(-0.7), &memory);  // the loop cannot close
  EXPECT_FALSE(bad.valid);
  EXPECT_FALSE(bad.eno);
  EXPECT_EQ(bad.status, static_cast<int>(codegen::Status::NoClosure));
  EXPECT_EQ(bad.outputs[0], std::vector<double>(4, 0.0));
  const BlockResult again = run_block(code_, *p_, inputs(0.0), &memory);
  EXPECT_TRUE(again.valid);
  EXPECT_EQ(again.status, 0);
  EXPECT_EQ(again.outputs[0], ok.outputs[0]);
}

TEST_F(StStatus, CheckerFailsOnBrokenStatusHandling) {
  const auto problems = [&](const std::string& t) {
    Problems pr;
    check_st(t, *p_, o_, pr);
    return pr;
  };
  // a RETURN before the outputs are set to 0.0
  std::string t = text_;
  const size_t zero = find(t, "  tau[2] := 0.0;\n");
  t.erase(zero, 16);
  const Problems a = problems(t);
  EXPECT_FALSE(a.empty());
  EXPECT_NE(a.str().find("output tau[2] (row-major index) is not set at this RETURN"), std::string::npos) << a.str();
  // STATUS not set before a RETURN
  t = text_;
  const size_t st = find(t, "    STATUS := 2;\n");
  t.erase(st, 17);
  EXPECT_NE(problems(t).str().find("VALID or STATUS is not set at this RETURN"), std::string::npos);
  // a statement after RETURN, the status outputs missing or mistyped
  t = text_;
  const size_t ret = find(t, "    RETURN;\n") + 12;
  t.insert(ret, "    STATUS := 5;\n");
  EXPECT_TRUE(problems(t).has(line_at(text_, ret), "statement after RETURN")) << problems(t).str();
  t = text_;
  t.replace(find(t, "VALID : BOOL"), 12, "VALID : INT");
  EXPECT_NE(problems(t).str().find("VALID has type INT, expected BOOL"), std::string::npos) << problems(t).str();
  t = text_;
  const size_t decl = find(t, "  STATUS : INT;");
  t.erase(decl, t.find('\n', decl) + 1 - decl);
  EXPECT_NE(problems(t).str().find("the outputs must end with VALID : BOOL and STATUS : INT"), std::string::npos);
}

TEST(StCheckerFailsOnIf, WhenABranchIsMissing) {
  // the four-bar's passive kinematics has ATAN quadrant IFs (atan2 is not standard)
  const std::string robot = "robots/fourbar.yaml";
  const Program& p = generated(robot).program("passive");
  const EmitOptions o = options_for(robot, false);
  const std::string text = st_project(p, o);
  Problems ok;
  check_st(text, p, o, ok);
  ASSERT_TRUE(ok.empty()) << ok.str();
  const size_t if_at = text.rfind("\n  IF ", find(text, ":= ATAN(")) + 1;  // the first quadrant IF
  const size_t else_at = find(text, "\n  ELSE ", if_at) + 1;
  const size_t eol = find(text, "\n", else_at) + 1;
  std::string t = text;
  t.erase(else_at, eol - else_at);
  Problems pr;
  check_st(t, p, o, pr);
  EXPECT_TRUE(pr.has(line_at(text, if_at), "IF without ELSE assigns variables on some paths only")) << pr.str();
  // a branch that assigns another temporary
  const size_t elsif = find(text, "\n  ELSIF ", if_at) + 1;
  const size_t assign = find(text, ":= ", elsif);
  const size_t name = text.rfind(" t", assign - 2) + 1;
  std::string t2 = text;
  t2.replace(name, assign - 1 - name, "t1");
  Problems pr2;
  check_st(t2, p, o, pr2);
  EXPECT_TRUE(pr2.has(line_at(text, elsif), "'t1' assigned twice")) << pr2.str();
  EXPECT_TRUE(pr2.has(line_at(text, if_at), "the branches of this IF assign different variables")) << pr2.str();
  // a condition that is not boolean, an empty branch
  std::string t3 = text;
  const size_t gt = find(t3, " > 0.0 THEN", if_at);
  t3.replace(gt, 6, " + 0.0");
  Problems pr3;
  check_st(t3, p, o, pr3);
  EXPECT_TRUE(pr3.has(line_at(text, if_at), "the condition is not a boolean expression")) << pr3.str();
}

}  // namespace
}  // namespace loopdyn::test

namespace loopdyn::test {
namespace {

// ID_xb.st (emit_st_constant_array): the global variable list inside a CONFIGURATION's RESOURCE
// (a top-level VAR_GLOBAL is no POU and no configuration: MatIEC rejects it), of the named type
// T_<ID>_XB of emit_st_types; one value a scalar.
TEST(StConstantArray, GlobalInsideAResourceOfTheNamedType) {
  codegen::EmitOptions o;
  o.id = "kr";
  const std::string st = codegen::emit_st_constant_array("xb", {1.5, -2.25, 3.0}, {"ZZR1", "MX2", "FV1"}, o);
  const size_t cfg = st.find("CONFIGURATION CFG_KR_XB"), res = st.find("RESOURCE RES_KR_XB ON PLC"),
               glob = st.find("    VAR_GLOBAL CONSTANT\n"), end_res = st.find("END_RESOURCE"),
               end_cfg = st.find("END_CONFIGURATION");
  ASSERT_NE(glob, std::string::npos) << st;
  EXPECT_LT(cfg, res);
  EXPECT_LT(res, glob);
  EXPECT_LT(glob, end_res);
  EXPECT_LT(end_res, end_cfg);
  EXPECT_EQ(st.find("\nVAR_GLOBAL"), std::string::npos) << "a top-level VAR_GLOBAL";  // (the comments name it)
  EXPECT_EQ(st.find("VAR_GLOBAL", glob + 15), std::string::npos);
  EXPECT_NE(st.find("KR_XB : T_KR_XB := ["), std::string::npos) << st;
  EXPECT_NE(st.find("PROGRAM INST_KR_XB WITH TASK_KR_XB : PRG_KR_XB;"), std::string::npos) << st;
  EXPECT_LT(st.find("END_PROGRAM"), cfg);  // the program is declared before the configuration uses it
  EXPECT_EQ(st.find("ARRAY"), std::string::npos) << "the type is T_KR_XB of kr_types.st";
  const std::string one = codegen::emit_st_constant_array("xb", {1.5}, {"ZZR1"}, o);
  EXPECT_NE(one.find("KR_XB : LREAL := 1.5"), std::string::npos) << one;
}

}  // namespace
}  // namespace loopdyn::test
