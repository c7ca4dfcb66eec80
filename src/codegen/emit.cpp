#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "loopdyn/codegen/program.hpp"

#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/markup.hpp"
#include "loopdyn/model/version.hpp"

namespace loopdyn::codegen {

namespace {

enum class Target { C, ST, Octave };

bool is_op(Op op) { return op != Op::Const && op != Op::Input; }

/// Which nodes are printed and how: reachable from the outputs; a temporary for results used
/// twice or more, for sign/atan2 (statement forms in ST) and their operands, and when an inline
/// expression would grow beyond kMaxInline operations.
struct Schedule {
  std::vector<char> reachable;
  std::vector<int> uses;
  std::vector<int> temp;   ///< 1-based temporary number, 0 = inline
  std::vector<int> order;  ///< nodes with a temporary, in definition order
};

constexpr int kMaxInline = 10;

Schedule schedule(const Program& p) {
  const auto& nodes = p.graph->nodes();
  const size_t nn = nodes.size();
  Schedule s;
  s.reachable.assign(nn, 0);
  s.uses.assign(nn, 0);
  s.temp.assign(nn, 0);
  for (const auto& out : p.output_nodes)
    for (int id : out) {
      s.reachable[static_cast<size_t>(id)] = 1;
      ++s.uses[static_cast<size_t>(id)];
    }
  for (size_t i = nn; i-- > 0;) {
    if (!s.reachable[i] || !is_op(nodes[i].op)) continue;
    for (int o : {nodes[i].a, nodes[i].b})
      if (o >= 0) {
        s.reachable[static_cast<size_t>(o)] = 1;
        ++s.uses[static_cast<size_t>(o)];
      }
  }
  std::vector<char> atom_operand(nn, 0);  // operands of statement-form ops must be atoms
  for (size_t i = 0; i < nn; ++i)
    if (s.reachable[i] && (nodes[i].op == Op::Sign || nodes[i].op == Op::Atan2))
      for (int o : {nodes[i].a, nodes[i].b})
        if (o >= 0) atom_operand[static_cast<size_t>(o)] = 1;
  std::vector<char> guarded(nn, 0);  // checked values are temporaries, checked after their definition
  for (const Guard& g : p.graph->guards()) guarded[static_cast<size_t>(g.node)] = 1;
  std::vector<int> size(nn, 0);
  int next = 0;
  for (size_t i = 0; i < nn; ++i) {
    if (!s.reachable[i] || !is_op(nodes[i].op)) continue;
    int sz = 1;
    for (int o : {nodes[i].a, nodes[i].b})
      if (o >= 0 && is_op(nodes[static_cast<size_t>(o)].op) && !s.temp[static_cast<size_t>(o)])
        sz += size[static_cast<size_t>(o)];
    size[i] = sz;
    const bool stmt = nodes[i].op == Op::Sign || nodes[i].op == Op::Atan2;
    if (s.uses[i] >= 2 || stmt || atom_operand[i] || guarded[i] || sz > kMaxInline) {
      s.temp[i] = ++next;
      s.order.push_back(static_cast<int>(i));
    }
  }
  return s;
}

/// The guards on printed values, in the order the code checks them (node order).
std::vector<Guard> checked_guards(const Program& p, const Schedule& s) {
  std::vector<Guard> gs;
  for (const Guard& g : p.graph->guards())
    if (s.reachable[static_cast<size_t>(g.node)]) gs.push_back(g);
  std::sort(gs.begin(), gs.end(), [](const Guard& a, const Guard& b) { return a.node < b.node; });
  return gs;
}

/// The threshold of a guard as the generated code holds it (rounded to float for --real32).
double guard_threshold(const Guard& g, bool real32) {
  const double t = singular_bound(g.kind, real32) * g.scale;
  return real32 ? static_cast<double>(static_cast<float>(t)) : t;
}

/// The status a guard gives for the value x (Valid when it passes).
Status guard_status(const Guard& g, double x, bool real32) {
  const double t = guard_threshold(g, real32);
  if (g.kind == Guard::Discriminant) {
    if (!(x >= 0)) return Status::NoClosure;
    if (!(x >= t)) return Status::Singular;
  } else if (g.kind == Guard::GasVolume) {
    if (!(x > t)) return Status::SpringStroke;
  } else if (!(std::abs(x) >= t)) {
    return Status::Singular;
  }
  return Status::Valid;
}

std::vector<char> used_arrays(const Program& p, const Schedule& s) {
  std::vector<char> used(p.inputs.size(), 0);
  const auto& nodes = p.graph->nodes();
  for (size_t i = 0; i < nodes.size(); ++i)
    if (s.reachable[i] && nodes[i].op == Op::Input)
      used[static_cast<size_t>(p.graph->inputs()[static_cast<size_t>(nodes[i].input)].array)] = 1;
  return used;
}

/// "tau" or "M, c": the output arrays, comma-separated.
std::string output_names(const Program& p) {
  std::string r;
  for (const ArraySpec& a : p.outputs) r += (r.empty() ? "" : ", ") + a.name;
  return r;
}

std::string literal(double v, bool real32, Target t) {
  if (!std::isfinite(v) || (real32 && !std::isfinite(static_cast<float>(v))))
    throw std::runtime_error(fmt::format("code generation: constant {} is not finite{}", v, real32 ? " in float" : ""));
  std::string s = real32 ? fmt::format("{}", static_cast<float>(v)) : fmt::format("{}", v);
  std::string mant = s, expo;
  const auto e = s.find_first_of("eE");
  if (e != std::string::npos) {
    mant = s.substr(0, e);
    expo = s.substr(e + 1);
  }
  if (mant.find('.') == std::string::npos) mant += ".0";
  std::string r = mant;
  if (!expo.empty()) {
    // IEC 61131-3 real_literal: digits '.' digits [('E'|'e') ['+'|'-'] digits]
    r += (t == Target::ST ? "E" : "e") + expo;
  }
  if (t == Target::C && real32) r += "f";
  return r;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

struct Printer {
  const Program& p;
  const Schedule& s;
  Target t;
  bool real32;
  std::string invalid;  ///< C: the name of the function that zeroes the outputs and returns a status

  /// The statement that ends the call with status `st` (C and ST; nothing in Octave).
  std::string fail(Status st, const std::string& ind) const {
    if (t == Target::C) return fmt::format("return {}({}, {});\n", invalid, output_names(p), static_cast<int>(st));
    return fmt::format("\n{0}  STATUS := {1};\n{0}  ENO := FALSE;\n{0}  RETURN;\n{0}END_IF;\n", ind,
                       static_cast<int>(st));
  }

  /// The checks of a guarded temporary `name` (C and ST).
  std::string guard_checks(const Guard& g, const std::string& name, const std::string& ind) const {
    const std::string thr = literal(guard_threshold(g, real32), real32, t);
    const std::string zero = literal(0.0, real32, t);
    const auto check = [&](const std::string& cond, Status st) {
      if (t == Target::C) return fmt::format("{}if (!({})) {}", ind, cond, fail(st, ind));
      return fmt::format("{}IF NOT ({}) THEN{}", ind, cond, fail(st, ind));
    };
    if (g.kind == Guard::Discriminant)
      return check(name + " >= " + zero, Status::NoClosure) + check(name + " >= " + thr, Status::Singular);
    if (g.kind == Guard::GasVolume) return check(name + " > " + thr, Status::SpringStroke);
    return check(fmt::format("{}({}) >= {}", t == Target::C ? (real32 ? "fabsf" : "fabs") : "ABS", name, thr),
                 Status::Singular);
  }

  const Node& nd(int id) const { return p.graph->node(id); }

  std::string element(int array, int index, bool output) const {
    const std::vector<ArraySpec>& specs = output ? p.outputs : p.inputs;
    const ArraySpec& a = specs[static_cast<size_t>(array)];
    const int r = index / a.cols, c = index % a.cols;
    if (t == Target::C) return fmt::format("{}[{}]", a.name, index);
    if (t == Target::ST && a.size() == 1) return a.name;  // a scalar in ST (st_type_of)
    if (a.cols == 1)
      return t == Target::ST ? fmt::format("{}[{}]", a.name, r + 1) : fmt::format("{}({})", a.name, r + 1);
    return t == Target::ST ? fmt::format("{}[{}, {}]", a.name, r + 1, c + 1)
                           : fmt::format("{}({}, {})", a.name, r + 1, c + 1);
  }

  std::string fn(const char* name) const {
    std::string n = name;
    if (t == Target::ST) {
      std::transform(n.begin(), n.end(), n.begin(), [](unsigned char ch) { return std::toupper(ch); });
      return n;
    }
    if (t == Target::C && real32) n += "f";
    return n;
  }

  /// The expression of node id as an operand (temporary name when it has one).
  std::string ref(int id, bool top) const {
    const Node& n = nd(id);
    if (n.op == Op::Const) {
      const std::string l = literal(n.c, real32, t);
      return (n.c < 0 && !top) ? "(" + l + ")" : l;
    }
    if (n.op == Op::Input) {
      const InputRef& in = p.graph->inputs()[static_cast<size_t>(n.input)];
      return element(in.array, in.index, false);
    }
    if (s.temp[static_cast<size_t>(id)]) return fmt::format("t{}", s.temp[static_cast<size_t>(id)]);
    return def(id, top);
  }

  /// The defining expression of an operation node.
  std::string def(int id, bool top) const {
    const Node& n = nd(id);
    auto bin = [&](const char* o) {
      const std::string e = ref(n.a, false) + " " + o + " " + ref(n.b, false);
      return top ? e : "(" + e + ")";
    };
    switch (n.op) {
      case Op::Add: return bin("+");
      case Op::Sub: return bin("-");
      case Op::Mul: return bin("*");
      case Op::Div: return bin("/");
      case Op::Neg: return top ? "-" + ref(n.a, false) : "(-" + ref(n.a, false) + ")";
      case Op::Sin: return fn("sin") + "(" + ref(n.a, true) + ")";
      case Op::Cos: return fn("cos") + "(" + ref(n.a, true) + ")";
      case Op::Sqrt: return fn("sqrt") + "(" + ref(n.a, true) + ")";
      case Op::Pow:
        if (t == Target::ST) return "EXPT(" + ref(n.a, true) + ", " + ref(n.b, true) + ")";
        if (t == Target::Octave) return "power(" + ref(n.a, true) + ", " + ref(n.b, true) + ")";
        return fn("pow") + "(" + ref(n.a, true) + ", " + ref(n.b, true) + ")";
      case Op::Atan2:
        LOOPDYN_ASSERT(t != Target::ST, "atan2 is a statement in ST, not an expression");
        return fn("atan2") + "(" + ref(n.a, true) + ", " + ref(n.b, true) + ")";
      case Op::Sign:
        LOOPDYN_ASSERT(t != Target::ST, "sign is a statement in ST, not an expression");
        if (t == Target::Octave) return "sign(" + ref(n.a, true) + ")";
        return fmt::format("({})(({} > 0) - ({} < 0))", real32 ? "float" : "double", ref(n.a, true), ref(n.a, true));
      default: assertion_failed(__FILE__, __LINE__, "op", "not an operation");
    }
  }

  /// Statements of the body (temporaries, then outputs), each line indented by `ind`; in C and ST
  /// each guarded temporary is checked right after its definition.
  std::string body(const std::string& ind) const {
    std::string out;
    std::vector<const Guard*> guard_of(p.graph->nodes().size(), nullptr);
    if (t != Target::Octave)
      for (const Guard& g : p.graph->guards()) guard_of[static_cast<size_t>(g.node)] = &g;
    const char* assign = t == Target::ST ? " := " : " = ";
    const std::string type = real32 ? "float" : "double";
    for (int id : s.order) {
      const Node& n = nd(id);
      const std::string name = fmt::format("t{}", s.temp[static_cast<size_t>(id)]);
      if (t == Target::ST && n.op == Op::Sign) {
        const std::string a = ref(n.a, true);
        out += fmt::format("{}IF {} > 0.0 THEN {} := 1.0; ELSIF {} < 0.0 THEN {} := -1.0; ELSE {} := 0.0; END_IF;\n",
                           ind, a, name, a, name, name);
        continue;
      }
      if (t == Target::ST && n.op == Op::Atan2) {
        // ATAN2 is not an IEC 61131-3 standard function: quadrants from ATAN (the standard one)
        const std::string y = ref(n.a, true), x = ref(n.b, true);
        const std::string pi = literal(M_PI, real32, t), hpi = literal(M_PI / 2, real32, t);
        out += fmt::format("{}IF {} > 0.0 THEN {} := ATAN({} / {});\n", ind, x, name, y, x);
        out +=
            fmt::format("{}ELSIF {} < 0.0 AND {} >= 0.0 THEN {} := ATAN({} / {}) + {};\n", ind, x, y, name, y, x, pi);
        out += fmt::format("{}ELSIF {} < 0.0 THEN {} := ATAN({} / {}) - {};\n", ind, x, name, y, x, pi);
        out += fmt::format("{}ELSIF {} > 0.0 THEN {} := {};\n", ind, y, name, hpi);
        out += fmt::format("{}ELSIF {} < 0.0 THEN {} := -{};\n", ind, y, name, hpi);
        out += fmt::format("{}ELSIF {} = 0.0 AND {} = 0.0 THEN {} := 0.0;\n", ind, x, y, name);
        // every comparison is false for a NaN operand (a loop that cannot close): propagate it
        out += fmt::format("{}ELSE {} := {} + {};\n{}END_IF;\n", ind, name, y, x, ind);
        continue;
      }
      const std::string decl = t == Target::C ? "const " + type + " " : "";
      out += ind + decl + name + assign + def(id, true) + ";\n";
      if (const Guard* g = guard_of[static_cast<size_t>(id)]) out += guard_checks(*g, name, ind);
    }
    for (size_t o = 0; o < p.outputs.size(); ++o)
      for (size_t k = 0; k < p.output_nodes[o].size(); ++k)
        out += ind + element(static_cast<int>(o), static_cast<int>(k), true) + assign +
               ref(p.output_nodes[o][k], true) + ";\n";
    return out;
  }

  /// The ST condition "some element of these arrays is not finite", one element per line: x - x
  /// is 0.0 for every finite x and NaN for NaN and infinity. (Not ABS(x) <= 1.0E308: MatIEC 0.9
  /// parses every real literal as float and rejects one beyond the REAL range in LREAL code,
  /// beremiz/matiec issue 12.)
  std::string st_not_finite(const std::vector<std::pair<int, bool>>& arrays, const std::string& ind) const {
    std::string c;
    for (const auto& [a, output] : arrays) {
      const ArraySpec& spec = output ? p.outputs[static_cast<size_t>(a)] : p.inputs[static_cast<size_t>(a)];
      for (int k = 0; k < spec.size(); ++k)
        c += fmt::format("{0}NOT ({1} - {1} = {2})", c.empty() ? "" : "\n" + ind + "    OR ", element(a, k, output),
                         literal(0.0, real32, t));
    }
    return c;
  }

  /// The whole body of a C function or ST block: the input checks, the statements with their
  /// guards, the output checks and the status (see Status).
  std::string checked_body(const std::string& ind, const std::vector<char>& used) const {
    std::string out;
    std::vector<std::pair<int, bool>> ins, outs;
    for (size_t a = 0; a < p.inputs.size(); ++a)
      if (used[a]) ins.emplace_back(static_cast<int>(a), false);
    for (size_t a = 0; a < p.outputs.size(); ++a) outs.emplace_back(static_cast<int>(a), true);
    const std::string zero = literal(0.0, real32, t);
    if (t == Target::C) {
      if (!ins.empty()) out += ind + "int i;\n";
      for (const auto& [a, o] : ins)
        out += fmt::format("{0}for (i = 0; i < {1}; ++i)\n{0}  if (!isfinite({2}[i])) {3}", ind,
                           p.inputs[static_cast<size_t>(a)].size(), p.inputs[static_cast<size_t>(a)].name,
                           fail(Status::NonFiniteInput, ind));
      out += body(ind);
      for (const auto& [a, o] : outs)
        out += fmt::format("{0}for ({4}i = 0; i < {1}; ++i)\n{0}  if (!isfinite({2}[i])) {3}", ind,
                           p.outputs[static_cast<size_t>(a)].size(), p.outputs[static_cast<size_t>(a)].name,
                           fail(Status::NonFiniteResult, ind), ins.empty() ? "int " : "");
      return out + ind + "return 0;\n";
    }
    // ST: the outputs are 0 until they are valid (a block keeps its outputs between calls)
    std::string zero_outputs;
    for (size_t o = 0; o < p.outputs.size(); ++o)
      for (int k = 0; k < p.outputs[o].size(); ++k)
        zero_outputs += ind + element(static_cast<int>(o), k, true) + " := " + zero + ";\n";
    out += zero_outputs + ind + "VALID := FALSE;\n";
    if (!ins.empty()) out += ind + "IF " + st_not_finite(ins, ind) + " THEN" + fail(Status::NonFiniteInput, ind);
    out += body(ind);
    std::string rezero;
    for (const std::string& line : split_lines(zero_outputs)) rezero += "  " + line + "\n";
    out += ind + "IF " + st_not_finite(outs, ind) + " THEN\n" + rezero;
    out += fail(Status::NonFiniteResult, ind).substr(1);
    return out + ind + "STATUS := 0;\n" + ind + "VALID := TRUE;\n";
  }
};

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return std::toupper(ch); });
  return s;
}

/// `text` with comment delimiters (C "*/", IEC "(*" "*)") broken up, so it cannot end or open a
/// comment it is put in.
std::string comment_safe(std::string text) {
  for (const std::string& bad : std::initializer_list<std::string>{"*/", "*)", "(*"}) {
    size_t pos;
    while ((pos = text.find(bad)) != std::string::npos) text.replace(pos, bad.size(), bad[0] == '*' ? "* " : "( ");
  }
  return text;
}

std::string commented(const std::string& text, const std::string& open, const std::string& close) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) out += open + comment_safe(line) + close + "\n";
  return out;
}

/// One line on a status code for the generated files' comments.
std::string status_text(Status st, bool real32) {
  switch (st) {
    case Status::NonFiniteInput: return "an input is NaN or infinite";
    case Status::NoClosure: return "a loop cannot close at q (the pose is outside the loop's workspace)";
    case Status::Singular:
      return fmt::format("q is at or within {:g} (relative) of a singular pose of a loop (dead point)",
                         singular_bound(Guard::Determinant, real32));
    case Status::NonFiniteResult: return "a result is not finite (overflow)";
    case Status::SpringStroke: return "a gas spring has no gas volume left at q (beyond its stroke)";
    default: return "valid";
  }
}

std::string interface_doc(const Program& p, bool real32, Target t) {
  std::string d = p.doc + "\n";
  auto dims = [&](const ArraySpec& a) {
    if (a.cols == 1) return fmt::format("[{}]", a.rows);
    return t == Target::C ? fmt::format("[{}] ({} x {}, row-major: [i*{} + j])", a.size(), a.rows, a.cols, a.cols)
                          : fmt::format("[{} x {}]", a.rows, a.cols);
  };
  d += "Inputs:\n";
  for (const ArraySpec& a : p.inputs) d += fmt::format("  {}{}: {}\n", a.name, dims(a), a.doc);
  d += "Outputs:\n";
  for (const ArraySpec& a : p.outputs) d += fmt::format("  {}{}: {}\n", a.name, dims(a), a.doc);
  d += fmt::format("Arithmetic: {}.\n", real32 ? "single precision (--real32)" : "double precision");
  if (t == Target::Octave) return d;
  d += t == Target::C ? "Returns 0 when the outputs are valid, else a status (outputs all 0):\n"
                      : "VALID is TRUE when the outputs are valid; else they are all 0, ENO is FALSE and STATUS is:\n";
  for (Status st :
       {Status::NonFiniteInput, Status::NoClosure, Status::Singular, Status::NonFiniteResult, Status::SpringStroke})
    d += fmt::format("  {}: {}\n", static_cast<int>(st), status_text(st, real32));
  return d;
}

std::string c_signature(const Program& p, const EmitOptions& o) {
  const std::string type = o.real32 ? "float" : "double";
  std::string sig = fmt::format("int {}_{}(", o.id, p.function);
  bool first = true;
  for (const ArraySpec& a : p.inputs) {
    sig += fmt::format("{}const {} {}[]", first ? "" : ", ", type, a.name);
    first = false;
  }
  for (const ArraySpec& a : p.outputs) {
    sig += fmt::format("{}{} {}[]", first ? "" : ", ", type, a.name);
    first = false;
  }
  return sig + ")";
}

}  // namespace

std::string generated_marker(const std::string& command) {
  return "Generated by loopdyn " LOOPDYN_VERSION_STRING " (" + command + "); do not edit, regenerate instead.";
}

OpCount count_ops(const Program& p) {
  const Schedule s = schedule(p);
  OpCount c;
  const auto& nodes = p.graph->nodes();
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (!s.reachable[i]) continue;
    switch (nodes[i].op) {
      case Op::Add:
      case Op::Sub:
      case Op::Neg: ++c.add; break;
      case Op::Mul: ++c.mul; break;
      case Op::Div: ++c.div; break;
      case Op::Sin:
        ++c.fcn;
        ++c.sin;
        break;
      case Op::Cos:
        ++c.fcn;
        ++c.cos;
        break;
      case Op::Sqrt:
        ++c.fcn;
        ++c.sqrt;
        break;
      case Op::Atan2:
        ++c.fcn;
        ++c.atan2;
        break;
      case Op::Sign:
        ++c.fcn;
        ++c.sign;
        break;
      case Op::Pow:
        ++c.fcn;
        ++c.pow;
        break;
      default: break;
    }
  }
  return c;
}

namespace {

/// The program evaluated in T (double, or float for the --real32 code): every operation rounded
/// to T, constants and inputs converted to T first, as the generated code does.
void check_inputs(const Program& p, const std::vector<std::vector<double>>& inputs) {
  if (inputs.size() != p.inputs.size())
    throw std::invalid_argument(
        fmt::format("{}: {} input arrays given, {} expected", p.function, inputs.size(), p.inputs.size()));
  for (size_t a = 0; a < inputs.size(); ++a)
    if (static_cast<int>(inputs[a].size()) != p.inputs[a].size())
      throw std::invalid_argument(fmt::format("{}: input {} has {} entries, {} expected", p.function, p.inputs[a].name,
                                              inputs[a].size(), p.inputs[a].size()));
}

/// The values of all nodes in T (double, or float for the --real32 code): every operation rounded
/// to T, constants and inputs converted to T first, as the generated code does.
template <class T>
std::vector<T> node_values(const Program& p, const std::vector<std::vector<double>>& inputs) {
  check_inputs(p, inputs);
  const auto& nodes = p.graph->nodes();
  std::vector<T> v(nodes.size(), T(0));
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = nodes[i];
    const T a = n.a >= 0 ? v[static_cast<size_t>(n.a)] : T(0), b = n.b >= 0 ? v[static_cast<size_t>(n.b)] : T(0);
    switch (n.op) {
      case Op::Const: v[i] = static_cast<T>(n.c); break;
      case Op::Input: {
        const InputRef& in = p.graph->inputs()[static_cast<size_t>(n.input)];
        v[i] = static_cast<T>(inputs[static_cast<size_t>(in.array)][static_cast<size_t>(in.index)]);
        break;
      }
      case Op::Add: v[i] = a + b; break;
      case Op::Sub: v[i] = a - b; break;
      case Op::Mul: v[i] = a * b; break;
      case Op::Div: v[i] = a / b; break;
      case Op::Neg: v[i] = -a; break;
      case Op::Sin: v[i] = std::sin(a); break;
      case Op::Cos: v[i] = std::cos(a); break;
      case Op::Sqrt: v[i] = std::sqrt(a); break;
      case Op::Pow: v[i] = std::pow(a, b); break;
      case Op::Atan2: v[i] = std::atan2(a, b); break;
      case Op::Sign: v[i] = a > 0 ? T(1) : (a < 0 ? T(-1) : T(0)); break;
    }
  }
  return v;
}

template <class T>
std::vector<std::vector<double>> outputs_of(const Program& p, const std::vector<T>& v) {
  std::vector<std::vector<double>> out;
  for (const auto& o : p.output_nodes) {
    out.emplace_back();
    for (int id : o) out.back().push_back(static_cast<double>(v[static_cast<size_t>(id)]));
  }
  return out;
}

template <class T>
std::vector<std::vector<double>> evaluate_in(const Program& p, const std::vector<std::vector<double>>& inputs) {
  return outputs_of(p, node_values<T>(p, inputs));
}

}  // namespace

std::vector<std::vector<double>> evaluate(const Program& p, const std::vector<std::vector<double>>& inputs) {
  return evaluate_in<double>(p, inputs);
}

std::vector<std::vector<double>> evaluate_float(const Program& p, const std::vector<std::vector<double>>& inputs) {
  return evaluate_in<float>(p, inputs);
}

const char* status_name(Status s) {
  switch (s) {
    case Status::Valid: return "valid";
    case Status::NonFiniteInput: return "non-finite input";
    case Status::NoClosure: return "loop cannot close";
    case Status::Singular: return "singular pose";
    case Status::NonFiniteResult: return "non-finite result";
    case Status::SpringStroke: return "gas spring beyond its stroke";
  }
  return "unknown status";
}

double singular_bound(Guard::Kind kind, bool real32) {
  if (kind == Guard::Discriminant) return real32 ? 1e-6 : 1e-12;
  if (kind == Guard::GasVolume) return 1e-9;  // of the spring's volume: no gas left
  return real32 ? 1e-3 : 1e-6;
}

namespace {

template <class T>
CheckedResult checked_in(const Program& p, const std::vector<std::vector<double>>& inputs) {
  const Schedule s = schedule(p);
  const std::vector<T> v = node_values<T>(p, inputs);
  CheckedResult r;
  r.outputs = outputs_of(p, v);
  const auto fail = [&](Status st) {
    r.status = st;
    for (auto& o : r.outputs) std::fill(o.begin(), o.end(), 0.0);
    return r;
  };
  const auto used = used_arrays(p, s);
  for (size_t a = 0; a < inputs.size(); ++a)
    if (used[a])
      for (double x : inputs[a])
        if (!std::isfinite(static_cast<T>(x))) return fail(Status::NonFiniteInput);
  const bool real32 = std::is_same_v<T, float>;
  for (const Guard& g : checked_guards(p, s)) {
    const T x = v[static_cast<size_t>(g.node)];
    const Status st = guard_status(g, static_cast<double>(x), real32);
    if (st != Status::Valid) return fail(st);
  }
  for (const auto& o : r.outputs)
    for (double x : o)
      if (!std::isfinite(x)) return fail(Status::NonFiniteResult);
  return r;
}

}  // namespace

CheckedResult evaluate_checked(const Program& p, const std::vector<std::vector<double>>& inputs, bool real32) {
  return real32 ? checked_in<float>(p, inputs) : checked_in<double>(p, inputs);
}

PrecisionReport float32_error(const Program& p, const InputSampler& sample, int samples, std::uint64_t seed) {
  if (samples < 1) throw std::invalid_argument(fmt::format("float32_error: samples is {}, expected >= 1", samples));
  std::mt19937_64 rng(seed);
  std::vector<std::vector<std::vector<double>>> doubles, floats;
  for (int k = 0; k < samples; ++k) {
    const std::vector<std::vector<double>> in = sample(rng);
    std::vector<std::vector<double>> d = evaluate(p, in);
    bool finite = true;
    for (const auto& a : d)
      for (double x : a) finite = finite && std::isfinite(x);
    if (!finite) continue;  // outside the workspace: no result to compare
    doubles.push_back(std::move(d));
    floats.push_back(evaluate_float(p, in));
  }
  PrecisionReport r;
  r.samples = static_cast<int>(doubles.size());
  if (doubles.empty()) return r;
  // per output element, relative to the largest |value| of that output array over the samples
  double sum = 0;
  long count = 0;
  for (size_t o = 0; o < p.outputs.size(); ++o) {
    double scale = 0;
    for (const auto& d : doubles)
      for (double x : d[o]) scale = std::max(scale, std::abs(x));
    if (scale == 0) continue;
    for (size_t k = 0; k < doubles.size(); ++k)
      for (size_t i = 0; i < doubles[k][o].size(); ++i) {
        const double e = std::abs(floats[k][o][i] - doubles[k][o][i]) / scale;
        const double err = std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
        r.max_relative = std::max(r.max_relative, err);
        sum += err;
        ++count;
      }
  }
  r.mean_relative = count > 0 ? sum / static_cast<double>(count) : 0;
  return r;
}

std::string emit_c_header(const Program& p, const EmitOptions& o) {
  const std::string guard = upper(o.id + "_" + p.function) + "_H";
  std::string h = "/* " + generated_marker() + " */\n";
  h += commented(o.banner, "/* ", " */");
  h += fmt::format("#ifndef {0}\n#define {0}\n\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n", guard);
  h += commented(interface_doc(p, o.real32, Target::C), "/* ", " */");
  const std::string ID = upper(o.id);
  h += fmt::format("#define {}_VALID 0\n#define {}_NONFINITE_INPUT 1\n#define {}_NO_CLOSURE 2\n#define {}_SINGULAR 3\n"
                   "#define {}_NONFINITE_RESULT 4\n#define {}_SPRING_STROKE 5\n\n",
                   ID, ID, ID, ID, ID, ID);
  h += c_signature(p, o) + ";\n\n#ifdef __cplusplus\n}\n#endif\n\n#endif\n";
  return h;
}

std::string emit_c_source(const Program& p, const EmitOptions& o) {
  const Schedule s = schedule(p);
  const std::string invalid = fmt::format("{}_{}_invalid", o.id, p.function);
  const Printer pr{p, s, Target::C, o.real32, invalid};
  const std::string type = o.real32 ? "float" : "double";
  std::string c = "/* " + generated_marker() + " */\n";
  c += fmt::format("#include <math.h>\n\n#include \"{}_{}.h\"\n\n", o.id, p.function);
  // the outputs of a call that is not valid: all 0, and the status
  c += fmt::format("static int {}(", invalid);
  for (size_t k = 0; k < p.outputs.size(); ++k) c += fmt::format("{}{} {}[]", k ? ", " : "", type, p.outputs[k].name);
  c += ", int status) {\n  int i;\n";
  for (const ArraySpec& a : p.outputs)
    c += fmt::format("  for (i = 0; i < {}; ++i) {}[i] = {};\n", a.size(), a.name, literal(0.0, o.real32, Target::C));
  c += "  return status;\n}\n\n";
  c += c_signature(p, o) + " {\n";
  const auto used = used_arrays(p, s);
  for (size_t a = 0; a < p.inputs.size(); ++a)
    if (!used[a]) c += fmt::format("  (void){};\n", p.inputs[a].name);
  c += pr.checked_body("  ", used);
  c += "}\n";
  return c;
}

std::string st_type_of(const std::string& id, const ArraySpec& a, bool real32) {
  if (a.size() == 1) return real32 ? "REAL" : "LREAL";
  if (a.name == "xb") return fmt::format("T_{}_XB", upper(id));
  if (a.cols == 1) return fmt::format("T_{}_VEC{}", upper(id), a.rows);
  return fmt::format("T_{}_MAT{}X{}", upper(id), a.rows, a.cols);
}

std::vector<StType> st_types(const std::vector<Program>& programs, const std::string& id, bool real32) {
  std::vector<StType> types;
  const auto add = [&](const ArraySpec& a) {
    if (a.size() == 1) return;
    const std::string name = st_type_of(id, a, real32);
    for (const StType& t : types)
      if (t.name == name) return;
    StType t;
    t.name = name;
    t.rows = a.rows;
    t.cols = a.cols;
    t.spec = (a.cols == 1 ? fmt::format("ARRAY[1..{}] OF ", a.rows)
                          : fmt::format("ARRAY[1..{}, 1..{}] OF ", a.rows, a.cols)) +
             (real32 ? "REAL" : "LREAL");
    types.push_back(t);
  };
  for (const Program& p : programs) {
    for (const ArraySpec& a : p.inputs)
      if (a.name == "xb") add(a);
    for (const ArraySpec& a : p.outputs)
      if (a.name == "xb") add(a);
  }
  for (const Program& p : programs) {
    for (const ArraySpec& a : p.inputs) add(a);
    for (const ArraySpec& a : p.outputs) add(a);
  }
  return types;
}

std::string emit_st_types(const std::vector<Program>& programs, const EmitOptions& o) {
  const std::vector<StType> types = st_types(programs, o.id, o.real32);
  std::string st = "(* " + generated_marker(o.command) + " *)\n";
  st += commented(o.banner, "(* ", " *)");
  st += commented(fmt::format("The array types of the function blocks FB_{}_... (and of {}_xb.st): declare them once "
                              "in the project, before the blocks.",
                              upper(o.id), o.id),
                  "(* ", " *)");
  if (types.empty()) return st + "(* No array types: every interface variable is a scalar. *)\n";
  st += "TYPE\n";
  for (const StType& t : types) st += fmt::format("  {} : {};\n", t.name, t.spec);
  return st + "END_TYPE\n";
}

std::string emit_st(const Program& p, const EmitOptions& o) {
  const Schedule s = schedule(p);
  const Printer pr{p, s, Target::ST, o.real32, ""};
  const std::string type = o.real32 ? "REAL" : "LREAL";
  std::string st = "(* " + generated_marker() + " *)\n";
  st += commented(o.banner, "(* ", " *)");
  st += commented(interface_doc(p, o.real32, Target::ST), "(* ", " *)");
  if (!st_types({p}, o.id, o.real32).empty())
    st += fmt::format("(* The array types T_{}_... are declared in {}_types.st (TYPE ... END_TYPE). *)\n", upper(o.id),
                      o.id);
  st += fmt::format("FUNCTION_BLOCK FB_{}_{}\n", upper(o.id), upper(p.function));
  auto decl = [&](const ArraySpec& a) {
    return fmt::format("  {} : {}; (* {} *)\n", a.name, st_type_of(o.id, a, o.real32), comment_safe(a.doc));
  };
  st += "VAR_INPUT\n";
  for (const ArraySpec& a : p.inputs) st += decl(a);
  st += "END_VAR\nVAR_OUTPUT\n";
  for (const ArraySpec& a : p.outputs) st += decl(a);
  st += "  VALID : BOOL; (* TRUE: the outputs are valid; FALSE: they are 0, see STATUS *)\n";
  st +=
      "  STATUS : INT; (* 0 valid, 1 non-finite input, 2 a loop cannot close, 3 singular pose, 4 non-finite result, 5 gas spring beyond its stroke *)\n";
  st += "END_VAR\n";
  if (!s.order.empty()) {
    st += "VAR_TEMP\n";
    for (size_t k = 0; k < s.order.size(); k += 12) {
      std::string line = "  ";
      for (size_t j = k; j < std::min(s.order.size(), k + 12); ++j)
        line += fmt::format("{}t{}", j == k ? "" : ", ", s.temp[static_cast<size_t>(s.order[j])]);
      st += line + " : " + type + ";\n";
    }
    st += "END_VAR\n";
  }
  st += pr.checked_body("  ", used_arrays(p, s));
  st += "END_FUNCTION_BLOCK\n";
  return st;
}

namespace {

void check_finite_values(const std::string& name, const std::vector<double>& values,
                         const std::vector<std::string>& docs) {
  if (docs.size() != values.size())
    throw std::invalid_argument(
        fmt::format("constant array {}: {} values and {} comments", name, values.size(), docs.size()));
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw std::invalid_argument(fmt::format("constant array {}: entry {} ({}) is not finite", name, i + 1, docs[i]));
}

/// A formattedText element (XHTML paragraph) of `tag` with the lines of `text`.
std::string xml_documentation(const std::string& tag, const std::string& text, const std::string& indent) {
  if (text.empty()) return "";
  return fmt::format("{0}<{1}>\n{0}  <xhtml:p>{2}</xhtml:p>\n{0}</{1}>\n", indent, tag, xml_escaped(text));
}

/// The TC6 type of an interface array: ARRAY[1..rows(, 1..cols)] OF LREAL / REAL.
std::string xml_array_type(const ArraySpec& a, bool real32, const std::string& indent) {
  std::string t = indent + "<array>\n";
  t += fmt::format("{}  <dimension lower=\"1\" upper=\"{}\"/>\n", indent, a.rows);
  if (a.cols > 1) t += fmt::format("{}  <dimension lower=\"1\" upper=\"{}\"/>\n", indent, a.cols);
  t +=
      fmt::format("{0}  <baseType>\n{0}    <{1}/>\n{0}  </baseType>\n{0}</array>\n", indent, real32 ? "REAL" : "LREAL");
  return t;
}

std::string xml_variable(const std::string& name, const std::string& type_xml, const std::string& doc,
                         const std::string& indent) {
  std::string v = fmt::format("{}<variable name=\"{}\">\n{}  <type>\n", indent, name, indent);
  v += type_xml;
  v += indent + "  </type>\n";
  v += xml_documentation("documentation", doc, indent + "  ");
  v += indent + "</variable>\n";
  return v;
}

}  // namespace

std::string emit_plcopen(const std::vector<Program>& programs, const std::vector<std::string>& banners,
                         const std::vector<std::string>& xb_doc, const EmitOptions& o, const std::string& creation_time,
                         const std::vector<double>& xb_values, const std::string& xb_banner) {
  if (!banners.empty() && banners.size() != programs.size())
    throw std::invalid_argument(
        fmt::format("emit_plcopen: {} banners for {} programs", banners.size(), programs.size()));
  const std::string type = o.real32 ? "REAL" : "LREAL";
  std::string marker = generated_marker(o.command);  // "--" may not appear in an XML comment
  for (size_t at; (at = marker.find("--")) != std::string::npos;) marker.replace(at, 2, "- -");
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?><!-- " + marker + " -->\n";
  x += "<project xmlns=\"http://www.plcopen.org/xml/tc6_0201\" xmlns:xhtml=\"http://www.w3.org/1999/xhtml\">\n";
  x += fmt::format("  <fileHeader companyName=\"loopdyn\" productName=\"loopdyn\" productVersion=\"{}\" "
                   "creationDateTime=\"{}\" contentDescription=\"{}\"/>\n",
                   xml_escaped(loopdyn::version()), xml_escaped(creation_time),
                   xml_escaped("Generated function blocks of " + o.id + " (Structured Text bodies)"));
  x += fmt::format("  <contentHeader name=\"{}\">\n", xml_escaped(o.id));
  x += "    <coordinateInfo>\n";
  for (const char* lang : {"fbd", "ld", "sfc"})
    x += fmt::format("      <{0}>\n        <scaling x=\"1\" y=\"1\"/>\n      </{0}>\n", lang);
  x += "    </coordinateInfo>\n  </contentHeader>\n  <types>\n    <dataTypes>\n";
  // the named array types of the interfaces (st_types), T_<ID>_XB documented with the order
  for (const StType& t : st_types(programs, o.id, o.real32)) {
    x += fmt::format("      <dataType name=\"{}\">\n        <baseType>\n", t.name);
    x += xml_array_type(ArraySpec{"", t.rows, t.cols, ""}, o.real32, "          ");
    x += "        </baseType>\n";
    if (t.name == fmt::format("T_{}_XB", upper(o.id))) {
      std::string doc = "Base parameters xb in the order the function blocks expect:";
      for (size_t k = 0; k < xb_doc.size(); ++k) doc += fmt::format("\n[{}] {}", k + 1, xb_doc[k]);
      x += xml_documentation("documentation", doc, "        ");
    }
    x += "      </dataType>\n";
  }
  x += "    </dataTypes>\n    <pous>\n";
  for (size_t k = 0; k < programs.size(); ++k) {
    const Program& p = programs[k];
    const Schedule s = schedule(p);
    const Printer pr{p, s, Target::ST, o.real32, ""};
    x += fmt::format("      <pou name=\"FB_{}_{}\" pouType=\"functionBlock\">\n        <interface>\n", upper(o.id),
                     upper(p.function));
    const auto type_of = [&](const ArraySpec& a) {
      return a.size() == 1 ? fmt::format("                <{}/>\n", type)
                           : fmt::format("                <derived name=\"{}\"/>\n", st_type_of(o.id, a, o.real32));
    };
    x += "          <inputVars>\n";
    for (const ArraySpec& a : p.inputs) x += xml_variable(a.name, type_of(a), a.doc, "            ");
    x += "          </inputVars>\n";
    x += "          <outputVars>\n";
    for (const ArraySpec& a : p.outputs) x += xml_variable(a.name, type_of(a), a.doc, "            ");
    x += xml_variable("VALID", "                <BOOL/>\n",
                      "TRUE: the outputs are valid; FALSE: they are 0, see STATUS", "            ");
    x += xml_variable("STATUS", "                <INT/>\n",
                      "0 valid, 1 non-finite input, 2 a loop cannot close, 3 singular pose, 4 non-finite result, 5 gas "
                      "spring beyond its stroke",
                      "            ");
    x += "          </outputVars>\n";
    if (!s.order.empty()) {
      x += "          <tempVars>\n";
      for (int id : s.order)
        x += xml_variable(fmt::format("t{}", s.temp[static_cast<size_t>(id)]),
                          fmt::format("                <{}/>\n", type), "", "            ");
      x += "          </tempVars>\n";
    }
    x += "        </interface>\n        <body>\n          <ST>\n            <xhtml:p><![CDATA[\n";
    std::string body = pr.checked_body("  ", used_arrays(p, s));
    if (body.find("]]>") != std::string::npos) throw std::logic_error("emit_plcopen: the body contains ]]>");
    x += body;
    x += "]]></xhtml:p>\n          </ST>\n        </body>\n";
    std::string doc = p.doc;
    if (!banners.empty() && !banners[k].empty()) doc = banners[k] + "\n" + doc;
    x += xml_documentation("documentation", doc + "\n" + interface_doc(p, o.real32, Target::ST), "        ");
    x += "      </pou>\n";
  }
  x += "    </pous>\n  </types>\n  <instances>\n";
  if (xb_values.empty()) return x + "    <configurations/>\n  </instances>\n</project>\n";
  if (xb_values.size() != xb_doc.size())
    throw std::invalid_argument(
        fmt::format("emit_plcopen: {} xb values for {} base parameters", xb_values.size(), xb_doc.size()));
  check_finite_values("xb", xb_values, xb_doc);
  // the base-parameter values as a constant global of a configuration's resource, for the project
  const std::string ID = upper(o.id);
  x += fmt::format("    <configurations>\n      <configuration name=\"CFG_{0}\">\n        <resource name=\"RES_{0}\">\n"
                   "          <globalVars constant=\"true\">\n            <variable name=\"{0}_XB\">\n"
                   "              <type>\n",
                   ID);
  x += xb_values.size() == 1 ? fmt::format("                <{}/>\n", type)
                             : fmt::format("                <derived name=\"T_{}_XB\"/>\n", ID);
  x += "              </type>\n              <initialValue>\n";
  if (xb_values.size() == 1) {
    x += fmt::format("                <simpleValue value=\"{}\"/>\n", literal(xb_values[0], o.real32, Target::ST));
  } else {
    x += "                <arrayValue>\n";
    for (double v : xb_values)
      x += fmt::format("                  <value>\n                    <simpleValue value=\"{}\"/>\n"
                       "                  </value>\n",
                       literal(v, o.real32, Target::ST));
    x += "                </arrayValue>\n";
  }
  x += "              </initialValue>\n";
  std::string doc = xb_banner.empty() ? std::string("Base parameters xb:") : xb_banner;
  for (size_t k = 0; k < xb_doc.size(); ++k) doc += fmt::format("\n[{}] {}", k + 1, xb_doc[k]);
  x += xml_documentation("documentation", doc, "              ");
  x += "            </variable>\n          </globalVars>\n        </resource>\n      </configuration>\n"
       "    </configurations>\n  </instances>\n</project>\n";
  return x;
}

std::string emit_octave(const Program& p, const EmitOptions& o) {
  const Schedule s = schedule(p);
  const Printer pr{p, s, Target::Octave, false, ""};
  std::string m = "% " + generated_marker() + "\n";
  std::string outs, ins;
  for (size_t k = 0; k < p.outputs.size(); ++k) outs += (k ? ", " : "") + p.outputs[k].name;
  for (size_t k = 0; k < p.inputs.size(); ++k) ins += (k ? ", " : "") + p.inputs[k].name;
  m += fmt::format("function [{}] = {}_{}({})\n", outs, o.id, p.function, ins);
  m += commented(o.banner, "% ", "");
  m += commented(interface_doc(p, false, Target::Octave), "% ", "");
  for (const ArraySpec& a : p.outputs) m += fmt::format("  {} = zeros({}, {});\n", a.name, a.rows, a.cols);
  m += pr.body("  ");
  m += "end\n";
  return m;
}

std::string identifier_problem(const std::string& id) {
  if (id.empty()) return "it is empty";
  if (id.size() > 40) return "it is longer than 40 characters";
  if (!std::isalpha(static_cast<unsigned char>(id[0]))) return "it must start with a letter";
  for (char ch : id)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_')
      return fmt::format("'{}' is not allowed (letters, digits and '_' only)", ch);
  if (id.find("__") != std::string::npos) return "IEC 61131-3 identifiers cannot contain \"__\"";
  if (id.back() == '_') return "IEC 61131-3 identifiers cannot end with '_'";
  return "";
}

std::string emit_c_constant_array(const std::string& name, const std::vector<double>& values,
                                  const std::vector<std::string>& entry_docs, const EmitOptions& o) {
  check_finite_values(name, values, entry_docs);
  const std::string id = o.id + "_" + name, type = o.real32 ? "float" : "double";
  std::string guard;
  for (char ch : id) guard += static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  std::string h = "/* " + generated_marker(o.command) + " */\n";
  h += commented(o.banner, "/* ", " */");
  h += fmt::format("#ifndef {0}_H\n#define {0}_H\n\n#define {0}_COUNT {1}\n\nstatic const {2} {3}[{0}_COUNT] = {{\n",
                   guard, values.size(), type, id);
  for (size_t i = 0; i < values.size(); ++i)
    h += fmt::format("  {}{} /* [{}] {} */\n", literal(values[i], o.real32, Target::C),
                     i + 1 < values.size() ? "," : "", i, comment_safe(entry_docs[i]));
  h += fmt::format("}};\n\n#endif /* {}_H */\n", guard);
  return h;
}

std::string emit_st_constant_array(const std::string& name, const std::vector<double>& values,
                                   const std::vector<std::string>& entry_docs, const EmitOptions& o) {
  check_finite_values(name, values, entry_docs);
  const std::string ID = upper(o.id), id = upper(o.id + "_" + name), NAME = upper(name);
  const std::string type =
      values.size() == 1 ? std::string(o.real32 ? "REAL" : "LREAL") : fmt::format("T_{}_{}", ID, NAME);
  std::string st = "(* " + generated_marker(o.command) + " *)\n";
  st += commented(o.banner, "(* ", " *)");
  st += commented(
      fmt::format("{0} is a constant global variable of the resource RES_{1} of the configuration CFG_{1}; the "
                  "program PRG_{1} (which only reads it) makes the configuration complete.{2} A project with its own "
                  "configuration takes the VAR_GLOBAL CONSTANT block into its resource (and "
                  "VAR_EXTERNAL CONSTANT {0} : {3}; END_VAR where a POU reads it).",
                  id, id,
                  values.size() == 1 ? std::string() : fmt::format(" {} is declared in {}_types.st.", type, o.id),
                  type),
      "(* ", " *)");
  st +=
      fmt::format("PROGRAM PRG_{0}\nVAR_EXTERNAL CONSTANT\n  {0} : {1};\nEND_VAR\nVAR_OUTPUT\n  VALUE : {1}; (* a copy "
                  "of {0} *)\nEND_VAR\n  VALUE := {0};\nEND_PROGRAM\n\n",
                  id, type);
  st += fmt::format(
      "CONFIGURATION CFG_{0}\n  RESOURCE RES_{0} ON PLC\n    VAR_GLOBAL CONSTANT\n      {0} : {1} := ", id, type);
  if (values.size() == 1) {
    st += fmt::format("{}; (* [1] {} *)\n", literal(values[0], o.real32, Target::ST), comment_safe(entry_docs[0]));
  } else {
    st += "[\n";
    for (size_t i = 0; i < values.size(); ++i)
      st += fmt::format("        {}{} (* [{}] {} *)\n", literal(values[i], o.real32, Target::ST),
                        i + 1 < values.size() ? "," : "", i + 1, comment_safe(entry_docs[i]));
    st += "      ];\n";
  }
  st += fmt::format("    END_VAR\n    TASK TASK_{0}(INTERVAL := T#100ms, PRIORITY := 1);\n    PROGRAM INST_{0} WITH "
                    "TASK_{0} : PRG_{0};\n  END_RESOURCE\nEND_CONFIGURATION\n",
                    id);
  return st;
}

}  // namespace loopdyn::codegen
