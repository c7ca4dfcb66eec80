#pragma once
/// \file springs.hpp
/// The springs' generalized forces in the open tree (issue 12 §2, weight compensation).
///
/// V = sum over springs of V_s(l_s), linear in the springs' standard parameters X_s
/// (model/parameters.hpp; the laws in model/spring_law.hpp). In the tree coordinates q (n):
///   tau_s = dV/dq = sum_s dV_s/dl (l_s) dl_s/dq = Y_s(q) X_s,
/// column of parameter k of spring s: (dV_s/dl per unit parameter k) dl_s/dq. The closed chain
/// adds W^T tau_s to the active forces wherever gravity enters (closed_chain.hpp).

#include <span>

#include <Eigen/Dense>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Number of spring parameters (2 per linear, 1 per gas spring).
int spring_parameter_total(const Model& model);

/// Y_s (n x spring_parameter_total): tau_s = Y_s X_s, at all coordinates q (n entries). Throws
/// NumericalError where a gas spring has no volume left or a spring's points coincide.
Eigen::MatrixXd spring_tree_regressor(const Model& model, std::span<const double> q);

/// The spring part X_s of a standard parameter vector X (the last spring_parameter_total entries;
/// X checked against standard_parameter_count).
Eigen::VectorXd spring_part(const char* function, const Model& model, const Eigen::VectorXd& X);

/// The springs' potential per parameter (1 x spring_parameter_total) at q: V = h_s X_s + const
/// (the linear law's constant 1/2 K l0^2 = KL^2 / (2 K) left out; spring_potential adds it).
Eigen::RowVectorXd spring_potential_regressor(const Model& model, std::span<const double> q);

/// V of all springs with the parameters X (full standard vector) at q (J): 1/2 K (l - l0)^2 per
/// linear spring (l0 = KL / K), -F0 g(l) per gas spring (zero at its reference_length).
double spring_potential(const Model& model, const Eigen::VectorXd& X, std::span<const double> q);

}  // namespace loopdyn
