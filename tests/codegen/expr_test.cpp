// The traced expression graph of code generation (include/loopdyn/codegen/expr.hpp): each local
// simplification the header promises, checked on the nodes it leaves (ids, operations, operands,
// node counts, values); hash-consing and the order of operands of + and *; snapping of
// constants; that the values at the trace point are those of the same formula in double (random
// expressions); GraphScope and input arrays; the limits expr.hpp states (relative snapping, tiny
// constants, the sign of zero).

#include "loopdyn/codegen/expr.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace loopdyn::codegen {
namespace {

/// A graph made current for the test, with the inputs q = (0.7, -1.3, 2.1).
class Expr : public ::testing::Test {
 protected:
  Expr() : scope_(g_) {
    const std::vector<int> q = g_.add_input_array("q", {0.7, -1.3, 2.1});
    a = Sym::node(q[0]);
    b = Sym::node(q[1]);
    c = Sym::node(q[2]);
  }

  const Node& node(const Sym& s) const { return g_.node(s.id); }
  size_t size() const { return g_.nodes().size(); }
  /// The constant node of value v, or -1 when there is none.
  int find_constant(double v) const {
    for (size_t i = 0; i < g_.nodes().size(); ++i)
      if (g_.nodes()[i].op == Op::Const && g_.nodes()[i].c == v) return static_cast<int>(i);
    return -1;
  }
  /// Expects `s` to be the node op(x, y) (y: none for unary operations).
  void expect_node(const Sym& s, Op op, const Sym& x, int y = -1) const {
    EXPECT_EQ(op_name(node(s).op), std::string(op_name(op))) << "node " << s.id;
    EXPECT_EQ(node(s).a, x.id) << "node " << s.id;
    EXPECT_EQ(node(s).b, y) << "node " << s.id;
  }

  Graph g_;
  GraphScope scope_;
  Sym a, b, c;
};

// ---------------------------------------------------------------------------------------------
// Graph, inputs, scope

TEST(ExprGraph, StartsWithZeroAndOne) {
  const Graph g;
  ASSERT_EQ(g.nodes().size(), 2u);
  EXPECT_EQ(g.node(Graph::kZero).op, Op::Const);
  EXPECT_EQ(g.node(Graph::kZero).c, 0.0);
  EXPECT_EQ(g.node(Graph::kZero).value, 0.0);
  EXPECT_EQ(g.node(Graph::kOne).op, Op::Const);
  EXPECT_EQ(g.node(Graph::kOne).c, 1.0);
  EXPECT_EQ(g.node(Graph::kOne).value, 1.0);
  EXPECT_TRUE(g.inputs().empty());
  EXPECT_TRUE(g.array_names().empty());
}

TEST(ExprGraph, InputArrays) {
  Graph g;
  const std::vector<int> q = g.add_input_array("q", {0.5, -2.0});
  const std::vector<int> none = g.add_input_array("none", {});
  const std::vector<int> qd = g.add_input_array("qd", {0.5});  // the same value as q[0]: another node
  EXPECT_EQ(q, (std::vector<int>{2, 3}));
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(qd, (std::vector<int>{4}));
  EXPECT_EQ(g.array_names(), (std::vector<std::string>{"q", "none", "qd"}));
  EXPECT_EQ(g.array_sizes(), (std::vector<int>{2, 0, 1}));
  ASSERT_EQ(g.inputs().size(), 3u);
  const int expected[3][2] = {{0, 0}, {0, 1}, {2, 0}};  // (array, index)
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(g.inputs()[k].array, expected[k][0]) << k;
    EXPECT_EQ(g.inputs()[k].index, expected[k][1]) << k;
  }
  const double values[3] = {0.5, -2.0, 0.5};
  for (int k = 0; k < 3; ++k) {
    const Node& n = g.node(2 + k);
    EXPECT_EQ(n.op, Op::Input);
    EXPECT_EQ(n.input, k);
    EXPECT_EQ(n.value, values[k]);
    EXPECT_EQ(n.a, -1);
    EXPECT_EQ(n.b, -1);
  }
  EXPECT_EQ(g.nodes().size(), 5u);
}

TEST(ExprGraph, ScopesNestAndRestore) {
  EXPECT_THROW(current_graph(), std::logic_error);  // no scope: no graph
  Graph outer, inner;
  {
    const GraphScope s1(outer);
    EXPECT_EQ(&current_graph(), &outer);
    const Sym x(2.5);
    {
      const GraphScope s2(inner);
      EXPECT_EQ(&current_graph(), &inner);
      const Sym y(3.5);
      EXPECT_EQ(inner.nodes().size(), 3u);
      EXPECT_EQ(inner.node(y.id).c, 3.5);
    }
    EXPECT_EQ(&current_graph(), &outer);
    EXPECT_EQ(outer.nodes().size(), 3u);  // 0, 1, 2.5: nothing of the inner scope
    EXPECT_EQ(x.value(), 2.5);
    const Sym z(4.5);
    EXPECT_EQ(outer.nodes().size(), 4u);
    EXPECT_EQ(inner.nodes().size(), 3u);
  }
  EXPECT_THROW(current_graph(), std::logic_error);
}

TEST(ExprGraph, OneCurrentGraphPerThread) {
  Graph mine, theirs;
  const GraphScope s(mine);
  bool threw = false;
  const Graph* seen = nullptr;
  std::thread t([&] {
    try {
      current_graph();
    } catch (const std::logic_error&) {
      threw = true;
    }
    const GraphScope st(theirs);
    seen = &current_graph();
    const Sym y(7.5);
  });
  t.join();
  EXPECT_TRUE(threw);  // this thread's scope is not the other's
  EXPECT_EQ(seen, &theirs);
  EXPECT_EQ(&current_graph(), &mine);
  EXPECT_EQ(mine.nodes().size(), 2u);
  EXPECT_EQ(theirs.nodes().size(), 3u);
}

TEST_F(Expr, SymBasics) {
  const Sym zero;
  EXPECT_EQ(zero.id, Graph::kZero);
  EXPECT_TRUE(zero.is_zero());
  EXPECT_FALSE(a.is_zero());
  EXPECT_EQ(a.value(), 0.7);
  EXPECT_EQ(value_of(b), -1.3);
  EXPECT_EQ(disc_value(c), 2.1);
  Sym d = a;
  const size_t n = size();
  clamp_rounding(d, 1.0);  // no clamp in generated code
  EXPECT_EQ(d.id, a.id);
  EXPECT_EQ(size(), n);
  // compound assignment is the binary operation
  Sym e = a;
  e += b;
  EXPECT_EQ(e.id, (a + b).id);
  e -= c;
  EXPECT_EQ(e.id, (a + b - c).id);
  e *= a;
  EXPECT_EQ(e.id, ((a + b - c) * a).id);
  e /= b;
  EXPECT_EQ(e.id, ((a + b - c) * a / b).id);
}

TEST(ExprGraph, OperationNames) {
  const std::vector<std::pair<Op, std::string>> names = {
      {Op::Const, "const"}, {Op::Input, "input"}, {Op::Add, "add"},     {Op::Sub, "sub"},
      {Op::Mul, "mul"},     {Op::Div, "div"},     {Op::Neg, "neg"},     {Op::Sin, "sin"},
      {Op::Cos, "cos"},     {Op::Sqrt, "sqrt"},   {Op::Atan2, "atan2"}, {Op::Sign, "sign"}};
  for (const auto& [op, name] : names) EXPECT_EQ(op_name(op), name);
}

// ---------------------------------------------------------------------------------------------
// Constants: folding, interning, snapping

TEST_F(Expr, ConstantsAreFolded) {
  const size_t n = size();
  const Sym two(2.0), three(3.0);
  EXPECT_EQ(size(), n + 2);
  const auto expect_const = [&](const Sym& s, double v, const char* what) {
    EXPECT_EQ(node(s).op, Op::Const) << what;
    EXPECT_EQ(node(s).c, v) << what;
    EXPECT_EQ(node(s).value, v) << what;
  };
  expect_const(two + three, 5, "2 + 3");
  expect_const(two - three, -1, "2 - 3");
  expect_const(two * three, 6, "2 * 3");
  expect_const(three / two, 1.5, "3 / 2");
  expect_const(-three, -3, "-3");
  expect_const(sin(two), std::sin(2.0), "sin 2");
  expect_const(cos(two), std::cos(2.0), "cos 2");
  expect_const(sqrt(two), std::sqrt(2.0), "sqrt 2");
  expect_const(atan2(two, -three), std::atan2(2.0, -3.0), "atan2(2, -3)");
  expect_const(sign(-three), -1, "sign -3");
  // nothing but constants was added
  for (size_t i = n; i < size(); ++i) EXPECT_EQ(g_.nodes()[i].op, Op::Const) << i;
  // (2 + 3) * 4 - 20 = 0: folded to the zero node
  EXPECT_EQ(((two + three) * Sym(4.0) - Sym(20.0)).id, Graph::kZero);
}

TEST_F(Expr, ConstantsAreInterned) {
  const Sym x(2.5);
  const size_t n = size();
  EXPECT_EQ(Sym(2.5).id, x.id);
  EXPECT_EQ(size(), n);
  EXPECT_NE(Sym(-2.5).id, x.id);
  EXPECT_EQ(Sym(0.0).id, Graph::kZero);
  EXPECT_EQ(Sym(-0.0).id, Graph::kZero);
  EXPECT_EQ(Sym(1.0).id, Graph::kOne);
  EXPECT_EQ((Sym(0.5) + Sym(0.5)).id, Graph::kOne);
}

TEST_F(Expr, ConstantsNearAnIntegerSnap) {
  EXPECT_EQ(Sym(1 + 1e-15).id, Graph::kOne);
  EXPECT_EQ(Sym(1 - 5e-15).id, Graph::kOne);
  EXPECT_EQ(Sym(3e-15).id, Graph::kZero);
  EXPECT_EQ(Sym(-3e-15).id, Graph::kZero);  // no -0 either
  const Sym minus_one(-1 + 5e-15);
  EXPECT_EQ(node(minus_one).c, -1.0);
  EXPECT_EQ(node(minus_one).value, -1.0);
  EXPECT_EQ(minus_one.id, Sym(-1.0).id);
  // a folded result snaps: 0.5 + (0.5 + 1e-15), sqrt(2)^2 = 2 + 4.4e-16, and the example of the
  // header, cos(pi/2) = 6.1e-17, and sin(pi) = 1.2e-16
  EXPECT_EQ((Sym(0.5) + Sym(0.5 + 1e-15)).id, Graph::kOne);
  const Sym two = sqrt(Sym(2.0)) * sqrt(Sym(2.0));
  EXPECT_EQ(node(two).c, 2.0);
  EXPECT_EQ(cos(Sym(std::numbers::pi / 2)).id, Graph::kZero);
  EXPECT_EQ(sin(Sym(std::numbers::pi)).id, Graph::kZero);
  EXPECT_EQ(node(cos(Sym(std::numbers::pi))).c, -1.0);
  // ... so that the structural zero propagates: a * cos(pi/2) is no node
  const Sym cos_half_pi = cos(Sym(std::numbers::pi / 2));
  const size_t n = size();
  EXPECT_EQ((a * cos_half_pi).id, Graph::kZero);
  EXPECT_EQ((b + a * cos_half_pi).id, b.id);
  EXPECT_EQ(size(), n);

  // not within 1e-14: kept exactly
  EXPECT_EQ(node(Sym(1 + 1e-13)).c, 1 + 1e-13);
  EXPECT_EQ(node(Sym(1 + 2e-14)).c, 1 + 2e-14);
  EXPECT_EQ(node(Sym(2e-14)).c, 2e-14);
  EXPECT_EQ(node(Sym(0.5 + 1e-15)).c, 0.5 + 1e-15);
  EXPECT_EQ(node(Sym(1 + 1e-13) - Sym(1.0)).c, (1 + 1e-13) - 1.0);
  // only constants snap: values of traced nodes are kept
  Graph g;
  const GraphScope s(g);
  const Sym x = Sym::node(g.add_input_array("x", {1 + 1e-15})[0]);
  EXPECT_EQ(x.value(), 1 + 1e-15);
  EXPECT_EQ((x * x).value(), (1 + 1e-15) * (1 + 1e-15));
}

// Snapping is within 1e-14 * max(1, |c|) of an integer: relative above magnitude 1.
TEST_F(Expr, SnapsRelativeAboveOne) {
  EXPECT_EQ(node(Sym(1000 + 5e-12)).c, 1000.0);        // 5e-12 < 1e-11
  EXPECT_EQ(node(Sym(1000 + 2e-11)).c, 1000 + 2e-11);  // 2e-11 > 1e-11: kept
  EXPECT_EQ(node(Sym(3 + 2e-14)).c, 3.0);              // 2e-14 < 3e-14
  EXPECT_EQ(node(Sym(3 + 8e-14)).c, 3 + 8e-14);        // kept
}

// A constant of magnitude below 1e-14 is the structural zero, so x / c with |c| > 1e14 is 0 (the
// generator's constants are far from that scale; expr.hpp says so).
TEST_F(Expr, TinyConstantsAreTheStructuralZero) {
  EXPECT_EQ(Sym(1e-15).id, Graph::kZero);
  EXPECT_EQ((a / Sym(1e15)).id, Graph::kZero);
  EXPECT_EQ((a * Sym(1e-15)).id, Graph::kZero);
  EXPECT_NE(Sym(1e-13).id, Graph::kZero);
}

// Signs of zero are not tracked: the structural zero is +0, so atan2(b * 0, b) with b < 0 is +pi
// (double gives -pi for -0 * ...: the same angle).
TEST_F(Expr, TheStructuralZeroIsPositive) {
  ASSERT_LT(b.value(), 0);
  EXPECT_EQ((b * Sym(0.0)).id, Graph::kZero);
  EXPECT_EQ(atan2(b * Sym(0.0), b).value(), std::numbers::pi);
  EXPECT_EQ(std::atan2(b.value() * 0.0, b.value()), -std::numbers::pi);
}

// ---------------------------------------------------------------------------------------------
// Removals

TEST_F(Expr, NeutralAndAbsorbingOperandsAreRemoved) {
  const Sym ab = a * b;
  const size_t n = size();
  const Sym zero(0.0), one(1.0);
  EXPECT_EQ((ab + zero).id, ab.id);
  EXPECT_EQ((zero + ab).id, ab.id);
  EXPECT_EQ((ab - zero).id, ab.id);
  EXPECT_EQ((ab * one).id, ab.id);
  EXPECT_EQ((one * ab).id, ab.id);
  EXPECT_EQ((ab * zero).id, Graph::kZero);
  EXPECT_EQ((zero * ab).id, Graph::kZero);
  EXPECT_EQ((ab / one).id, ab.id);
  EXPECT_EQ((ab - ab).id, Graph::kZero);
  EXPECT_EQ((a - a).id, Graph::kZero);
  EXPECT_EQ((ab - b * a).id, Graph::kZero);  // b*a is a*b
  EXPECT_EQ((-(-ab)).id, ab.id);             // the inner -ab is one new node
  EXPECT_EQ(size(), n + 1);
  EXPECT_EQ((zero - ab).id, (-ab).id);  // 0 - x = -x
  EXPECT_EQ(size(), n + 1);
}

TEST_F(Expr, DivisionByAConstantIsAMultiplication) {
  const Sym quarter = a / Sym(4.0);
  expect_node(quarter, Op::Mul, a, find_constant(0.25));
  EXPECT_EQ(node(quarter).value, 0.7 * 0.25);
  EXPECT_EQ((a * Sym(0.25)).id, quarter.id);
  EXPECT_EQ((Sym(0.25) * a).id, quarter.id);
  const Sym third = a / Sym(3.0);
  ASSERT_NE(find_constant(1.0 / 3), -1);
  EXPECT_EQ(node(third).op, Op::Mul);
  EXPECT_EQ(node(third).b, find_constant(1.0 / 3));
  // by a non-constant: a division
  expect_node(a / b, Op::Div, a, b.id);
  EXPECT_EQ(node(a / b).value, 0.7 / -1.3);
}

// ---------------------------------------------------------------------------------------------
// Signs

TEST_F(Expr, NegationsLeaveProducts) {
  const Sym ab = a * b;
  const Sym minus_ab = -ab;
  expect_node(minus_ab, Op::Neg, ab);
  EXPECT_EQ(node(minus_ab).value, -(0.7 * -1.3));
  EXPECT_EQ(((-a) * b).id, minus_ab.id);
  EXPECT_EQ((a * (-b)).id, minus_ab.id);
  EXPECT_EQ((b * (-a)).id, minus_ab.id);
  EXPECT_EQ(((-a) * (-b)).id, ab.id);  // no operation for the two signs
  EXPECT_EQ(((-b) * (-a)).id, ab.id);
  // quotients too
  const Sym q = a / b;
  EXPECT_EQ(((-a) / b).id, (-q).id);
  EXPECT_EQ((a / (-b)).id, (-q).id);
  EXPECT_EQ(((-a) / (-b)).id, q.id);
}

TEST_F(Expr, SumsAbsorbNegations) {
  const Sym sum = a + b, diff = a - b;
  expect_node(sum, Op::Add, a, b.id);
  expect_node(diff, Op::Sub, a, b.id);
  EXPECT_EQ((a + (-b)).id, diff.id);  // a + (-b) = a - b
  EXPECT_EQ(((-b) + a).id, diff.id);
  EXPECT_EQ((a - (-b)).id, sum.id);  // a - (-b) = a + b
  const Sym minus_sum = -sum;
  EXPECT_EQ(((-a) + (-b)).id, minus_sum.id);
  EXPECT_EQ(((-a) - b).id, minus_sum.id);
  EXPECT_EQ(((-a) - (-b)).id, (b - a).id);
  expect_node(b - a, Op::Sub, b, a.id);
  EXPECT_NE((b - a).id, diff.id);  // - is not commutative
}

TEST_F(Expr, ConstantFactorsStayPositive) {
  const Sym two(2.0);
  const Sym twice = two * a;
  const Sym minus_twice = -twice;
  EXPECT_EQ((Sym(-2.0) * a).id, minus_twice.id);
  EXPECT_EQ((a * Sym(-2.0)).id, minus_twice.id);
  EXPECT_EQ((-(a * two)).id, minus_twice.id);
  EXPECT_EQ((a / Sym(-0.5)).id, minus_twice.id);
  EXPECT_EQ(((-a) * Sym(-2.0)).id, twice.id);
  // constant terms of a sum: x + (-3) = x - 3, x - (-3) = x + 3
  const Sym three(3.0);
  const Sym minus3 = a - three, plus3 = a + three;
  expect_node(minus3, Op::Sub, a, three.id);
  EXPECT_EQ((a + Sym(-3.0)).id, minus3.id);
  EXPECT_EQ((Sym(-3.0) + a).id, minus3.id);
  EXPECT_EQ((a - Sym(-3.0)).id, plus3.id);
  EXPECT_EQ((three + a).id, plus3.id);
}

// Not in the header's list, but of the same kind (src/codegen/expr.cpp): sin, sign odd, cos even.
TEST_F(Expr, OddAndEvenFunctionsOfANegation) {
  EXPECT_EQ(sin(-a).id, (-sin(a)).id);
  EXPECT_EQ(cos(-a).id, cos(a).id);
  EXPECT_EQ(sign(-a).id, (-sign(a)).id);
}

// ---------------------------------------------------------------------------------------------
// Sharing

TEST_F(Expr, SameExpressionIsOneNode) {
  const auto build = [&] { return (a * b + c) * sin(a) - sqrt(c) / atan2(b, a) + cos(a) * sign(b); };
  const Sym first = build();
  const size_t n = size();
  const Sym second = build();
  EXPECT_EQ(second.id, first.id);
  EXPECT_EQ(size(), n);
  // sin and cos of a coordinate are computed once however often they are used
  const Sym s2c2 = sin(b) * sin(b) + cos(b) * cos(b) + sin(b) * cos(b);
  size_t sines = 0, cosines = 0;
  for (const Node& x : g_.nodes()) {
    sines += x.op == Op::Sin && x.a == b.id;
    cosines += x.op == Op::Cos && x.a == b.id;
  }
  EXPECT_EQ(sines, 1u);
  EXPECT_EQ(cosines, 1u);
  EXPECT_NEAR(s2c2.value(), 1 + std::sin(-1.3) * std::cos(-1.3), 1e-15);
}

TEST_F(Expr, OperandsOfSumsAndProductsAreOrdered) {
  const Sym ab = a * b, ba = b * a;
  EXPECT_EQ(ab.id, ba.id);
  EXPECT_LT(node(ab).a, node(ab).b);
  const Sym sum = c + a;
  EXPECT_EQ(sum.id, (a + c).id);
  EXPECT_EQ(node(sum).a, a.id);  // a was made first
  EXPECT_EQ(node(sum).b, c.id);
  // with constants and compound operands
  EXPECT_EQ((Sym(2.5) * ab).id, (ab * Sym(2.5)).id);
  EXPECT_EQ((sin(c) + ab).id, (ab + sin(c)).id);
  EXPECT_EQ(((a + b) * (b + c)).id, ((c + b) * (b + a)).id);
  // - / atan2 keep their order
  EXPECT_NE((a / b).id, (b / a).id);
  EXPECT_NE(atan2(a, b).id, atan2(b, a).id);
  expect_node(atan2(a, b), Op::Atan2, a, b.id);
}

// ---------------------------------------------------------------------------------------------
// Values at the trace point

/// The value of `n` recomputed from its operands' values.
double recompute(const Graph& g, const Node& n) {
  const double x = n.a >= 0 ? g.node(n.a).value : 0, y = n.b >= 0 ? g.node(n.b).value : 0;
  switch (n.op) {
    case Op::Const: return n.c;
    case Op::Input: return n.value;
    case Op::Add: return x + y;
    case Op::Sub: return x - y;
    case Op::Mul: return x * y;
    case Op::Div: return x / y;
    case Op::Neg: return -x;
    case Op::Sin: return std::sin(x);
    case Op::Cos: return std::cos(x);
    case Op::Sqrt: return std::sqrt(x);
    case Op::Atan2: return std::atan2(x, y);
    case Op::Sign: return x > 0 ? 1 : (x < 0 ? -1 : 0);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Random expressions traced and evaluated in double side by side. Operands are drawn from
/// everything made so far, often the same one twice, its negation or a constant (0, 1, -1 among
/// them), so that every simplification fires; values stay within about 1e-3..1e3. Each step's
/// value is exactly the double one, except where a constant was folded (it may snap:
/// sqrt(1.5)^2 + 0.5 is 2) or a division by a constant became x * (1/c) (the last bit): there
/// within 1e-15 (relative; absolute below 1), and the double side continues from the graph's
/// value. atan2 of a zero is left out: see TheStructuralZeroIsPositive.
TEST(ExprValues, RandomExpressionsKeepTheirValue) {
  struct Term {
    Sym s;
    double d;
    bool pure;  ///< d is the formula in double from the inputs (no step of tolerance on the way)
  };
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> u(0, 1);
  size_t unchanged = 0, terms = 0, pure = 0, inexact = 0;
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Graph g;
    const GraphScope scope(g);
    std::vector<Term> pool;
    std::vector<double> q;
    for (int i = 0; i < 4; ++i) q.push_back(4 * u(rng) - 2);
    const std::vector<int> ids = g.add_input_array("q", q);
    for (int i = 0; i < 4; ++i) pool.push_back({Sym::node(ids[i]), q[i], true});
    for (const double k : {0.0, 1.0, -1.0, 0.5 + 2.5 * u(rng), -(0.5 + 2.5 * u(rng))})
      pool.push_back({Sym(k), k, true});
    const auto pick = [&]() -> const Term& { return pool[static_cast<size_t>(u(rng) * pool.size())]; };
    const auto is_const = [&](const Sym& s) { return g.node(s.id).op == Op::Const; };
    for (int step = 0; step < 60; ++step) {
      Term x = pick(), y = pick();
      const double r = u(rng);
      if (r < 0.15) y = x;                         // x op x
      else if (r < 0.3) y = {-x.s, -x.d, x.pure};  // x op -x
      else if (r < 0.4) x = {-x.s, -x.d, x.pure};  // (-x) op y
      const size_t before = g.nodes().size();
      bool binary = true, by_constant = false;
      Term t{};
      switch (static_cast<int>(u(rng) * 10)) {
        case 0: t = {x.s + y.s, x.d + y.d}; break;
        case 1: t = {x.s - y.s, x.d - y.d}; break;
        case 2:
        case 3: t = {x.s * y.s, x.d * y.d}; break;
        case 4:
          if (std::abs(y.d) < 0.3) continue;
          t = {x.s / y.s, x.d / y.d};
          by_constant = is_const(y.s) && !is_const(x.s);
          break;
        case 5: t = {-x.s, -x.d}, binary = false; break;
        case 6: t = {sin(x.s), std::sin(x.d)}, binary = false; break;
        case 7: t = {cos(x.s), std::cos(x.d)}, binary = false; break;
        case 8: t = {sqrt(x.s * x.s + Sym(0.5)), std::sqrt(x.d * x.d + 0.5)}, binary = false; break;
        default:
          if (x.d == 0) continue;
          t = {atan2(x.s, y.s), std::atan2(x.d, y.d)};
          break;
      }
      unchanged += g.nodes().size() == before;  // simplified away, shared or folded into a known constant
      if (!(std::abs(t.d) < 1e3) || (t.d != 0 && std::abs(t.d) < 1e-3)) continue;
      const bool folded = is_const(x.s) && (!binary || is_const(y.s));
      const double got = t.s.value();
      ++terms;
      if (folded || by_constant) {
        const double rel = std::abs(got - t.d) / std::max(std::abs(t.d), 1.0);
        worst = std::max(worst, rel);
        EXPECT_LE(rel, 1e-15) << "trial " << trial << " step " << step << ": " << got << " vs " << t.d;
        inexact += got != t.d;
        t.pure = got == t.d && x.pure && (!binary || y.pure);
        t.d = got;
      } else {
        EXPECT_EQ(got, t.d) << "trial " << trial << " step " << step;
        t.pure = x.pure && (!binary || y.pure);
      }
      pure += t.pure;
      pool.push_back(t);
    }
    // every node's value is its operation on its operands' values; no product has a negative
    // constant factor
    for (size_t i = 0; i < g.nodes().size(); ++i) {
      const Node& n = g.nodes()[i];
      const double v = recompute(g, n);
      if (std::isnan(v)) {
        EXPECT_TRUE(std::isnan(n.value)) << i;
      } else {
        EXPECT_EQ(n.value, v) << "node " << i << " " << op_name(n.op);
      }
      if (n.op == Op::Mul)
        for (const int o : {n.a, n.b})
          if (g.node(o).op == Op::Const) EXPECT_GT(g.node(o).c, 0) << "node " << i;
    }
  }
  EXPECT_GT(unchanged, 1000u);  // the simplifications were exercised
  EXPECT_GT(terms, 5000u);
  EXPECT_GT(pure, terms / 2);  // most compared exactly with the formula from the inputs
  std::ostringstream os;
  os << worst;
  RecordProperty("worst_relative_error", os.str());
  RecordProperty("terms", std::to_string(terms) + " (pure " + std::to_string(pure) + ", last bit " +
                              std::to_string(inexact) + ", steps adding no node " + std::to_string(unchanged) + ")");
}

}  // namespace
}  // namespace loopdyn::codegen
