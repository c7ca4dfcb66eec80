#include "loopdyn/dynamics/springs.hpp"

#include <cmath>

#include "loopdyn/kinematics/spring_geometry.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/model/spring_law.hpp"

namespace loopdyn {

int spring_parameter_total(const Model& model) {
  int n = 0;
  for (const Spring& s : model.springs) n += spring_parameter_count(s);
  return n;
}

Eigen::MatrixXd spring_tree_regressor(const Model& model, std::span<const double> q) {
  check_size("spring_tree_regressor", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(model.n(), spring_parameter_total(model));
  if (model.springs.empty()) return Y;
  const auto T0 = forward_kinematics(model, q);
  Eigen::Index col = 0;
  for (const Spring& s : model.springs) {
    const SpringGeometry g = spring_geometry(model, s, T0);
    for (double c : spring_force_coefficients(s, g.length)) Y.col(col++) = c * g.dl_dq;
  }
  return Y;
}

Eigen::VectorXd spring_part(const char* function, const Model& model, const Eigen::VectorXd& X) {
  check_size(function, "X", static_cast<size_t>(X.size()), static_cast<size_t>(standard_parameter_count(model)),
             "standard parameters");
  return X.tail(spring_parameter_total(model));
}

Eigen::RowVectorXd spring_potential_regressor(const Model& model, std::span<const double> q) {
  check_size("spring_potential_regressor", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  Eigen::RowVectorXd h = Eigen::RowVectorXd::Zero(spring_parameter_total(model));
  if (model.springs.empty()) return h;
  const auto T0 = forward_kinematics(model, q);
  Eigen::Index col = 0;
  for (const Spring& s : model.springs) {
    const Vec3<double> d = spring_point(s.to, T0) - spring_point(s.from, T0);
    for (double c : spring_potential_coefficients(s, std::sqrt(dot(d, d)))) h[col++] = c;
  }
  return h;
}

double spring_potential(const Model& model, const Eigen::VectorXd& X, std::span<const double> q) {
  const Eigen::VectorXd Xs = spring_part("spring_potential", model, X);
  double V = spring_potential_regressor(model, q).dot(Xs);
  // the linear law's constant 1/2 K l0^2 = KL^2 / (2 K), so that V = 1/2 K (l - l0)^2
  Eigen::Index col = 0;
  for (const Spring& s : model.springs) {
    if (s.law == Spring::Law::Linear && Xs[col] != 0) V += Xs[col + 1] * Xs[col + 1] / (2 * Xs[col]);
    col += spring_parameter_count(s);
  }
  return V;
}

}  // namespace loopdyn
