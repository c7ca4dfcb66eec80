// The emitted IEC 61131-3 Structured Text and Octave text of every program, checked as text,
// independently of the emitter: a small tokenizer/parser of our own (nothing from src/codegen
// except the public emit_st / emit_octave / evaluate) that
//   1. checks that the ST conforms to IEC 61131-3 (3rd edition), in LREAL and in REAL;
//   2. interprets the LREAL ST body and compares it with codegen::evaluate;
//   3. interprets the Octave function and compares it with codegen::evaluate;
//   4. is shown to fail (naming the line) on modified copies of a real emitted text.
//
// Grammar facts, looked up in the MatIEC compiler (repository beremiz/matiec), used as a
// reference only (no code copied):
//   stage1_2/iec_flex.ll
//     - "%option case-insensitive": keywords and identifiers are case-insensitive;
//     - identifier: (letter | '_' (letter|digit)) { ['_'] (letter|digit) }, i.e. no "__" and
//       no trailing '_' (a leading '_' must be followed by a letter or digit);
//     - integer: digit { ['_'] digit };  exponent: [Ee] [+-]? integer;
//       real: integer '.' integer exponent, fixed_point: integer '.' integer (both are reals in
//       the grammar), so "2.0" and "1.5E-05" are real literals, "2" is an integer,
//       "1e-05", ".5", "2." and "0.42E" are not real literals;
//     - comments: comment_beg "(*", comment_end "*)"; nesting only with a non-standard option,
//       so "(*" inside a comment is not portable;
//     - the keywords (FUNCTION_BLOCK, VAR_INPUT, VAR_OUTPUT, VAR_TEMP, END_VAR, ARRAY, OF, REAL,
//       LREAL, IF, THEN, ELSIF, ELSE, END_IF, AND, OR, XOR, NOT, MOD, ...), the multi-character
//       delimiters ":=", "..", "<=", ">=", "<>", "**".
//   stage1_2/iec_bison.yy
//     - function_block_declaration: FUNCTION_BLOCK name {io_var_declarations |
//       other_var_declarations} function_block_body END_FUNCTION_BLOCK, where
//       other_var_declarations includes temp_var_decls (VAR_TEMP ... END_VAR): VAR_TEMP is
//       allowed in a FUNCTION_BLOCK (and reported as unexpected in a FUNCTION);
//     - temp_var_decls_list: temp_var_decl ';' { temp_var_decl ';' } (VAR_TEMP END_VAR empty is
//       an error);
//     - array_specification: ARRAY '[' subrange {',' subrange} ']' OF type, subrange:
//       signed_integer '..' signed_integer;
//     - real_literal: ['+'|'-'] real | real_type_name '#' signed_real;
//     - expression precedence (lowest first): OR, XOR, AND/&, = <>, < > <= >=, + -, * / MOD,
//       **, unary ('-' primary_expression, NOT primary_expression); a unary '-' takes a primary
//       expression (literal, variable, '(' expression ')', function invocation), not another
//       unary expression;
//     - statement_list: statement ';' {statement ';'}; assignment: variable ':=' expression;
//       if_statement: IF expression THEN statement_list {ELSIF expression THEN statement_list}
//       [ELSE statement_list] END_IF (a statement list is never empty);
//     - function_invocation: function_name '(' param_assignment_list ')'.
//   stage1_2/standard_function_names.c
//     - the standard numerical functions are ABS, SQRT, LN, LOG, EXP, SIN, COS, TAN, ASIN, ACOS,
//       ATAN; there is no ATAN2.
// Keywords of the 3rd edition that MatIEC does not list (CLASS, METHOD, ...) are added from the
// standard's keyword table; they are marked below.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/codegen/generate.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

using codegen::ArraySpec;
using codegen::EmitOptions;
using codegen::GeneratedCode;
using codegen::Program;

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool is_digit(char c) { return c >= '0' && c <= '9'; }

// ---------------------------------------------------------------------------------------------
// Generated code, once per robot file for the whole binary

const GeneratedCode& generated(const std::string& rel) {
  static std::map<std::string, std::unique_ptr<GeneratedCode>> cache;
  auto it = cache.find(rel);
  if (it == cache.end())
    it = cache.emplace(rel, std::make_unique<GeneratedCode>(codegen::generate_code(load_model(source_path(rel))))).first;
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
// Problems found by a checker, each with its line

struct Problems {
  std::vector<std::pair<int, std::string>> items;
  void add(int line, const std::string& what) { items.emplace_back(line, what); }
  bool empty() const { return items.empty(); }
  std::string str() const {
    std::string s;
    for (const auto& [line, what] : items) s += fmt::format("line {}: {}\n", line, what);
    return s;
  }
  /// Whether a problem on `line` mentions `part`.
  bool has(int line, const std::string& part) const {
    for (const auto& [l, what] : items)
      if (l == line && what.find(part) != std::string::npos) return true;
    return false;
  }
};

// ---------------------------------------------------------------------------------------------
// Tokens (shared by the ST and Octave readers)

enum class Tk { Ident, Int, Real, Sym, End };

struct Token {
  Tk kind = Tk::End;
  std::string text;
  int line = 0;
  double real = 0;
  long integer = 0;
};

std::string describe(const Token& t) { return t.kind == Tk::End ? "end of text" : "'" + t.text + "'"; }

/// IEC integer: digit { ['_'] digit }.
bool iec_integer(const std::string& s) {
  if (s.empty() || !is_digit(s[0])) return false;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '_') {
      if (i + 1 >= s.size() || !is_digit(s[i + 1])) return false;
    } else if (!is_digit(s[i])) {
      return false;
    }
  }
  return true;
}

/// Why `s` is not an IEC identifier ((letter | '_' (letter|digit)) {['_'] (letter|digit)}), or "".
std::string iec_identifier_issue(const std::string& s) {
  if (s.empty()) return "empty identifier";
  if (!is_letter(s[0]) && s[0] != '_') return "must start with a letter or '_'";
  for (char c : s)
    if (!is_letter(c) && !is_digit(c) && c != '_') return fmt::format("character '{}' not allowed", c);
  if (s.find("__") != std::string::npos) return "contains \"__\" (not allowed in IEC 61131-3 identifiers)";
  if (s.back() == '_') return "ends with '_' (not allowed in IEC 61131-3 identifiers)";
  if (s == "_") return "a lone '_' is not an identifier";
  return "";
}

const std::set<std::string>& st_keywords() {
  static const std::set<std::string> k = {
      // iec_flex.ll (MatIEC)
      "EN", "ENO", "TRUE", "FALSE", "TIME", "TIME_OF_DAY", "TOD", "DATE", "DATE_AND_TIME", "DT", "BOOL", "BYTE",
      "WORD", "DWORD", "LWORD", "SINT", "INT", "DINT", "LINT", "USINT", "UINT", "UDINT", "ULINT", "REAL", "LREAL",
      "WSTRING", "STRING", "ANY", "ANY_DERIVED", "ANY_ELEMENTARY", "ANY_MAGNITUDE", "ANY_NUM", "ANY_REAL", "ANY_INT",
      "ANY_BIT", "ANY_STRING", "ANY_DATE", "TYPE", "END_TYPE", "ARRAY", "OF", "STRUCT", "END_STRUCT", "VAR_INPUT",
      "VAR_OUTPUT", "VAR_IN_OUT", "VAR_EXTERNAL", "VAR_GLOBAL", "END_VAR", "RETAIN", "NON_RETAIN", "R_EDGE", "F_EDGE",
      "AT", "FUNCTION", "END_FUNCTION", "VAR", "CONSTANT", "FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_TEMP",
      "PROGRAM", "END_PROGRAM", "ACTION", "END_ACTION", "TRANSITION", "END_TRANSITION", "FROM", "TO", "INITIAL_STEP",
      "STEP", "END_STEP", "CONFIGURATION", "END_CONFIGURATION", "TASK", "RESOURCE", "ON", "END_RESOURCE",
      "VAR_CONFIG", "VAR_ACCESS", "WITH", "READ_WRITE", "READ_ONLY", "AND", "MOD", "OR", "XOR", "NOT", "RETURN", "IF",
      "THEN", "ELSIF", "ELSE", "END_IF", "CASE", "END_CASE", "FOR", "BY", "DO", "END_FOR", "WHILE", "END_WHILE",
      "REPEAT", "UNTIL", "END_REPEAT", "EXIT",
      // iec_flex.ll, marked "Keyword in IEC 61131-3 v3"
      "REF", "DREF", "REF_TO", "NULL",
      // 3rd edition keywords not in MatIEC (from the standard's keyword table)
      "CHAR", "WCHAR", "LTIME", "LDATE", "LTOD", "LDT", "CLASS", "END_CLASS", "METHOD", "END_METHOD", "INTERFACE",
      "END_INTERFACE", "NAMESPACE", "END_NAMESPACE", "USING", "EXTENDS", "IMPLEMENTS", "THIS", "SUPER", "ABSTRACT",
      "FINAL", "OVERRIDE", "PUBLIC", "PRIVATE", "PROTECTED", "INTERNAL", "CONTINUE", "OVERLAP"};
  return k;
}

/// standard_function_names.c (MatIEC), the non-conversion part: a variable of that name would
/// shadow a standard function.
const std::set<std::string>& st_standard_functions() {
  static const std::set<std::string> k = {"ABS",  "SQRT", "LN",    "LOG",   "EXP",    "SIN",    "COS",    "TAN",
                                          "ASIN", "ACOS", "ATAN",  "ADD",   "MUL",    "SUB",    "DIV",    "EXPT",
                                          "MOVE", "SHL",  "SHR",   "ROR",   "ROL",    "SEL",    "MAX",    "MIN",
                                          "LIMIT", "MUX", "GT",    "GE",    "EQ",     "LT",     "LE",     "NE",
                                          "LEN",  "LEFT", "RIGHT", "MID",   "CONCAT", "INSERT", "DELETE", "REPLACE",
                                          "FIND", "TRUNC"};
  return k;
}

/// The ST tokens of `s` (comments skipped, lexical problems recorded).
std::vector<Token> lex_st(const std::string& s, Problems& pr) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  const size_t n = s.size();
  auto at = [&](size_t k) { return k < n ? s[k] : '\0'; };
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    if (c == '(' && at(i + 1) == '*') {
      const int start = line;
      i += 2;
      bool closed = false;
      while (i < n) {
        if (s[i] == '*' && at(i + 1) == ')') {
          i += 2;
          closed = true;
          break;
        }
        if (s[i] == '(' && at(i + 1) == '*')
          pr.add(line, "'(*' inside a comment (comments do not nest in IEC 61131-3)");
        if (s[i] == '\n') ++line;
        ++i;
      }
      if (!closed) pr.add(start, "unterminated comment");
      continue;
    }
    if (is_letter(c) || c == '_') {
      size_t j = i;
      while (j < n && (is_letter(s[j]) || is_digit(s[j]) || s[j] == '_')) ++j;
      Token t{Tk::Ident, s.substr(i, j - i), line};
      if (const std::string why = iec_identifier_issue(t.text); !why.empty())
        pr.add(line, fmt::format("identifier '{}': {}", t.text, why));
      out.push_back(t);
      i = j;
      continue;
    }
    if (is_digit(c) || (c == '.' && is_digit(at(i + 1)))) {
      size_t j = i;
      auto run = [&] {
        const size_t from = j;
        while (j < n && (is_digit(s[j]) || s[j] == '_')) ++j;
        return s.substr(from, j - from);
      };
      bool real = false, bad = false, letters = false;
      const std::string ip = run();
      std::string frac, expo;
      if (ip.empty()) bad = true;  // ".5"
      if (at(j) == '.' && is_digit(at(j + 1))) {
        real = true;
        ++j;
        frac = run();
      } else if (at(j) == '.' && at(j + 1) != '.') {
        real = true;  // "2." without fraction digits
        bad = true;
        ++j;
      }
      if (at(j) == 'e' || at(j) == 'E') {
        ++j;
        if (at(j) == '+' || at(j) == '-') ++j;
        expo = run();
        if (expo.empty() || !real) bad = true;  // "0.42E", "1e-05"
        real = true;
      }
      if (is_letter(at(j)) || at(j) == '_' || (at(j) == '.' && at(j + 1) != '.')) {
        bad = letters = true;
        while (j < n && (is_letter(s[j]) || is_digit(s[j]) || s[j] == '_' || s[j] == '.')) ++j;
      }
      if (!ip.empty() && !iec_integer(ip)) bad = true;
      if (real && !bad && (!iec_integer(frac) || (!expo.empty() && !iec_integer(expo)))) bad = true;
      Token t{real ? Tk::Real : Tk::Int, s.substr(i, j - i), line};
      if (bad && letters && !real)
        pr.add(line, fmt::format("'{}' is neither a number nor an identifier (identifiers start with a letter or '_')",
                                 t.text));
      else if (bad)
        pr.add(line, fmt::format("malformed real literal '{}' (IEC 61131-3 real_literal: integer '.' integer "
                                 "[('E'|'e') ['+'|'-'] integer])",
                                 t.text));
      std::string digits;
      for (char ch : t.text)
        if (ch != '_') digits += ch;
      t.real = std::strtod(digits.c_str(), nullptr);
      t.integer = std::strtol(digits.c_str(), nullptr, 10);
      out.push_back(t);
      i = j;
      continue;
    }
    static const char* const two[] = {":=", "..", "<=", ">=", "<>", "**", "=>"};
    bool done = false;
    for (const char* t : two)
      if (c == t[0] && at(i + 1) == t[1]) {
        out.push_back({Tk::Sym, t, line});
        i += 2;
        done = true;
        break;
      }
    if (done) continue;
    if (std::string("()[],;:+-*/<>=&").find(c) != std::string::npos) {
      out.push_back({Tk::Sym, std::string(1, c), line});
      ++i;
      continue;
    }
    pr.add(line, fmt::format("unexpected character '{}'", c));
    ++i;
  }
  out.push_back({Tk::End, "", line});
  return out;
}

// ---------------------------------------------------------------------------------------------
// The checked program: variables in a flat memory, expressions and statements (shared by the
// ST and Octave readers, run by one interpreter)

enum class Fn { Sin, Cos, Sqrt, Atan, Abs, Atan2, Sign };

struct Expr {
  enum Kind { Num, Ref, Neg, Add, Sub, Mul, Div, Call, Lt, Gt, Le, Ge, Eq, Ne, And } kind = Num;
  double value = 0;
  int slot = -1;
  Fn fn = Fn::Sin;
  bool boolean = false;
  std::vector<std::unique_ptr<Expr>> args;
};
using ExprP = std::unique_ptr<Expr>;

ExprP num(double v) {
  auto e = std::make_unique<Expr>();
  e->value = v;
  return e;
}
ExprP node(Expr::Kind k, ExprP a, ExprP b = nullptr, bool boolean = false) {
  auto e = std::make_unique<Expr>();
  e->kind = k;
  e->boolean = boolean;
  e->args.push_back(std::move(a));
  if (b) e->args.push_back(std::move(b));
  return e;
}

struct Stmt {
  bool is_if = false;
  int line = 0;
  int slot = -1;  ///< assignment target
  ExprP rhs;
  std::vector<ExprP> conds;                 ///< IF / ELSIF conditions
  std::vector<std::vector<Stmt>> branches;  ///< their statement lists
  std::vector<Stmt> otherwise;
  bool has_else = false;
};

struct Var {
  enum Kind { Input, Output, Temp } kind = Temp;
  std::string name;
  std::vector<std::pair<long, long>> dims;  ///< [lo, hi] per dimension; empty: scalar
  int offset = 0;
  int size = 1;
  int line = 0;
};

struct Code {
  std::vector<Var> vars;
  int memory = 0;
  std::vector<Stmt> body;
  std::vector<int> input_offset, output_offset;  ///< per program input / output array
  int statements = 0;                            ///< assignments parsed (all branches)
};

double eval(const Expr& e, const std::vector<double>& m);

bool test(const Expr& e, const std::vector<double>& m) {
  switch (e.kind) {
    case Expr::Lt: return eval(*e.args[0], m) < eval(*e.args[1], m);
    case Expr::Gt: return eval(*e.args[0], m) > eval(*e.args[1], m);
    case Expr::Le: return eval(*e.args[0], m) <= eval(*e.args[1], m);
    case Expr::Ge: return eval(*e.args[0], m) >= eval(*e.args[1], m);
    case Expr::Eq: return eval(*e.args[0], m) == eval(*e.args[1], m);
    case Expr::Ne: return eval(*e.args[0], m) != eval(*e.args[1], m);
    case Expr::And: return test(*e.args[0], m) && test(*e.args[1], m);
    default: throw std::logic_error("arithmetic expression used as a condition");
  }
}

double eval(const Expr& e, const std::vector<double>& m) {
  switch (e.kind) {
    case Expr::Num: return e.value;
    case Expr::Ref: return m[static_cast<size_t>(e.slot)];
    case Expr::Neg: return -eval(*e.args[0], m);
    case Expr::Add: return eval(*e.args[0], m) + eval(*e.args[1], m);
    case Expr::Sub: return eval(*e.args[0], m) - eval(*e.args[1], m);
    case Expr::Mul: return eval(*e.args[0], m) * eval(*e.args[1], m);
    case Expr::Div: return eval(*e.args[0], m) / eval(*e.args[1], m);
    case Expr::Call: {
      const double a = eval(*e.args[0], m);
      switch (e.fn) {
        case Fn::Sin: return std::sin(a);
        case Fn::Cos: return std::cos(a);
        case Fn::Sqrt: return std::sqrt(a);
        case Fn::Atan: return std::atan(a);
        case Fn::Abs: return std::fabs(a);
        case Fn::Atan2: return std::atan2(a, eval(*e.args[1], m));
        case Fn::Sign: return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
      }
      break;
    }
    default: break;
  }
  throw std::logic_error("boolean expression used as a number");
}

void exec(const std::vector<Stmt>& body, std::vector<double>& m) {
  for (const Stmt& s : body) {
    if (!s.is_if) {
      m[static_cast<size_t>(s.slot)] = eval(*s.rhs, m);
      continue;
    }
    bool taken = false;
    for (size_t k = 0; k < s.conds.size() && !taken; ++k)
      if (test(*s.conds[k], m)) {
        exec(s.branches[k], m);
        taken = true;
      }
    if (!taken && s.has_else) exec(s.otherwise, m);
  }
}

/// Runs checked code on the program's inputs; outputs row-major as codegen::evaluate.
std::vector<std::vector<double>> run(const Code& c, const Program& p, const std::vector<std::vector<double>>& in) {
  std::vector<double> m(static_cast<size_t>(c.memory), std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < p.inputs.size(); ++k)
    std::copy(in[k].begin(), in[k].end(), m.begin() + c.input_offset[k]);
  exec(c.body, m);
  std::vector<std::vector<double>> out;
  for (size_t k = 0; k < p.outputs.size(); ++k)
    out.emplace_back(m.begin() + c.output_offset[k], m.begin() + c.output_offset[k] + p.outputs[k].size());
  return out;
}

// ---------------------------------------------------------------------------------------------
// IEC 61131-3 Structured Text: conformance checker and reader

class StReader {
 public:
  StReader(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr)
      : toks_(lex_st(text, pr)), p_(p), o_(o), pr_(pr) {}

  Code read() {
    try {
      parse();
    } catch (const Abort&) {
    }
    return std::move(code_);
  }

 private:
  struct Abort {};

  std::vector<Token> toks_;
  size_t pos_ = 0;
  const Program& p_;
  const EmitOptions& o_;
  Problems& pr_;
  Code code_;
  std::unordered_map<std::string, int> index_;  // lower-case name -> code_.vars index

  const Token& tok() const { return toks_[pos_]; }
  const Token& ahead(size_t k = 1) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  static bool kw(const Token& t, const char* k) { return t.kind == Tk::Ident && upper(t.text) == k; }
  static bool sym(const Token& t, const char* s) { return t.kind == Tk::Sym && t.text == s; }
  static bool keyword(const Token& t) { return t.kind == Tk::Ident && st_keywords().count(upper(t.text)) > 0; }
  static bool var_section(const Token& t) {
    static const std::set<std::string> k = {"VAR",        "VAR_INPUT",  "VAR_OUTPUT", "VAR_IN_OUT", "VAR_TEMP",
                                            "VAR_GLOBAL", "VAR_EXTERNAL", "VAR_ACCESS", "VAR_CONFIG"};
    return t.kind == Tk::Ident && k.count(upper(t.text)) > 0;
  }
  [[noreturn]] void fail(const std::string& what) {
    pr_.add(tok().line, what + ", found " + describe(tok()));
    throw Abort{};
  }
  void expect_kw(const char* k) {
    if (!kw(tok(), k)) fail(std::string("expected ") + k);
    ++pos_;
  }
  void expect_sym(const char* s) {
    if (!sym(tok(), s)) fail(fmt::format("expected '{}'", s));
    ++pos_;
  }
  Token ident() {
    if (tok().kind != Tk::Ident) fail("expected an identifier");
    if (keyword(tok())) pr_.add(tok().line, fmt::format("'{}' is a keyword, not an identifier", tok().text));
    return toks_[pos_++];
  }
  std::string type_name() const { return o_.real32 ? "REAL" : "LREAL"; }

  void parse() {
    const int fb_line = tok().line;
    expect_kw("FUNCTION_BLOCK");
    const Token name = ident();
    const std::string expected = "FB_" + upper(o_.id) + "_" + upper(p_.function);
    if (name.text != expected)
      pr_.add(name.line, fmt::format("function block named '{}', expected '{}'", name.text, expected));
    std::vector<std::string> order;
    while (var_section(tok())) {
      const std::string section = upper(tok().text);
      const int line = tok().line;
      ++pos_;
      Var::Kind kind = Var::Temp;
      if (section == "VAR_INPUT") kind = Var::Input;
      else if (section == "VAR_OUTPUT") kind = Var::Output;
      else if (section != "VAR_TEMP") pr_.add(line, fmt::format("{} section not expected in the generated block", section));
      order.push_back(section);
      if (kw(tok(), "END_VAR")) pr_.add(line, section + " END_VAR without declarations");
      declarations(kind);
    }
    const bool order_ok = order == std::vector<std::string>{"VAR_INPUT", "VAR_OUTPUT"} ||
                          order == std::vector<std::string>{"VAR_INPUT", "VAR_OUTPUT", "VAR_TEMP"};
    if (!order_ok) pr_.add(fb_line, "sections must be VAR_INPUT, VAR_OUTPUT and optionally VAR_TEMP, in this order");
    interface(Var::Input, p_.inputs, "input", code_.input_offset);
    interface(Var::Output, p_.outputs, "output", code_.output_offset);

    std::vector<char> assigned(static_cast<size_t>(code_.memory), 0);
    code_.body = statements(assigned, {"END_FUNCTION_BLOCK"});
    expect_kw("END_FUNCTION_BLOCK");
    if (tok().kind != Tk::End) pr_.add(tok().line, "text after END_FUNCTION_BLOCK");

    for (const Var& v : code_.vars) {
      if (v.kind == Var::Input) continue;
      int missing = 0;
      for (int k = 0; k < v.size; ++k)
        if (!assigned[static_cast<size_t>(v.offset + k)] && ++missing <= 5)
          pr_.add(v.line, v.kind == Var::Temp ? fmt::format("temporary '{}' is declared but never assigned", v.name)
                                              : fmt::format("output element {}[{}] (row-major index) is never assigned",
                                                            v.name, k + 1));
    }
  }

  void declarations(Var::Kind kind) {
    while (!kw(tok(), "END_VAR")) {
      if (tok().kind == Tk::End || kw(tok(), "END_FUNCTION_BLOCK") || var_section(tok())) fail("missing END_VAR");
      std::vector<Token> names{ident()};
      while (sym(tok(), ",")) {
        ++pos_;
        names.push_back(ident());
      }
      expect_sym(":");
      std::vector<std::pair<long, long>> dims;
      const int line = tok().line;
      if (kw(tok(), "ARRAY")) {
        ++pos_;
        expect_sym("[");
        while (true) {
          const long lo = signed_integer();
          expect_sym("..");
          const long hi = signed_integer();
          if (hi < lo) pr_.add(line, fmt::format("empty subrange {}..{}", lo, hi));
          dims.emplace_back(lo, hi);
          if (!sym(tok(), ",")) break;
          ++pos_;
        }
        expect_sym("]");
        expect_kw("OF");
      }
      if (tok().kind != Tk::Ident) fail("expected a type name");
      if (upper(tok().text) != type_name())
        pr_.add(tok().line, fmt::format("element type {}, expected {}", tok().text, type_name()));
      ++pos_;
      if (sym(tok(), ":=")) fail("initial values are not expected in the generated declarations");
      expect_sym(";");
      for (const Token& t : names) declare(t, kind, dims);
    }
    ++pos_;
  }

  long signed_integer() {
    long sign = 1;
    if (sym(tok(), "-") || sym(tok(), "+")) {
      sign = tok().text == "-" ? -1 : 1;
      ++pos_;
    }
    if (tok().kind != Tk::Int) fail("expected an integer bound");
    return sign * toks_[pos_++].integer;
  }

  void declare(const Token& t, Var::Kind kind, const std::vector<std::pair<long, long>>& dims) {
    const std::string key = lower(t.text);
    if (auto it = index_.find(key); it != index_.end()) {
      pr_.add(t.line, fmt::format("'{}' declared twice (identifiers are case-insensitive; first on line {})", t.text,
                                  code_.vars[static_cast<size_t>(it->second)].line));
      return;
    }
    if (st_standard_functions().count(upper(t.text)))
      pr_.add(t.line, fmt::format("'{}' shadows a standard function", t.text));
    if (kind != Var::Temp && dims.empty()) pr_.add(t.line, fmt::format("interface variable '{}' is not an array", t.text));
    if (kind == Var::Temp && !dims.empty()) pr_.add(t.line, fmt::format("temporary '{}' is not a scalar", t.text));
    Var v;
    v.kind = kind;
    v.name = t.text;
    v.dims = dims;
    v.line = t.line;
    v.offset = code_.memory;
    v.size = 1;
    for (const auto& [lo, hi] : dims) v.size *= static_cast<int>(std::max(0L, hi - lo + 1));
    code_.memory += v.size;
    index_[key] = static_cast<int>(code_.vars.size());
    code_.vars.push_back(v);
  }

  void interface(Var::Kind kind, const std::vector<ArraySpec>& specs, const char* what, std::vector<int>& offsets) {
    std::vector<const Var*> vs;
    for (const Var& v : code_.vars)
      if (v.kind == kind) vs.push_back(&v);
    if (vs.size() != specs.size())
      pr_.add(toks_[0].line, fmt::format("{} {} arrays declared, the program has {}", vs.size(), what, specs.size()));
    offsets.assign(specs.size(), 0);
    for (size_t k = 0; k < std::min(vs.size(), specs.size()); ++k) {
      const Var& v = *vs[k];
      const ArraySpec& s = specs[k];
      offsets[k] = v.offset;
      if (v.name != s.name)
        pr_.add(v.line, fmt::format("{} {} declared as '{}', the program calls it '{}'", what, k + 1, v.name, s.name));
      std::vector<std::pair<long, long>> want{{1, s.rows}};
      if (s.cols > 1) want.emplace_back(1, s.cols);
      if (v.dims != want) {
        auto show = [](const std::vector<std::pair<long, long>>& d) {
          std::string r;
          for (const auto& [lo, hi] : d) r += fmt::format("{}{}..{}", r.empty() ? "" : ", ", lo, hi);
          return "ARRAY[" + r + "]";
        };
        pr_.add(v.line, fmt::format("{} '{}' declared {}, the program's array is {} x {}: expected {}", what, v.name,
                                    show(v.dims), s.rows, s.cols, show(want)));
      }
    }
  }

  std::vector<Stmt> statements(std::vector<char>& assigned, std::initializer_list<const char*> stops) {
    std::vector<Stmt> out;
    while (true) {
      if (tok().kind == Tk::End) fail("unexpected end of text (END_FUNCTION_BLOCK missing?)");
      bool stop = false;
      for (const char* s : stops) stop = stop || kw(tok(), s);
      if (stop) break;
      out.push_back(statement(assigned));
    }
    return out;
  }

  Stmt statement(std::vector<char>& assigned) {
    const int line = tok().line;
    if (kw(tok(), "IF")) return if_statement(assigned);
    if (tok().kind != Tk::Ident || keyword(tok())) fail("statement expected");
    Stmt s;
    s.line = line;
    const Token name = toks_[pos_++];
    const Var* v = lookup(name);
    if (v && v->kind == Var::Input) pr_.add(line, fmt::format("input '{}' is assigned (inputs are read-only)", name.text));
    const int slot = v ? indices(*v, line) : (skip_indices(), -1);
    expect_sym(":=");
    s.rhs = expression(assigned);
    if (s.rhs->boolean) pr_.add(line, "a boolean expression is assigned to a real variable");
    if (!sym(tok(), ";")) fail("';' missing at the end of the statement");
    ++pos_;
    s.slot = slot;
    ++code_.statements;
    if (slot >= 0) {
      if (assigned[static_cast<size_t>(slot)])
        pr_.add(line, fmt::format("'{}' assigned twice on one path (each temporary and output element is assigned "
                                  "exactly once)",
                                  name.text));
      assigned[static_cast<size_t>(slot)] = 1;
    }
    return s;
  }

  Stmt if_statement(std::vector<char>& assigned) {
    Stmt s;
    s.is_if = true;
    s.line = tok().line;
    ++pos_;
    const std::vector<char> base = assigned;
    std::vector<std::vector<char>> after;
    while (true) {
      const int line = tok().line;
      ExprP c = expression(base);
      if (!c->boolean) pr_.add(line, "the condition is not a boolean expression");
      expect_kw("THEN");
      std::vector<char> b = base;
      std::vector<Stmt> list = statements(b, {"ELSIF", "ELSE", "END_IF"});
      if (list.empty()) pr_.add(line, "empty statement list after THEN");
      s.conds.push_back(std::move(c));
      s.branches.push_back(std::move(list));
      after.push_back(std::move(b));
      if (!kw(tok(), "ELSIF")) break;
      ++pos_;
    }
    if (kw(tok(), "ELSE")) {
      const int line = tok().line;
      ++pos_;
      std::vector<char> b = base;
      s.otherwise = statements(b, {"END_IF"});
      if (s.otherwise.empty()) pr_.add(line, "empty statement list after ELSE");
      s.has_else = true;
      after.push_back(std::move(b));
    }
    expect_kw("END_IF");
    if (!sym(tok(), ";")) fail("';' missing after END_IF");
    ++pos_;
    // each path assigns the same variables, so that after the IF they are assigned exactly once
    bool assigns = false, same = true;
    for (size_t k = 0; k < base.size(); ++k) {
      const char first = after[0][k];
      for (const auto& a : after) {
        assigns = assigns || (a[k] && !base[k]);
        same = same && a[k] == first;
      }
    }
    if (assigns && !s.has_else) pr_.add(s.line, "IF without ELSE assigns variables on some paths only");
    else if (!same) pr_.add(s.line, "the branches of this IF assign different variables (assigned on some paths only)");
    for (const auto& a : after)
      for (size_t k = 0; k < base.size(); ++k) assigned[k] = assigned[k] || a[k];
    return s;
  }

  const Var* lookup(const Token& t) {
    auto it = index_.find(lower(t.text));
    if (it == index_.end()) {
      pr_.add(t.line, fmt::format("undeclared identifier '{}'", t.text));
      return nullptr;
    }
    return &code_.vars[static_cast<size_t>(it->second)];
  }

  void skip_indices() {
    if (!sym(tok(), "[")) return;
    while (tok().kind != Tk::End && !sym(tok(), "]")) ++pos_;
    expect_sym("]");
  }

  /// The memory slot of `v` with the indices that follow (if any); -1 when invalid.
  int indices(const Var& v, int line) {
    std::vector<long> idx;
    bool ok = true;
    if (sym(tok(), "[")) {
      ++pos_;
      while (true) {
        long sign = 1;
        if (sym(tok(), "-")) {
          sign = -1;
          ++pos_;
        }
        if (tok().kind == Tk::Int) {
          idx.push_back(sign * tok().integer);
        } else {
          pr_.add(line, fmt::format("index of '{}' is not an integer literal: {}", v.name, describe(tok())));
          ok = false;
        }
        ++pos_;
        if (!sym(tok(), ",")) break;
        ++pos_;
      }
      expect_sym("]");
    }
    if (!ok) return -1;
    if (idx.size() != v.dims.size()) {
      pr_.add(line, v.dims.empty() ? fmt::format("scalar '{}' is indexed", v.name)
                                   : fmt::format("'{}' needs {} indices, {} given", v.name, v.dims.size(), idx.size()));
      return -1;
    }
    int flat = 0;
    for (size_t k = 0; k < idx.size(); ++k) {
      const auto [lo, hi] = v.dims[k];
      if (idx[k] < lo || idx[k] > hi) {
        pr_.add(line, fmt::format("index {} of '{}' out of range [{}..{}]", idx[k], v.name, lo, hi));
        ok = false;
      }
      flat = flat * static_cast<int>(hi - lo + 1) + static_cast<int>(idx[k] - lo);
    }
    return ok ? v.offset + flat : -1;
  }

  // expression ::= comparison { AND comparison }   (OR, XOR, NOT, MOD, ** are outside the subset)
  ExprP expression(const std::vector<char>& defined) {
    ExprP l = comparison(defined);
    while (kw(tok(), "AND") || sym(tok(), "&")) {
      const int line = tok().line;
      ++pos_;
      ExprP r = comparison(defined);
      if (!l->boolean || !r->boolean) pr_.add(line, "AND needs boolean operands");
      l = node(Expr::And, std::move(l), std::move(r), true);
    }
    if (kw(tok(), "OR") || kw(tok(), "XOR")) fail("only comparisons and AND are expected in conditions");
    return l;
  }

  ExprP comparison(const std::vector<char>& defined) {
    ExprP l = sum(defined);
    static const std::map<std::string, Expr::Kind> ops = {{"<", Expr::Lt},  {">", Expr::Gt}, {"<=", Expr::Le},
                                                          {">=", Expr::Ge}, {"=", Expr::Eq}, {"<>", Expr::Ne}};
    if (tok().kind == Tk::Sym && ops.count(tok().text)) {
      const int line = tok().line;
      const Expr::Kind k = ops.at(tok().text);
      ++pos_;
      ExprP r = sum(defined);
      if (l->boolean || r->boolean) pr_.add(line, "a comparison needs real operands");
      l = node(k, std::move(l), std::move(r), true);
      if (tok().kind == Tk::Sym && ops.count(tok().text)) pr_.add(line, "chained comparison");
    }
    return l;
  }

  ExprP sum(const std::vector<char>& defined) {
    ExprP l = term(defined);
    while (sym(tok(), "+") || sym(tok(), "-")) {
      const int line = tok().line;
      const Expr::Kind k = tok().text == "+" ? Expr::Add : Expr::Sub;
      ++pos_;
      ExprP r = term(defined);
      if (l->boolean || r->boolean) pr_.add(line, "arithmetic on a boolean");
      l = node(k, std::move(l), std::move(r));
    }
    return l;
  }

  ExprP term(const std::vector<char>& defined) {
    ExprP l = unary(defined);
    while (sym(tok(), "*") || sym(tok(), "/")) {
      const int line = tok().line;
      const Expr::Kind k = tok().text == "*" ? Expr::Mul : Expr::Div;
      ++pos_;
      ExprP r = unary(defined);
      if (l->boolean || r->boolean) pr_.add(line, "arithmetic on a boolean");
      l = node(k, std::move(l), std::move(r));
    }
    if (kw(tok(), "MOD") || sym(tok(), "**")) fail("operator outside the emitted subset");
    return l;
  }

  // unary ::= ['-'] primary, where '-' real is a signed real literal (real_literal ::= ['+'|'-'] real)
  ExprP unary(const std::vector<char>& defined) {
    if (kw(tok(), "NOT")) fail("NOT is outside the emitted subset");
    if (!sym(tok(), "-") && !sym(tok(), "+")) return primary(defined);
    const int line = tok().line;
    const bool minus = tok().text == "-";
    ++pos_;
    if (tok().kind == Tk::Real || tok().kind == Tk::Int) {
      if (tok().kind == Tk::Int)
        pr_.add(line, fmt::format("integer literal {} outside an array index (a real literal needs a '.')", tok().text));
      const double v = toks_[pos_++].real;
      return num(minus ? -v : v);
    }
    if (!minus) pr_.add(line, "unary '+' is only part of a signed literal");
    if (sym(tok(), "-") || sym(tok(), "+"))
      pr_.add(line, "two signs in a row ('-' takes a primary expression: a literal, variable, parenthesised "
                    "expression or function call)");
    ExprP a = (sym(tok(), "-") || sym(tok(), "+")) ? unary(defined) : primary(defined);
    if (a->boolean) pr_.add(line, "unary '-' on a boolean");
    if (!minus) return a;
    return node(Expr::Neg, std::move(a));
  }

  ExprP primary(const std::vector<char>& defined) {
    const Token t = tok();
    if (t.kind == Tk::Real) {
      ++pos_;
      return num(t.real);
    }
    if (t.kind == Tk::Int) {
      pr_.add(t.line, fmt::format("integer literal {} outside an array index (a real literal needs a '.')", t.text));
      ++pos_;
      return num(t.real);
    }
    if (sym(t, "(")) {
      ++pos_;
      ExprP e = expression(defined);
      expect_sym(")");
      return e;
    }
    if (t.kind != Tk::Ident) fail("expression expected");
    if (keyword(t)) fail(fmt::format("keyword {} in an expression", t.text));
    if (sym(ahead(), "(")) return call(defined);
    ++pos_;
    const Var* v = lookup(t);
    if (!v) {
      skip_indices();
      return num(0);
    }
    const int slot = indices(*v, t.line);
    if (slot < 0) return num(0);
    if (v->kind != Var::Input && !defined[static_cast<size_t>(slot)])
      pr_.add(t.line, v->kind == Var::Temp ? fmt::format("temporary '{}' is read before it is assigned", v->name)
                                           : fmt::format("output '{}' is read before it is assigned", v->name));
    auto e = std::make_unique<Expr>();
    e->kind = Expr::Ref;
    e->slot = slot;
    return e;
  }

  ExprP call(const std::vector<char>& defined) {
    const Token t = toks_[pos_++];
    static const std::map<std::string, Fn> allowed = {
        {"SIN", Fn::Sin}, {"COS", Fn::Cos}, {"SQRT", Fn::Sqrt}, {"ATAN", Fn::Atan}, {"ABS", Fn::Abs}};
    const auto it = allowed.find(upper(t.text));
    if (index_.count(lower(t.text))) pr_.add(t.line, fmt::format("'{}' is a variable, not a function", t.text));
    else if (it == allowed.end())
      pr_.add(t.line, fmt::format("'{}' is not a standard function of IEC 61131-3 (allowed here: SIN, COS, SQRT, "
                                  "ATAN, ABS)",
                                  t.text));
    expect_sym("(");
    auto e = std::make_unique<Expr>();
    e->kind = Expr::Call;
    e->fn = it == allowed.end() ? Fn::Sin : it->second;
    if (!sym(tok(), ")")) {
      while (true) {
        if (tok().kind == Tk::Ident && (sym(ahead(), ":=") || sym(ahead(), "=>")))
          fail("formal parameter assignment outside the emitted subset");
        ExprP a = expression(defined);
        if (a->boolean) pr_.add(t.line, fmt::format("boolean argument of {}", t.text));
        e->args.push_back(std::move(a));
        if (!sym(tok(), ",")) break;
        ++pos_;
      }
    }
    expect_sym(")");
    if (e->args.size() != 1) {
      pr_.add(t.line, fmt::format("{} takes one argument, {} given", t.text, e->args.size()));
      if (e->args.empty()) return num(0);
    }
    return e;
  }
};

/// Checks an emitted ST text; the code is usable (interpretable) when no problem was found.
Code check_st(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr) {
  return StReader(text, p, o, pr).read();
}

// ---------------------------------------------------------------------------------------------
// Octave reader (function [outs] = id_fn(ins), X = zeros(r, c);, t = ...;, X(i) / X(i, j))

std::vector<Token> lex_octave(const std::string& s, Problems& pr) {
  std::vector<Token> out;
  int line = 1;
  size_t i = 0;
  const size_t n = s.size();
  auto at = [&](size_t k) { return k < n ? s[k] : '\0'; };
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '%' || c == '#') {
      while (i < n && s[i] != '\n') ++i;
    } else if (is_letter(c) || c == '_') {
      size_t j = i;
      while (j < n && (is_letter(s[j]) || is_digit(s[j]) || s[j] == '_')) ++j;
      out.push_back({Tk::Ident, s.substr(i, j - i), line});
      i = j;
    } else if (is_digit(c) || (c == '.' && is_digit(at(i + 1)))) {
      size_t j = i;
      bool real = false;
      while (is_digit(at(j))) ++j;
      if (at(j) == '.') {
        real = true;
        ++j;
        while (is_digit(at(j))) ++j;
      }
      if (at(j) == 'e' || at(j) == 'E') {
        real = true;
        size_t k = j + 1;
        if (at(k) == '+' || at(k) == '-') ++k;
        if (!is_digit(at(k))) pr.add(line, "malformed number");
        j = k;
        while (is_digit(at(j))) ++j;
      }
      if (is_letter(at(j)) || at(j) == '_') pr.add(line, "malformed number");
      Token t{real ? Tk::Real : Tk::Int, s.substr(i, j - i), line};
      t.real = std::strtod(t.text.c_str(), nullptr);
      t.integer = std::strtol(t.text.c_str(), nullptr, 10);
      out.push_back(t);
      i = j;
    } else if (std::string("()[],;=+-*/").find(c) != std::string::npos) {
      out.push_back({Tk::Sym, std::string(1, c), line});
      ++i;
    } else {
      pr.add(line, fmt::format("unexpected character '{}'", c));
      ++i;
    }
  }
  out.push_back({Tk::End, "", line});
  return out;
}

class OctaveReader {
 public:
  OctaveReader(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr)
      : toks_(lex_octave(text, pr)), p_(p), o_(o), pr_(pr) {}

  Code read() {
    try {
      parse();
    } catch (const Abort&) {
    }
    return std::move(code_);
  }

 private:
  struct Abort {};
  struct Array {
    int var = -1;
    int rows = 0, cols = 0;
    bool output = false;
    bool zeroed = false;
  };

  std::vector<Token> toks_;
  size_t pos_ = 0;
  const Program& p_;
  const EmitOptions& o_;
  Problems& pr_;
  Code code_;
  std::map<std::string, Array> arrays_;  // inputs and outputs (case-sensitive, as Octave)
  std::map<std::string, int> temps_;     // temporary -> slot
  std::vector<char> assigned_;

  const Token& tok() const { return toks_[pos_]; }
  const Token& ahead(size_t k = 1) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  static bool sym(const Token& t, const char* s) { return t.kind == Tk::Sym && t.text == s; }
  [[noreturn]] void fail(const std::string& what) {
    pr_.add(tok().line, what + ", found " + describe(tok()));
    throw Abort{};
  }
  void expect_sym(const char* s) {
    if (!sym(tok(), s)) fail(fmt::format("expected '{}'", s));
    ++pos_;
  }
  std::string ident() {
    if (tok().kind != Tk::Ident) fail("expected a name");
    return toks_[pos_++].text;
  }
  int new_slot() {
    assigned_.push_back(0);
    return code_.memory++;
  }

  void parse() {
    if (!(tok().kind == Tk::Ident && tok().text == "function")) fail("expected 'function'");
    ++pos_;
    const int line = tok().line;
    std::vector<std::string> outs, ins;
    expect_sym("[");
    while (!sym(tok(), "]")) {
      outs.push_back(ident());
      if (sym(tok(), ",")) ++pos_;
    }
    ++pos_;
    expect_sym("=");
    const std::string name = ident();
    if (name != o_.id + "_" + p_.function)
      pr_.add(line, fmt::format("function named '{}', expected '{}_{}'", name, o_.id, p_.function));
    expect_sym("(");
    while (!sym(tok(), ")")) {
      ins.push_back(ident());
      if (sym(tok(), ",")) ++pos_;
    }
    ++pos_;
    auto names = [](const std::vector<ArraySpec>& v) {
      std::vector<std::string> r;
      for (const ArraySpec& a : v) r.push_back(a.name);
      return r;
    };
    if (outs != names(p_.outputs)) pr_.add(line, "output list differs from the program's outputs");
    if (ins != names(p_.inputs)) pr_.add(line, "input list differs from the program's inputs");
    auto add = [&](const std::vector<ArraySpec>& specs, bool output, std::vector<int>& offsets) {
      for (const ArraySpec& a : specs) {
        Array arr{static_cast<int>(code_.vars.size()), a.rows, a.cols, output, false};
        Var v;
        v.kind = output ? Var::Output : Var::Input;
        v.name = a.name;
        v.offset = code_.memory;
        v.size = a.size();
        code_.vars.push_back(v);
        offsets.push_back(code_.memory);
        for (int k = 0; k < a.size(); ++k) new_slot();
        arrays_[a.name] = arr;
      }
    };
    add(p_.inputs, false, code_.input_offset);
    add(p_.outputs, true, code_.output_offset);
    while (!(tok().kind == Tk::Ident && tok().text == "end")) {
      if (tok().kind == Tk::End) fail("missing 'end'");
      statement();
    }
    ++pos_;
    if (tok().kind != Tk::End) pr_.add(tok().line, "text after 'end'");
    for (const auto& [nm, a] : arrays_) {
      if (!a.output) continue;
      if (!a.zeroed) pr_.add(line, fmt::format("output '{}' is not initialised with zeros", nm));
      const Var& v = code_.vars[static_cast<size_t>(a.var)];
      for (int k = 0; k < v.size; ++k)
        if (!assigned_[static_cast<size_t>(v.offset + k)]) {
          pr_.add(line, fmt::format("output element {}[{}] is never assigned", nm, k + 1));
          break;
        }
    }
  }

  void statement() {
    const int line = tok().line;
    const std::string name = ident();
    auto arr = arrays_.find(name);
    if (arr != arrays_.end() && sym(tok(), "=")) {  // X = zeros(r, c);
      ++pos_;
      if (!arr->second.output) pr_.add(line, fmt::format("input '{}' is assigned", name));
      if (!(tok().kind == Tk::Ident && tok().text == "zeros")) fail("expected zeros(r, c)");
      ++pos_;
      expect_sym("(");
      const long r = tok().kind == Tk::Int ? tok().integer : -1;
      ++pos_;
      expect_sym(",");
      const long c = tok().kind == Tk::Int ? tok().integer : -1;
      ++pos_;
      expect_sym(")");
      expect_sym(";");
      if (r != arr->second.rows || c != arr->second.cols)
        pr_.add(line, fmt::format("zeros({}, {}) for '{}', expected zeros({}, {})", r, c, name, arr->second.rows,
                                  arr->second.cols));
      arr->second.zeroed = true;
      return;
    }
    Stmt s;
    s.line = line;
    if (arr != arrays_.end()) {
      if (!arr->second.output) pr_.add(line, fmt::format("input '{}' is assigned", name));
      if (!arr->second.zeroed) pr_.add(line, fmt::format("'{}' assigned before zeros()", name));
      s.slot = element(arr->second, name, line);
    } else {
      if (temps_.count(name)) pr_.add(line, fmt::format("'{}' assigned twice", name));
      if (sym(tok(), "(")) fail("indexed assignment to an unknown array");
    }
    expect_sym("=");
    s.rhs = sum();
    expect_sym(";");
    if (arr == arrays_.end()) {
      if (!temps_.count(name)) temps_[name] = new_slot();
      s.slot = temps_[name];
    }
    if (s.slot >= 0) {
      if (arr != arrays_.end() && assigned_[static_cast<size_t>(s.slot)])
        pr_.add(line, fmt::format("'{}' element assigned twice", name));
      assigned_[static_cast<size_t>(s.slot)] = 1;
    }
    ++code_.statements;
    code_.body.push_back(std::move(s));
  }

  /// X(i) or X(i, j) (1-based, Octave: one index is column-major linear); the row-major slot.
  int element(const Array& a, const std::string& name, int line) {
    expect_sym("(");
    std::vector<long> idx;
    while (true) {
      if (tok().kind != Tk::Int) fail(fmt::format("index of '{}' is not an integer", name));
      idx.push_back(tok().integer);
      ++pos_;
      if (!sym(tok(), ",")) break;
      ++pos_;
    }
    expect_sym(")");
    long r = 0, c = 0;
    if (idx.size() == 1) {
      if (idx[0] < 1 || idx[0] > static_cast<long>(a.rows) * a.cols) {
        pr_.add(line, fmt::format("index {} of '{}' out of range", idx[0], name));
        return -1;
      }
      r = (idx[0] - 1) % a.rows;
      c = (idx[0] - 1) / a.rows;
    } else if (idx.size() == 2) {
      if (idx[0] < 1 || idx[0] > a.rows || idx[1] < 1 || idx[1] > a.cols) {
        pr_.add(line, fmt::format("index ({}, {}) of '{}' out of range", idx[0], idx[1], name));
        return -1;
      }
      r = idx[0] - 1;
      c = idx[1] - 1;
    } else {
      pr_.add(line, fmt::format("'{}' with {} indices", name, idx.size()));
      return -1;
    }
    return code_.vars[static_cast<size_t>(a.var)].offset + static_cast<int>(r * a.cols + c);
  }

  // Octave precedence: + - (left) < * / (left) < unary minus
  ExprP sum() {
    ExprP l = term();
    while (sym(tok(), "+") || sym(tok(), "-")) {
      const Expr::Kind k = tok().text == "+" ? Expr::Add : Expr::Sub;
      ++pos_;
      l = node(k, std::move(l), term());
    }
    return l;
  }
  ExprP term() {
    ExprP l = unary();
    while (sym(tok(), "*") || sym(tok(), "/")) {
      const Expr::Kind k = tok().text == "*" ? Expr::Mul : Expr::Div;
      ++pos_;
      l = node(k, std::move(l), unary());
    }
    return l;
  }
  ExprP unary() {
    if (sym(tok(), "-")) {
      ++pos_;
      return node(Expr::Neg, unary());
    }
    if (sym(tok(), "+")) {
      ++pos_;
      return unary();
    }
    return primary();
  }
  ExprP primary() {
    const Token t = tok();
    if (t.kind == Tk::Real || t.kind == Tk::Int) {
      ++pos_;
      return num(t.real);
    }
    if (sym(t, "(")) {
      ++pos_;
      ExprP e = sum();
      expect_sym(")");
      return e;
    }
    if (t.kind != Tk::Ident) fail("expression expected");
    ++pos_;
    if (auto a = arrays_.find(t.text); a != arrays_.end()) {
      const int slot = element(a->second, t.text, t.line);
      if (slot < 0) return num(0);
      if (!assigned_[static_cast<size_t>(slot)] && a->second.output)
        pr_.add(t.line, fmt::format("output '{}' read before it is assigned", t.text));
      auto e = std::make_unique<Expr>();
      e->kind = Expr::Ref;
      e->slot = slot;
      return e;
    }
    if (auto it = temps_.find(t.text); it != temps_.end()) {
      if (sym(tok(), "(")) fail(fmt::format("scalar '{}' indexed", t.text));
      auto e = std::make_unique<Expr>();
      e->kind = Expr::Ref;
      e->slot = it->second;
      return e;
    }
    static const std::map<std::string, std::pair<Fn, size_t>> fns = {{"sin", {Fn::Sin, 1}},
                                                                     {"cos", {Fn::Cos, 1}},
                                                                     {"sqrt", {Fn::Sqrt, 1}},
                                                                     {"atan2", {Fn::Atan2, 2}},
                                                                     {"sign", {Fn::Sign, 1}}};
    const auto f = fns.find(t.text);
    if (f == fns.end() || !sym(tok(), "(")) {
      pr_.add(t.line, fmt::format("'{}' is neither a variable defined before nor a known function", t.text));
      return num(0);
    }
    ++pos_;
    auto e = std::make_unique<Expr>();
    e->kind = Expr::Call;
    e->fn = f->second.first;
    while (true) {
      e->args.push_back(sum());
      if (!sym(tok(), ",")) break;
      ++pos_;
    }
    expect_sym(")");
    if (e->args.size() != f->second.second) {
      pr_.add(t.line, fmt::format("{} takes {} arguments, {} given", t.text, f->second.second, e->args.size()));
      return num(0);
    }
    return e;
  }
};

Code read_octave(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr) {
  return OctaveReader(text, p, o, pr).read();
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
