#pragma once
/// \file closed_chain.hpp
/// Inverse dynamics, dynamics terms and regressor of the closed chain (seed 2.4).
///
/// The open tree's dynamics is projected onto the active coordinates with W = dq/dq1:
///   qd = W qd1, qdd = W qdd1 + Wdot qd1,  tau1 = W^T tau_o(q, qd, qdd)   (seed 2.4.3),
///   M = W^T M_o W,  c = W^T (c_o(q, qd) + M_o Wdot qd1),  g = W^T g_o,  Y = W^T Y_o.
/// W comes from the implicit form, W = [E; B] with B = -J2^-1 J1 (method IC), or from the
/// explicit form by exact jet differentiation of the TE (or DE) solution (methods TE, DE); the
/// results must agree (seed 3.3). Drive terms (reflected rotor inertia, viscous and Coulomb
/// friction per active coordinate) add linear parameters; they act on the active coordinates.
/// Springs (dynamics/springs.hpp) add tau_s = dV/dq of the tree, projected like gravity:
/// tau1 += W^T dV/dq; they are part of g, and their columns of Y are W^T Y_s.

#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/kinematics/solve_point.hpp"
#include "loopdyn/model/model.hpp"
#include "loopdyn/model/parameters.hpp"

namespace loopdyn {

/// Closed-chain kinematic state: all coordinates with their rates and W = dq/dq1 (n x n1).
struct ClosedState {
  std::vector<double> q, qd, qdd;
  Eigen::MatrixXd W;
  Eigen::VectorXd Wd_qd1;  ///< Wdot qd1 (n)
};

/// Solves the loops at (q1, qd1, qdd1) (n1 entries each). IC continues from `previous` (all n
/// coordinates; empty: the reference); TE/DE use the explicit form (hint: previous; parallelogram
/// plans per `options`). Throws NumericalError at singular poses; OverflowError (an InputError)
/// when the passive rates or accelerations are not finite at a pose that is not singular
/// (throw_not_finite: the rates given overflow double precision).
ClosedState closed_state(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                         std::span<const double> qdd1, KinematicsMethod method, std::span<const double> previous = {},
                         const ExplicitOptions& options = {});

/// The error for results that are not finite at pose q (all n coordinates) reached with active rates
/// qd1 and accelerations qdd1: NumericalError "... not finite here (singular pose)" when q is
/// (numerically) singular (singularity_measure < kSingularError), else OverflowError saying that the
/// `what` ("rates", "torques", ...) overflow, with the size of the rates given.
[[noreturn]] void throw_not_finite(const Model& model, std::span<const double> q, std::span<const double> qd1,
                                   std::span<const double> qdd1, const std::string& what);

/// Active-coordinate forces tau1 = Y X (bodies, payload, drives and springs), n1 entries; X has 10
/// entries per body, 3 per drive and 2 or 1 per spring (standard_parameters), s is the closed
/// state at (q1, qd1, qdd1).
Eigen::VectorXd inverse_dynamics(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                                 std::span<const double> qd1, std::span<const double> qdd1);

/// M (n1 x n1), c, g (n1) of the closed chain, drives included (rotor inertia in M, friction
/// in c), springs in g (gravity and springs: the position-dependent forces). tau1 = M qdd1 + c + g.
struct DynamicsTerms {
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  Eigen::VectorXd springs;  ///< the springs' part of g, W^T dV/dq (n1; zero without springs)
};
DynamicsTerms dynamics_terms(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                             std::span<const double> qd1);

/// Open-tree terms (every joint free, n = n1 + n2 coordinates): tau_o = M_o qdd + c_o + g_o.
/// Only the body part of X is used (drives act on the closed chain; springs: springs.hpp).
struct TreeTerms {
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
};
TreeTerms tree_terms(const Model& model, const Eigen::VectorXd& X, std::span<const double> q,
                     std::span<const double> qd);

/// Regressor Y (n1 x p): tau1 = Y X.
Eigen::MatrixXd regressor(const Model& model, const ClosedState& s, std::span<const double> qd1,
                          std::span<const double> qdd1);

/// Kinetic and potential energy of the bodies and drive rotors (rotor: 1/2 IA qd1^2) at a
/// closed state, the springs' potential V included; used for energy balances.
struct Energy {
  double kinetic = 0, potential = 0;
};
Energy energy(const Model& model, const Eigen::VectorXd& X, std::span<const double> q, std::span<const double> qd);

/// Energy regressors (rows of p entries; drive columns zero): T = h_T X, U = h_U X (+ const),
/// with T = sum 1/2 w'Jw + MS.(v x w) + 1/2 M v'v and U = -sum g'(M p + R MS) (seed eq. 2.64)
/// plus the springs' V per parameter (spring_potential_regressor; without the linear springs'
/// constant 1/2 K l0^2, which `energy` includes).
struct EnergyRegressor {
  Eigen::RowVectorXd kinetic, potential;
};
EnergyRegressor energy_regressor(const Model& model, std::span<const double> q, std::span<const double> qd);

/// Forward dynamics qdd1 = M^-1 (tau1 - c - g).
Eigen::VectorXd forward_dynamics(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                                 std::span<const double> qd1, const Eigen::VectorXd& tau1);

/// Classical Runge-Kutta 4 integration of the closed chain under a torque law tau1(t, q1, qd1).
struct SimulationSample {
  double t;
  std::vector<double> q1, qd1, qdd1;
  std::vector<double> q;  ///< all coordinates
};
/// From (q1, qd1) (n1 entries each), `steps` steps of `dt`; the law gets (t, q1, qd1) as
/// std::vector<double> and returns n1 forces (Eigen::VectorXd).
template <class TorqueLaw>
std::vector<SimulationSample> simulate(const Model& model, const Eigen::VectorXd& X, std::span<const double> q1,
                                       std::span<const double> qd1, double dt, int steps, KinematicsMethod method,
                                       TorqueLaw&& tau_law);

}  // namespace loopdyn

#include "loopdyn/dynamics/closed_chain_simulate.hpp"
