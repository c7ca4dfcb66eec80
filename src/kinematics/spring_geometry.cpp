#include "loopdyn/kinematics/spring_geometry.hpp"

#include <cmath>

#include <fmt/format.h>

namespace loopdyn {

namespace {

/// Adds sign * u . dp/dq for a point p fixed in frame j to g.
void add_point_gradient(const Model& m, int j, const Vec3<double>& p, const Vec3<double>& u, double sign,
                        const std::vector<Pose<double>>& T0, Eigen::VectorXd& g) {
  for (int f = j; f > 0; f = m.frames[static_cast<size_t>(f)].pred) {
    const Frame& fr = m.frames[static_cast<size_t>(f)];
    if (fr.type == JointType::Fixed) continue;
    const Pose<double> A = T0[static_cast<size_t>(fr.pred)] * fr.pre;  // the joint's axis frame
    const Vec3<double> z = A.R.col(2);
    const Vec3<double> dp = fr.type == JointType::Revolute ? cross(z, p - A.p) : z;
    g[fr.coord] += sign * dot(u, dp);
  }
}

}  // namespace

SpringGeometry spring_geometry(const Model& model, const Spring& spring, const std::vector<Pose<double>>& T0) {
  LOOPDYN_ASSERT(T0.size() == model.frames.size(), "spring_geometry: one pose per frame");
  SpringGeometry s;
  s.p_from = spring_point(spring.from, T0);
  s.p_to = spring_point(spring.to, T0);
  const Vec3<double> d = s.p_to - s.p_from;
  s.length = std::sqrt(dot(d, d));
  if (!(s.length > 0))
    throw NumericalError(fmt::format("error: the two points of spring '{}' coincide here (length 0): the direction "
                                     "of its force is undefined",
                                     spring.name));
  const Vec3<double> u = (1 / s.length) * d;
  s.dl_dq = Eigen::VectorXd::Zero(model.n());
  add_point_gradient(model, spring.to.frame, s.p_to, u, 1, T0, s.dl_dq);
  add_point_gradient(model, spring.from.frame, s.p_from, u, -1, T0, s.dl_dq);
  return s;
}

SpringGeometry spring_geometry(const Model& model, const Spring& spring, std::span<const double> q) {
  check_size("spring_geometry", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  return spring_geometry(model, spring, forward_kinematics(model, q));
}

}  // namespace loopdyn
