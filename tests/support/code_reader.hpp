#pragma once
/// \file code_reader.hpp
/// What the readers of emitted text share (st_reader.hpp, octave_reader.hpp): character
/// classes, tokens, the problems a checker finds (each with its line), the program read from a
/// text (variables in a flat memory, expressions and statements) and one interpreter for it.
/// Written independently of the emitter: of src/codegen only the public Program interface is
/// used.

#include <cctype>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/codegen/program.hpp"

namespace loopdyn::test {

// ---------------------------------------------------------------------------------------------
// Characters

/// `s` with the ASCII letters in upper case.
inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}
/// `s` with the ASCII letters in lower case.
inline std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
/// Whether `c` is an ASCII letter (the letters of IEC and Octave identifiers).
inline bool is_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
/// Whether `c` is a decimal digit.
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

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

/// "'text'" of a token, or "end of text" (for "expected ..., found ..." messages).
std::string describe(const Token& t);

// ---------------------------------------------------------------------------------------------
// The checked program: variables in a flat memory, expressions and statements (shared by the
// ST and Octave readers, run by one interpreter)

enum class Fn { Sin, Cos, Sqrt, Atan, Abs, Atan2, Sign, Pow };

struct Expr {
  enum Kind { Num, Ref, Neg, Add, Sub, Mul, Div, Call, Lt, Gt, Le, Ge, Eq, Ne, And, Or, Not } kind = Num;
  double value = 0;
  int slot = -1;
  Fn fn = Fn::Sin;
  bool boolean = false;
  std::vector<std::unique_ptr<Expr>> args;
};
using ExprP = std::unique_ptr<Expr>;

/// The literal `v`.
ExprP num(double v);
/// The operation `k` on `a` (and `b`, when given); `boolean` marks a comparison or AND.
ExprP node(Expr::Kind k, ExprP a, ExprP b = nullptr, bool boolean = false);

struct Stmt {
  bool is_if = false;
  bool is_return = false;  ///< RETURN: ends the call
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
  enum Type { Real, Bool, Int } type = Real;  ///< BOOL: VALID, ENO; INT: STATUS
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
  std::vector<int> input_offset, output_offset;          ///< per program input / output array
  int statements = 0;                                    ///< assignments parsed (all branches)
  int valid_slot = -1, status_slot = -1, eno_slot = -1;  ///< the status outputs (ST), -1: none
};

/// What a block call gives: the outputs (as run()), and the status outputs (ST).
struct BlockResult {
  std::vector<std::vector<double>> outputs;
  bool valid = false, eno = false;
  int status = -1;
};

/// Runs checked code as a PLC runs a block: memory that the code does not assign keeps its value
/// from `memory` (a block instance; zero-initialised on a PLC, pass an empty vector for zeros),
/// ENO set TRUE before the body; the call ends at RETURN or at the end of the body.
BlockResult run_block(const Code& c, const codegen::Program& p, const std::vector<std::vector<double>>& in,
                      std::vector<double>* memory = nullptr);

/// Runs checked code on the program's inputs (in the order of p.inputs); returns the outputs
/// row-major, in the order of p.outputs, as codegen::evaluate. Memory not assigned reads as NaN.
std::vector<std::vector<double>> run(const Code& c, const codegen::Program& p,
                                     const std::vector<std::vector<double>>& in);

}  // namespace loopdyn::test
