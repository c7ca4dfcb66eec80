#pragma once
/// \file parameters.hpp
/// The standard parameter vector X of a model and Khalil's preference order of its entries.

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// The kinds of a body's 10 standard parameters in Khalil's order (their names are KIND + frame id:
/// XX5, MY2, ...): inertia tensor entries about the frame origin, first moments, mass.
inline constexpr std::array<const char*, 10> kStandardKinds = {"XX", "XY", "XZ", "YY", "YZ",
                                                               "ZZ", "MX", "MY", "MZ", "M"};

/// The standard parameter vector X of the model: 10 per body (payload merged into the body on
/// its frame) in model.bodies order, then IA, FV, FC per drive, then the spring parameters in
/// file order: a linear spring K = stiffness and KL = stiffness * free_length (V = 1/2 K l^2 -
/// KL l + const), a gas spring F = force (its force scale F0; the shape f(l) stays known).
/// Names: "XX1" ... "M8" (suffix = frame id), "IA2", "FV2", "FC2" (suffix = active coordinate
/// number, 1-based), "K_balancer", "KL_balancer", "F_hydro" (suffix = the spring's name).
struct ParameterSet {
  std::vector<std::string> names;
  Eigen::VectorXd values;
};
ParameterSet standard_parameters(const Model& model);

/// Number of standard parameters: 10 per body, 3 per drive, 2 per linear and 1 per gas spring.
int standard_parameter_count(const Model& model);

/// Number of parameters of one spring: 2 (linear: K, KL) or 1 (gas: F).
int spring_parameter_count(const Spring& spring);

/// Index in X of the first parameter of spring `index` (model.springs order).
int spring_parameter_offset(const Model& model, size_t index);

/// Khalil's preference order of the standard parameters (used for the greedy base choice): per
/// body in frame order XX XY XZ YZ ZZ MX MY, then YY MZ M (the ones Khalil & Bennis regroup into
/// the predecessor), drive parameters, spring parameters last (a spring parameter whose column
/// depends on the inertial ones, e.g. a zero-free-length spring acting like gravity, is the
/// dependent one).
std::vector<int> preference_order(const Model& model);

}  // namespace loopdyn
