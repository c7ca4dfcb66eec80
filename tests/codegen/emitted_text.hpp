#pragma once
// What the tests of the emitted Structured Text (st_text_test.cpp) and Octave text
// (octave_text_test.cpp) share: the generated code once per robot file, the emit options,
// random inputs, the comparison of an interpreted text with codegen::evaluate (worst error kept)
// and its tolerance, the per-robot fixture, and the two checks on handwritten and changed text
// that both languages run. The texts are read by tests/support/st_reader.hpp and
// octave_reader.hpp.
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
#include "support/code_reader.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {

/// Emits a program's text: codegen::emit_st or codegen::emit_octave.
using EmitText = std::string (*)(const codegen::Program& p, const codegen::EmitOptions& o);
/// Reads an emitted text: check_st or read_octave.
using ReadText = Code (*)(const std::string& text, const codegen::Program& p, const codegen::EmitOptions& o,
                          Problems& pr);

// ---------------------------------------------------------------------------------------------
// Generated code, once per robot file for the whole binary

/// The generated code of the robot file `rel` (relative to the source directory).
inline const codegen::GeneratedCode& generated(const std::string& rel) {
  static std::map<std::string, std::unique_ptr<codegen::GeneratedCode>> cache;
  auto it = cache.find(rel);
  if (it == cache.end())
    it = cache
             .emplace(rel,
                      std::make_unique<codegen::GeneratedCode>(codegen::generate_code(load_model(source_path(rel)))))
             .first;
  return *it->second;
}

/// "robots/kr700pa_table.yaml" -> "kr700pa_table" (a valid generated-code id).
inline std::string robot_id(const std::string& rel) {
  std::string s = rel.substr(rel.find_last_of('/') + 1);
  if (s.size() > 5 && s.substr(s.size() - 5) == ".yaml") s.resize(s.size() - 5);
  for (char& c : s)
    if (!is_letter(c) && !is_digit(c)) c = '_';
  return s;
}

/// A banner with comment delimiters in it: the emitter must neutralise them inside its comments.
inline constexpr const char* kBanner = "Banner (* with a nested opener *) and a closer *), xb[1] = 2*3\nsecond line (*";

/// The options of the texts under test: id robot_id(rel), kBanner, REAL when `real32`.
inline codegen::EmitOptions options_for(const std::string& rel, bool real32) {
  codegen::EmitOptions o;
  o.id = robot_id(rel);
  o.real32 = real32;
  o.banner = kBanner;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Random inputs and comparison

/// Random inputs of `p`: active coordinates q within the limits of `m`, all else in [-1, 1].
inline std::vector<std::vector<double>> random_inputs(const codegen::Program& p, const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<std::vector<double>> in;
  for (const codegen::ArraySpec& a : p.inputs) {
    if (a.name == "q" && a.size() == m.n_active) {
      in.push_back(sample_q1(m, rng));
      continue;
    }
    in.emplace_back(static_cast<size_t>(a.size()));
    for (double& x : in.back()) x = u(rng);
  }
  return in;
}

/// Whether every value is finite.
inline bool all_finite(const std::vector<std::vector<double>>& v) {
  for (const auto& a : v)
    for (double x : a)
      if (!std::isfinite(x)) return false;
  return true;
}

/// The worst relative error of a comparison and the output element where it occurred.
struct Worst {
  double error = 0;
  std::string where = "-";
};

/// Compares `run(code)` with codegen::evaluate at `samples` random finite input sets; returns the
/// worst relative error |a - b| / max(1, |b|).
inline Worst compare_with_evaluate(const Code& code, const codegen::Program& p, const Model& m, std::mt19937_64& rng,
                                   int samples, double tol, const std::string& what) {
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

/// max over outputs of |a - b| / max(1, |b|) between the interpreted text and evaluate at `in`.
inline double max_error(const Code& c, const codegen::Program& p, const std::vector<std::vector<double>>& in) {
  const auto ref = codegen::evaluate(p, in), got = run(c, p, in);
  double e = 0;
  for (size_t o = 0; o < ref.size(); ++o)
    for (size_t k = 0; k < ref[o].size(); ++k) {
      const double d = std::abs(got[o][k] - ref[o][k]) / std::max(1.0, std::abs(ref[o][k]));
      e = std::max(e, std::isnan(d) ? std::numeric_limits<double>::infinity() : d);
    }
  return e;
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
inline constexpr double kTol = 1e-12;
inline constexpr int kSamples = 50;

/// The 1-based line of position `pos` in `text`.
inline int line_at(const std::string& text, size_t pos) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// ---------------------------------------------------------------------------------------------
// Per-robot tests

/// Tests over the robot files that have an explicit form.
class EmittedText : public RobotFileTest {
 protected:
  void SetUp() override {
    RobotFileTest::SetUp();
    if (HasFatalFailure() || IsSkipped()) return;
    if (!model_.has_explicit) GTEST_SKIP() << "no explicit form: generate_code refuses it";
  }

  /// Emits every program of the robot in LREAL / double with `emit`, reads it with `read` (no
  /// problem allowed) and compares the interpreted text with codegen::evaluate at kSamples
  /// random input sets (random engine seeded with `seed`, one engine for all programs); prints
  /// the worst relative error as "<robot> <what> vs evaluate" and records it as `property`.
  void expect_interpreter_matches_evaluate(EmitText emit, ReadText read, std::mt19937_64::result_type seed,
                                           const std::string& what, const std::string& property) {
    const codegen::GeneratedCode& g = generated(GetParam());
    std::mt19937_64 rng(seed);
    Worst worst;
    for (const codegen::Program& p : g.programs) {
      const codegen::EmitOptions o = options_for(GetParam(), false);
      Problems pr;
      const Code c = read(emit(p, o), p, o, pr);
      ASSERT_TRUE(pr.empty()) << p.function << ":\n" << pr.str();
      const Worst w = compare_with_evaluate(c, p, model_, rng, kSamples, kTol, what);
      if (w.error >= worst.error) worst = w;
    }
    std::cout << fmt::format("[ worst    ] {} {} vs evaluate: {:.3g} ({})\n", robot_id(GetParam()), what, worst.error,
                             worst.where);
    RecordProperty(property, fmt::format("{:.3g}", worst.error));
  }
};

// ---------------------------------------------------------------------------------------------
// The interpreters' precedence on handwritten text (the emitter parenthesises every inlined
// binary subexpression, so the emitted text alone would not test it), and the comparison with
// evaluate seeing a changed operator

/// A program with an interface only (no graph): `function`(a) -> y, a of in_rows x 1, y of
/// out_rows x out_cols.
inline codegen::Program interface_only(const std::string& function, int in_rows, int out_rows, int out_cols) {
  codegen::Program p;
  p.function = function;
  p.inputs = {codegen::ArraySpec{"a", in_rows, 1, ""}};
  p.outputs = {codegen::ArraySpec{"y", out_rows, out_cols, ""}};
  return p;
}

/// Reads the handwritten `text` of prec(a) -> y (2 x 3), id "t", with `read` (no problem allowed)
/// and checks the interpretation at three inputs a = (a1, a2): in both languages the text
/// computes
///   t1 = -a1 * a2 - -2, y(1, 1) = a1 + a2 * 3 - 4 / a2, y(1, 2) = t1, y(1, 3) = a1 - a2 - 1,
///   y(2, 1) = 8 / a2 / 2, y(2, 3) = -(a1 + a2) * 2
/// with the standard precedence, and y(2, 2) = y22(a1, a2), its own per language. `what` names
/// the language in the failure messages.
inline void expect_standard_precedence(const std::string& text, ReadText read, double (*y22)(double a1, double a2),
                                       const std::string& what) {
  const codegen::Program p = interface_only("prec", 2, 2, 3);
  codegen::EmitOptions o;
  o.id = "t";
  Problems pr;
  const Code c = read(text, p, o, pr);
  ASSERT_TRUE(pr.empty()) << pr.str();
  for (const std::vector<double>& a :
       {std::vector<double>{0.7, -1.3}, std::vector<double>{-0.4, 2.5}, std::vector<double>{0.2, 0.9}}) {
    const double a1 = a[0], a2 = a[1];
    const std::vector<double> common = {a1 + a2 * 3.0 - 4.0 / a2, (-a1) * a2 + 2.0, (a1 - a2) - 1.0, (8.0 / a2) / 2.0};
    const auto y = run(c, p, {a})[0];
    for (size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(y[k], common[k]) << what << " y[" << k << "]";
    EXPECT_DOUBLE_EQ(y[4], y22(a1, a2)) << what << " y[4]";
    EXPECT_DOUBLE_EQ(y[5], -(a1 + a2) * 2.0) << what << " y[5]";
  }
}

/// The comparison with evaluate is not vacuous: the KR 700 PA's feedforward, emitted with `emit`
/// and read with `read`, matches evaluate within kTol at a random input, and one '+' of its
/// body (the first " + " from the position body(text)) turned into '-' (still valid text) is seen
/// as an error above 1e-6.
inline void expect_a_changed_operator_seen(EmitText emit, ReadText read, size_t (*body)(const std::string& text)) {
  const std::string robot = "robots/kr700pa.yaml";
  const codegen::Program& p = generated(robot).program("feedforward");
  const codegen::EmitOptions o = options_for(robot, false);
  Model m = load_model(source_path(robot));
  std::mt19937_64 rng(7);
  const auto in = random_inputs(p, m, rng);
  const std::string text = emit(p, o);
  auto read_ok = [&](const std::string& t) {
    Problems pr;
    Code c = read(t, p, o, pr);
    EXPECT_TRUE(pr.empty()) << pr.str();
    return c;
  };
  EXPECT_LE(max_error(read_ok(text), p, in), kTol);
  const size_t plus = text.find(" + ", body(text));
  ASSERT_NE(plus, std::string::npos);
  std::string changed = text;
  changed[plus + 1] = '-';
  EXPECT_GT(max_error(read_ok(changed), p, in), 1e-6) << "changed line " << line_at(text, plus);
}

}  // namespace loopdyn::test
