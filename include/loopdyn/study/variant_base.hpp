#pragma once
/// \file variant_base.hpp
/// The base parameters of a simplified model (a variant of loopdyn compare: assumptions that
/// give X = A theta, assumptions/assumptions.hpp): the numeric base of the reduced regressor Y A,
/// chosen in the parametrization's preference order, with the file's values. The same set backs
/// `loopdyn base-params --variant`, `loopdyn codegen --variant` and the compare study, so they
/// agree by construction.
///
/// With W the regressor stacked at random states within the limits (loopdyn base-params), the
/// columns of W A split into base and dependent ones, W A_dep = W A_base K, and
///   theta_b = theta(base) + K theta(dependent),   tau = Y A(:, base) theta_b.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/assumptions/assumptions.hpp"
#include "loopdyn/regressor/base_parameters.hpp"

namespace loopdyn::study {

struct VariantBase {
  ModelVariant variant;
  ParameterMap map;                      ///< X = A theta
  NumericBase numeric;                   ///< of W A (base and dependent: theta columns)
  std::vector<std::string> names;        ///< of theta_b: "ZZR2" for a regrouped entry, "M6" for a body's mass
  std::vector<std::string> expressions;  ///< theta_b as a combination of theta, e.g. "ZZ2 + 0.25*M3"
  Eigen::MatrixXd A_base;                ///< A(:, base): X = A_base theta_b reproduces the torques
  Eigen::VectorXd values;                ///< theta_b of the file's data (map.theta reduced)
  int rank_symbolic = 0;                 ///< rank of the symbolic regrouping composed with A (check)
};

/// The base of variant `spec` ("full", "massless-rods", "thin-plates+symmetric", ...; see
/// parse_variant). `W` is the stacked regressor of the model (stacked_regressor with the file's
/// gravity) and `B` the symbolic base coefficients (base_coefficients of the file's gravity);
/// each is computed when empty. Throws InputError for an unknown or inapplicable variant.
VariantBase variant_base(const Model& model, const std::string& spec, const Eigen::MatrixXd& W = {},
                         const Eigen::MatrixXd& B = {});

}  // namespace loopdyn::study
