#include "loopdyn/description/parse.hpp"

#include "loopdyn/model/expression_text.hpp"
#include "loopdyn/model/inertia.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace loopdyn {

namespace {

SourceLoc loc_of(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.line < 0) return {};
  return {m.line + 1, m.column + 1};
}

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Null: return "empty";
    default: return "undefined";
  }
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

/// Parser state: the file name for messages and the constants' symbol table.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) { table_["pi"] = GiNaC::Pi; }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const { fail(loc_of(n), msg); }
  [[noreturn]] void fail(SourceLoc loc, const std::string& msg) const {
    throw InputError(located_message(file_, loc, msg));
  }

  void require_map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) fail(n, fmt::format("{} must be a mapping (key: value), got {}", what, type_name(n)));
  }
  void require_seq(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence()) fail(n, fmt::format("{} must be a list, got {}", what, type_name(n)));
  }

  /// Rejects keys outside `allowed`, naming the allowed ones.
  void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& where) const {
    std::set<std::string> seen;
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second)
        fail(kv.first, fmt::format("key '{}' appears twice in {}; give each key once", key, where));
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(kv.first, fmt::format("unknown key '{}' in {}; allowed keys: {}{}", key, where, join(allowed),
                                   key.find_first_of("()") != std::string::npos
                                       ? " (in a flow mapping {...} a comma ends the value: quote an expression "
                                         "with a comma, e.g. a: 'atan2(y, x)')"
                                       : ""));
    }
  }

  std::string scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, fmt::format("{} must be a single value, got {}", what, type_name(n)));
    return n.Scalar();
  }

  /// Parses a scalar as an expression of the constants defined so far.
  GiNaC::ex expression(const YAML::Node& n, const std::string& what) const {
    const std::string text = scalar(n, what);
    std::string lower = text;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    for (const char* bad : {"nan", ".nan", "inf", ".inf", "-.inf", "+.inf", "-inf", "+inf", "infinity"})
      if (lower == bad)
        fail(n, fmt::format("{} is '{}': NaN and Inf are not allowed; give a finite number", what, text));
    if (text.find("**") != std::string::npos)
      fail(n, fmt::format("{}: '{}': write powers with ^ (e.g. AB^2), not **", what, text));
    for (char ch : text)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || std::string("_.+-*/^(), ").find(ch) != std::string::npos))
        fail(n, fmt::format("{}: '{}': the character '{}' is not allowed in an expression (numbers, constants, "
                            "+ - * / ^, parentheses and functions such as sqrt, sin, cos, atan2; pi)",
                            what, text, ch));
    GiNaC::ex e;
    try {
      GiNaC::parser p(table_, true);
      e = p(text);
    } catch (const GiNaC::parse_error& e) {
      std::string m = e.what();
      m = m.substr(0, m.find('\n'));
      const auto colon = m.find(": ", m.find("column"));
      if (colon != std::string::npos) m = m.substr(colon + 2);
      fail(n, fmt::format("{}: cannot read '{}' as an expression ({}); use numbers, constants, + - * / ^, "
                          "parentheses, sqrt sin cos atan2 ..., pi",
                          what, text, m));
    } catch (const std::invalid_argument& e) {
      std::string m = e.what();
      const auto q1 = m.find('"'), q2 = m.rfind('"');
      if (q1 != std::string::npos && q2 > q1)
        fail(n, fmt::format("{}: '{}' names no constant defined before this point (defined: {}); define it under "
                            "'constants:' above its first use",
                            what, m.substr(q1 + 1, q2 - q1 - 1), defined_names()));
      if (m.find("power should have exactly 2 operands") != std::string::npos)
        fail(n, fmt::format("{}: '{}': a chain of powers a^b^c is ambiguous; write a^(b^c) or (a^b)^c", what, text));
      fail(n, fmt::format("{}: cannot read '{}' as an expression (use numbers, constants, + - * / ^, parentheses, "
                          "sqrt sin cos atan2 ..., pi)",
                          what, text));
    } catch (const std::exception& ex) {
      fail(n, fmt::format("{}: '{}' {}", what, text, undefined_because(ex)));
    }
    if (e.has(GiNaC::Euler) || e.has(GiNaC::Catalan))
      fail(n, fmt::format("{}: '{}' uses a GiNaC constant (Euler, Catalan); only pi and your constants are "
                          "allowed",
                          what, text));
    return e;
  }

  double evaluate(const GiNaC::ex& e, const YAML::Node& n, const std::string& what) const {
    GiNaC::ex v;
    try {
      v = GiNaC::evalf(e.subs(values_));
    } catch (const std::exception& ex) {
      fail(n, fmt::format("{}: '{}' {}", what, n.Scalar(), undefined_because(ex)));
    }
    if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
      fail(n, fmt::format("{}: '{}' does not evaluate to a real number (got {})", what, n.Scalar(), to_string(v)));
    const double d = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    if (!std::isfinite(d)) fail(n, fmt::format("{}: '{}' evaluates to {}, not a finite number", what, n.Scalar(), d));
    return d;
  }

  /// A geometric quantity: its value and its text (the expression in file syntax), and the
  /// expression itself in `e`.
  Param param(const YAML::Node& n, const std::string& what, GiNaC::ex& e) const {
    e = expression(n, what);
    Param p;
    p.value = evaluate(e, n, what);
    p.text = file_syntax(e);
    return p;
  }
  double number(const YAML::Node& n, const std::string& what) const {
    GiNaC::ex e;
    return param(n, what, e).value;
  }

  int integer(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    try {
      size_t pos = 0;
      const int v = std::stoi(s, &pos);
      if (pos == s.size()) return v;
    } catch (const std::exception&) {
    }
    fail(n, fmt::format("{} must be an integer, got '{}'", what, s));
  }

  bool boolean(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    if (s == "true" || s == "yes" || s == "True") return true;
    if (s == "false" || s == "no" || s == "False") return false;
    fail(n, fmt::format("{} must be true or false, got '{}'", what, s));
  }

  std::vector<double> vector(const YAML::Node& n, size_t len, const std::string& what) const {
    require_seq(n, what);
    if (len && n.size() != len) fail(n, fmt::format("{} must have {} values, got {}", what, len, n.size()));
    std::vector<double> v;
    for (size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], fmt::format("{}[{}]", what, i)));
    return v;
  }

  void add_constant(const Constant& c, const ConstantSymbol& s) {
    LOOPDYN_ASSERT(!table_.count(c.name), "constant '" + c.name + "' added twice (checked by the caller)");
    table_[c.name] = s.symbol;
    values_.append(s.symbol == c.value);
  }
  bool defined(const std::string& name) const { return table_.count(name) > 0; }

 private:
  std::string defined_names() const {
    std::vector<std::string> v;
    for (const auto& kv : table_)
      if (kv.first != "pi") v.push_back(kv.first);
    return v.empty() ? "none" : join(v);
  }
  /// Why GiNaC could not evaluate an expression, in the file's terms (GiNaC's own texts name its
  /// internals, e.g. "power::eval(): division by zero").
  static std::string undefined_because(const std::exception& ex) {
    const std::string m = ex.what();
    if (m.find("division by zero") != std::string::npos)
      return "divides by zero (with the values of its constants); change the expression or its constants";
    if (dynamic_cast<const GiNaC::pole_error*>(&ex) != nullptr)
      return "is undefined: it hits a pole of a function (such as log(0) or tan(pi/2)); change the expression or "
             "its constants";
    if (m.find("0^0") != std::string::npos || m.find("undefined") != std::string::npos)
      return "is undefined (such as 0^0); change the expression or its constants";
    return "cannot be evaluated to a number (use numbers, constants, + - * / ^, sqrt sin cos tan atan2 ..., pi)";
  }
  static std::string to_string(const GiNaC::ex& e) {
    std::ostringstream os;
    os << e;
    return os.str();
  }

  std::string file_;
  GiNaC::symtab table_;
  GiNaC::lst values_;
};

bool valid_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

/// Inertia tensor entries from a {xx, yy, zz, xy, xz, yz} mapping.
std::array<double, 6> read_tensor(const Reader& r, const YAML::Node& n, const std::string& what) {
  r.require_map(n, what);
  r.check_keys(n, {"xx", "yy", "zz", "xy", "xz", "yz"}, what);
  auto get = [&](const char* k) { return n[k] ? r.number(n[k], what + "." + k) : 0.0; };
  return {get("xx"), get("xy"), get("xz"), get("yy"), get("yz"), get("zz")};  // XX XY XZ YY YZ ZZ
}

Vec3<double> vec3(const Reader& r, const YAML::Node& n, const std::string& what) {
  const auto v = r.vector(n, 3, what);
  return {v[0], v[1], v[2]};
}

int axis_of(const Reader& r, const YAML::Node& n, const std::string& what) {
  const std::string a = r.scalar(n, what);
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z") return 2;
  r.fail(n, fmt::format("{} is '{}'; give an axis of the body frame: x, y or z", what, a));
}

/// `assume: {thin_plate: {...}, slender_rod: {...}, point_mass: ..., symmetric: true,
/// com_on_axis: x, massless_rod: true}`: the simplifications a comparison may apply.
std::vector<Assumption> read_assumptions(const Reader& r, const YAML::Node& n, const std::string& where) {
  r.require_map(n, where);
  r.check_keys(n, {"thin_plate", "slender_rod", "point_mass", "symmetric", "com_on_axis", "massless_rod"}, where);
  std::vector<Assumption> out;
  auto flag = [&](const YAML::Node& v, const std::string& what) {
    const std::string s = r.scalar(v, what);
    if (s != "true") r.fail(v, fmt::format("{} is '{}'; write 'true' (or leave the assumption out)", what, s));
  };
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node v = kv.second;
    const std::string what = where + "." + key;
    Assumption a;
    a.loc = loc_of(v);
    if (key == "thin_plate") {
      a.kind = Assumption::Kind::ThinPlate;
      r.require_map(v, what);
      r.check_keys(v, {"size", "normal", "centre"}, what);
      if (!v["size"] || !v["centre"])
        r.fail(v, what + " needs 'size: [a, b]' (side lengths in the plane, m) and 'centre: [x, y, z]' (m, body "
                         "frame); 'normal: x|y|z' defaults to z");
      const auto size = r.vector(v["size"], 2, what + ".size");
      if (size[0] < 0 || size[1] < 0) r.fail(v["size"], what + ".size: side lengths must not be negative");
      a.a = size[0];
      a.b = size[1];
      a.axis = v["normal"] ? axis_of(r, v["normal"], what + ".normal") : 2;
      a.p1 = vec3(r, v["centre"], what + ".centre");
    } else if (key == "slender_rod") {
      a.kind = Assumption::Kind::SlenderRod;
      r.require_map(v, what);
      r.check_keys(v, {"from", "to"}, what);
      if (!v["from"] || !v["to"])
        r.fail(v, what + " needs 'from: [x, y, z]' and 'to: [x, y, z]' (the rod's ends in the body frame, m)");
      a.p1 = vec3(r, v["from"], what + ".from");
      a.p2 = vec3(r, v["to"], what + ".to");
    } else if (key == "point_mass") {
      a.kind = Assumption::Kind::PointMass;
      if (v.IsMap()) {
        r.check_keys(v, {"at"}, what);
        if (!v["at"]) r.fail(v, what + " needs 'at: [x, y, z]' (m, body frame), or write 'point_mass: true'");
        a.p1 = vec3(r, v["at"], what + ".at");
      } else {
        flag(v, what);
        a.axis = -1;  // at the body's centre of mass (set by the caller from the inertial data)
      }
    } else if (key == "symmetric") {
      a.kind = Assumption::Kind::Symmetric;
      flag(v, what);
    } else if (key == "com_on_axis") {
      a.kind = Assumption::Kind::ComOnAxis;
      a.axis = axis_of(r, v, what);
    } else {
      a.kind = Assumption::Kind::MasslessRod;
      flag(v, what);
    }
    out.push_back(a);
  }
  return out;
}

/// The largest mass bound (kg) and centre-of-mass bound (m) of `bounds:`: 1000 t and 1 km, far beyond
/// any robot link, and within what the consistent identification's SDP solves (at 1e9 kg SDPA
/// finds no point at all).
constexpr double kMaxMassBound = 1e6, kMaxComBound = 1e3;

/// A range [lo, hi] with lo <= hi (and lo >= 0 for a mass), within kMaxMassBound / kMaxComBound.
std::array<double, 2> read_range(const Reader& r, const YAML::Node& n, const std::string& what, bool mass) {
  const auto v = r.vector(n, 2, what);
  if (!(v[0] <= v[1]))
    r.fail(n, fmt::format("{}: the lower bound {} must not exceed the upper bound {}", what, v[0], v[1]));
  if (mass && v[0] < 0) r.fail(n, fmt::format("{}: a mass cannot be negative (lower bound {})", what, v[0]));
  const double limit = mass ? kMaxMassBound : kMaxComBound;
  for (double x : v)
    if (!(std::abs(x) <= limit))
      r.fail(n, fmt::format("{}: the bound {:.6g} {} is beyond {:.0e} {} ({}), the largest loopdyn accepts; give {} "
                            "(docs/format.md)",
                            what, x, mass ? "kg" : "m", limit, mass ? "kg" : "m", mass ? "1000 t" : "1 km",
                            mass ? "masses in kg" : "centre-of-mass coordinates in m, in the body's frame"));
  return {v[0], v[1]};
}

/// `bounds: {mass: [lo, hi], com: {x: [lo, hi], y: [...], z: [...]}}` for the consistent identification.
void read_bounds(const Reader& r, const YAML::Node& n, const std::string& where, Body& b) {
  r.require_map(n, where);
  r.check_keys(n, {"mass", "com"}, where);
  if (n["mass"]) b.mass_bounds = read_range(r, n["mass"], where + ".mass", true);
  if (const YAML::Node c = n["com"]) {
    r.require_map(c, where + ".com");
    r.check_keys(c, {"x", "y", "z"}, where + ".com");
    const char* axes[3] = {"x", "y", "z"};
    for (size_t a = 0; a < 3; ++a)
      if (c[axes[a]]) b.com_bounds[a] = read_range(r, c[axes[a]], where + ".com." + axes[a], false);
  }
}

/// `point_mass: true` stands at the body's centre of mass.
void place_point_masses(const Reader& r, const YAML::Node& n, const std::string& where, Body& b) {
  for (Assumption& a : b.assumptions)
    if (a.kind == Assumption::Kind::PointMass && a.axis == -1) {
      if (!(b.standard[9] > 0))
        r.fail(n["assume"], where + ".assume.point_mass: true places the mass at the centre of mass, but the body has "
                                    "no mass; give 'point_mass: {at: [x, y, z]}'");
      a.p1 = {b.standard[6] / b.standard[9], b.standard[7] / b.standard[9], b.standard[8] / b.standard[9]};
      a.axis = 2;
    }
}

Body read_body(const Reader& r, const YAML::Node& n, const std::string& where) {
  r.require_map(n, where);
  r.check_keys(n, {"frame", "name", "mass", "com", "inertia_com", "inertia_origin", "standard", "assume", "bounds"},
               where);
  Body b;
  b.loc = loc_of(n);
  if (n["assume"]) b.assumptions = read_assumptions(r, n["assume"], where + ".assume");
  if (n["bounds"]) read_bounds(r, n["bounds"], where + ".bounds", b);
  if (!n["frame"]) r.fail(n, where + " needs 'frame: ID' (the frame the body sits on)");
  b.frame = r.integer(n["frame"], where + ".frame");
  b.name = n["name"] ? r.scalar(n["name"], where + ".name") : fmt::format("body{}", b.frame);
  const bool has_std = static_cast<bool>(n["standard"]);
  const bool has_mass = n["mass"] || n["com"] || n["inertia_com"] || n["inertia_origin"];
  if (has_std && has_mass)
    r.fail(n, where + ": give either 'standard: [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]' or 'mass'/'com'/"
                      "'inertia_com' (or 'inertia_origin'), not both");
  if (has_std) {
    const auto v = r.vector(n["standard"], 10, where + ".standard");
    std::copy(v.begin(), v.end(), b.standard.begin());
    if (b.standard[9] < 0) r.fail(n["standard"], where + ".standard: the mass M (10th value) must not be negative");
    place_point_masses(r, n, where, b);
    return b;
  }
  if (!n["mass"]) r.fail(n, where + " needs 'mass' (kg), or 'standard: [10 values]'");
  const double m = r.number(n["mass"], where + ".mass");
  if (m < 0) r.fail(n["mass"], fmt::format("{}.mass is {}; a mass must not be negative", where, m));
  const auto c = n["com"] ? r.vector(n["com"], 3, where + ".com") : std::vector<double>{0, 0, 0};
  if (n["inertia_com"] && n["inertia_origin"])
    r.fail(n, where + ": give 'inertia_com' (about the centre of mass) or 'inertia_origin' (about the frame "
                      "origin), not both");
  // inertia about the centre of mass (zero without 'inertia_com': a point mass at 'com'), moved to
  // the origin; or given about the origin
  std::array<double, 6> I{};  // XX XY XZ YY YZ ZZ
  if (n["inertia_com"]) I = read_tensor(r, n["inertia_com"], where + ".inertia_com");
  const StandardParameters x = standard_from_com(m, Eigen::Vector3d(c[0], c[1], c[2]), tensor_of(I.data()));
  std::copy(x.data(), x.data() + 10, b.standard.begin());
  if (n["inertia_origin"]) {
    I = read_tensor(r, n["inertia_origin"], where + ".inertia_origin");
    std::copy(I.begin(), I.end(), b.standard.begin());
  }
  place_point_masses(r, n, where, b);
  return b;
}

/// `{frame: ID, point: [x, y, z]}`: one end of a spring.
SpringEnd read_spring_end(const Reader& r, const YAML::Node& n, const std::string& what, SourceLoc& frame_loc) {
  r.require_map(n, what);
  r.check_keys(n, {"frame", "point"}, what);
  if (!n["frame"]) r.fail(n, what + " needs 'frame: ID' (0 for the base, else the frame the point is fixed in)");
  if (!n["point"]) r.fail(n, what + " needs 'point: [x, y, z]' (m, in the frame's axes)");
  SpringEnd e;
  e.frame = r.integer(n["frame"], what + ".frame");
  frame_loc = loc_of(n["frame"]);
  e.point = vec3(r, n["point"], what + ".point");
  return e;
}

/// One entry of `springs:` (docs/format.md, Springs).
Description::SpringSpec read_spring(const Reader& r, const YAML::Node& n, const std::string& where) {
  r.require_map(n, where);
  static const std::vector<std::string> linear_keys = {"name", "from", "to", "law", "stiffness", "free_length"};
  static const std::vector<std::string> gas_keys = {"name", "from",   "to",      "law", "force", "reference_length",
                                                    "area", "volume", "exponent"};
  if (!n["law"]) r.fail(n, where + " needs 'law: linear' (a coil spring) or 'law: gas' (a hydropneumatic one)");
  const std::string law = r.scalar(n["law"], where + ".law");
  if (law != "linear" && law != "gas")
    r.fail(n["law"], fmt::format("{}.law is '{}'; allowed: linear, gas", where, law));
  Description::SpringSpec spec;
  Spring& sp = spec.spring;
  sp.law = law == "linear" ? Spring::Law::Linear : Spring::Law::Gas;
  r.check_keys(n, sp.law == Spring::Law::Linear ? linear_keys : gas_keys, where + " (law: " + law + ")");
  sp.loc = loc_of(n);
  if (!n["name"]) r.fail(n, where + " needs 'name: NAME' (an identifier; it names the spring's parameters)");
  sp.name = r.scalar(n["name"], where + ".name");
  if (!valid_identifier(sp.name))
    r.fail(n["name"], fmt::format("{}.name '{}' is not an identifier (letters, digits and _, starting with a letter): "
                                  "it names the spring's parameters (K_{}, ...)",
                                  where, sp.name, sp.name));
  for (const char* k : {"from", "to"})
    if (!n[k]) r.fail(n, fmt::format("{} needs '{}: {{frame: ID, point: [x, y, z]}}'", where, k));
  sp.from = read_spring_end(r, n["from"], where + ".from", spec.from_frame_loc);
  sp.to = read_spring_end(r, n["to"], where + ".to", spec.to_frame_loc);
  auto required = [&](const char* k, const char* meaning) {
    if (!n[k]) r.fail(n, fmt::format("{} (law: {}) needs '{}' ({})", where, law, k, meaning));
    return r.number(n[k], where + "." + k);
  };
  auto positive = [&](const char* k, double v) {
    if (!(v > 0)) r.fail(n[k], fmt::format("{}.{} is {}; it must be positive", where, k, v));
  };
  // magnitudes as for bodies: a spring parameter (K, KL = K free_length, F) at most
  // kMaxStandardParameter, a length, area or volume at most 1e6 (m, m^2, m^3), the polytropic
  // exponent at most 10 (1 isothermal, 1.4 adiabatic air): beyond, the forces overflow
  auto at_most = [&](const char* k, double v, double max, const char* unit, const char* what) {
    if (!(std::abs(v) <= max))
      r.fail(n[k], fmt::format("{}.{} is {:.6g}{}, beyond {:.0e}{}: {}", where, k, v, unit, max, unit, what));
  };
  const char* overflow = "the spring forces would overflow; give forces in N, lengths in m (docs/format.md)";
  if (sp.law == Spring::Law::Linear) {
    sp.stiffness = required("stiffness", "N/m");
    positive("stiffness", sp.stiffness);
    at_most("stiffness", sp.stiffness, kMaxStandardParameter, " N/m", overflow);
    sp.free_length = required("free_length", "m, the unloaded length");
    if (sp.free_length < 0)
      r.fail(n["free_length"],
             fmt::format("{}.free_length is {}; a length must not be negative", where, sp.free_length));
    at_most("free_length", sp.free_length, 1e6, " m", overflow);
    if (!(sp.stiffness * sp.free_length <= kMaxStandardParameter))
      r.fail(n["free_length"],
             fmt::format("{}: stiffness times free_length is {:.6g} N, beyond {:.0e} N (the "
                         "spring parameter KL_{}): {}",
                         where, sp.stiffness * sp.free_length, kMaxStandardParameter, sp.name, overflow));
  } else {
    sp.force = required("force", "N, the force at reference_length");
    positive("force", sp.force);
    at_most("force", sp.force, kMaxStandardParameter, " N", overflow);
    sp.reference_length = required("reference_length", "m, the length at which it pushes with 'force'");
    positive("reference_length", sp.reference_length);
    at_most("reference_length", sp.reference_length, 1e6, " m", overflow);
    sp.area = required("area", "m^2, the piston area");
    positive("area", sp.area);
    at_most("area", sp.area, 1e6, " m^2", overflow);
    sp.volume = required("volume", "m^3, the gas volume at reference_length");
    positive("volume", sp.volume);
    at_most("volume", sp.volume, 1e6, " m^3", overflow);
    sp.exponent = n["exponent"] ? r.number(n["exponent"], where + ".exponent") : 1.0;
    positive("exponent", sp.exponent);
    at_most("exponent", sp.exponent, 10, "",
            "a polytropic exponent is 1 (isothermal) to 1.4 (adiabatic air); the force law would overflow");
  }
  return spec;
}

/// A payload: block (a body's keys and rules) as the 10 standard parameters about its frame.
Payload read_payload(Reader& r, const YAML::Node& pl) {
  const Body b = read_body(r, pl, "payload");
  Payload p;
  p.frame = b.frame;
  if (pl["name"]) p.name = b.name;
  p.standard = b.standard;
  p.loc = b.loc;
  return p;
}

/// The YAML document of `text`; malformed YAML is an InputError at its place in `file`.
YAML::Node load_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(located_message(file, {e.mark.line + 1, e.mark.column + 1}, "malformed YAML: " + e.msg));
  }
}

}  // namespace

Payload parse_payload(const std::string& text, const std::string& file) {
  Reader r(file);
  const YAML::Node root = load_yaml(text, file);
  if (!root.IsMap())
    throw InputError(
        located_message(file, loc_of(root),
                        "a load file is a YAML mapping: 'payload: {frame: F, mass: M, com: [x, y, z], ...}' "
                        "as in a description (docs/format.md#payload)"));
  YAML::Node pl = root;
  if (root["payload"]) {
    r.check_keys(root, {"payload", "name", "loopdyn"}, "the top level");
    pl = root["payload"];
  }
  return read_payload(r, pl);
}

Description parse_description(const std::string& text, const std::string& file) {
  Reader r(file);
  const YAML::Node root = load_yaml(text, file);
  if (!root.IsMap())
    throw InputError(located_message(file, loc_of(root),
                                     "a description file is a YAML mapping starting with "
                                     "'loopdyn: 1'; see docs/format.md"));
  r.check_keys(root,
               {"loopdyn", "name", "gravity", "constants", "frames", "bodies", "reference", "limits", "drives",
                "payload", "springs"},
               "the top level");
  Description d;
  d.file = file;
  if (!root["loopdyn"]) r.fail(root, "missing 'loopdyn: 1' (the format version) at the top level");
  if (r.scalar(root["loopdyn"], "loopdyn") != "1")
    r.fail(root["loopdyn"], fmt::format("format version '{}' is not supported; this loopdyn reads 'loopdyn: 1'",
                                        root["loopdyn"].Scalar()));
  d.name = root["name"] ? r.scalar(root["name"], "name") : "robot";

  // constants: in order, each an expression of earlier ones
  if (const YAML::Node cs = root["constants"]) {
    if (!cs.IsNull()) {
      r.require_map(cs, "constants");
      for (const auto& kv : cs) {
        Constant c;
        c.name = kv.first.Scalar();
        c.loc = loc_of(kv.first);
        if (!valid_identifier(c.name) || c.name == "pi")
          r.fail(kv.first, fmt::format("constant name '{}' is not allowed: use letters, digits and _, starting with "
                                       "a letter, and not 'pi'",
                                       c.name));
        if (r.defined(c.name)) r.fail(kv.first, fmt::format("constant '{}' is defined twice", c.name));
        ConstantSymbol cs{GiNaC::symbol(c.name), r.expression(kv.second, "constant " + c.name)};
        c.value = r.evaluate(cs.expr, kv.second, "constant " + c.name);
        r.add_constant(c, cs);
        d.constants.push_back(c);
        d.constant_symbols.push_back(cs);
      }
    }
  }

  if (root["gravity"]) {
    const auto g = r.vector(root["gravity"], 3, "gravity");
    d.gravity = {g[0], g[1], g[2]};
  }

  // frames
  if (!root["frames"]) r.fail(root, "missing 'frames:' (the MDH rows, frame 1 first)");
  const YAML::Node fs = root["frames"];
  r.require_seq(fs, "frames");
  if (fs.size() == 0) r.fail(fs, "'frames' is empty; a robot needs at least one frame");
  const std::vector<std::string> frame_keys = {"id", "pred",  "joint", "active", "var", "offset", "beta",
                                               "b",  "alpha", "a",     "theta",  "d",   "closes"};
  for (size_t i = 0; i < fs.size(); ++i) {
    const YAML::Node fn = fs[i];
    const std::string where = fmt::format("frames[{}]", i);
    r.require_map(fn, where);
    r.check_keys(fn, frame_keys, where);
    Description::FrameSpec spec;
    Frame& f = spec.frame;
    f.loc = loc_of(fn);
    if (!fn["id"]) r.fail(fn, where + " needs 'id'");
    f.id = r.integer(fn["id"], where + ".id");
    if (f.id != static_cast<int>(i) + 1)
      r.fail(fn["id"], fmt::format("frame ids must be 1, 2, ... in list order: entry {} has id {}, expected {}", i + 1,
                                   f.id, i + 1));
    const std::string fw = fmt::format("frame {}", f.id);
    if (!fn["pred"]) r.fail(fn, fw + " needs 'pred' (its predecessor frame, 0 for the base)");
    f.pred = r.integer(fn["pred"], fw + ".pred");
    spec.pred_loc = loc_of(fn["pred"]);
    if (!fn["joint"]) r.fail(fn, fw + " needs 'joint: revolute | prismatic | fixed'");
    const std::string jt = r.scalar(fn["joint"], fw + ".joint");
    if (jt == "revolute") f.type = JointType::Revolute;
    else if (jt == "prismatic") f.type = JointType::Prismatic;
    else if (jt == "fixed") f.type = JointType::Fixed;
    else r.fail(fn["joint"], fmt::format("{}.joint is '{}'; allowed: revolute, prismatic, fixed", fw, jt));
    if (fn["active"]) {
      f.active = r.boolean(fn["active"], fw + ".active");
      spec.active_loc = loc_of(fn["active"]);
    }
    if (fn["var"]) {
      f.var = r.scalar(fn["var"], fw + ".var");
      spec.var_loc = loc_of(fn["var"]);
      if (!valid_identifier(f.var))
        r.fail(fn["var"], fmt::format("{}.var '{}' is not a valid coordinate name (letters, digits, _)", fw, f.var));
      if (f.var == "pi")
        r.fail(fn["var"], fmt::format("{}.var 'pi' is the constant pi; name the coordinate otherwise", fw));
      if (r.defined(f.var))
        r.fail(fn["var"], fmt::format("{}.var '{}' is also the name of a constant (constants:); a coordinate needs a "
                                      "name of its own",
                                      fw, f.var));
    }
    auto get = [&](const char* key, GiNaC::ex& e) {
      return fn[key] ? r.param(fn[key], fmt::format("{}.{}", fw, key), e) : Param{};
    };
    FrameExpressions& x = spec.expressions;
    f.offset = get("offset", x.offset);
    f.beta = get("beta", x.beta);
    f.b = get("b", x.b);
    f.alpha = get("alpha", x.alpha);
    f.a = get("a", x.a);
    f.theta = get("theta", x.theta);
    f.d = get("d", x.d);
    if (fn["closes"]) {
      f.closes = r.integer(fn["closes"], fw + ".closes");
      if (f.closes < 0)
        r.fail(fn["closes"], fmt::format("{} 'closes: {}' names no frame (frames are 0..{})", fw, f.closes, fs.size()));
      spec.closes_loc = loc_of(fn["closes"]);
    }
    d.frames.push_back(spec);
  }

  if (const YAML::Node bs = root["bodies"]) {
    if (!bs.IsNull()) {
      r.require_seq(bs, "bodies");
      for (size_t i = 0; i < bs.size(); ++i) {
        d.bodies.push_back(read_body(r, bs[i], fmt::format("bodies[{}]", i)));
        d.body_frame_locs.push_back(loc_of(bs[i]["frame"]));
      }
    }
  }

  if (const YAML::Node ds = root["drives"]) {
    if (!ds.IsNull()) {
      r.require_seq(ds, "drives");
      for (size_t i = 0; i < ds.size(); ++i) {
        const YAML::Node dn = ds[i];
        const std::string where = fmt::format("drives[{}]", i);
        r.require_map(dn, where);
        r.check_keys(
            dn, {"coord", "gear_ratio", "coupling", "zero", "rotor_inertia", "viscous", "coulomb", "torque_constant"},
            where);
        if (!dn["coord"]) r.fail(dn, where + " needs 'coord: NAME' (the active coordinate it drives)");
        Description::DriveSpec spec;
        spec.coord = r.scalar(dn["coord"], where + ".coord");
        spec.drive.loc = loc_of(dn["coord"]);
        auto get = [&](const char* k, double def) { return dn[k] ? r.number(dn[k], where + "." + k) : def; };
        spec.drive.gear_ratio = get("gear_ratio", 1.0);
        spec.drive.zero = get("zero", 0.0);
        spec.drive.has_rotor_inertia = static_cast<bool>(dn["rotor_inertia"]);
        spec.drive.rotor_inertia = get("rotor_inertia", 0.0);
        spec.drive.viscous = get("viscous", 0.0);
        spec.drive.coulomb = get("coulomb", 0.0);
        spec.drive.torque_constant = get("torque_constant", 0.0);
        for (const char* k : {"rotor_inertia", "viscous", "coulomb"})
          if (get(k, 0.0) < 0) r.fail(dn[k], fmt::format("{}.{} must not be negative", where, k));
        if (spec.drive.gear_ratio == 0) r.fail(dn["gear_ratio"], where + ".gear_ratio must not be zero");
        if (dn["torque_constant"] && spec.drive.torque_constant == 0)
          r.fail(dn["torque_constant"], where + ".torque_constant must not be zero (leave it out when not known)");
        if (const YAML::Node cp = dn["coupling"]) {
          r.require_map(cp, where + ".coupling");
          for (const auto& kv : cp) {
            const std::string name = r.scalar(kv.first, where + ".coupling");
            const double ratio = r.number(kv.second, where + ".coupling." + name);
            if (ratio == 0)
              r.fail(kv.second, fmt::format("{}.coupling.{} must not be zero (leave the coordinate out)", where, name));
            spec.coupling.emplace_back(name, ratio);
            spec.coupling_locs.push_back(loc_of(kv.first));
          }
        }
        // magnitudes as for bodies (kMaxStandardParameter): the drive's parameters IA, FV, FC
        for (const char* k : {"viscous", "coulomb"})
          if (!(get(k, 0.0) <= kMaxStandardParameter))
            r.fail(dn[k], fmt::format("{}.{} is {:.6g}, beyond {:.0e}: the joint forces would overflow; give "
                                      "friction in N m s/rad (N s/m) and N m (N)",
                                      where, k, get(k, 0.0), kMaxStandardParameter));
        // the rotor's inertia reflected through the gear ratio and every coupling ratio (J ratio^2)
        double ratio = std::abs(spec.drive.gear_ratio);
        for (const auto& c : spec.coupling) ratio = std::max(ratio, std::abs(c.second));
        const double ia = ratio * ratio * spec.drive.rotor_inertia;
        if (!(std::abs(ia) <= kMaxStandardParameter))
          r.fail(dn[dn["rotor_inertia"] ? "rotor_inertia" : "gear_ratio"],
                 fmt::format("{}: gear_ratio^2 rotor_inertia (the reflected inertia IA; with coupling the largest "
                             "ratio) is {:.6g}, beyond {:.0e}: the joint forces would overflow; give rotor_inertia in "
                             "kg m^2 at the motor",
                             where, ia, kMaxStandardParameter));
        d.drives.push_back(spec);
      }
    }
  }

  if (const YAML::Node pl = root["payload"]) {
    d.payload = read_payload(r, pl);
    d.payload_frame_loc = loc_of(pl["frame"]);
  }

  if (const YAML::Node ss = root["springs"]) {
    if (!ss.IsNull()) {
      r.require_seq(ss, "springs");
      for (size_t i = 0; i < ss.size(); ++i) {
        Description::SpringSpec spec = read_spring(r, ss[i], fmt::format("springs[{}]", i));
        for (const auto& other : d.springs)
          if (other.spring.name == spec.spring.name)
            r.fail(ss[i]["name"],
                   fmt::format("spring name '{}' is used twice; give every spring its own name", spec.spring.name));
        d.springs.push_back(spec);
      }
    }
  }

  if (const YAML::Node ref = root["reference"]) {
    r.require_map(ref, "reference");
    r.check_keys(ref, {"q", "passive"}, "reference");
    d.has_reference = true;
    d.reference_loc = loc_of(ref);
    if (!ref["q"]) r.fail(ref, "reference needs 'q: [...]' (the active coordinates in frame order)");
    d.reference_q = r.vector(ref["q"], 0, "reference.q");
    d.reference_q_loc = loc_of(ref["q"]);
    if (const YAML::Node p = ref["passive"]) {
      r.require_map(p, "reference.passive");
      for (const auto& kv : p)
        d.reference_passive.push_back(
            {kv.first.Scalar(), r.number(kv.second, "reference.passive." + kv.first.Scalar()), loc_of(kv.first)});
    }
  }

  if (const YAML::Node lim = root["limits"]) {
    if (!lim.IsNull()) {
      r.require_map(lim, "limits");
      for (const auto& kv : lim) {
        const std::string nm = kv.first.Scalar();
        const auto v = r.vector(kv.second, 2, "limits." + nm);
        if (!(v[0] < v[1]))
          r.fail(kv.second,
                 fmt::format("limits.{}: the lower limit {} must be below the upper limit {}", nm, v[0], v[1]));
        d.limits.push_back({nm, v[0], v[1], loc_of(kv.first)});
      }
    }
  }
  return d;
}

}  // namespace loopdyn
