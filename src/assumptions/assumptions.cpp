#include "loopdyn/assumptions/assumptions.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "loopdyn/model/inertia.hpp"
#include "loopdyn/model/parameters.hpp"

namespace loopdyn {

namespace {

using Kind = Assumption::Kind;

constexpr Kind kKinds[] = {Kind::ThinPlate,   Kind::SlenderRod, Kind::PointMass,
                           Kind::MasslessRod, Kind::Symmetric,  Kind::ComOnAxis};

bool geometric(Kind k) {
  return k == Kind::ThinPlate || k == Kind::SlenderRod || k == Kind::PointMass || k == Kind::MasslessRod;
}

const char* axis_name(int a) { return a == 0 ? "x" : (a == 1 ? "y" : "z"); }

Eigen::Vector3d ev(const Vec3<double>& v) { return {v.x, v.y, v.z}; }

std::string describe(const Assumption& a) {
  switch (a.kind) {
    case Kind::ThinPlate:
      return fmt::format("thin plate {} x {} m, normal {}, centre ({}, {}, {})", a.a, a.b, axis_name(a.axis), a.p1.x,
                         a.p1.y, a.p1.z);
    case Kind::SlenderRod:
      return fmt::format("slender rod ({}, {}, {}) to ({}, {}, {})", a.p1.x, a.p1.y, a.p1.z, a.p2.x, a.p2.y, a.p2.z);
    case Kind::PointMass: return fmt::format("point mass at ({:.4g}, {:.4g}, {:.4g})", a.p1.x, a.p1.y, a.p1.z);
    case Kind::Symmetric: return "symmetric (XY = XZ = YZ = 0)";
    case Kind::ComOnAxis: return fmt::format("centre of mass on the {} axis", axis_name(a.axis));
    default: return "massless";
  }
}

}  // namespace

const std::vector<Assumption::Kind>& assumption_kinds() {
  static const std::vector<Kind> kinds(std::begin(kKinds), std::end(kKinds));
  return kinds;
}

const char* assumption_key(Assumption::Kind k) {
  switch (k) {
    case Kind::ThinPlate: return "thin_plate";
    case Kind::SlenderRod: return "slender_rod";
    case Kind::PointMass: return "point_mass";
    case Kind::Symmetric: return "symmetric";
    case Kind::ComOnAxis: return "com_on_axis";
    default: return "massless_rod";
  }
}

const char* assumption_variant(Assumption::Kind k) {
  switch (k) {
    case Kind::ThinPlate: return "thin-plates";
    case Kind::SlenderRod: return "slender-rods";
    case Kind::PointMass: return "point-masses";
    case Kind::Symmetric: return "symmetric";
    case Kind::ComOnAxis: return "com-on-axis";
    default: return "massless-rods";
  }
}

std::optional<Assumption::Kind> assumption_kind_named(const std::string& name) {
  const auto dashed = [](std::string s) {
    std::replace(s.begin(), s.end(), '_', '-');
    return s;
  };
  const std::string n = dashed(name);
  for (Kind k : kKinds)
    if (n == dashed(assumption_variant(k)) || n == dashed(assumption_key(k))) return k;
  return std::nullopt;
}

std::vector<std::string> declared_variants(const Model& m) {
  std::vector<std::string> v{"full"};
  for (Kind k : kKinds)
    for (const Body& b : m.bodies)
      if (std::any_of(b.assumptions.begin(), b.assumptions.end(), [&](const Assumption& a) { return a.kind == k; })) {
        v.push_back(assumption_variant(k));
        break;
      }
  return v;
}

ModelVariant parse_variant(const Model& m, const std::string& spec) {
  ModelVariant v;
  v.name = spec;
  v.per_body.resize(m.bodies.size());
  if (spec == "full") {
    v.description = "no assumption: all standard parameters";
    return v;
  }
  std::vector<std::string> parts;
  std::string cur;
  for (char ch : spec + "+") {
    if (ch == '+') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  std::string known;
  for (Kind k : kKinds) known += std::string(known.empty() ? "" : ", ") + assumption_variant(k);
  for (const std::string& part : parts) {
    const std::optional<Kind> named = assumption_kind_named(part);
    const Kind* kind = named ? &*named : nullptr;
    if (!kind)
      throw InputError(fmt::format("error: variant '{}': '{}' is not a variant; use full or {} (joined by '+')",
                                   excerpt(spec), excerpt(part), known));
    std::vector<int> frames;
    for (size_t b = 0; b < m.bodies.size(); ++b)
      for (const Assumption& a : m.bodies[b].assumptions)
        if (a.kind == *kind) {
          for (const Assumption& other : v.per_body[b])
            if (geometric(other.kind) && geometric(a.kind))
              throw InputError(fmt::format("error: variant '{}': body '{}' (frame {}) would be both {} and {}; apply "
                                           "one of them",
                                           spec, m.bodies[b].name, m.bodies[b].frame, assumption_key(other.kind),
                                           assumption_key(a.kind)));
          v.per_body[b].push_back(a);
          frames.push_back(m.bodies[b].frame);
        }
    if (frames.empty())
      throw InputError(fmt::format("error: variant '{}': no body declares '{}'; add 'assume: {{{}: ...}}' to a body in "
                                   "the description (or declare it with add_assumption)",
                                   spec, part, assumption_key(*kind)));
    for (size_t b = 0; b < m.bodies.size(); ++b)
      for (const Assumption& a : m.bodies[b].assumptions)
        if (a.kind == *kind)
          v.description += fmt::format("{}frame {} ({}): {}", v.description.empty() ? "" : "; ", m.bodies[b].frame,
                                       m.bodies[b].name, describe(a));
  }
  // the canonical spelling ("massless_rod+symmetric" -> "massless-rods+symmetric")
  v.name.clear();
  for (const std::string& part : parts)
    v.name += (v.name.empty() ? "" : "+") + std::string(assumption_variant(*assumption_kind_named(part)));
  return v;
}

ParameterMap parameter_map(const Model& m, const ModelVariant& v) {
  const ParameterSet P = standard_parameters(m);
  const auto p = static_cast<Eigen::Index>(P.values.size());
  std::vector<Eigen::VectorXd> cols;
  std::vector<int> rep;  // the standard column a theta column stands for (preference order)
  ParameterMap out;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const Body& body = m.bodies[b];
    const std::vector<Assumption>& as = v.per_body.empty() ? std::vector<Assumption>{} : v.per_body[b];
    const auto o = static_cast<Eigen::Index>(10 * b);
    if (!as.empty() && m.payload && m.payload->frame == body.frame)
      throw InputError(
          fmt::format("error: variant '{}': body '{}' (frame {}) carries the payload; an assumption on its "
                      "shape does not hold for body and payload together",
                      v.name, body.name, body.frame));
    const Assumption* shape = nullptr;
    std::set<int> zero;
    for (const Assumption& a : as) {
      if (geometric(a.kind)) shape = &a;
      if (a.kind == Kind::Symmetric) zero.insert({1, 2, 4});
      if (a.kind == Kind::ComOnAxis)
        for (int k = 0; k < 3; ++k)
          if (k != a.axis) zero.insert(6 + k);
    }
    if (shape && !zero.empty())
      throw InputError(fmt::format("error: variant '{}': body '{}' (frame {}) is a {}, which fixes all its parameters; "
                                   "it cannot also be symmetric or have its centre of mass on an axis",
                                   v.name, body.name, body.frame, assumption_key(shape->kind)));
    if (shape) {
      if (shape->kind == Kind::MasslessRod) continue;
      Eigen::Matrix3d Jc = Eigen::Matrix3d::Zero();
      Eigen::Vector3d c = ev(shape->p1);
      if (shape->kind == Kind::ThinPlate) {
        const int n = shape->axis, u = (n + 1) % 3, w = (n + 2) % 3;  // side a along u, b along w
        Jc(u, u) = shape->b * shape->b / 12;
        Jc(w, w) = shape->a * shape->a / 12;
        Jc(n, n) = (shape->a * shape->a + shape->b * shape->b) / 12;
      } else if (shape->kind == Kind::SlenderRod) {
        const Eigen::Vector3d d = ev(shape->p2) - ev(shape->p1);
        const double L = d.norm();
        if (L == 0)
          throw InputError(fmt::format("error: body '{}' (frame {}): slender_rod has zero length (from == to)",
                                       body.name, body.frame));
        const Eigen::Vector3d u = d / L;
        Jc = L * L / 12 * (Eigen::Matrix3d::Identity() - u * u.transpose());
        c = 0.5 * (ev(shape->p1) + ev(shape->p2));
      }
      Eigen::VectorXd col = Eigen::VectorXd::Zero(p);
      col.segment(o, 10) = standard_from_com(1.0, c, Jc);  // per unit mass
      cols.push_back(col);
      rep.push_back(static_cast<int>(o + 9));
      out.names.push_back(fmt::format("M{}", body.frame));
      continue;
    }
    for (int k = 0; k < 10; ++k) {
      if (zero.count(k)) continue;
      Eigen::VectorXd col = Eigen::VectorXd::Zero(p);
      col[o + k] = 1;
      cols.push_back(col);
      rep.push_back(static_cast<int>(o + k));
      out.names.push_back(P.names[static_cast<size_t>(o + k)]);
    }
  }
  for (Eigen::Index i = static_cast<Eigen::Index>(10 * m.bodies.size()); i < p; ++i) {  // drives
    Eigen::VectorXd col = Eigen::VectorXd::Zero(p);
    col[i] = 1;
    cols.push_back(col);
    rep.push_back(static_cast<int>(i));
    out.names.push_back(P.names[static_cast<size_t>(i)]);
  }
  out.A = Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) out.A.col(static_cast<Eigen::Index>(k)) = cols[k];
  const std::vector<int> order = preference_order(m);
  std::vector<int> rank_of(static_cast<size_t>(p), 0);
  for (size_t r = 0; r < order.size(); ++r) rank_of[static_cast<size_t>(order[r])] = static_cast<int>(r);
  for (size_t k = 0; k < cols.size(); ++k) out.preference.push_back(static_cast<int>(k));
  std::stable_sort(out.preference.begin(), out.preference.end(), [&](int a, int b) {
    return rank_of[static_cast<size_t>(rep[static_cast<size_t>(a)])] <
           rank_of[static_cast<size_t>(rep[static_cast<size_t>(b)])];
  });
  out.theta = out.A.cols() ? Eigen::VectorXd(out.A.colPivHouseholderQr().solve(P.values)) : Eigen::VectorXd();
  return out;
}

void add_assumption(Model& m, int frame, const Assumption& a) {
  auto body = std::find_if(m.bodies.begin(), m.bodies.end(), [&](const Body& b) { return b.frame == frame; });
  if (body == m.bodies.end())
    throw InputError(
        fmt::format("error: add_assumption: no body on frame {} (the model's bodies sit on frames {})", frame, [&] {
          std::string f;
          for (const Body& b : m.bodies) f += (f.empty() ? "" : ", ") + std::to_string(b.frame);
          return f.empty() ? std::string("none") : f;
        }()));
  body->assumptions.erase(std::remove_if(body->assumptions.begin(), body->assumptions.end(),
                                         [&](const Assumption& x) { return x.kind == a.kind; }),
                          body->assumptions.end());
  body->assumptions.push_back(a);
}

}  // namespace loopdyn
