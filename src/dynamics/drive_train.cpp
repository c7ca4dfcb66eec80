#include "loopdyn/dynamics/drive_train.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace loopdyn {

bool has_motor_side(const Model& model) {
  return model.n_active > 0 && static_cast<int>(model.drives.size()) == model.n_active;
}

Eigen::MatrixXd motor_matrix(const Model& model) {
  if (!has_motor_side(model))
    throw std::invalid_argument(fmt::format("motor_matrix: the model has {} drives for {} active coordinates",
                                            model.drives.size(), model.n_active));
  const int n1 = model.n_active;
  Eigen::MatrixXd G(n1, n1);
  for (int k = 0; k < n1; ++k) {
    const Drive& d = model.drives[static_cast<size_t>(k)];
    for (int j = 0; j < n1; ++j) G(k, j) = d.gear_ratio * d.speed[static_cast<size_t>(j)];
  }
  return G;
}

Eigen::VectorXd drive_zeros(const Model& model) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(model.n_active);
  for (const Drive& d : model.drives) z[d.coord] = d.zero;
  return z;
}

}  // namespace loopdyn
