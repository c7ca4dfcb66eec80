#pragma once
/// \file parameters.hpp
/// The standard parameter vector X of a model and Khalil's preference order of its entries.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// The standard parameter vector X of the model: 10 per body (payload merged into the body on
/// its frame) in model.bodies order, then IA, FV, FC per drive. Names: "XX1" ... "M8" (suffix =
/// frame id), "IA2", "FV2", "FC2" (suffix = active coordinate number, 1-based).
struct ParameterSet {
  std::vector<std::string> names;
  Eigen::VectorXd values;
};
ParameterSet standard_parameters(const Model& model);

/// Number of standard parameters: 10 per body, 3 per drive.
int standard_parameter_count(const Model& model);

/// Khalil's preference order of the standard parameters (used for the greedy base choice): per
/// body in frame order XX XY XZ YZ ZZ MX MY, then YY MZ M (the ones Khalil & Bennis regroup into
/// the predecessor), drive parameters last.
std::vector<int> preference_order(const Model& model);

}  // namespace loopdyn
