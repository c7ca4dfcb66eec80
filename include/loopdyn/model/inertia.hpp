#pragma once
/// \file inertia.hpp
/// The 10 standard parameters of a body (XX XY XZ YY YZ ZZ MX MY MZ M about the frame origin,
/// tensor entries, so XY = -integral(x y dm)) from and to mass, centre of mass and the inertia
/// tensor about the centre of mass (Steiner: J_O = J_C + m (|c|^2 E - c c^T), MS = m c).

#include <Eigen/Dense>

namespace loopdyn {

using StandardParameters = Eigen::Matrix<double, 10, 1>;

/// Largest magnitude of a standard parameter loopdyn accepts (a body's 10, a drive's IA = gear_ratio^2
/// rotor_inertia, FV, FC, a spring's K, KL = K free_length, F): far beyond any robot (a 1e6 kg body
/// 1e3 m from its frame gives 1e12), yet far enough from the double range that the dynamics
/// (products of these with squared rates and lengths) cannot overflow.
inline constexpr double kMaxStandardParameter = 1e30;

inline StandardParameters standard_from_com(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Jc) {
  const Eigen::Matrix3d J = Jc + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  StandardParameters x;
  x << J(0, 0), J(0, 1), J(0, 2), J(1, 1), J(1, 2), J(2, 2), m * c.x(), m * c.y(), m * c.z(), m;
  return x;
}

/// The inertia tensor from its six entries in standard order (XX XY XZ YY YZ ZZ).
inline Eigen::Matrix3d tensor_of(const double* j) {
  Eigen::Matrix3d J;
  J << j[0], j[1], j[2], j[1], j[3], j[4], j[2], j[4], j[5];
  return J;
}

/// Mass, centre of mass and inertia about it of standard parameters x[0..9] (mass > 0).
struct MassProperties {
  double m = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Jc = Eigen::Matrix3d::Zero();
};
inline MassProperties com_from_standard(const double* x) {
  MassProperties p;
  p.m = x[9];
  p.c = Eigen::Vector3d(x[6], x[7], x[8]) / p.m;
  p.Jc = tensor_of(x) - p.m * (p.c.squaredNorm() * Eigen::Matrix3d::Identity() - p.c * p.c.transpose());
  return p;
}

}  // namespace loopdyn
