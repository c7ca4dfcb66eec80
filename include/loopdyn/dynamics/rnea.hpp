#pragma once
/// \file rnea.hpp
/// Inverse dynamics and regressor of the open MDH tree (every joint free), over any scalar.
///
/// Recursive Newton-Euler in Khalil's modified-DH form (Khalil & Dombre 2002, ch. 9; seed
/// 2.4.1): velocities, accelerations of every frame in its own coordinates, gravity as a base
/// acceleration v0dot = -g. Body j (on frame j) has the 10 standard parameters
/// X_j = (XX XY XZ YY YZ ZZ MX MY MZ M) about the frame origin (seed eq. 2.27):
///   F_j = M vdot + omegadot x MS + omega x (omega x MS),
///   N_j = J omegadot + omega x (J omega) + MS x vdot.
/// Joint force: tau_j = z . n_j (revolute) or z . f_j (prismatic), z the frame's own z axis.
/// The regressor Y_o (n x 10 nb) is computed column-wise from the same kinematics, so
/// Y_o X == tau_o is an identity between two separate code paths.

#include <array>
#include <vector>

#include "loopdyn/kinematics/forward_kinematics.hpp"

namespace loopdyn {

/// Per-frame kinematics of the tree: in frame j coordinates.
template <class S>
struct FrameMotion {
  Vec3<S> w, wd, vd;  ///< angular velocity, angular acceleration, linear acceleration of the origin
  Vec3<S> v;          ///< linear velocity of the origin
};

/// Forward pass. st, qd, qdd have one entry per coordinate (checked).
template <class S>
std::vector<FrameMotion<S>> tree_motion(const Model& model, const CoordState<S>& st, const std::vector<S>& qd,
                                        const std::vector<S>& qdd, const Vec3<double>& gravity) {
  const auto n = static_cast<size_t>(model.n());
  check_size("tree_motion", "st", st.size(), n, "coordinates");
  check_size("tree_motion", "qd", qd.size(), n, "coordinates");
  check_size("tree_motion", "qdd", qdd.size(), n, "coordinates");
  std::vector<FrameMotion<S>> m(model.frames.size());
  m[0].w = {S(0), S(0), S(0)};
  m[0].wd = {S(0), S(0), S(0)};
  m[0].vd = {S(-gravity.x), S(-gravity.y), S(-gravity.z)};
  m[0].v = {S(0), S(0), S(0)};
  const Vec3<S> z{S(0), S(0), S(1)};
  for (size_t j = 1; j < model.frames.size(); ++j) {
    const Frame& f = model.frames[j];
    const FrameMotion<S>& p = m[f.pred];
    const Pose<S> T = frame_transform(f, st);
    const Mat3<S> Rt = T.R.transpose();
    FrameMotion<S>& c = m[j];
    const Vec3<S> wp = Rt * p.w;  // parent's angular velocity in frame j
    // acceleration of the origin of j as a point of the parent body, in frame j
    c.vd = Rt * (p.vd + cross(p.wd, T.p) + cross(p.w, cross(p.w, T.p)));
    c.v = Rt * (p.v + cross(p.w, T.p));
    c.w = wp;
    c.wd = Rt * p.wd;
    if (f.type == JointType::Revolute) {
      const S& qdj = qd[f.coord];
      c.w = wp + qdj * z;
      c.wd = c.wd + qdd[f.coord] * z + cross(wp, qdj * z);
    } else if (f.type == JointType::Prismatic) {
      const S& qdj = qd[f.coord];
      c.vd = c.vd + qdd[f.coord] * z + S(2) * cross(wp, qdj * z);
      c.v = c.v + qdj * z;
    }
  }
  return m;
}

namespace detail {

template <class S, class P>
Vec3<S> inertia_times(const P* X, const Vec3<S>& v) {  // J v, J from XX XY XZ YY YZ ZZ
  return {S(X[0]) * v.x + S(X[1]) * v.y + S(X[2]) * v.z, S(X[1]) * v.x + S(X[3]) * v.y + S(X[4]) * v.z,
          S(X[2]) * v.x + S(X[4]) * v.y + S(X[5]) * v.z};
}

}  // namespace detail

/// Joint forces of the open tree, tau_o (one per coordinate), by RNEA. `X` holds 10 parameters
/// per entry of model.bodies, in that order.
template <class S, class P>
std::vector<S> tree_rnea(const Model& model, const std::vector<P>& X, const CoordState<S>& st, const std::vector<S>& qd,
                         const std::vector<S>& qdd, const Vec3<double>& gravity) {
  check_size("tree_rnea", "X", X.size(), 10 * model.bodies.size(), "body parameters (10 per body)");
  const auto mo = tree_motion(model, st, qd, qdd, gravity);
  const size_t nf = model.frames.size();
  std::vector<Vec3<S>> f(nf, Vec3<S>{S(0), S(0), S(0)}), n(nf, Vec3<S>{S(0), S(0), S(0)});
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const int j = model.bodies[b].frame;
    const P* x = X.data() + 10 * b;
    const Vec3<S> MS{S(x[6]), S(x[7]), S(x[8])};
    const FrameMotion<S>& m = mo[j];
    f[j] = S(x[9]) * m.vd + cross(m.wd, MS) + cross(m.w, cross(m.w, MS));
    n[j] = detail::inertia_times(x, m.wd) + cross(m.w, detail::inertia_times(x, m.w)) + cross(MS, m.vd);
  }
  std::vector<S> tau(static_cast<size_t>(model.n()), S(0));
  for (size_t j = nf - 1; j >= 1; --j) {
    const Frame& fr = model.frames[j];
    if (fr.type == JointType::Revolute) tau[fr.coord] = n[j].z;
    else if (fr.type == JointType::Prismatic) tau[fr.coord] = f[j].z;
    // wrench onto the predecessor: f_i += R f_j, n_i += R n_j + p x (R f_j)
    const Pose<S> T = frame_transform(fr, st);
    const Vec3<S> Rf = T.R * f[j];
    f[fr.pred] = f[fr.pred] + Rf;
    n[fr.pred] = n[fr.pred] + T.R * n[j] + cross(T.p, Rf);
  }
  return tau;
}

/// Regressor of the open tree: tau_o = Y_o X, Y_o stored row-major as n rows of 10 nb entries.
template <class S>
std::vector<std::vector<S>> tree_regressor(const Model& model, const CoordState<S>& st, const std::vector<S>& qd,
                                           const std::vector<S>& qdd, const Vec3<double>& gravity) {
  const auto mo = tree_motion(model, st, qd, qdd, gravity);
  const size_t nb = model.bodies.size();
  std::vector<std::vector<S>> Y(static_cast<size_t>(model.n()), std::vector<S>(10 * nb, S(0)));
  std::vector<Pose<S>> T(model.frames.size());
  for (size_t j = 1; j < model.frames.size(); ++j) T[j] = frame_transform(model.frames[j], st);
  for (size_t b = 0; b < nb; ++b) {
    const int k = model.bodies[b].frame;
    const FrameMotion<S>& m = mo[k];
    for (int col = 0; col < 10; ++col) {
      std::array<double, 10> e{};
      e[static_cast<size_t>(col)] = 1.0;
      const Vec3<S> MS{S(e[6]), S(e[7]), S(e[8])};
      Vec3<S> f = S(e[9]) * m.vd + cross(m.wd, MS) + cross(m.w, cross(m.w, MS));
      Vec3<S> n =
          detail::inertia_times(e.data(), m.wd) + cross(m.w, detail::inertia_times(e.data(), m.w)) + cross(MS, m.vd);
      // walk to the root, projecting on each joint axis
      for (int j = k; j > 0; j = model.frames[j].pred) {
        const Frame& fr = model.frames[j];
        if (fr.type == JointType::Revolute) Y[fr.coord][10 * b + col] = n.z;
        else if (fr.type == JointType::Prismatic) Y[fr.coord][10 * b + col] = f.z;
        const Vec3<S> Rf = T[j].R * f;
        n = T[j].R * n + cross(T[j].p, Rf);
        f = Rf;
      }
    }
  }
  return Y;
}

}  // namespace loopdyn
