/// \file code_reader.cpp
/// Tokens, expression nodes and the interpreter of the readers of emitted text.
#include "support/code_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace loopdyn::test {

std::string describe(const Token& t) { return t.kind == Tk::End ? "end of text" : "'" + t.text + "'"; }

ExprP num(double v) {
  auto e = std::make_unique<Expr>();
  e->value = v;
  return e;
}
ExprP node(Expr::Kind k, ExprP a, ExprP b, bool boolean) {
  auto e = std::make_unique<Expr>();
  e->kind = k;
  e->boolean = boolean;
  e->args.push_back(std::move(a));
  if (b) e->args.push_back(std::move(b));
  return e;
}

namespace {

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
    case Expr::Or: return test(*e.args[0], m) || test(*e.args[1], m);
    case Expr::Not: return !test(*e.args[0], m);
    case Expr::Num: return e.value != 0;  // TRUE, FALSE
    case Expr::Ref: return m[static_cast<size_t>(e.slot)] != 0;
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
        case Fn::Pow: return std::pow(a, eval(*e.args[1], m));
      }
      break;
    }
    default: break;
  }
  throw std::logic_error("boolean expression used as a number");
}

/// Runs the statements; returns true when a RETURN ended the call.
bool exec(const std::vector<Stmt>& body, std::vector<double>& m) {
  for (const Stmt& s : body) {
    if (s.is_return) return true;
    if (!s.is_if) {
      m[static_cast<size_t>(s.slot)] = s.rhs->boolean ? (test(*s.rhs, m) ? 1.0 : 0.0) : eval(*s.rhs, m);
      continue;
    }
    bool taken = false;
    for (size_t k = 0; k < s.conds.size() && !taken; ++k)
      if (test(*s.conds[k], m)) {
        if (exec(s.branches[k], m)) return true;
        taken = true;
      }
    if (!taken && s.has_else && exec(s.otherwise, m)) return true;
  }
  return false;
}

}  // namespace

std::vector<std::vector<double>> run(const Code& c, const codegen::Program& p,
                                     const std::vector<std::vector<double>>& in) {
  std::vector<double> m(static_cast<size_t>(c.memory), std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < p.inputs.size(); ++k) std::copy(in[k].begin(), in[k].end(), m.begin() + c.input_offset[k]);
  exec(c.body, m);
  std::vector<std::vector<double>> out;
  for (size_t k = 0; k < p.outputs.size(); ++k)
    out.emplace_back(m.begin() + c.output_offset[k], m.begin() + c.output_offset[k] + p.outputs[k].size());
  return out;
}

BlockResult run_block(const Code& c, const codegen::Program& p, const std::vector<std::vector<double>>& in,
                      std::vector<double>* memory) {
  std::vector<double> local;
  std::vector<double>& m = memory ? *memory : local;
  if (m.size() != static_cast<size_t>(c.memory)) m.assign(static_cast<size_t>(c.memory), 0.0);
  for (size_t k = 0; k < p.inputs.size(); ++k) std::copy(in[k].begin(), in[k].end(), m.begin() + c.input_offset[k]);
  if (c.eno_slot >= 0) m[static_cast<size_t>(c.eno_slot)] = 1;
  exec(c.body, m);
  BlockResult r;
  for (size_t k = 0; k < p.outputs.size(); ++k)
    r.outputs.emplace_back(m.begin() + c.output_offset[k], m.begin() + c.output_offset[k] + p.outputs[k].size());
  if (c.valid_slot >= 0) r.valid = m[static_cast<size_t>(c.valid_slot)] != 0;
  if (c.status_slot >= 0) r.status = static_cast<int>(m[static_cast<size_t>(c.status_slot)]);
  if (c.eno_slot >= 0) r.eno = m[static_cast<size_t>(c.eno_slot)] != 0;
  return r;
}

}  // namespace loopdyn::test
