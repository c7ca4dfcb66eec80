#include "loopdyn/regressor/symbolic_base.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/expression_text.hpp"
#include "loopdyn/model/symbolic_geometry.hpp"

namespace loopdyn {

namespace {

using GiNaC::ex;

/// Inertial parameters of a (virtual) body about its frame origin: J (tensor), MS, M.
struct Inertia {
  Mat3<ex> J;
  Vec3<ex> MS{0, 0, 0};
  ex M = 0;
  Inertia() {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) J(i, k) = 0;
  }
};

Mat3<ex> skew(const Vec3<ex>& a) {
  Mat3<ex> S;
  S(0, 0) = 0;
  S(0, 1) = -a.z;
  S(0, 2) = a.y;
  S(1, 0) = a.z;
  S(1, 1) = 0;
  S(1, 2) = -a.x;
  S(2, 0) = -a.y;
  S(2, 1) = a.x;
  S(2, 2) = 0;
  return S;
}

Mat3<ex> add(const Mat3<ex>& A, const Mat3<ex>& B, const ex& kb = 1) {
  Mat3<ex> C;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) C(i, k) = A(i, k) + kb * B(i, k);
  return C;
}

/// Parameters of a body given in frame j, expressed about the origin of frame i, T = T(i -> j):
/// M' = M, MS' = R MS + M p, J' = R J R^T - S(p) S(R MS) - S(R MS) S(p) - M S(p)^2.
Inertia transport(const Inertia& b, const Pose<ex>& T) {
  Inertia r;
  r.M = b.M;
  const Vec3<ex> RMS = T.R * b.MS;
  r.MS = RMS + b.M * T.p;
  const Mat3<ex> Sp = skew(T.p), Sm = skew(RMS);
  Mat3<ex> J = T.R * b.J * T.R.transpose();
  J = add(J, Sp * Sm, -1);
  J = add(J, Sm * Sp, -1);
  J = add(J, Sp * Sp, -b.M);
  r.J = J;
  return r;
}

void accumulate(Inertia& a, const Inertia& b) {
  a.J = add(a.J, b.J);
  a.MS = a.MS + b.MS;
  a.M = a.M + b.M;
}

Pose<ex> rz(const ex& a) {
  Pose<ex> t;
  t.R = rot_z<ex>(GiNaC::cos(a), GiNaC::sin(a));
  return t;
}
Pose<ex> rx(const ex& a) {
  Pose<ex> t;
  t.R = rot_x<ex>(GiNaC::cos(a), GiNaC::sin(a));
  return t;
}
Pose<ex> tz(const ex& d) {
  Pose<ex> t;
  t.p.z = d;
  return t;
}
Pose<ex> tx(const ex& a) {
  Pose<ex> t;
  t.p.x = a;
  return t;
}

/// T(pred -> j) at q_j = 0, in the geometric symbols.
Pose<ex> constant_transform(const Model& m, const Frame& f) {
  const FrameExpressions& g = symbolic_geometry(m).frames[static_cast<size_t>(f.id)];
  Pose<ex> T = rz(g.beta) * tz(g.b) * rx(g.alpha) * tx(g.a);
  if (f.type == JointType::Revolute) return T * rz(g.theta + g.offset) * tz(g.d);
  if (f.type == JointType::Prismatic) return T * rz(g.theta) * tz(g.d + g.offset);
  return T * rz(g.theta) * tz(g.d);
}

ex component(const Inertia& b, int k) {
  switch (k) {
    case 0: return b.J(0, 0);
    case 1: return b.J(0, 1);
    case 2: return b.J(0, 2);
    case 3: return b.J(1, 1);
    case 4: return b.J(1, 2);
    case 5: return b.J(2, 2);
    case 6: return b.MS.x;
    case 7: return b.MS.y;
    case 8: return b.MS.z;
    default: return b.M;
  }
}

/// Evaluates an expression in the standard parameters and the geometry.
double evaluate(const ex& e, const GiNaC::lst& subs) {
  const ex v = GiNaC::evalf(e.subs(subs));
  LOOPDYN_ASSERT(GiNaC::is_a<GiNaC::numeric>(v), "a base parameter does not evaluate to a number");
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

/// Zero symbolically, or numerically at the file's geometry (trigonometric identities GiNaC does
/// not apply); 1e-12 relative to the magnitude of the terms.
bool is_zero_ex(const ex& e, const GiNaC::lst& geo) {
  if (e.is_zero()) return true;
  const ex n = GiNaC::normal(e);
  if (n.is_zero()) return true;
  ex v;
  try {
    v = GiNaC::evalf(n.subs(geo));
  } catch (const std::exception&) {
    return false;
  }
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return false;  // depends on parameters: not zero
  return std::abs(GiNaC::ex_to<GiNaC::numeric>(v).to_double()) < 1e-12;
}

/// Tree rules (Khalil & Bennis): a linear map of standard-parameter vectors (10 per body, drive
/// parameters unchanged), applied from the end effector to the base.
std::vector<ex> tree_group(const Model& model, const std::vector<ex>& X) {
  const size_t nb = model.bodies.size(), nf = model.frames.size();
  std::vector<Inertia> acc(nf);
  for (size_t b = 0; b < nb; ++b) {
    Inertia& I = acc[static_cast<size_t>(model.bodies[b].frame)];
    const size_t o = 10 * b;
    I.J(0, 0) = X[o + 0];
    I.J(0, 1) = X[o + 1];
    I.J(0, 2) = X[o + 2];
    I.J(1, 0) = X[o + 1];
    I.J(1, 1) = X[o + 3];
    I.J(1, 2) = X[o + 4];
    I.J(2, 0) = X[o + 2];
    I.J(2, 1) = X[o + 4];
    I.J(2, 2) = X[o + 5];
    I.MS = {X[o + 6], X[o + 7], X[o + 8]};
    I.M = X[o + 9];
  }
  for (size_t j = nf - 1; j >= 1; --j) {
    const Frame& f = model.frames[j];
    Inertia& a = acc[j];
    Inertia moved;
    if (f.type == JointType::Revolute) {
      // J* = diag(YY, YY, 0), MS* = (0, 0, MZ), M* = M: energy independent of q_j
      const ex YY = a.J(1, 1);
      moved.J(0, 0) = YY;
      moved.J(1, 1) = YY;
      moved.MS.z = a.MS.z;
      moved.M = a.M;
      a.J(0, 0) = a.J(0, 0) - YY;
      a.J(1, 1) = 0;
      a.MS.z = 0;
      a.M = 0;
    } else if (f.type == JointType::Prismatic) {
      moved.J = a.J;  // rotational inertia only (no mass, no first moment: about any point)
      a.J = Inertia().J;
    } else {
      moved = a;  // rigidly attached
      a = Inertia();
    }
    // onto the base: constant energy, eliminated
    if (f.pred > 0) accumulate(acc[static_cast<size_t>(f.pred)], transport(moved, constant_transform(model, f)));
  }
  std::vector<ex> g(X.size(), ex(0));
  for (size_t b = 0; b < nb; ++b)
    for (int k = 0; k < 10; ++k)
      g[10 * b + k] = GiNaC::expand(component(acc[static_cast<size_t>(model.bodies[b].frame)], k));
  for (size_t d = 10 * nb; d < X.size(); ++d) g[d] = X[d];
  return g;
}

/// The rigid carrier of frame f: the first frame at or above f that moves (revolute/prismatic)
/// or the base, and the pose of f in it.
std::pair<int, Pose<ex>> carrier(const Model& m, int f) {
  Pose<ex> T;
  while (f > 0 && m.frames[static_cast<size_t>(f)].type == JointType::Fixed) {
    T = constant_transform(m, m.frames[static_cast<size_t>(f)]) * T;
    f = m.frames[static_cast<size_t>(f)].pred;
  }
  return {f, T};
}

/// A point mass on the body of frame f at r (in frame f), as a parameter vector direction.
void add_point_terms(std::vector<ex>& X, int body, const Vec3<ex>& r, const Vec3<ex>& z, int order, const ex& sign) {
  // point r(t) = r + t z: J = |r|^2 E - r r^T, MS = r, M = 1, expanded in t (order 0, 1, 2)
  ex J[6], MS[3], M = 0;
  if (order == 0) {
    J[0] = r.y * r.y + r.z * r.z;
    J[1] = -r.x * r.y;
    J[2] = -r.x * r.z;
    J[3] = r.x * r.x + r.z * r.z;
    J[4] = -r.y * r.z;
    J[5] = r.x * r.x + r.y * r.y;
    MS[0] = r.x;
    MS[1] = r.y;
    MS[2] = r.z;
    M = 1;
  } else if (order == 1) {
    const ex rz = 2 * (r.x * z.x + r.y * z.y + r.z * z.z);
    J[0] = rz - 2 * r.x * z.x;
    J[1] = -(r.x * z.y + z.x * r.y);
    J[2] = -(r.x * z.z + z.x * r.z);
    J[3] = rz - 2 * r.y * z.y;
    J[4] = -(r.y * z.z + z.y * r.z);
    J[5] = rz - 2 * r.z * z.z;
    MS[0] = z.x;
    MS[1] = z.y;
    MS[2] = z.z;
  } else {
    J[0] = 1 - z.x * z.x;
    J[1] = -z.x * z.y;
    J[2] = -z.x * z.z;
    J[3] = 1 - z.y * z.y;
    J[4] = -z.y * z.z;
    J[5] = 1 - z.z * z.z;
    MS[0] = MS[1] = MS[2] = 0;
  }
  const size_t o = 10 * static_cast<size_t>(body);
  for (int k = 0; k < 6; ++k) X[o + k] += sign * J[k];
  for (int k = 0; k < 3; ++k) X[o + 6 + k] += sign * MS[k];
  X[o + 9] += sign * M;
}

/// Directions X with Y X = 0 from a revolute cut joint: a point mass anywhere on the joint axis
/// belongs to both bodies meeting there, so moving it from one to the other changes nothing
/// (the seed's MX/MY and XZ/YZ rules at the cut joint, for any a and alpha).
std::vector<std::vector<ex>> cut_joint_directions(const Model& m, const Loop& loop) {
  std::vector<std::vector<ex>> dirs;
  const Frame& k = m.frames[static_cast<size_t>(loop.target)];
  if (k.type != JointType::Revolute) return dirs;
  // side a: the closing frame's carrier; side b: the carrier of the cut joint's predecessor
  const auto [fa, Ta] = carrier(m, loop.closing);
  auto [fb, Tb] = carrier(m, k.pred);
  Tb = Tb * constant_transform(m, k);
  int ba = -1, bb = -1;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    if (m.bodies[b].frame == fa) ba = static_cast<int>(b);
    if (m.bodies[b].frame == fb) bb = static_cast<int>(b);
  }
  if ((fa > 0 && ba < 0) || (fb > 0 && bb < 0) || fa == fb) return dirs;
  const auto p = static_cast<size_t>(standard_parameter_count(m));
  for (int order = 0; order < 3; ++order) {
    std::vector<ex> X(p, ex(0));
    if (ba >= 0) add_point_terms(X, ba, Ta.p, Ta.R.col(2), order, 1);
    if (bb >= 0) add_point_terms(X, bb, Tb.p, Tb.R.col(2), order, -1);
    dirs.push_back(X);
  }
  return dirs;
}

/// Two bodies whose relative orientation never changes (opposite links of a parallelogram, a
/// rocker kept parallel to the ground): a pure rotational inertia may sit on either.
struct ParallelPair {
  int a = -1, b = -1;  ///< body indices
  Mat3<ex> R;          ///< R_ab = R_a^T R_b (constant), symbolic
  std::string angle;   ///< how the constant angle was written
};

/// Sample closed configurations (the reference and random active values within the limits).
std::vector<std::vector<Pose<double>>> sample_poses(const Model& m, int count) {
  std::vector<std::vector<Pose<double>>> poses;
  poses.push_back(forward_kinematics(m, m.q_ref));
  std::mt19937_64 rng(4242);
  for (int k = 0; k < count; ++k) {
    const KinematicsMethod method = m.has_explicit ? KinematicsMethod::TE : KinematicsMethod::IC;
    const std::vector<double> q1 = closable_active(m, rng, method);
    const std::vector<double> z(q1.size(), 0.0);
    poses.push_back(forward_kinematics(m, closed_state(m, q1, z, z, method).q));
  }
  return poses;
}

/// The constant angle gamma as pi/2 multiples plus a -1/0/+1 combination of the angle constants
/// (those used in beta, alpha, theta, offset, directly or through other constants), if one
/// matches to 1e-11; the match is an identification at the file's geometry, not a derivation.
std::optional<ex> recognise_angle(const Model& m, double gamma) {
  const SymbolicGeometry& G = symbolic_geometry(m);
  std::vector<size_t> angles;  // indices into m.constants
  std::vector<ex> slots;
  for (const FrameExpressions& f : G.frames)
    for (const ex* p : {&f.beta, &f.alpha, &f.theta, &f.offset}) slots.push_back(*p);
  for (size_t i = m.constants.size(); i-- > 0;) {
    bool used = false;
    for (const ex& e : slots) used = used || e.has(G.constants[i].symbol);
    if (used) {
      angles.push_back(i);
      slots.push_back(G.constants[i].expr);
    }
  }
  if (angles.size() > 7) angles.resize(7);
  const size_t n = angles.size();
  std::optional<ex> best;
  int best_terms = 1 << 30;
  size_t combos = 1;
  for (size_t i = 0; i < n; ++i) combos *= 3;
  for (size_t c = 0; c < combos; ++c) {
    double v = 0;
    ex e = 0;
    int terms = 0;
    size_t code = c;
    for (size_t i = 0; i < n; ++i, code /= 3) {
      const int k = static_cast<int>(code % 3) - 1;
      if (k == 0) continue;
      v += k * m.constants[angles[i]].value;
      e += k * ex(G.constants[angles[i]].symbol);
      ++terms;
    }
    const double rest = gamma - v;
    const double quarter = std::round(rest / (M_PI / 2));
    const double diff = std::remainder(rest - quarter * M_PI / 2, 2 * M_PI);
    if (std::abs(diff) < 1e-11 && terms < best_terms) {
      best_terms = terms;
      best = e + GiNaC::numeric(static_cast<long>(quarter), 2) * GiNaC::Pi;
    }
  }
  return best;
}

std::vector<ParallelPair> parallel_bodies(const Model& m) {
  std::vector<ParallelPair> pairs;
  const auto poses = sample_poses(m, 6);
  for (size_t a = 0; a < m.bodies.size(); ++a)
    for (size_t b = a + 1; b < m.bodies.size(); ++b) {
      const int fa = m.bodies[a].frame, fb = m.bodies[b].frame;
      const Mat3<double> R0 = poses[0][static_cast<size_t>(fa)].R.transpose() * poses[0][static_cast<size_t>(fb)].R;
      bool constant = true;
      for (const auto& T : poses) {
        const Mat3<double> R = T[static_cast<size_t>(fa)].R.transpose() * T[static_cast<size_t>(fb)].R;
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) constant = constant && std::abs(R(i, k) - R0(i, k)) < 1e-10;
      }
      if (!constant) continue;
      ParallelPair pp;
      pp.a = static_cast<int>(a);
      pp.b = static_cast<int>(b);
      bool integer = true;
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) integer = integer && std::abs(R0(i, k) - std::round(R0(i, k))) < 1e-12;
      if (integer) {
        for (int i = 0; i < 3; ++i)
          for (int k = 0; k < 3; ++k) pp.R(i, k) = static_cast<long>(std::round(R0(i, k)));
        pp.angle = "exact";
        pairs.push_back(pp);
        continue;
      }
      // a rotation about a common z axis (planar loops), possibly with the axis reversed
      const double flip = R0(2, 2) > 0 ? 1.0 : -1.0;
      if (std::abs(std::abs(R0(2, 2)) - 1) > 1e-12) continue;
      const double gamma = std::atan2(R0(1, 0), R0(0, 0));
      const auto g = recognise_angle(m, gamma);
      if (!g) continue;
      const Mat3<ex> Rz = rot_z<ex>(GiNaC::cos(*g), GiNaC::sin(*g));
      Mat3<ex> F = Mat3<ex>::identity();
      F(1, 1) = static_cast<long>(flip);
      F(2, 2) = static_cast<long>(flip);
      pp.R = Rz * F;  // Rz(gamma) Rx(pi) when the axes are opposite
      // check against the numeric rotation
      bool ok = true;
      const GiNaC::lst geo = geometry_values(m);
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) ok = ok && std::abs(evaluate(pp.R(i, k), geo) - R0(i, k)) < 1e-11;
      if (!ok) continue;
      pp.angle = file_syntax(*g);
      pairs.push_back(pp);
    }
  return pairs;
}

/// Directions of zero torque from a parallel pair: a unit rotational inertia E on body a equals
/// R_ab^T E R_ab on body b (omega_a = R_ab omega_b).
std::vector<std::vector<ex>> parallel_directions(const Model& m, const ParallelPair& pp) {
  std::vector<std::vector<ex>> dirs;
  const auto p = static_cast<size_t>(standard_parameter_count(m));
  static const int slot[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  static const int pos[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  for (const auto& s : slot) {
    Mat3<ex> E;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) E(i, k) = 0;
    E(s[0], s[1]) = 1;
    E(s[1], s[0]) = 1;  // symmetric unit tensor
    const Mat3<ex> Eb = pp.R.transpose() * E * pp.R;
    std::vector<ex> X(p, ex(0));
    const size_t oa = 10 * static_cast<size_t>(pp.a), ob = 10 * static_cast<size_t>(pp.b);
    X[oa + static_cast<size_t>(pos[s[0]][s[1]])] += 1;
    for (int i = 0; i < 3; ++i)
      for (int k = i; k < 3; ++k) X[ob + static_cast<size_t>(pos[i][k])] -= GiNaC::expand(Eb(i, k));
    dirs.push_back(X);
  }
  return dirs;
}

/// Position of a loop vertex (a pivot, given by the frames at it) in the frame of carrier X
/// (a body frame, or 0 for the base), when the vertex is fixed in X.
std::optional<Vec3<ex>> vertex_in(const Model& m, const std::vector<int>& frames, int X) {
  for (int k : frames) {
    const auto [c, T] = carrier(m, k);
    if (c == X) return T.p;
    if (m.frames[static_cast<size_t>(k)].type != JointType::Fixed) {
      const auto [c2, T2] = carrier(m, m.frames[static_cast<size_t>(k)].pred);
      if (c2 == X) return (T2 * constant_transform(m, m.frames[static_cast<size_t>(k)])).p;
    }
  }
  return std::nullopt;
}

/// A vector with integer entries (within 1e-12) as exact expressions, else nothing.
std::optional<Vec3<ex>> integer_vector(const Vec3<double>& v) {
  Vec3<ex> r;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i] - std::round(v[i])) > 1e-12) return std::nullopt;
    r[i] = static_cast<long>(std::round(v[i]));
  }
  return r;
}

/// n . z_f (spatial) for the frame f at the reference poses.
double n_spatial_dot_axis(const std::vector<Pose<double>>& T0, int f, const Vec3<double>& n) {
  return dot(T0[static_cast<size_t>(f)].R.col(2), n);
}

/// Parallelogram rule (first moments): for a side g with adjacent sides a (pivot P_a on g,
/// joined to the opposite side r at Q_a) and b (pivot P_b, joined to r at Q_b), with
/// S = Q_b - Q_a = P_b - P_a and s = Q_a - P_a = Q_b - P_b:
///   dipole(r, Q_a, S) - dipole(g, P_a, S) + dipole(a, P_a, s) - dipole(b, P_b, s)
/// has zero energy (r parallel to g, a parallel to b; derivation in docs/base_parameters.md).
/// A dipole at point P along z is the first-order term of a point mass at P + t z.
std::vector<std::vector<ex>> parallelogram_directions(const Model& m, const Loop& loop) {
  std::vector<std::vector<ex>> dirs;
  if (loop.cls != LoopClass::Parallelogram || loop.vertices.size() != 4) return dirs;
  std::vector<std::vector<int>> V;
  for (const Vertex& v : loop.vertices) {
    V.push_back(v.frames);
    if (std::find(v.frames.begin(), v.frames.end(), loop.target) != v.frames.end()) V.back().push_back(loop.closing);
  }
  std::vector<int> carriers{0};
  for (const Body& b : m.bodies) carriers.push_back(b.frame);
  std::array<int, 4> side{-1, -1, -1, -1};  // carrier frame of side V_i -> V_{i+1}
  for (int i = 0; i < 4; ++i)
    for (int X : carriers)
      if (vertex_in(m, V[static_cast<size_t>(i)], X) && vertex_in(m, V[static_cast<size_t>((i + 1) % 4)], X)) {
        side[static_cast<size_t>(i)] = X;
        break;
      }
  for (int x : side)
    if (x < 0) return dirs;
  auto body_index = [&](int frame) {
    for (size_t b = 0; b < m.bodies.size(); ++b)
      if (m.bodies[b].frame == frame) return static_cast<int>(b);
    return -1;
  };
  const auto p = static_cast<size_t>(standard_parameter_count(m));
  auto at = [&](int vi, int X) { return *vertex_in(m, V[static_cast<size_t>((vi + 4) % 4)], X); };
  const std::vector<Pose<double>> poses0 = forward_kinematics(m, m.q_ref);
  const Vec3<double> n_spatial = poses0[static_cast<size_t>(loop.ancestor)].R * loop.normal;
  for (int gi = 0; gi < 4; ++gi) {
    const int g = side[static_cast<size_t>(gi)], a = side[static_cast<size_t>((gi + 3) % 4)],
              b = side[static_cast<size_t>((gi + 1) % 4)], r = side[static_cast<size_t>((gi + 2) % 4)];
    const int Pa = gi, Pb = gi + 1, Qa = gi - 1, Qb = gi + 2;
    std::vector<ex> X(p, ex(0));
    auto dipole = [&](int carrier_frame, const Vec3<ex>& point, const Vec3<ex>& along, int sign) {
      const int bi = body_index(carrier_frame);
      if (bi >= 0) add_point_terms(X, bi, point, along, 1, sign);  // on the base: constant energy
    };
    dipole(r, at(Qa, r), at(Qb, r) - at(Qa, r), 1);
    dipole(g, at(Pa, g), at(Pb, g) - at(Pa, g), -1);
    dipole(a, at(Pa, a), at(Qa, a) - at(Pa, a), 1);
    dipole(b, at(Pb, b), at(Qb, b) - at(Pb, b), -1);
    dirs.push_back(X);
    // Special geometry: g turns about one fixed axis z_g (its joint sits on the base) lying in the
    // loop plane. Then for the in-plane direction w = n x S (perpendicular to S) only horizontal
    // projections (perpendicular to z_g, unit e_h) enter, and
    //   dipole(r, Q_a, w) - dipole(g, P_a, w) + (w.e_h)/(S.e_h) [dipole(a, P_a, s) - dipole(b, P_b, s)]
    // has zero energy (docs/base_parameters.md, "Open item").
    if (g <= 0 || m.frames[static_cast<size_t>(g)].type != JointType::Revolute ||
        carrier(m, m.frames[static_cast<size_t>(g)].pred).first != 0 || r <= 0)
      continue;
    const auto n_g = integer_vector(poses0[static_cast<size_t>(g)].R.transpose() * n_spatial);
    const auto n_r = integer_vector(poses0[static_cast<size_t>(r)].R.transpose() * n_spatial);
    if (!n_g || !n_r || std::abs(n_spatial_dot_axis(poses0, g, n_spatial)) > 1e-12) continue;
    const Vec3<ex> zg{0, 0, 1};
    const Vec3<ex> eh = cross(*n_g, zg);  // in-plane, perpendicular to z_g (unit: n_g and z_g orthonormal)
    const Vec3<ex> Sg = at(Pb, g) - at(Pa, g), Sr = at(Qb, r) - at(Qa, r);
    const Vec3<ex> wg = cross(*n_g, Sg), wr = cross(*n_r, Sr);
    const ex den = GiNaC::normal(dot(Sg, eh));
    if (is_zero_ex(den, geometry_values(m))) continue;
    const ex c = GiNaC::normal(dot(wg, eh) / den);
    std::fill(X.begin(), X.end(), ex(0));  // the dipole helper writes into X
    dipole(a, at(Pa, a), at(Qa, a) - at(Pa, a), 1);
    dipole(b, at(Pb, b), at(Qb, b) - at(Pb, b), -1);
    for (ex& x : X) x = c * x;
    dipole(r, at(Qa, r), wr, 1);
    dipole(g, at(Pa, g), wg, -1);
    dirs.push_back(X);
  }
  return dirs;
}

/// Collects an expression linear in the standard parameters by parameter; coefficients are
/// normalized, and dropped when they vanish at the file's geometry (trigonometric identities
/// GiNaC does not apply, e.g. sin(phi79)^2 + cos(phi79)^2 - 1).
ex tidy(const ex& e, const std::vector<GiNaC::symbol>& syms, const GiNaC::lst& geo) {
  ex out = 0;
  for (const GiNaC::symbol& x : syms) {
    // sin(u)^2 -> 1 - cos(u)^2, then normalize: removes sin^2 + cos^2 pairs
    const GiNaC::wildcard w(0);
    const ex c = GiNaC::normal(GiNaC::expand(e.coeff(x, 1).subs(
        GiNaC::pow(GiNaC::sin(w), 2) == 1 - GiNaC::pow(GiNaC::cos(w), 2), GiNaC::subs_options::algebraic)));
    if (c.is_zero() || is_zero_ex(c, geo)) continue;
    out += c * x;
  }
  return out;
}

}  // namespace

std::vector<GiNaC::symbol> standard_parameter_symbols(const Model& model) {
  const ParameterSet P = standard_parameters(model);
  std::vector<GiNaC::symbol> s;
  for (const std::string& n : P.names) s.emplace_back(n);
  return s;
}

BaseParameterSet symbolic_base_parameters(const Model& model, GravityCase gravity, std::uint64_t seed,
                                          const ExplicitOptions& options) {
  check_base_size(model);
  BaseParameterSet out;
  const size_t nb = model.bodies.size(), nf = model.frames.size();
  const int p = standard_parameter_count(model);
  out.standard = p;
  out.symbols = standard_parameter_symbols(model);
  std::vector<int> body_of(nf, -1);
  for (size_t b = 0; b < nb; ++b) body_of[static_cast<size_t>(model.bodies[b].frame)] = static_cast<int>(b);
  // every predecessor of a body must carry a body of its own to receive regrouped parameters
  for (size_t b = 0; b < nb; ++b)
    for (int j = model.frames[model.bodies[b].frame].pred; j > 0; j = model.frames[j].pred)
      if (body_of[static_cast<size_t>(j)] < 0)
        throw InputError(fmt::format(
            "error: symbolic base parameters: frame {} carries no body but lies between body '{}' and the base; the regrouping "
            "rules need a body there to receive parameters: add '{{frame: {}, standard: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}'",
            j, model.bodies[b].name, j));

  const std::vector<ex> Xs(out.symbols.begin(), out.symbols.end());
  std::vector<ex> grouped = tree_group(model, Xs);
  out.after_tree_rules =
      static_cast<int>(std::count_if(grouped.begin(), grouped.end(), [](const ex& e) { return !e.is_zero(); }));

  // closed-loop rules at each revolute cut joint (symbolic directions of zero torque)
  const GiNaC::lst geo0 = geometry_values(model);
  std::vector<int> eliminated;
  std::vector<std::pair<int, std::vector<ex>>> elims;
  std::vector<std::vector<ex>> all_dirs;
  for (const Loop& loop : model.loops)
    for (auto& d : cut_joint_directions(model, loop)) all_dirs.push_back(std::move(d));
  const std::vector<ParallelPair> pairs = parallel_bodies(model);
  for (const ParallelPair& pp : pairs) {
    for (auto& d : parallel_directions(model, pp)) all_dirs.push_back(std::move(d));
    out.notes.push_back(fmt::format("bodies '{}' and '{}' keep a constant relative orientation ({}): their rotational "
                                    "inertias are regrouped",
                                    model.bodies[static_cast<size_t>(pp.a)].name,
                                    model.bodies[static_cast<size_t>(pp.b)].name,
                                    pp.angle == "exact" ? "an exact rotation" : "angle " + pp.angle + ", identified"));
  }
  for (const Loop& loop : model.loops)
    for (auto& d : parallelogram_directions(model, loop)) all_dirs.push_back(std::move(d));
  // every direction must have zero torque (a guard against a violated assumption, e.g. a crossed
  // parallelogram): |W G(phi)| <= 1e-9 |W| |G(phi)| on the stacked regressor
  const int samples = default_samples(model);
  const Eigen::MatrixXd W = stacked_regressor(model, gravity, samples, seed, options);
  const double wnorm = W.norm();
  auto zero_torque = [&](const std::vector<ex>& d) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(d.size()));
    for (size_t k = 0; k < d.size(); ++k) v[static_cast<Eigen::Index>(k)] = evaluate(d[k], geo0);
    if (v.cwiseAbs().maxCoeff() < 1e-12) return true;  // zero up to identities GiNaC leaves (sin^2 + cos^2 - 1)
    return (W * v).norm() <= 1e-9 * wnorm * v.norm();
  };
  int rejected = 0;
  {
    for (const auto& phi : all_dirs) {
      std::vector<ex> d = tree_group(model, phi);
      if (!zero_torque(d)) {
        ++rejected;
        continue;
      }
      for (const auto& [e, v] : elims)
        if (!is_zero_ex(d[static_cast<size_t>(e)], geo0)) {
          const ex f = d[static_cast<size_t>(e)] / v[static_cast<size_t>(e)];
          for (size_t k = 0; k < d.size(); ++k)
            if (!v[k].is_zero()) d[k] = GiNaC::normal(d[k] - f * v[k]);  // only the entries v touches
        }
      // eliminate the least preferred surviving position the direction touches
      const std::vector<int> pref = preference_order(model);
      int e = -1;
      for (auto it = pref.rbegin(); it != pref.rend(); ++it)
        if (!grouped[static_cast<size_t>(*it)].is_zero() && !is_zero_ex(d[static_cast<size_t>(*it)], geo0) &&
            std::find(eliminated.begin(), eliminated.end(), *it) == eliminated.end()) {
          e = *it;
          break;
        }
      if (e < 0) continue;
      const ex f = grouped[static_cast<size_t>(e)] / d[static_cast<size_t>(e)];
      for (size_t k = 0; k < grouped.size(); ++k)
        if (!d[k].is_zero()) grouped[k] = GiNaC::normal(grouped[k] - f * d[k]);
      grouped[static_cast<size_t>(e)] = 0;
      eliminated.push_back(e);
      elims.push_back({e, d});
    }
  }
  out.loop_rule_eliminations = static_cast<int>(eliminated.size());

  // survivors, in Khalil's preference order
  std::vector<int> order;
  for (int k : preference_order(model))
    if (!grouped[static_cast<size_t>(k)].is_zero()) order.push_back(k);

  if (rejected)
    out.notes.push_back(
        fmt::format("{} candidate loop-rule directions did not have zero torque and were not used", rejected));
  // numeric side: the same stacked regressor decides rank, zero columns and loop dependencies
  out.numeric = analyse_columns(model, W, preference_order(model));
  out.numeric.samples = samples;
  const NumericBase sym = analyse_columns(model, W, order);
  out.after_elimination = static_cast<int>(sym.base.size() + sym.dependent.size());
  out.base = static_cast<int>(sym.base.size());
  for (const auto& w : sym.warnings)
    if (std::find(out.numeric.warnings.begin(), out.numeric.warnings.end(), w) == out.numeric.warnings.end())
      out.notes.push_back(w);

  // base parameters: grouped expression + numeric loop coefficients times the dependent ones
  const GiNaC::lst geo = geometry_values(model);
  const ParameterSet P = standard_parameters(model);
  GiNaC::lst values = geo;
  for (int k = 0; k < p; ++k) values.append(out.symbols[static_cast<size_t>(k)] == P.values[k]);
  for (size_t i = 0; i < sym.base.size(); ++i) {
    BaseParameter bp;
    bp.position = sym.base[i];
    ex e = grouped[static_cast<size_t>(bp.position)];
    for (size_t d = 0; d < sym.dependent.size(); ++d) {
      const double k = sym.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
      if (std::abs(k) < 1e-12) continue;
      bp.numeric = bp.numeric || std::abs(k - std::round(k)) > 0;
      e += (std::abs(k - std::round(k)) == 0 ? ex(static_cast<long>(std::round(k))) : ex(k)) *
           grouped[static_cast<size_t>(sym.dependent[d])];
    }
    bp.expression = tidy(GiNaC::expand(e), out.symbols, geo);
    const std::string& nm = P.names[static_cast<size_t>(bp.position)];
    const bool regrouped = !(bp.expression - out.symbols[static_cast<size_t>(bp.position)]).is_zero();
    if (regrouped) {
      // "MX2" -> "MXR2"; a spring's "K_balancer" -> "KR_balancer"
      const size_t digit = nm.find_first_of(nm.find('_') != std::string::npos ? "_" : "0123456789");
      bp.name = digit == std::string::npos ? nm + "R" : nm.substr(0, digit) + "R" + nm.substr(digit);
    } else {
      bp.name = nm;
    }
    bp.value = evaluate(bp.expression, values);
    out.parameters.push_back(bp);
  }
  int numeric_count = 0;
  for (const auto& bp : out.parameters) numeric_count += bp.numeric;
  if (numeric_count) {
    std::string dep;
    for (int d : sym.dependent) dep += (dep.empty() ? "" : ", ") + P.names[static_cast<size_t>(d)];
    out.notes.push_back(fmt::format(
        "{} base parameters carry numeric coefficients: after the tree and cut-joint rules {} parameters have a "
        "nonzero regressor column; the closed loops make {} of them dependent ({}), regrouped with coefficients from "
        "the stacked regressor",
        numeric_count, out.after_elimination, out.after_elimination - out.base, dep));
  }

  // proof: Y_b X_b(X) == Y X at fresh random states and random parameters
  std::mt19937_64 rng(seed + 7919);
  std::normal_distribution<double> nrm(0.0, 1.0);
  const Eigen::MatrixXd Wt = stacked_regressor(model, gravity, 20, seed + 104729, options);
  double worst = 0;
  for (int t = 0; t < 5; ++t) {
    Eigen::VectorXd X = P.values;
    for (Eigen::Index k = 0; k < X.size(); ++k) X[k] += nrm(rng) * (1 + std::abs(X[k]));
    const Eigen::VectorXd Xb = base_values(model, out, X);
    const Eigen::VectorXd full = Wt * X, red = base_regressor(out, Wt) * Xb;
    worst = std::max(worst, (full - red).cwiseAbs().maxCoeff() / (1 + full.cwiseAbs().maxCoeff()));
  }
  out.torque_check = worst;
  out.agree = out.base == out.numeric.rank && worst < 1e-10;
  return out;
}

std::string expression_text(const BaseParameterSet& b, const BaseParameter& p) {
  std::string out;
  for (const GiNaC::symbol& x : b.symbols) {
    const ex c = readable(p.expression.coeff(x, 1));
    if (c.is_zero()) continue;
    std::string mag = file_syntax(c);
    const bool sum = GiNaC::is_a<GiNaC::add>(c);
    const bool negative = !sum && !mag.empty() && mag[0] == '-';  // a product or number with a minus sign
    if (negative) mag = mag.substr(1);
    out += out.empty() ? (negative ? "-" : "") : (negative ? " - " : " + ");
    if (mag != "1") out += (sum ? "(" + mag + ")" : mag) + "*";
    out += x.get_name();
  }
  return out.empty() ? "0" : out;
}

Eigen::VectorXd base_values(const Model& model, const BaseParameterSet& b, const Eigen::VectorXd& X) {
  check_size("base_values", "X", static_cast<size_t>(X.size()), b.symbols.size(), "standard parameters");
  GiNaC::lst subs = geometry_values(model);
  for (size_t k = 0; k < b.symbols.size(); ++k) subs.append(b.symbols[k] == X[static_cast<Eigen::Index>(k)]);
  Eigen::VectorXd xb(static_cast<Eigen::Index>(b.parameters.size()));
  for (size_t i = 0; i < b.parameters.size(); ++i)
    xb[static_cast<Eigen::Index>(i)] = evaluate(b.parameters[i].expression, subs);
  return xb;
}

Eigen::MatrixXd base_regressor(const BaseParameterSet& b, const Eigen::MatrixXd& Y) {
  check_size("base_regressor", "Y (columns)", static_cast<size_t>(Y.cols()), static_cast<size_t>(b.standard),
             "standard parameters");
  Eigen::MatrixXd Yb(Y.rows(), static_cast<Eigen::Index>(b.parameters.size()));
  for (size_t i = 0; i < b.parameters.size(); ++i)
    Yb.col(static_cast<Eigen::Index>(i)) = Y.col(b.parameters[i].position);
  return Yb;
}

}  // namespace loopdyn

namespace loopdyn {

Eigen::MatrixXd base_coefficients(const Model& model, const BaseParameterSet& b) {
  const GiNaC::lst geometry = geometry_values(model);
  const auto np = static_cast<Eigen::Index>(b.symbols.size());
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(b.parameters.size()), np);
  for (size_t i = 0; i < b.parameters.size(); ++i) {
    const BaseParameter& bp = b.parameters[i];
    const GiNaC::ex e = GiNaC::expand(bp.expression.subs(geometry));
    GiNaC::ex rest = e;
    for (Eigen::Index j = 0; j < np; ++j) {
      const GiNaC::symbol& sym = b.symbols[static_cast<size_t>(j)];
      const GiNaC::ex cf = e.coeff(sym, 1);
      const GiNaC::ex v = GiNaC::evalf(cf);
      LOOPDYN_ASSERT(GiNaC::is_a<GiNaC::numeric>(v),
                     "base parameter " + bp.name + " is not linear in the standard parameters");
      B(static_cast<Eigen::Index>(i), j) = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
      rest = rest - cf * sym;
    }
    const GiNaC::ex r = GiNaC::evalf(GiNaC::expand(rest));
    LOOPDYN_ASSERT(GiNaC::is_a<GiNaC::numeric>(r) && std::abs(GiNaC::ex_to<GiNaC::numeric>(r).to_double()) <= 1e-12,
                   "base parameter " + bp.name + " is not linear in the standard parameters");
  }
  return B;
}

}  // namespace loopdyn
