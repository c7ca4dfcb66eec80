// The emitted IEC 61131-3 Structured Text and Octave text of every program, checked as text,
// independently of the emitter: a small tokenizer/parser of our own (nothing from src/codegen
// except the public emit_st / emit_octave / evaluate) that
//   1. checks that the ST conforms to IEC 61131-3 (3rd edition), in LREAL and in REAL;
//   2. interprets the LREAL ST body and compares it with codegen::evaluate;
//   3. interprets the Octave function and compares it with codegen::evaluate;
//   4. is shown to fail (naming the line) on modified copies of a real emitted text.
//
// The readers: tests/support/st_reader.hpp and octave_reader.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/codegen/generate.hpp"
#include "support/octave_reader.hpp"
#include "support/st_reader.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

using codegen::ArraySpec;
using codegen::EmitOptions;
using codegen::GeneratedCode;
using codegen::Program;

// ---------------------------------------------------------------------------------------------
// Generated code, once per robot file for the whole binary

const GeneratedCode& generated(const std::string& rel) {
  static std::map<std::string, std::unique_ptr<GeneratedCode>> cache;
  auto it = cache.find(rel);
  if (it == cache.end())
    it = cache.emplace(rel, std::make_unique<GeneratedCode>(codegen::generate_code(source_path(rel)))).first;
  return *it->second;
}

/// "robots/kr700pa_table.yaml" -> "kr700pa_table" (a valid generated-code id).
std::string robot_id(const std::string& rel) {
  std::string s = rel.substr(rel.find_last_of('/') + 1);
  if (s.size() > 5 && s.substr(s.size() - 5) == ".yaml") s.resize(s.size() - 5);
  for (char& c : s)
    if (!is_letter(c) && !is_digit(c)) c = '_';
  return s;
}

// A banner with comment delimiters in it: the emitter must neutralise them inside its comments.
const char* const kBanner = "Banner (* with a nested opener *) and a closer *), xb[1] = 2*3\nsecond line (*";

EmitOptions options_for(const std::string& rel, bool real32) {
  EmitOptions o;
  o.id = robot_id(rel);
  o.real32 = real32;
  o.banner = kBanner;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Random inputs and comparison

std::vector<std::vector<double>> random_inputs(const Program& p, const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> in;
  for (const ArraySpec& a : p.inputs) {
    if (a.name == "q" && a.size() == m.n_active) {
      in.push_back(sample_q1(m, rng));
      continue;
    }
    in.emplace_back(static_cast<size_t>(a.size()));
    for (double& x : in.back()) x = u(rng);
  }
  return in;
}

bool all_finite(const std::vector<std::vector<double>>& v) {
  for (const auto& a : v)
    for (double x : a)
      if (!std::isfinite(x)) return false;
  return true;
}

struct Worst {
  double error = 0;
  std::string where = "-";
};

/// Compares `run(code)` with codegen::evaluate at `samples` random finite input sets; returns the
/// worst relative error |a - b| / max(1, |b|).
Worst compare_with_evaluate(const Code& code, const Program& p, const Model& m, std::mt19937_64& rng, int samples,
                            double tol, const std::string& what) {
  Worst w;
  int done = 0, tries = 0, failures = 0;
  while (done < samples && tries < 20 * samples) {
    ++tries;
    const auto in = random_inputs(p, m, rng);
    const auto ref = codegen::evaluate(p, in);
    // A random q where a loop does not close gives NaN (no rounding clamp in generated code); such
    // inputs are skipped. (There the emitted ST differs from evaluate, C and Octave: its atan2
    // emulation falls through all comparisons to ELSE t := 0.0 and gives a finite angle instead
    // of NaN. That is a matter of the emitter, not of this reader.)
    if (!all_finite(ref)) continue;
    ++done;
    const auto got = run(code, p, in);
    for (size_t o = 0; o < ref.size(); ++o)
      for (size_t k = 0; k < ref[o].size(); ++k) {
        double e = std::abs(got[o][k] - ref[o][k]) / std::max(1.0, std::abs(ref[o][k]));
        if (std::isnan(e)) e = std::numeric_limits<double>::infinity();
        if (e > w.error) {
          w.error = e;
          w.where = fmt::format("{} {}[{}]", p.function, p.outputs[o].name, k);
        }
        if (!(e <= tol) && ++failures <= 5)
          ADD_FAILURE() << what << " " << p.function << " " << p.outputs[o].name << "[" << k << "]: " << got[o][k]
                        << " vs evaluate " << ref[o][k] << " (relative error " << e << ")";
      }
  }
  EXPECT_EQ(done, samples) << what << " " << p.function << ": too few input sets where the program is finite";
  return w;
}

// Tolerance of the interpreters against codegen::evaluate. Both evaluate the same operations
// in the same order in double (the literals are printed in shortest round-trip form, so they
// parse back to the same doubles; sin/cos/sqrt/atan2 are the same libm calls), so the results
// are bitwise equal, except for one thing in ST: there is no ATAN2, and the emitter writes
// atan2(y, x) as ATAN(y / x) (+-pi by quadrant). That angle differs from std::atan2 by a few ulps
// (rounding of y / x: relative 2^-53, times the condition number of atan, at most 1; plus the
// rounding of the +-pi addition), i.e. an absolute error of ~1e-15 rad at most; it enters the
// kinematics and dynamics through sin/cos and products of factors of order 1 to 1e3 (link
// lengths, masses), which would leave the output error below ~1e-13 relative to max(1, |value|).
// 1e-12 is that bound with a margin; a real bug (a wrong operator, operand or precedence) gives
// errors of order 1 (InterpretersSeeAChangedOperator). Measured: Octave is bitwise equal; ST
// differs by at most 4.4e-16, in the passive angles only (the dynamics use the sines and cosines
// of the loop solution, not the atan2 angles, and are bitwise equal).
constexpr double kTol = 1e-12;
constexpr int kSamples = 50;

// ---------------------------------------------------------------------------------------------
// Per-robot tests

class EmittedText : public RobotFileTest {
 protected:
  void SetUp() override {
    RobotFileTest::SetUp();
    if (IsSkipped()) return;
    if (!model_.has_explicit) GTEST_SKIP() << "no explicit form: generate_code refuses it";
  }
};

TEST_P(EmittedText, StConformsToIec61131_3InLrealAndReal) {
  const GeneratedCode& g = generated(GetParam());
  ASSERT_EQ(g.programs.size(), 7u);
  for (const Program& p : g.programs)
    for (bool real32 : {false, true}) {
      const EmitOptions o = options_for(GetParam(), real32);
      const std::string text = codegen::emit_st(p, o);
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
  const GeneratedCode& g = generated(GetParam());
  std::mt19937_64 rng(20240611);
  Worst worst;
  for (const Program& p : g.programs) {
    const EmitOptions o = options_for(GetParam(), false);
    Problems pr;
    const Code c = check_st(codegen::emit_st(p, o), p, o, pr);
    ASSERT_TRUE(pr.empty()) << p.function << ":\n" << pr.str();
    const Worst w = compare_with_evaluate(c, p, model_, rng, kSamples, kTol, "ST");
    if (w.error >= worst.error) worst = w;
  }
  std::cout << fmt::format("[ worst    ] {} ST vs evaluate: {:.3g} ({})\n", robot_id(GetParam()), worst.error,
                           worst.where);
  RecordProperty("st_worst_relative_error", fmt::format("{:.3g}", worst.error));
}

TEST_P(EmittedText, OctaveInterpreterMatchesEvaluate) {
  const GeneratedCode& g = generated(GetParam());
  std::mt19937_64 rng(20240612);
  Worst worst;
  for (const Program& p : g.programs) {
    const EmitOptions o = options_for(GetParam(), false);
    Problems pr;
    const Code c = read_octave(codegen::emit_octave(p, o), p, o, pr);
    ASSERT_TRUE(pr.empty()) << p.function << ":\n" << pr.str();
    const Worst w = compare_with_evaluate(c, p, model_, rng, kSamples, kTol, "Octave");
    if (w.error >= worst.error) worst = w;
  }
  std::cout << fmt::format("[ worst    ] {} Octave vs evaluate: {:.3g} ({})\n", robot_id(GetParam()), worst.error,
                           worst.where);
  RecordProperty("octave_worst_relative_error", fmt::format("{:.3g}", worst.error));
}

INSTANTIATE_TEST_SUITE_P(Robots, EmittedText, testing::ValuesIn(robot_files()), param_name);

// ---------------------------------------------------------------------------------------------
// The interpreters' precedence on handwritten text (the emitter parenthesises every inlined
// binary subexpression, so the emitted text alone would not test it)

Program interface_only(const std::string& function, int in_rows, int out_rows, int out_cols) {
  Program p;
  p.function = function;
  p.inputs = {ArraySpec{"a", in_rows, 1, ""}};
  p.outputs = {ArraySpec{"y", out_rows, out_cols, ""}};
  return p;
}

TEST(TextInterpreters, StandardPrecedence) {
  const Program p = interface_only("prec", 2, 2, 3);
  EmitOptions o;
  o.id = "t";
  const std::string st = R"((* precedence *)
FUNCTION_BLOCK FB_T_PREC
VAR_INPUT
  a : ARRAY[1..2] OF LREAL;
END_VAR
VAR_OUTPUT
  y : ARRAY[1..2, 1..3] OF LREAL;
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
END_FUNCTION_BLOCK
)";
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
  Problems ps, pm;
  const Code cs = check_st(st, p, o, ps);
  const Code cm = read_octave(m, p, o, pm);
  ASSERT_TRUE(ps.empty()) << ps.str();
  ASSERT_TRUE(pm.empty()) << pm.str();
  for (const std::vector<double>& a : {std::vector<double>{0.7, -1.3}, std::vector<double>{-0.4, 2.5},
                                       std::vector<double>{0.2, 0.9}}) {
    const double a1 = a[0], a2 = a[1];
    const double ifv = (a1 > 0 && a2 < 0) ? 1.0
                       : a1 >= 0         ? 2.0 + 0.1 * 3.0
                                         : std::sqrt(std::fabs(a1)) + std::atan(a2) * std::cos(a1) - std::sin(a2);
    const std::vector<double> common = {a1 + a2 * 3.0 - 4.0 / a2, (-a1) * a2 + 2.0, (a1 - a2) - 1.0,
                                        (8.0 / a2) / 2.0};
    const auto ys = run(cs, p, {a})[0];
    const auto ym = run(cm, p, {a})[0];
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_DOUBLE_EQ(ys[k], common[k]) << "ST y[" << k << "]";
      EXPECT_DOUBLE_EQ(ym[k], common[k]) << "Octave y[" << k << "]";
    }
    EXPECT_DOUBLE_EQ(ys[4], ifv);
    EXPECT_DOUBLE_EQ(ym[4], std::atan2(a1, a2) + (a2 > 0 ? 1.0 : -1.0) * 0.15);
    EXPECT_DOUBLE_EQ(ys[5], -(a1 + a2) * 2.0);
    EXPECT_DOUBLE_EQ(ym[5], -(a1 + a2) * 2.0);
  }
}

int line_at_pos(const std::string& text, size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

/// max over outputs of |a - b| / max(1, |b|) between the interpreted text and evaluate at `in`.
double max_error(const Code& c, const Program& p, const std::vector<std::vector<double>>& in) {
  const auto ref = codegen::evaluate(p, in), got = run(c, p, in);
  double e = 0;
  for (size_t o = 0; o < ref.size(); ++o)
    for (size_t k = 0; k < ref[o].size(); ++k) {
      const double d = std::abs(got[o][k] - ref[o][k]) / std::max(1.0, std::abs(ref[o][k]));
      e = std::max(e, std::isnan(d) ? std::numeric_limits<double>::infinity() : d);
    }
  return e;
}

TEST(TextInterpreters, InterpretersSeeAChangedOperator) {
  // The comparison with evaluate is not vacuous: one '+' turned into '-' (still valid text) is seen.
  const std::string robot = "robots/kr700pa.yaml";
  const Program& p = generated(robot).program("feedforward");
  const EmitOptions o = options_for(robot, false);
  Model m = load_model(source_path(robot));
  std::mt19937_64 rng(7);
  const auto in = random_inputs(p, m, rng);
  for (bool octave : {false, true}) {
    SCOPED_TRACE(octave ? "Octave" : "ST");
    const std::string text = octave ? codegen::emit_octave(p, o) : codegen::emit_st(p, o);
    auto read = [&](const std::string& t) {
      Problems pr;
      Code c = octave ? read_octave(t, p, o, pr) : check_st(t, p, o, pr);
      EXPECT_TRUE(pr.empty()) << pr.str();
      return c;
    };
    EXPECT_LE(max_error(read(text), p, in), kTol);
    const size_t body = octave ? text.find("zeros(") : text.rfind("END_VAR\n");
    const size_t plus = text.find(" + ", body);
    ASSERT_NE(plus, std::string::npos);
    std::string changed = text;
    changed[plus + 1] = '-';
    EXPECT_GT(max_error(read(changed), p, in), 1e-6) << "changed line " << line_at_pos(text, plus);
  }
}

// ---------------------------------------------------------------------------------------------
// The checker fails, naming the line, on modified copies of a real emitted text

/// text.find(what, from), throwing (a test failure) when it is not there.
size_t find(const std::string& text, const std::string& what, size_t from = 0) {
  const size_t at = text.find(what, from);
  if (at == std::string::npos) throw std::runtime_error("test bug: '" + what + "' not in the emitted text");
  return at;
}

int line_at(const std::string& text, size_t pos) { return line_at_pos(text, pos); }

/// Where the body starts (after the last END_VAR line).
size_t body_start(const std::string& text) {
  const size_t at = text.rfind("END_VAR\n");
  EXPECT_NE(at, std::string::npos);
  return at + 8;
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
    text_ = codegen::emit_st(*p_, o_);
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
    EXPECT_TRUE(pr.has(line, part)) << "expected a problem on line " << line << " mentioning '" << part
                                    << "', got:\n"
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
  const std::string decl = "q : ARRAY[1..4]";
  const auto [t, line] = edit(find(text_, decl), decl.size(), "q : ARRAY[1..3]");
  expect_problem(t, line, "declared ARRAY[1..3], the program's array is 4 x 1: expected ARRAY[1..4]");
  // and every use of q[4] is now out of range
  const int use = line_at(text_, find(text_, "q[4]", body_start(text_)));
  expect_problem(t, use, "index 4 of 'q' out of range [1..3]");
}

TEST_F(StCheckerFails, OnAMalformedRealLiteral) {
  size_t len = 0;
  const size_t at = first_body_literal(text_, &len);
  const std::string lit = text_.substr(at, len);
  for (const std::string& bad : {lit + "E", lit + "E+", std::string("1e-05"), std::string(".5"), lit.substr(0, lit.find('.') + 1)}) {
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
  expect_problem(edit(temp, 0, "  _ok1, 9lives : LREAL;\n").first, line, "'9lives' is neither a number nor an identifier");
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
  expect_problem(edit(end, 0, "  tau[1] := 0.0;\n").first, end_line, "'tau' assigned twice");
  expect_problem(edit(end, 0, "  t1 := 0.0;\n").first, end_line, "'t1' assigned twice");
  // an output element never assigned
  const size_t out = find(text_, "\n  tau[4] := ") + 1;
  const size_t eol = find(text_, "\n", out) + 1;
  expect_problem(edit(out, eol - out, "").first, line_at(text_, find(text_, "tau : ARRAY")),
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
}

TEST_F(StCheckerFails, OnLrealInRealText) {
  const EmitOptions o32 = options_for(kRobot, true);
  const std::string t32 = codegen::emit_st(*p_, o32);
  Problems ok;
  check_st(t32, *p_, o32, ok);
  ASSERT_TRUE(ok.empty()) << ok.str();
  const size_t at = find(t32, "OF REAL;");
  std::string t = t32;
  t.replace(at, 8, "OF LREAL;");
  expect_problem(t, line_at(t32, at), "element type LREAL, expected REAL", p_, &o32);
  // and the LREAL text checked as REAL fails on every declaration
  expect_problem(text_, line_at(text_, find(text_, "q : ARRAY")), "element type LREAL, expected REAL", p_, &o32);
}

TEST(StCheckerFailsOnIf, WhenABranchIsMissing) {
  // the four-bar's passive kinematics has ATAN quadrant IFs (atan2 is not standard)
  const std::string robot = "robots/fourbar.yaml";
  const Program& p = generated(robot).program("passive");
  const EmitOptions o = options_for(robot, false);
  const std::string text = codegen::emit_st(p, o);
  Problems ok;
  check_st(text, p, o, ok);
  ASSERT_TRUE(ok.empty()) << ok.str();
  const size_t if_at = find(text, "\n  IF ") + 1;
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
