#pragma once
/// \file implicit_constraints.hpp
/// Implicit loop-closure constraints h(q1, q2) = 0 and their derivatives (seed 2.3.4).
///
/// Per loop, with the closing (virtual) frame a and its target frame b expressed in the loop's
/// ancestor frame (so h depends on loop joints only):
///  - planar loop (all revolute axes parallel to the normal n, prismatic axes in the plane):
///    h = (e1 . dp, e2 . dp, h_r), dp = p_a - p_b, h_r the angle of R_b^T R_a about n
///    (seed eq. 2.16-2.19);
///  - spatial loop: h = (dp, vee(R_e - R_e^T) / 2), R_e = R_b^T R_a.
/// All loops are stacked in loop order. J = dh/dq = [J1 J2] (columns of q = [q1; q2]),
/// qd2 = B qd1 with B = -J2^-1 J1 (seed 2.20-2.22), qdd2 = B qdd1 + Bdot qd1 with
/// Bdot qd1 = -J2^-1 (Jdot qd).

#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/math/span.hpp"

namespace loopdyn {

/// Residual of one loop from the frame poses T_0_j (any scalar). Writes loop.n_eq values.
template <class S>
void loop_residual(const Loop& loop, const std::vector<Pose<S>>& T0, S* h) {
  using std::atan2;
  const Pose<S> Tinv = T0[loop.ancestor].inverse();
  const Pose<S> Ta = Tinv * T0[loop.closing];
  const Pose<S> Tb = Tinv * T0[loop.target];
  const Vec3<S> dp = Ta.p - Tb.p;
  const Mat3<S> Re = Tb.R.transpose() * Ta.R;
  const Vec3<S> w{(Re(2, 1) - Re(1, 2)) / S(2), (Re(0, 2) - Re(2, 0)) / S(2), (Re(1, 0) - Re(0, 1)) / S(2)};
  if (loop.planar) {
    const Vec3<S> e1{S(loop.e1.x), S(loop.e1.y), S(loop.e1.z)};
    const Vec3<S> e2{S(loop.e2.x), S(loop.e2.y), S(loop.e2.z)};
    const Vec3<S> n{S(loop.normal.x), S(loop.normal.y), S(loop.normal.z)};
    const Vec3<S> m = Tb.R.transpose() * n;  // the normal in frame b
    h[0] = dot(e1, dp);
    h[1] = dot(e2, dp);
    h[2] = atan2(dot(m, w), (Re(0, 0) + Re(1, 1) + Re(2, 2) - S(1)) / S(2));
  } else {
    h[0] = dp.x;
    h[1] = dp.y;
    h[2] = dp.z;
    h[3] = w.x;
    h[4] = w.y;
    h[5] = w.z;
  }
}

/// Stacked residual h(q) of all loops.
template <class S>
std::vector<S> constraint_residual(const Model& model, const CoordState<S>& st) {
  const auto T0 = forward_kinematics(model, st);
  std::vector<S> h(model.n_constraint_eq);
  int row = 0;
  for (const Loop& loop : model.loops) {
    loop_residual(loop, T0, h.data() + row);
    row += loop.n_eq;
  }
  return h;
}

/// h(q) in double; q holds all n coordinates.
Eigen::VectorXd constraint_residual(const Model& model, std::span<const double> q);

/// Full 6-D closure error of one loop (max of |dp| and the rotation angle), for diagnostics.
double loop_closure_error(const Model& model, const Loop& loop, const std::vector<Pose<double>>& T0);

/// Analytic Jacobian J = dh/dq (n_eq x n), from the geometric Jacobians of both loop branches.
Eigen::MatrixXd constraint_jacobian(const Model& model, std::span<const double> q);

/// Jdot * qd (exact, by second-order Taylor propagation of h along q + t qd); q, qd: n entries.
Eigen::VectorXd constraint_bias(const Model& model, std::span<const double> q, std::span<const double> qd);

/// The loop whose own constraint block is nearest to singular at q, e.g. "loop 2 (frame 12 closes
/// frame 10)" (for messages at singular poses).
std::string most_singular_loop(const Model& model, std::span<const double> q);

/// The singularity measure of the closed chain at a closed configuration q (all n coordinates):
/// s(q) = sigma_min(J2) / sigma_max(J2) of the passive constraint Jacobian, 1 without passive
/// coordinates. Every method and command uses it (solve_point, implicit_rates, the CLI):
///   s < kSingularError: a singular pose (a dead point, a parallelogram's change point): qd2 =
///     B qd1 is not defined: an error (NumericalError), whatever the method;
///   s < kSingularWarning: near one: the passive rates are amplified by up to 1/s; results are
///     given with a warning, and generated code returns its Singular status there (its own
///     measure has the same bound, program.hpp).
/// Near a dead point s grows like the square root of the distance in q: 1e-6 is about 1e-12 rad
/// from it, so the warning band is narrow and real trajectories never enter it by accident.
double singularity_measure(const Model& model, std::span<const double> q);
inline constexpr double kSingularError = 1e-10;
inline constexpr double kSingularWarning = 1e-6;
/// The band in which a description's reference gets a warning (it selects the assembly modes, so it
/// should be clearly away from a singular pose): about 1e-8 rad from a dead point.
inline constexpr double kReferenceSingularWarning = 1e-4;

/// Checks s(q): throws NumericalError below kSingularError (naming the loop), returns a warning
/// text below kSingularWarning, else "".
std::string check_singularity(const Model& model, std::span<const double> q);
/// The same for s = singularity_measure(model, q) computed by the caller.
std::string check_singularity(const Model& model, std::span<const double> q, double s);

/// Passive rates from the implicit form at a closed configuration q.
struct ImplicitRates {
  Eigen::MatrixXd J1, J2, B;  ///< B = -J2^-1 J1 (least squares when equations are redundant)
  Eigen::VectorXd qd2, qdd2;  ///< filled when qd1 (and qdd1) are given
  Eigen::VectorXd bias;       ///< Bdot qd1 = -J2^-1 Jdot qd
};

/// At the closed configuration q (n entries); qd1 and qdd1 (n1 entries each) may be empty: then
/// qd2, bias (and qdd2) are not computed; qdd1 needs qd1. Throws NumericalError when J2 is
/// singular here (names the loop and the singular value).
ImplicitRates implicit_rates(const Model& model, std::span<const double> q, std::span<const double> qd1 = {},
                             std::span<const double> qdd1 = {});

}  // namespace loopdyn
