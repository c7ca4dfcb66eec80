#pragma once
/// \file forward_kinematics.hpp
/// Poses of all frames of the MDH tree from the joint coordinates, over any scalar type.
///
/// Joint values enter as `JointValue{x, c, s}`: x is the coordinate (angle in rad or
/// displacement in m); for revolute joints c = cos(x), s = sin(x) are what the transforms use.
/// The trigonometric elimination delivers (c, s) directly, so the same code evaluates TE models
/// without any atan2; `state_from_coordinates` builds the state from plain angles (IC, DE).

#include <cmath>
#include <span>
#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

template <class S>
struct JointValue {
  S x{};  ///< coordinate value
  S c{};  ///< cos(x), revolute joints
  S s{};  ///< sin(x), revolute joints
};

/// One entry per coordinate of q = [q1; q2].
template <class S>
using CoordState = std::vector<JointValue<S>>;

/// State from coordinate values (computes cos and sin of revolute coordinates).
template <class S>
CoordState<S> state_from_coordinates(const Model& model, const std::vector<S>& q) {
  using std::cos;
  using std::sin;
  CoordState<S> st(q.size());
  for (size_t i = 0; i < q.size(); ++i) {
    st[i].x = q[i];
    if (model.is_revolute(static_cast<int>(i))) {
      st[i].c = cos(q[i]);
      st[i].s = sin(q[i]);
    }
  }
  return st;
}

/// Motion of a joint: Rz(x) (revolute) or Tz(x) (prismatic); dir = -1 gives the inverse motion.
template <class S>
Pose<S> joint_motion(JointType type, const JointValue<S>& v, int dir) {
  if (type == JointType::Revolute) {
    Pose<S> m;
    m.R = dir > 0 ? rot_z(v.c, v.s) : rot_z(v.c, S(-v.s));
    return m;
  }
  if (type == JointType::Prismatic) return trans_z(dir > 0 ? v.x : S(-v.x));
  return Pose<S>::identity();
}

/// T(pred -> j) = pre * Motion(q_j) * post.
template <class S>
Pose<S> frame_transform(const Frame& f, const CoordState<S>& st) {
  if (f.type == JointType::Fixed) return f.pre.template cast<S>();
  return f.pre.template cast<S>() * joint_motion(f.type, st[f.coord], 1) * f.post.template cast<S>();
}

/// T_0_j for every frame j (index = frame id; entry 0 is the identity).
template <class S>
std::vector<Pose<S>> forward_kinematics(const Model& model, const CoordState<S>& st) {
  std::vector<Pose<S>> T(model.frames.size());
  T[0] = Pose<S>::identity();
  for (size_t j = 1; j < model.frames.size(); ++j) {
    const Frame& f = model.frames[j];
    T[j] = T[f.pred] * frame_transform(f, st);
  }
  return T;
}

/// State from all coordinate values q (n = n1 + n2 entries, checked).
CoordState<double> state_from_coordinates(const Model& model, std::span<const double> q);

/// T_0_j for every frame from all coordinate values q (n entries, checked).
std::vector<Pose<double>> forward_kinematics(const Model& model, std::span<const double> q);

}  // namespace loopdyn
