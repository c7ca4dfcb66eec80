/// \file st_reader.cpp
/// IEC 61131-3 Structured Text: lexer, conformance checker and reader (check_st).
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

#include "support/st_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <set>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

namespace loopdyn::test {

using codegen::ArraySpec;
using codegen::EmitOptions;
using codegen::Program;

namespace {

// ---------------------------------------------------------------------------------------------
// Lexical rules, keywords, standard functions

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
      "EN", "ENO", "TRUE", "FALSE", "TIME", "TIME_OF_DAY", "TOD", "DATE", "DATE_AND_TIME", "DT", "BOOL", "BYTE", "WORD",
      "DWORD", "LWORD", "SINT", "INT", "DINT", "LINT", "USINT", "UINT", "UDINT", "ULINT", "REAL", "LREAL", "WSTRING",
      "STRING", "ANY", "ANY_DERIVED", "ANY_ELEMENTARY", "ANY_MAGNITUDE", "ANY_NUM", "ANY_REAL", "ANY_INT", "ANY_BIT",
      "ANY_STRING", "ANY_DATE", "TYPE", "END_TYPE", "ARRAY", "OF", "STRUCT", "END_STRUCT", "VAR_INPUT", "VAR_OUTPUT",
      "VAR_IN_OUT", "VAR_EXTERNAL", "VAR_GLOBAL", "END_VAR", "RETAIN", "NON_RETAIN", "R_EDGE", "F_EDGE", "AT",
      "FUNCTION", "END_FUNCTION", "VAR", "CONSTANT", "FUNCTION_BLOCK", "END_FUNCTION_BLOCK", "VAR_TEMP", "PROGRAM",
      "END_PROGRAM", "ACTION", "END_ACTION", "TRANSITION", "END_TRANSITION", "FROM", "TO", "INITIAL_STEP", "STEP",
      "END_STEP", "CONFIGURATION", "END_CONFIGURATION", "TASK", "RESOURCE", "ON", "END_RESOURCE", "VAR_CONFIG",
      "VAR_ACCESS", "WITH", "READ_WRITE", "READ_ONLY", "AND", "MOD", "OR", "XOR", "NOT", "RETURN", "IF", "THEN",
      "ELSIF", "ELSE", "END_IF", "CASE", "END_CASE", "FOR", "BY", "DO", "END_FOR", "WHILE", "END_WHILE", "REPEAT",
      "UNTIL", "END_REPEAT", "EXIT",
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
  static const std::set<std::string> k = {
      "ABS",  "SQRT",  "LN",    "LOG",    "EXP",    "SIN",    "COS",     "TAN",  "ASIN", "ACOS", "ATAN",
      "ADD",  "MUL",   "SUB",   "DIV",    "EXPT",   "MOVE",   "SHL",     "SHR",  "ROR",  "ROL",  "SEL",
      "MAX",  "MIN",   "LIMIT", "MUX",    "GT",     "GE",     "EQ",      "LT",   "LE",   "NE",   "LEN",
      "LEFT", "RIGHT", "MID",   "CONCAT", "INSERT", "DELETE", "REPLACE", "FIND", "TRUNC"};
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
// The reader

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
  std::unordered_map<std::string, int> index_;                       // lower-case name -> code_.vars index
  std::map<std::string, std::vector<std::pair<long, long>>> types_;  // upper-case type name -> its dimensions

  const Token& tok() const { return toks_[pos_]; }
  const Token& ahead(size_t k = 1) const { return toks_[std::min(pos_ + k, toks_.size() - 1)]; }
  static bool kw(const Token& t, const char* k) { return t.kind == Tk::Ident && upper(t.text) == k; }
  static bool sym(const Token& t, const char* s) { return t.kind == Tk::Sym && t.text == s; }
  static bool keyword(const Token& t) { return t.kind == Tk::Ident && st_keywords().count(upper(t.text)) > 0; }
  static bool var_section(const Token& t) {
    static const std::set<std::string> k = {"VAR",        "VAR_INPUT",    "VAR_OUTPUT", "VAR_IN_OUT", "VAR_TEMP",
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

  /// TYPE name : ARRAY[lo..hi(, lo..hi)] OF <real type>; ... END_TYPE blocks (data_type_declaration:
  /// TYPE type_declaration ';' {type_declaration ';'} END_TYPE), before the block that uses them.
  void type_blocks() {
    while (kw(tok(), "TYPE")) {
      ++pos_;
      if (kw(tok(), "END_TYPE")) pr_.add(tok().line, "TYPE END_TYPE without declarations");
      while (!kw(tok(), "END_TYPE")) {
        if (tok().kind == Tk::End) fail("missing END_TYPE");
        const Token name = ident();
        expect_sym(":");
        const int line = tok().line;
        if (!kw(tok(), "ARRAY")) fail("expected an ARRAY type");
        std::vector<std::pair<long, long>> dims = array_dims(line);
        if (tok().kind != Tk::Ident) fail("expected a type name");
        if (upper(tok().text) != type_name())
          pr_.add(tok().line, fmt::format("element type {}, expected {}", tok().text, type_name()));
        ++pos_;
        expect_sym(";");
        if (types_.count(upper(name.text))) pr_.add(name.line, fmt::format("type '{}' declared twice", name.text));
        types_[upper(name.text)] = dims;
      }
      ++pos_;
    }
  }

  /// ARRAY '[' subrange {',' subrange} ']' OF (the element type follows).
  std::vector<std::pair<long, long>> array_dims(int line) {
    std::vector<std::pair<long, long>> dims;
    expect_kw("ARRAY");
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
    return dims;
  }

  void parse() {
    type_blocks();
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
      else if (section != "VAR_TEMP")
        pr_.add(line, fmt::format("{} section not expected in the generated block", section));
      order.push_back(section);
      if (kw(tok(), "END_VAR")) pr_.add(line, section + " END_VAR without declarations");
      declarations(kind);
    }
    const bool order_ok = order == std::vector<std::string>{"VAR_INPUT", "VAR_OUTPUT"} ||
                          order == std::vector<std::string>{"VAR_INPUT", "VAR_OUTPUT", "VAR_TEMP"};
    if (!order_ok) pr_.add(fb_line, "sections must be VAR_INPUT, VAR_OUTPUT and optionally VAR_TEMP, in this order");
    interface(Var::Input, p_.inputs, "input", code_.input_offset);
    interface(Var::Output, p_.outputs, "output", code_.output_offset);
    status_outputs();
    // ENO: the implicit output of every block (IEC 61131-3 2.5.1.2), TRUE on entry
    Token eno{Tk::Ident, "ENO", fb_line};
    declare(eno, Var::Output, {}, Var::Bool, true);
    code_.eno_slot = code_.vars.back().offset;

    std::vector<char> assigned(static_cast<size_t>(code_.memory), 0);
    assigned[static_cast<size_t>(code_.eno_slot)] = 1;
    code_.body = statements(assigned, {"END_FUNCTION_BLOCK"});
    const bool returned = returned_;
    expect_kw("END_FUNCTION_BLOCK");
    if (tok().kind != Tk::End) pr_.add(tok().line, "text after END_FUNCTION_BLOCK");
    if (returned) return;  // the last statement is a RETURN: its checks were made there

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
        dims = array_dims(line);
        // an anonymous array type in the interface cannot take a variable of a named type
        // (MatIEC: "Data type incompatibility between parameter ... and value being passed")
        if (kind != Var::Temp) pr_.add(line, "anonymous ARRAY type in the interface; declare a named type (TYPE)");
      }
      if (tok().kind != Tk::Ident) fail("expected a type name");
      if (dims.empty()) {
        if (const auto it = types_.find(upper(tok().text)); it != types_.end()) {
          dims = it->second;
          ++pos_;
          if (sym(tok(), ":=")) fail("initial values are not expected in the generated declarations");
          expect_sym(";");
          for (const Token& t : names) declare(t, kind, dims, Var::Real);
          continue;
        }
        const std::string tn = upper(tok().text);
        if (tn.rfind("T_", 0) == 0)
          pr_.add(tok().line, fmt::format("type '{}' is not declared before its use", tok().text));
      }
      // VALID : BOOL and STATUS : INT are the status outputs; everything else is real
      Var::Type type = Var::Real;
      const std::string tn = upper(tok().text);
      const bool status_name =
          names.size() == 1 && (upper(names[0].text) == "VALID" || upper(names[0].text) == "STATUS");
      if (kind == Var::Output && dims.empty() && status_name) {
        type = upper(names[0].text) == "VALID" ? Var::Bool : Var::Int;
        const char* want = type == Var::Bool ? "BOOL" : "INT";
        if (tn != want)
          pr_.add(tok().line, fmt::format("{} has type {}, expected {}", names[0].text, tok().text, want));
      } else if (tn != type_name()) {
        pr_.add(tok().line, fmt::format("element type {}, expected {}", tok().text, type_name()));
      }
      ++pos_;
      if (sym(tok(), ":=")) fail("initial values are not expected in the generated declarations");
      expect_sym(";");
      for (const Token& t : names) declare(t, kind, dims, type);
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

  void declare(const Token& t, Var::Kind kind, const std::vector<std::pair<long, long>>& dims,
               Var::Type type = Var::Real, bool implicit = false) {
    const std::string key = lower(t.text);
    if (auto it = index_.find(key); it != index_.end()) {
      pr_.add(t.line, fmt::format("'{}' declared twice (identifiers are case-insensitive; first on line {})", t.text,
                                  code_.vars[static_cast<size_t>(it->second)].line));
      return;
    }
    if (st_standard_functions().count(upper(t.text)))
      pr_.add(t.line, fmt::format("'{}' shadows a standard function", t.text));
    if (!implicit && keyword(t)) pr_.add(t.line, fmt::format("'{}' is a keyword and cannot be declared", t.text));

    if (kind == Var::Temp && !dims.empty()) pr_.add(t.line, fmt::format("temporary '{}' is not a scalar", t.text));
    Var v;
    v.kind = kind;
    v.type = type;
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
      if (v.kind == kind && v.type == Var::Real) vs.push_back(&v);
    if (vs.size() != specs.size())
      pr_.add(toks_[0].line, fmt::format("{} {} arrays declared, the program has {}", vs.size(), what, specs.size()));
    offsets.assign(specs.size(), 0);
    for (size_t k = 0; k < std::min(vs.size(), specs.size()); ++k) {
      const Var& v = *vs[k];
      const ArraySpec& s = specs[k];
      offsets[k] = v.offset;
      if (v.name != s.name)
        pr_.add(v.line, fmt::format("{} {} declared as '{}', the program calls it '{}'", what, k + 1, v.name, s.name));
      std::vector<std::pair<long, long>> want{{1, s.rows}};  // a scalar for one element
      if (s.cols > 1) want.emplace_back(1, s.cols);
      if (s.size() == 1) want.clear();
      if (v.dims != want) {
        auto show = [](const std::vector<std::pair<long, long>>& d) {
          std::string r;
          for (const auto& [lo, hi] : d) r += fmt::format("{}{}..{}", r.empty() ? "" : ", ", lo, hi);
          return d.empty() ? std::string("a scalar") : "ARRAY[" + r + "]";
        };
        pr_.add(v.line, fmt::format("{} '{}' declared {}, the program's array is {} x {}: expected {}", what, v.name,
                                    show(v.dims), s.rows, s.cols, show(want)));
      }
    }
  }

  /// The status outputs VALID : BOOL and STATUS : INT, declared after the arrays.
  void status_outputs() {
    std::vector<const Var*> outs;
    for (const Var& v : code_.vars)
      if (v.kind == Var::Output) outs.push_back(&v);
    const size_t n = outs.size();
    const bool ok = n >= 2 && upper(outs[n - 2]->name) == "VALID" && upper(outs[n - 1]->name) == "STATUS";
    if (!ok) {
      pr_.add(toks_[0].line, "the outputs must end with VALID : BOOL and STATUS : INT");
      return;
    }
    code_.valid_slot = outs[n - 2]->offset;
    code_.status_slot = outs[n - 1]->offset;
  }

  bool status_var(int slot) const {
    return slot >= 0 && (slot == code_.valid_slot || slot == code_.status_slot || slot == code_.eno_slot);
  }

  /// Checks at a RETURN or the end of the body: every output element has a value (its result, or
  /// 0.0 on an invalid return) and VALID and STATUS are set.
  void check_outputs_set(const std::vector<char>& assigned, int line, const char* where) {
    int missing = 0;
    for (const Var& v : code_.vars)
      if (v.kind == Var::Output)
        for (int k = 0; k < v.size; ++k)
          if (!assigned[static_cast<size_t>(v.offset + k)] && ++missing <= 5)
            pr_.add(line, fmt::format("output {}[{}] (row-major index) is not set {}", v.name, k + 1, where));
  }

  std::vector<Stmt> statements(std::vector<char>& assigned, std::initializer_list<const char*> stops) {
    std::vector<Stmt> out;
    returned_ = false;
    while (true) {
      if (tok().kind == Tk::End) fail("unexpected end of text (END_FUNCTION_BLOCK missing?)");
      bool stop = false;
      for (const char* s : stops) stop = stop || kw(tok(), s);
      if (stop) break;
      if (returned_) pr_.add(tok().line, "statement after RETURN (never executed)");
      out.push_back(statement(assigned));
    }
    return out;
  }

  bool returned_ = false;  ///< the statement list parsed last ends every path with RETURN

  Stmt statement(std::vector<char>& assigned) {
    const int line = tok().line;
    if (kw(tok(), "IF")) return if_statement(assigned);
    if (kw(tok(), "RETURN")) {
      ++pos_;
      if (!sym(tok(), ";")) fail("';' missing after RETURN");
      ++pos_;
      check_outputs_set(assigned, line, "at this RETURN");
      for (int slot : {code_.valid_slot, code_.status_slot})
        if (slot >= 0 && !assigned[static_cast<size_t>(slot)])
          pr_.add(line, "VALID or STATUS is not set at this RETURN");
      returned_ = true;
      Stmt s;
      s.line = line;
      s.is_return = true;
      return s;
    }
    if (tok().kind != Tk::Ident || (keyword(tok()) && !kw(tok(), "ENO"))) fail("statement expected");
    Stmt s;
    s.line = line;
    const Token name = toks_[pos_++];
    const Var* v = lookup(name);
    if (v && v->kind == Var::Input)
      pr_.add(line, fmt::format("input '{}' is assigned (inputs are read-only)", name.text));
    const int slot = v ? indices(*v, line) : (skip_indices(), -1);
    expect_sym(":=");
    const Var::Type type = v ? v->type : Var::Real;
    if (type == Var::Int) {
      if (tok().kind != Tk::Int) fail(fmt::format("an integer literal expected for {}", name.text));
      s.rhs = num(static_cast<double>(toks_[pos_++].integer));
    } else {
      s.rhs = expression(assigned);
      if (type == Var::Real && s.rhs->boolean) pr_.add(line, "a boolean expression is assigned to a real variable");
      if (type == Var::Bool && !s.rhs->boolean)
        pr_.add(line, fmt::format("{} is BOOL, the expression is not boolean", name.text));
    }
    if (!sym(tok(), ";")) fail("';' missing at the end of the statement");
    ++pos_;
    s.slot = slot;
    ++code_.statements;
    if (slot >= 0 && !status_var(slot)) {
      // outputs are set to 0.0 (the invalid result) before they get their value once
      const bool zero = v->kind == Var::Output && s.rhs->kind == Expr::Num && s.rhs->value == 0 && !s.rhs->boolean;
      char& a = assigned[static_cast<size_t>(slot)];
      if (zero) {
        if (a != 1) a = 2;
      } else {
        if (a == 1)
          pr_.add(line, fmt::format("'{}' assigned twice on one path (each temporary and output element is assigned "
                                    "exactly once)",
                                    name.text));
        a = 1;
      }
    } else if (slot >= 0) {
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
      if (!returned_) after.push_back(std::move(b));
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
      if (!returned_) after.push_back(std::move(b));
    }
    if (!s.has_else) after.push_back(base);  // the path that takes no branch
    expect_kw("END_IF");
    if (!sym(tok(), ";")) fail("';' missing after END_IF");
    ++pos_;
    // each path that goes on assigns the same variables, so that after the IF they are assigned
    // exactly once (paths that end in RETURN do not go on; the status outputs are flags)
    returned_ = after.empty();
    if (returned_) return s;
    bool same = true;
    for (size_t k = 0; k < base.size(); ++k) {
      if (status_var(static_cast<int>(k))) continue;
      for (const auto& a : after) same = same && a[k] == after[0][k];
    }
    if (!same) {
      pr_.add(s.line, s.has_else ? "the branches of this IF assign different variables (assigned on some paths only)"
                                 : "IF without ELSE assigns variables on some paths only");
    }
    for (const auto& a : after)
      for (size_t k = 0; k < base.size(); ++k) assigned[k] = std::max(assigned[k], a[k]);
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

  // expression ::= conjunction { OR conjunction }   (XOR, MOD, ** are outside the subset)
  ExprP expression(const std::vector<char>& defined) {
    ExprP l = conjunction(defined);
    while (kw(tok(), "OR")) {
      const int line = tok().line;
      ++pos_;
      ExprP r = conjunction(defined);
      if (!l->boolean || !r->boolean) pr_.add(line, "OR needs boolean operands");
      l = node(Expr::Or, std::move(l), std::move(r), true);
    }
    if (kw(tok(), "XOR")) fail("XOR is outside the emitted subset");
    return l;
  }

  // conjunction ::= comparison { AND comparison }
  ExprP conjunction(const std::vector<char>& defined) {
    ExprP l = comparison(defined);
    while (kw(tok(), "AND") || sym(tok(), "&")) {
      const int line = tok().line;
      ++pos_;
      ExprP r = comparison(defined);
      if (!l->boolean || !r->boolean) pr_.add(line, "AND needs boolean operands");
      l = node(Expr::And, std::move(l), std::move(r), true);
    }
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
    if (kw(tok(), "NOT")) {  // NOT primary_expression
      const int line = tok().line;
      ++pos_;
      ExprP a = primary(defined);
      if (!a->boolean) pr_.add(line, "NOT needs a boolean operand");
      return node(Expr::Not, std::move(a), nullptr, true);
    }
    if (!sym(tok(), "-") && !sym(tok(), "+")) return primary(defined);
    const int line = tok().line;
    const bool minus = tok().text == "-";
    ++pos_;
    if (tok().kind == Tk::Real || tok().kind == Tk::Int) {
      if (tok().kind == Tk::Int)
        pr_.add(line,
                fmt::format("integer literal {} outside an array index (a real literal needs a '.')", tok().text));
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
    if (kw(t, "TRUE") || kw(t, "FALSE")) {
      ++pos_;
      ExprP e = num(kw(t, "TRUE") ? 1 : 0);
      e->boolean = true;
      return e;
    }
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
    static const std::map<std::string, Fn> allowed = {{"SIN", Fn::Sin},   {"COS", Fn::Cos}, {"SQRT", Fn::Sqrt},
                                                      {"ATAN", Fn::Atan}, {"ABS", Fn::Abs}, {"EXPT", Fn::Pow}};
    const auto it = allowed.find(upper(t.text));
    if (index_.count(lower(t.text))) pr_.add(t.line, fmt::format("'{}' is a variable, not a function", t.text));
    else if (it == allowed.end())
      pr_.add(t.line, fmt::format("'{}' is not a standard function of IEC 61131-3 (allowed here: SIN, COS, SQRT, "
                                  "ATAN, ABS, EXPT)",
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
    const size_t want = e->fn == Fn::Pow ? 2 : 1;  // EXPT(IN1, IN2) = IN1 ** IN2
    if (e->args.size() != want) {
      pr_.add(t.line,
              fmt::format("{} takes {} argument{}, {} given", t.text, want, want == 1 ? "" : "s", e->args.size()));
      if (e->args.empty()) return num(0);
    }
    return e;
  }
};

}  // namespace

Code check_st(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr) {
  return StReader(text, p, o, pr).read();
}

}  // namespace loopdyn::test
