/// \file octave_reader.cpp
/// Octave reader (function [outs] = id_fn(ins), X = zeros(r, c);, t = ...;, X(i) / X(i, j)).
#include "support/octave_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <vector>

#include <fmt/format.h>

namespace loopdyn::test {

using codegen::ArraySpec;
using codegen::EmitOptions;
using codegen::Program;

namespace {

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
    static const std::map<std::string, std::pair<Fn, size_t>> fns = {{"sin", {Fn::Sin, 1}},   {"cos", {Fn::Cos, 1}},
                                                                     {"sqrt", {Fn::Sqrt, 1}}, {"atan2", {Fn::Atan2, 2}},
                                                                     {"sign", {Fn::Sign, 1}}, {"power", {Fn::Pow, 2}}};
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

}  // namespace

Code read_octave(const std::string& text, const Program& p, const EmitOptions& o, Problems& pr) {
  return OctaveReader(text, p, o, pr).read();
}

}  // namespace loopdyn::test
