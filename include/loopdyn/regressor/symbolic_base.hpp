#pragma once
/// \file symbolic_base.hpp
/// Symbolic base parameters: Khalil & Bennis regrouping (seed 2.6) with GiNaC, geometric
/// constants kept as symbols, completed to the numeric minimum.
///
/// Tree rules, applied from the end effector to the base (seed 2.6.2, 2.6.4): the part of body
/// j's parameters whose energy does not depend on its own joint moves to the predecessor i,
/// transported with the constant transform C = T(i -> j) at q_j = 0 (parallel-axis theorem):
///   revolute j:  J* = diag(YY, YY, 0), MS* = (0, 0, MZ), M* = M   (so XXR = XX - YY, and
///                YY, MZ, M of j vanish);
///   prismatic j: J* = J (the rotational inertia only; MS and M stay);
///   fixed j:     everything (a rigid attachment).
/// Moved onto the base, a part has constant energy and is eliminated. Parameters whose
/// regressor column is zero (constant energy coefficient, e.g. MX1 for a vertical first axis)
/// are eliminated too. The closed loops add dependencies the tree rules cannot see; they are
/// found from the stacked regressor and regrouped with numeric coefficients, reported as such,
/// so that the result always has the numeric minimum size and reproduces the torques.

#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "loopdyn/regressor/base_parameters.hpp"

namespace loopdyn {

struct BaseParameter {
  std::string name;      ///< e.g. "ZZR1" (R: regrouped), "MX2"
  GiNaC::ex expression;  ///< in the standard parameters XX1 ... and the geometric constants
  double value = 0;      ///< with the file's inertial data
  int position = 0;      ///< the standard parameter (regressor column) it stands at
  bool numeric = false;  ///< carries numeric (loop) coefficients
};

struct BaseParameterSet {
  int standard = 0;                       ///< p
  int after_tree_rules = 0;               ///< parameters left by the symbolic tree rules (nonzero expression)
  int loop_rule_eliminations = 0;         ///< parameters removed by the closed-loop (cut-joint) rules
  int after_elimination = 0;              ///< ... and with a nonzero regressor column
  int base = 0;                           ///< final count (= numeric rank when the methods agree)
  NumericBase numeric;                    ///< the independent numeric result (Gautier)
  std::vector<BaseParameter> parameters;  ///< the order of X_b everywhere (codegen, identification)
  std::vector<GiNaC::symbol> symbols;     ///< the standard parameters' symbols used in the expressions
  bool agree = false;                     ///< symbolic count == numeric rank and both reproduce Y X
  double torque_check = 0;                ///< max relative |Y_b X_b - Y X| at fresh random states and parameters
  std::vector<std::string> notes;
};

/// Symbolic base parameters of the model for a gravity case (the numeric side stacks the
/// regressor with the parallelogram plans of `options`).
BaseParameterSet symbolic_base_parameters(const Model& model, GravityCase gravity = GravityCase::File,
                                          std::uint64_t seed = 1, const ExplicitOptions& options = {});

/// The symbols of the standard parameters ("XX1" ... "M8", drive "IA2" ...), in X order.
std::vector<GiNaC::symbol> standard_parameter_symbols(const Model& model);

/// The expression as text, term by term in the order of the standard parameters (stable output):
/// "ZZ3 - DC*MX3".
std::string expression_text(const BaseParameterSet& b, const BaseParameter& p);

/// X_b from standard parameter values X (evaluates the expressions; geometry from the model).
Eigen::VectorXd base_values(const Model& model, const BaseParameterSet& b, const Eigen::VectorXd& X);

/// Y_b = Y(:, positions).
Eigen::MatrixXd base_regressor(const BaseParameterSet& b, const Eigen::MatrixXd& Y);

/// The coefficients of the expressions at the model's geometry: X_b = B X (B: base x p).
/// Throws std::logic_error if an expression is not linear in the standard parameters.
Eigen::MatrixXd base_coefficients(const Model& model, const BaseParameterSet& b);

}  // namespace loopdyn
