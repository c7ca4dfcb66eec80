#include "loopdyn/codegen/expr.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>

namespace loopdyn::codegen {

const char* op_name(Op op) {
  switch (op) {
    case Op::Const: return "const";
    case Op::Input: return "input";
    case Op::Add: return "add";
    case Op::Sub: return "sub";
    case Op::Mul: return "mul";
    case Op::Div: return "div";
    case Op::Neg: return "neg";
    case Op::Sin: return "sin";
    case Op::Cos: return "cos";
    case Op::Sqrt: return "sqrt";
    case Op::Pow: return "pow";
    case Op::Atan2: return "atan2";
    case Op::Sign: return "sign";
  }
  return "?";
}

namespace {

thread_local Graph* g_current = nullptr;

/// Constants within 1e-14 (relative above 1) of an integer are that integer: rounding of exact
/// geometry such as cos(pi/2) = 6.1e-17 or sin(pi) = 1.2e-16.
double snap(double v) {
  if (!std::isfinite(v)) return v;
  const double r = std::round(v);
  if (std::abs(v - r) <= 1e-14 * std::max(1.0, std::abs(v))) return r == 0 ? 0.0 : r;  // no -0
  return v;
}

double sign_of(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

}  // namespace

size_t Graph::KeyHash::operator()(const Key& k) const {
  std::uint64_t h = static_cast<std::uint64_t>(k.op) * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.a)) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.b)) + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  h ^= k.bits + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
  return static_cast<size_t>(h);
}

Graph::Graph() {
  intern(Op::Const, -1, -1, 0.0, 0.0);  // kZero
  intern(Op::Const, -1, -1, 1.0, 1.0);  // kOne
}

int Graph::intern(Op op, int a, int b, double c, double value) {
  const Key key{op, a, b, op == Op::Const ? std::bit_cast<std::uint64_t>(c) : 0};
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  n.c = c;
  n.value = value;
  nodes_.push_back(n);
  const int id = static_cast<int>(nodes_.size()) - 1;
  index_.emplace(key, id);
  return id;
}

void Graph::add_guard(Guard::Kind kind, int id, double scale) {
  if (is_const(id)) return;  // a structural value: nothing to check at run time
  for (const Guard& g : guards_)
    if (g.node == id && g.kind == kind) return;
  guards_.push_back(Guard{kind, id, std::abs(scale)});
}

std::vector<int> Graph::add_input_array(const std::string& name, const std::vector<double>& values) {
  const int array = static_cast<int>(array_names_.size());
  array_names_.push_back(name);
  array_sizes_.push_back(static_cast<int>(values.size()));
  std::vector<int> ids;
  for (size_t i = 0; i < values.size(); ++i) {
    Node n;
    n.op = Op::Input;
    n.input = static_cast<int>(inputs_.size());
    n.value = values[i];
    inputs_.push_back({array, static_cast<int>(i)});
    nodes_.push_back(n);
    ids.push_back(static_cast<int>(nodes_.size()) - 1);
  }
  return ids;
}

int Graph::constant(double v) {
  v = snap(v);
  if (v == 0) return kZero;
  if (v == 1) return kOne;
  return intern(Op::Const, -1, -1, v, v);
}

int Graph::neg(int a) {
  if (is_const(a)) return constant(-cval(a));
  if (is_neg(a)) return arg(a);
  return intern(Op::Neg, a, -1, 0, -val(a));
}

int Graph::add(int a, int b) {
  if (is_const(a) && is_const(b)) return constant(cval(a) + cval(b));
  if (a == kZero) return b;
  if (b == kZero) return a;
  if (is_neg(b)) return sub(a, arg(b));
  if (is_neg(a)) return sub(b, arg(a));
  if (is_const(b) && cval(b) < 0) return sub(a, constant(-cval(b)));
  if (is_const(a) && cval(a) < 0) return sub(b, constant(-cval(a)));
  if (a > b) std::swap(a, b);
  return intern(Op::Add, a, b, 0, val(a) + val(b));
}

int Graph::sub(int a, int b) {
  if (is_const(a) && is_const(b)) return constant(cval(a) - cval(b));
  if (a == b) return kZero;
  if (b == kZero) return a;
  if (a == kZero) return neg(b);
  if (is_neg(b)) return add(a, arg(b));
  if (is_neg(a)) return neg(add(arg(a), b));
  if (is_const(b) && cval(b) < 0) return add(a, constant(-cval(b)));
  return intern(Op::Sub, a, b, 0, val(a) - val(b));
}

int Graph::mul(int a, int b) {
  if (is_const(a) && is_const(b)) return constant(cval(a) * cval(b));
  if (a == kZero || b == kZero) return kZero;
  if (a == kOne) return b;
  if (b == kOne) return a;
  if (is_neg(a)) return neg(mul(arg(a), b));
  if (is_neg(b)) return neg(mul(a, arg(b)));
  if (is_const(a) && cval(a) < 0) return neg(mul(constant(-cval(a)), b));
  if (is_const(b) && cval(b) < 0) return neg(mul(a, constant(-cval(b))));
  if (a > b) std::swap(a, b);
  return intern(Op::Mul, a, b, 0, val(a) * val(b));
}

int Graph::div(int a, int b) {
  if (b == kZero) throw std::domain_error("code generation: division by a structural zero");
  if (is_const(a) && is_const(b)) return constant(cval(a) / cval(b));
  if (a == kZero) return kZero;
  if (b == kOne) return a;
  if (is_const(b)) return mul(a, constant(1.0 / cval(b)));
  if (is_neg(a)) return neg(div(arg(a), b));
  if (is_neg(b)) return neg(div(a, arg(b)));
  if (a == b) return kOne;
  return intern(Op::Div, a, b, 0, val(a) / val(b));
}

int Graph::sin(int a) {
  if (is_const(a)) return constant(std::sin(cval(a)));
  if (is_neg(a)) return neg(sin(arg(a)));
  return intern(Op::Sin, a, -1, 0, std::sin(val(a)));
}

int Graph::cos(int a) {
  if (is_const(a)) return constant(std::cos(cval(a)));
  if (is_neg(a)) return cos(arg(a));
  return intern(Op::Cos, a, -1, 0, std::cos(val(a)));
}

int Graph::sqrt(int a) {
  if (is_const(a)) return constant(std::sqrt(cval(a)));
  return intern(Op::Sqrt, a, -1, 0, std::sqrt(val(a)));
}

int Graph::pow(int a, double e) {
  if (e == 1) return a;
  if (is_const(a)) return constant(std::pow(cval(a), e));
  return intern(Op::Pow, a, constant(e), 0, std::pow(val(a), e));
}

int Graph::atan2(int y, int x) {
  if (is_const(y) && is_const(x)) return constant(std::atan2(cval(y), cval(x)));
  return intern(Op::Atan2, y, x, 0, std::atan2(val(y), val(x)));
}

int Graph::sign(int a) {
  if (is_const(a)) return constant(sign_of(cval(a)));
  if (is_neg(a)) return neg(sign(arg(a)));
  return intern(Op::Sign, a, -1, 0, sign_of(val(a)));
}

Graph& current_graph() {
  if (!g_current) throw std::logic_error("code generation: no current graph (use GraphScope)");
  return *g_current;
}

GraphScope::GraphScope(Graph& g) : previous_(g_current) { g_current = &g; }
GraphScope::~GraphScope() { g_current = previous_; }

}  // namespace loopdyn::codegen
