#pragma once
/// \file drive_train.hpp
/// The drive trains of a model (Drive, model/model.hpp): the speed of a drive along the joints,
/// the forces it puts on them, and the motor side (motor angles and torques) of a recording.
///
/// A drive's joint-side speed is s = speed . qd1 (Drive::speed: 1 at its own coordinate, coupling /
/// gear_ratio at the coordinates it is coupled to); a force f along s acts on the joints as
/// tau1 += speed f (the drive's power f s is speed^T f . qd1). The motor angles are theta = G (q1 -
/// zero), G_kj = gear_ratio_k speed_kj, and the motor torques tau_m relate to the joint forces by
/// tau1 = G^T tau_m (power theta_dot . tau_m = qd1 . tau1).
///
/// The helpers are templates over the scalar (double, and the traced scalar of the code generator),
/// so that the library and the generated code cannot drift apart; V is anything indexable by the
/// coordinate (std::span, std::vector, an Eigen vector).

#include <Eigen/Dense>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// s = speed . v of drive d for the active-coordinate vector v (qd1, or qdd1 for its acceleration).
/// Without coupling exactly v[coord] (no multiplication by 1 in traced code).
template <class T, class V>
T drive_speed(const Drive& d, const V& v) {
  T s = v[static_cast<size_t>(d.coord)];
  for (const auto& [j, ratio] : d.coupling) s = s + T(ratio / d.gear_ratio) * v[static_cast<size_t>(j)];
  return s;
}

/// tau1 += speed f: the force f along drive d's speed on the active coordinates.
template <class T, class V>
void add_drive_force(const Drive& d, const T& f, V& tau1) {
  tau1[static_cast<size_t>(d.coord)] = tau1[static_cast<size_t>(d.coord)] + f;
  for (const auto& [j, ratio] : d.coupling)
    tau1[static_cast<size_t>(j)] = tau1[static_cast<size_t>(j)] + T(ratio / d.gear_ratio) * f;
}

/// Whether every active coordinate has a drive: then the motor side of a recording exists (G is
/// square and, by the model builder's check, invertible).
bool has_motor_side(const Model& model);

/// G (n_active x n_active): motor angle per joint angle, G_kj = gear_ratio_k speed_kj, rows in the
/// order of the drives (of their own coordinates). Throws std::invalid_argument unless
/// has_motor_side(model).
Eigen::MatrixXd motor_matrix(const Model& model);

/// The encoder zeros per active coordinate (Drive::zero of its drive; 0 without one).
Eigen::VectorXd drive_zeros(const Model& model);

}  // namespace loopdyn
