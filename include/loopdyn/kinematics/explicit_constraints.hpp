#pragma once
/// \file explicit_constraints.hpp
/// Explicit loop closure: passive coordinates as functions of the active ones (seed 2.3.3).
///
/// Trigonometric elimination (TE): every planar loop with three unknown joints is a triangle of
/// the three unknown joints' pivots (U1, U2, U3 in cycle order). Writing the closure cycle as
/// J1 A1 J2 A2 J3 G = I (A1, A2, G products of constant transforms and known joints), in the
/// frame F1 of U1:
///   RRR: P1 = 0, P3 = G^-1 origin, |P2| = |A1 origin|, |P2 - P3| = |A2^-1 origin| -> P2 is a
///        circle-circle intersection; theta1, theta3 from directions, theta2 from the rotation
///        closure;
///   one prismatic unknown: the same with a circle-line intersection.
/// Only +, -, *, /, sqrt are used, and the result is (cos, sin) of revolute unknowns, so the
/// code runs on double, on jets (exact rates) and on symbolic scalars alike. The branch of
/// each intersection is fixed at model build time to match the reference configuration.
/// Parallelograms (in their parallel mode) use their identities instead: the passive angles
/// are affine in the known ones with integer coefficients (seed eq. 2.39).
/// Direct elimination (DE): angles from TE by atan2, unwrapped towards a hint.

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/math/jet.hpp"

namespace loopdyn {

enum class ExplicitMode { TE, DE };

/// Run-time choices of the explicit solution.
struct ExplicitOptions {
  /// Solve parallelograms (in their parallel mode) by their identities (Loop::plan); when false,
  /// by circle intersection like any four-bar (Loop::circle_plan; a cross-check of both forms).
  bool parallelogram_identities = true;
};

/// The plan of a loop under the options: its circle plan for a parallelogram when identities are
/// off, else its plan.
inline const ExplicitPlan& explicit_plan(const Loop& loop, const ExplicitOptions& options) {
  if (!options.parallelogram_identities && loop.plan.kind == ExplicitPlan::Kind::Parallelogram) return loop.circle_plan;
  return loop.plan;
}

/// Why the model has no explicit solution under the options: "loop 1 (frame 5 closes frame 3):
/// REASON; ..." for every loop without a plan, or "" when every loop has one.
std::string explicit_form_problem(const Model& model, const ExplicitOptions& options = {});

/// The model's warnings with the warnings of the plans the options choose (Model::warnings holds
/// those of the default plans).
std::vector<std::string> model_warnings(const Model& model, const ExplicitOptions& options = {});

namespace detail {

template <class S>
Pose<S> cycle_product(const Model& model, const Loop& loop, const CoordState<S>& st, int from, int to) {
  Pose<S> T;
  for (int i = from; i < to; ++i) {
    const CycleElement& e = loop.cycle[static_cast<size_t>(i)];
    if (e.is_joint) {
      const Frame& f = model.frames[e.frame];
      T = T * joint_motion(f.type, st[f.coord], e.dir);
    } else {
      T = T * e.T.template cast<S>();
    }
  }
  return T;
}

/// (cos, sin) of the rotation about z of a matrix that is one (planar loops).
template <class S>
void z_angle(const Mat3<S>& M, S& c, S& s) {
  c = (M(0, 0) + M(1, 1)) / S(2);
  s = (M(1, 0) - M(0, 1)) / S(2);
}

inline double disc_value(double x) { return x; }
template <class T>
double disc_value(const Jet2<T>& x) {
  return disc_value(x.v);
}

/// A discriminant that is negative by rounding only (|disc| <= 1e-14 scale, a singular pose)
/// is set to zero; a clearly negative one means the loop cannot close.
inline void clamp_rounding(double& disc, double scale) {
  if (disc < 0 && disc >= -1e-14 * scale) disc = 0;
}
template <class T>
void clamp_rounding(Jet2<T>& disc, double scale) {
  clamp_rounding(disc.v, scale);
}

[[noreturn]] void throw_no_intersection(const Loop& loop, const char* what, double disc);

template <class S>
S proj_norm2(const Vec3<S>& v, const Vec3<double>& n) {
  const S vn = v.x * S(n.x) + v.y * S(n.y) + v.z * S(n.z);
  return dot(v, v) - vn * vn;
}

template <class S>
Vec3<S> cvec(const Vec3<double>& v) {
  return {S(v.x), S(v.y), S(v.z)};
}

/// Root of t^2 + 2 b t + c = 0 on the given branch.
template <class S>
S quadratic_root(const Loop& loop, const S& b, const S& c, int branch) {
  using std::sqrt;
  S disc = b * b - c;
  clamp_rounding(disc, disc_value(b * b) + std::abs(disc_value(c)));
  if (disc_value(disc) < 0) throw_no_intersection(loop, "the circle and the line", disc_value(disc));
  return -b + S(branch) * sqrt(disc);
}

/// Solves one planar loop's three unknowns by circle (or circle-line) intersection, by plan `P`
/// (Kind::CircleCircle or CircleLine) of the loop.
template <class S>
void solve_triangle(const Model& model, const Loop& loop, const ExplicitPlan& P, CoordState<S>& st) {
  using std::sqrt;
  const int e1 = P.elem[0], e2 = P.elem[1], e3 = P.elem[2];
  const int nc = static_cast<int>(loop.cycle.size());
  const Pose<S> A1 = cycle_product(model, loop, st, e1 + 1, e2);
  const Pose<S> A2 = cycle_product(model, loop, st, e2 + 1, e3);
  const Pose<S> G = cycle_product(model, loop, st, e3 + 1, nc) * cycle_product(model, loop, st, 0, e1);
  const Pose<S> Ginv = G.inverse();
  const Pose<S> A2inv = A2.inverse();
  const Vec3<double>& n1 = P.normal_f1;
  const Vec3<S> ez{S(0), S(0), S(1)};
  const int sigma = P.branch;

  // Rotations of the unknown joints (identity for a prismatic one), (cos, sin) of revolute ones.
  S c[3], s[3], t[3];  // t: prismatic displacement
  for (int i = 0; i < 3; ++i) {
    c[i] = S(1);
    s[i] = S(0);
    t[i] = S(0);
  }

  const Vec3<S> a1 = A1.p;
  const Vec3<S> w = A2inv.p;  // F2 origin in F3
  const Vec3<S> P3 = Ginv.p;  // F3 origin in F1
  Vec3<S> P2;                 // F2 origin in F1
  if (P.prismatic < 0) {
    // RRR: circle about P1 = 0 (radius |a1|) and about P3 (radius |w|)
    const S r1 = a1.x * a1.x + a1.y * a1.y;
    const S r3 = w.x * w.x + w.y * w.y;
    const S d2 = P3.x * P3.x + P3.y * P3.y;
    const S k = (d2 + r1 - r3) / (S(2) * d2);
    S disc = r1 / d2 - k * k;
    clamp_rounding(disc, disc_value(r1 / d2));
    if (disc_value(disc) < 0) throw_no_intersection(loop, "the two circles", disc_value(disc));
    const S m = S(sigma) * sqrt(disc);
    P2 = {k * P3.x - m * P3.y, k * P3.y + m * P3.x, a1.z};
  } else if (P.prismatic == 0) {
    // P2 = t1 ez + a1 on a line in F1; |P2 - P3|_plane = |w|_plane
    const Vec3<S> D = a1 - P3;
    const S c0 = proj_norm2(D, n1) - (w.x * w.x + w.y * w.y);
    t[0] = quadratic_root(loop, D.z, c0, sigma);
    P2 = t[0] * ez + a1;
  } else if (P.prismatic == 2) {
    // P2 = q0 + t3 e', q0 = G^-1 (w), e' = -R(G^-1) ez; |P2|_plane = |a1|_plane
    const Vec3<S> q0 = Ginv.apply(w);
    const Vec3<S> ep = -(Ginv.R * ez);
    const S b = dot(ep, q0);
    const S c0 = proj_norm2(q0, n1) - (a1.x * a1.x + a1.y * a1.y);
    t[2] = quadratic_root(loop, b, c0, sigma);
    P2 = q0 + t[2] * ep;
  } else {
    // prismatic U2: P3 = Rz(theta1) (cc + t2 u), cc = A1 (A2 origin), u = R(A1) ez
    const Vec3<S> cc = A1.apply(A2.p);
    const Vec3<S> u = A1.R * ez;
    const S b = cc.x * u.x + cc.y * u.y;
    const S c0 = cc.x * cc.x + cc.y * cc.y - (P3.x * P3.x + P3.y * P3.y);
    t[1] = quadratic_root(loop, b, c0, sigma);
    const Vec3<S> v0 = cc + t[1] * u;
    const S r = P3.x * P3.x + P3.y * P3.y;
    c[0] = (v0.x * P3.x + v0.y * P3.y) / r;
    s[0] = (v0.x * P3.y - v0.y * P3.x) / r;
  }
  if (P.prismatic != 1) {
    if (P.prismatic != 0) {  // theta1 from the direction of P2 in F1
      const S r1 = a1.x * a1.x + a1.y * a1.y;
      c[0] = (a1.x * P2.x + a1.y * P2.y) / r1;
      s[0] = (a1.x * P2.y - a1.y * P2.x) / r1;
    }
    if (P.prismatic != 2) {  // theta3: R(G) (P2 - P3) = Rz(-theta3) w
      const Vec3<S> dl = G.R * (P2 - P3);
      const S r3 = w.x * w.x + w.y * w.y;
      c[2] = (w.x * dl.x + w.y * dl.y) / r3;
      s[2] = (dl.x * w.y - dl.y * w.x) / r3;
    }
  }
  // rotation closure for the remaining unknown: R(Jk) = (product of the rest, cyclically)^T
  const Mat3<S> RJ1 = rot_z(c[0], s[0]), RJ2 = rot_z(c[1], s[1]), RJ3 = rot_z(c[2], s[2]);
  Mat3<S> rest;
  if (P.rotation == 0) rest = A1.R * RJ2 * A2.R * RJ3 * G.R;
  else if (P.rotation == 1) rest = A2.R * RJ3 * G.R * RJ1 * A1.R;
  else rest = G.R * RJ1 * A1.R * RJ2 * A2.R;
  z_angle(rest.transpose(), c[P.rotation], s[P.rotation]);

  // theta = dir * q
  for (int i = 0; i < 3; ++i) {
    const CycleElement& e = loop.cycle[static_cast<size_t>(P.elem[i])];
    const Frame& f = model.frames[e.frame];
    JointValue<S>& v = st[f.coord];
    if (f.type == JointType::Revolute) {
      v.c = c[i];
      v.s = e.dir > 0 ? s[i] : S(-s[i]);
    } else {
      v.x = e.dir > 0 ? t[i] : S(-t[i]);
    }
  }
}

/// Parallelogram identities (plan `P` of Kind::Parallelogram): q_u = c_u + sum_k S(u,k) q_k.
template <class S>
void solve_parallelogram(const ExplicitPlan& P, CoordState<S>& st, ExplicitMode mode) {
  using std::cos;
  using std::sin;
  for (size_t u = 0; u < P.unknown_coords.size(); ++u) {
    JointValue<S>& v = st[P.unknown_coords[u]];
    if (mode == ExplicitMode::DE) {
      S x = S(P.c[u]);
      for (size_t k = 0; k < P.known_coords.size(); ++k)
        if (P.S[u][k] != 0) x = x + S(static_cast<double>(P.S[u][k])) * st[P.known_coords[k]].x;
      v.x = x;
      v.c = cos(x);
      v.s = sin(x);
    } else {
      // (c + i s) = e^{i c_u} * prod_k (c_k + i s_k)^S(u,k)
      S cr = S(std::cos(P.c[u])), sr = S(std::sin(P.c[u]));
      for (size_t k = 0; k < P.known_coords.size(); ++k) {
        const int e = P.S[u][k];
        const JointValue<S>& kv = st[P.known_coords[k]];
        for (int r = 0; r < std::abs(e); ++r) {
          const S ks = e > 0 ? kv.s : S(-kv.s);
          const S nc = cr * kv.c - sr * ks;
          sr = sr * kv.c + cr * ks;
          cr = nc;
        }
      }
      v.c = cr;
      v.s = sr;
    }
  }
}

inline double unwrap_to(double x, double hint) {
  const double two_pi = 2 * M_PI;
  return x + two_pi * std::round((hint - x) / two_pi);
}
template <class T>
Jet2<T> unwrap_to(const Jet2<T>& x, double hint) {
  Jet2<T> r = x;
  r.v = unwrap_to(x.v, hint);
  return r;
}

}  // namespace detail

/// Explicit solution of all loops. `q1` holds the active coordinates (n1 entries). In TE mode the
/// passive revolute entries carry (c, s) only (x is left 0); in DE mode x is the angle, unwrapped
/// towards `hint` (all n coordinates, e.g. the previous solution; empty: the reference).
/// Throws NumericalError if a loop cannot close, InputError if the model has no explicit form
/// under `options`.
template <class S>
CoordState<S> solve_explicit(const Model& model, const std::vector<S>& q1, ExplicitMode mode,
                             std::span<const double> hint = {}, const ExplicitOptions& options = {}) {
  using std::atan2;
  using std::cos;
  using std::sin;
  check_size("solve_explicit", "q1", q1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  check_size("solve_explicit", "hint", hint.size(), static_cast<size_t>(model.n()), "coordinates", true);
  if (!model.has_explicit || !options.parallelogram_identities) {
    const std::string why = explicit_form_problem(model, options);
    if (!why.empty())
      throw InputError("error: solve_explicit (KinematicsMethod::TE/DE): no explicit form: " + why +
                       "; use KinematicsMethod::IC");
  }
  const std::span<const double> h = hint.empty() ? std::span<const double>(model.q_ref) : hint;
  CoordState<S> st(static_cast<size_t>(model.n()));
  for (int i = 0; i < model.n_active; ++i) {
    st[i].x = q1[i];
    if (model.is_revolute(i)) {
      st[i].c = cos(q1[i]);
      st[i].s = sin(q1[i]);
    }
  }
  for (int li : model.explicit_order) {
    const Loop& loop = model.loops[static_cast<size_t>(li)];
    const ExplicitPlan& plan = explicit_plan(loop, options);
    if (plan.kind == ExplicitPlan::Kind::Parallelogram) {
      detail::solve_parallelogram(plan, st, mode);
      if (mode == ExplicitMode::DE)  // the affine angles, as the representative nearest the hint
        for (int coord : plan.unknown_coords)
          st[coord].x = detail::unwrap_to(st[coord].x, h[static_cast<size_t>(coord)]);
      continue;
    }
    try {
      detail::solve_triangle(model, loop, plan, st);
    } catch (const NumericalError& e) {
      std::string at;
      for (int i = 0; i < model.n_active; ++i) at += fmt::format("{}{:.6g}", i ? ", " : "", value_of(q1[i]));
      throw NumericalError(fmt::format("{} (at q1 = ({}))", e.what(), at));
    }
    if (mode == ExplicitMode::DE)
      for (int coord : loop.solves)
        if (model.is_revolute(coord))
          st[coord].x = detail::unwrap_to(atan2(st[coord].s, st[coord].c), h[static_cast<size_t>(coord)]);
  }
  return st;
}

/// Passive coordinates, rates and accelerations by the explicit form: the TE (or DE)
/// solution is evaluated on second-order jets, so qd2 and qdd2 are the exact time derivatives
/// of the explicit formulas (independent of the implicit B = -J2^-1 J1).
struct ExplicitSolution {
  std::vector<double> q;        ///< all coordinates (passive angles by atan2 of the TE values)
  std::vector<double> qd, qdd;  ///< all coordinates (empty when the rates were not given)
};

/// Positions only: q1 (n1 entries); `hint` (all n coordinates, empty: the reference) selects the
/// representative of the passive angles.
ExplicitSolution explicit_solution(const Model& model, std::span<const double> q1, ExplicitMode mode,
                                   const ExplicitOptions& options = {}, std::span<const double> hint = {});

/// Positions and rates: qd1 (n1 entries), qdd1 (n1 entries, or empty: no accelerations).
ExplicitSolution explicit_solution(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                                   std::span<const double> qdd1, ExplicitMode mode, const ExplicitOptions& options = {},
                                   std::span<const double> hint = {});

}  // namespace loopdyn
