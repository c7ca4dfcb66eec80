#pragma once
/// \file spring_geometry.hpp
/// The geometry of a spring (model.hpp, `Spring`) in the open tree: its two points in base
/// coordinates, its length l = |p_to - p_from| and the gradient dl/dq over all n coordinates,
///   dl/dq_i = u . (dp_to/dq_i - dp_from/dq_i),  u = (p_to - p_from) / l,
/// with the point Jacobian of a point p fixed in frame j: for every moving joint i on the path from
/// j to the base, with axis z_i through o_i (the frame after pred(i) -> pre(i), base coordinates),
/// dp/dq_i = z_i x (p - o_i) (revolute) or z_i (prismatic).

#include <span>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/kinematics/forward_kinematics.hpp"

namespace loopdyn {

/// A point of frame `frame` (0: the base) in base coordinates, from the poses T_0_j.
template <class S>
Vec3<S> spring_point(const SpringEnd& end, const std::vector<Pose<S>>& T0) {
  const Pose<S>& T = T0[static_cast<size_t>(end.frame)];
  const Vec3<S> r{S(end.point.x), S(end.point.y), S(end.point.z)};
  return T.R * r + T.p;
}

struct SpringGeometry {
  Vec3<double> p_from, p_to;  ///< base coordinates (m)
  double length = 0;          ///< l (m)
  Eigen::VectorXd dl_dq;      ///< n entries (m/rad, m/m)
};

/// The spring's geometry at all coordinates q (n entries, checked). Throws NumericalError when
/// the two points coincide (l = 0: no direction of the force).
SpringGeometry spring_geometry(const Model& model, const Spring& spring, std::span<const double> q);

/// The same from the poses T_0_j of q (forward_kinematics).
SpringGeometry spring_geometry(const Model& model, const Spring& spring, const std::vector<Pose<double>>& T0);

}  // namespace loopdyn
