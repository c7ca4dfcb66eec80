#pragma once
/// \file expr.hpp
/// The symbolic scalar of code generation: a traced expression graph with sharing.
///
/// `Sym` is a scalar type for the templated algorithms of loopdyn (kinematics, explicit loop
/// solution, jets, RNEA): every operation appends a node to the current `Graph` (set with
/// `GraphScope`) instead of computing a number. The graph is hash-consed, so an expression
/// that is computed twice (the same operation on the same operands) is one node: common
/// subexpressions, and sin/cos of each coordinate, are shared by construction. While
/// tracing, the graph simplifies locally:
///   - constants are folded; a constant within 1e-14 * max(1, |c|) of an integer becomes that
///     integer (the rounding of cos(pi/2) = 6.1e-17 in the frame transforms, so that structural
///     zeros of the modified-DH geometry propagate). So a constant of magnitude below 1e-14 is the
///     structural zero (and x / c with |c| > 1e14 is 0): the generator's constants are geometry,
///     its rounding noise and small integers, far from that scale;
///   - x + 0, x * 1, x * 0, x / 1, x - x, -(-x) are removed, x / c becomes x * (1/c);
///   - negations are pulled out of products and absorbed by sums (a + (-b) = a - b), and
///     constant factors are kept positive, so that a sign change rarely costs an operation;
///   - the operands of + and * are ordered, so a*b and b*a are the same node.
/// Every node also carries its value at the trace point (the inputs' values given when the
/// graph was made), so the algorithms' numeric checks (e.g. that a loop closes at the reference)
/// run while tracing, and the straight-line program can be checked against its own trace.
/// Signs of zero are not tracked: the structural zero is +0, so atan2(0, x) with x < 0 is +pi
/// where double arithmetic might give -pi (the same angle).
///
/// This is deliberately not GiNaC's `ex`: GiNaC flattens and re-sorts sums and products when
/// it builds them, which discards the sharing of intermediate results that a straight-line
/// program needs (a*b*c and a*b*d share no node); the tracer keeps every intermediate result
/// of the algorithm and shares it. GiNaC supplies the symbolic base-parameter map (see
/// generate.hpp).

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace loopdyn::codegen {

enum class Op : std::uint8_t { Const, Input, Add, Sub, Mul, Div, Neg, Sin, Cos, Sqrt, Atan2, Sign, Pow };

/// Name of an operation ("add", "sin", ...).
const char* op_name(Op op);

struct Node {
  Op op = Op::Const;
  int a = -1, b = -1;  ///< operands (node ids); -1 when unused
  double c = 0;        ///< constant value (Const)
  int input = -1;      ///< index into Graph::inputs (Input)
  double value = 0;    ///< value at the trace point
};

/// A run-time check of generated code on a traced value (see program.hpp, Status):
///   Discriminant: the argument of a circle intersection's square root. Negative: the loop cannot
///     close (Status::NoClosure); below singular_bound * scale: a dead point (Status::Singular).
///   Determinant: a divisor that vanishes at singular poses (det J_u of the implicit
///     formulation); |value| below singular_bound * scale: Status::Singular.
///   GasVolume: the gas volume of a gas spring; not above 1e-9 * scale: Status::SpringStroke.
/// `scale` is |value| (Determinant) or the discriminant's own scale (Discriminant) at the trace
/// point, the reference configuration, so the bound is relative to the mechanism's size.
struct Guard {
  enum Kind : std::uint8_t { Discriminant, Determinant, GasVolume } kind = Discriminant;
  int node = 0;
  double scale = 1;
};

/// One input variable: an element of a named array (e.g. q[2]), 0-based.
struct InputRef {
  int array = 0;  ///< index into Graph::arrays
  int index = 0;
};

class Graph {
 public:
  Graph();
  /// Declares an input array of `size` elements with values at the trace point; returns the
  /// node ids of its elements.
  std::vector<int> add_input_array(const std::string& name, const std::vector<double>& values);

  int constant(double v);
  int add(int a, int b);
  int sub(int a, int b);
  int mul(int a, int b);
  int div(int a, int b);
  int neg(int a);
  int sin(int a);
  int cos(int a);
  int sqrt(int a);
  int atan2(int y, int x);
  int sign(int a);
  /// a^e for a constant exponent e (a > 0 in the generated code: a gas spring's volume ratio).
  int pow(int a, double e);
  /// Records a run-time check on node `id` (once per node).
  void add_guard(Guard::Kind kind, int id, double scale);

  const Node& node(int id) const { return nodes_[static_cast<size_t>(id)]; }
  const std::vector<Node>& nodes() const { return nodes_; }
  const std::vector<std::string>& array_names() const { return array_names_; }
  const std::vector<int>& array_sizes() const { return array_sizes_; }
  const std::vector<InputRef>& inputs() const { return inputs_; }
  const std::vector<Guard>& guards() const { return guards_; }

  static constexpr int kZero = 0;
  static constexpr int kOne = 1;

 private:
  struct Key {
    Op op;
    int a, b;
    std::uint64_t bits;
    bool operator==(const Key& o) const { return op == o.op && a == o.a && b == o.b && bits == o.bits; }
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  int intern(Op op, int a, int b, double c, double value);
  bool is_const(int id) const { return nodes_[static_cast<size_t>(id)].op == Op::Const; }
  double cval(int id) const { return nodes_[static_cast<size_t>(id)].c; }
  bool is_neg(int id) const { return nodes_[static_cast<size_t>(id)].op == Op::Neg; }
  int arg(int id) const { return nodes_[static_cast<size_t>(id)].a; }
  double val(int id) const { return nodes_[static_cast<size_t>(id)].value; }

  std::vector<Node> nodes_;
  std::unordered_map<Key, int, KeyHash> index_;
  std::vector<std::string> array_names_;
  std::vector<int> array_sizes_;
  std::vector<InputRef> inputs_;
  std::vector<Guard> guards_;
};

/// The graph that `Sym` operations record into (one per thread).
Graph& current_graph();

/// Makes `g` the current graph for its lifetime (restores the previous one afterwards).
class GraphScope {
 public:
  explicit GraphScope(Graph& g);
  ~GraphScope();
  GraphScope(const GraphScope&) = delete;
  GraphScope& operator=(const GraphScope&) = delete;

 private:
  Graph* previous_;
};

/// A traced scalar: a node of the current graph.
struct Sym {
  int id = Graph::kZero;

  Sym() = default;
  Sym(double v) : id(current_graph().constant(v)) {}  // NOLINT: implicit promotion of constants
  static Sym node(int id) {
    Sym s;
    s.id = id;
    return s;
  }
  double value() const { return current_graph().node(id).value; }
  bool is_zero() const { return id == Graph::kZero; }

  Sym& operator+=(const Sym& o) { return *this = *this + o; }
  Sym& operator-=(const Sym& o) { return *this = *this - o; }
  Sym& operator*=(const Sym& o) { return *this = *this * o; }
  Sym& operator/=(const Sym& o) { return *this = *this / o; }
  friend Sym operator+(const Sym& a, const Sym& b) { return node(current_graph().add(a.id, b.id)); }
  friend Sym operator-(const Sym& a, const Sym& b) { return node(current_graph().sub(a.id, b.id)); }
  friend Sym operator*(const Sym& a, const Sym& b) { return node(current_graph().mul(a.id, b.id)); }
  friend Sym operator/(const Sym& a, const Sym& b) { return node(current_graph().div(a.id, b.id)); }
  friend Sym operator-(const Sym& a) { return node(current_graph().neg(a.id)); }
};

inline Sym sin(const Sym& x) { return Sym::node(current_graph().sin(x.id)); }
inline Sym cos(const Sym& x) { return Sym::node(current_graph().cos(x.id)); }
inline Sym sqrt(const Sym& x) { return Sym::node(current_graph().sqrt(x.id)); }
inline Sym atan2(const Sym& y, const Sym& x) { return Sym::node(current_graph().atan2(y.id, x.id)); }
inline Sym sign(const Sym& x) { return Sym::node(current_graph().sign(x.id)); }
inline Sym pow(const Sym& x, double e) { return Sym::node(current_graph().pow(x.id, e)); }

/// Hooks of the templated algorithms: the value at the trace point (their numeric checks,
/// e.g. that a loop closes there, run while tracing), and, in place of the numeric rounding
/// clamp, a run-time check of the discriminant (Guard::Discriminant): generated code returns a
/// status instead of taking the square root of a negative number.
inline double value_of(const Sym& x) { return x.value(); }
inline double disc_value(const Sym& x) { return x.value(); }
inline void clamp_rounding(Sym& disc, double scale) { current_graph().add_guard(Guard::Discriminant, disc.id, scale); }

}  // namespace loopdyn::codegen
