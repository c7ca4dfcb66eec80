#pragma once
/// \file parametrization.hpp
/// What identification estimates, and its regressor: tau1 = Phi(q, qd, qdd) theta.
///
/// theta = (the model's base parameters, then the friction terms of every active coordinate).
/// The base parameters are those of symbolic_base_parameters (file gravity), in the order of
/// `loopdyn base-params` and of the generated feedforward's xb, except that the drives' viscous and
/// Coulomb coefficients (FVk, FCk of a `drives:` entry) are left out: friction is identified for
/// every active coordinate k (1-based) as FVk s_k (viscous), FCk sign(s_k) (Coulomb) and FOk (a
/// constant offset), whichever are asked for, whether or not the file declares drives; s_k = qd_k, or
/// the joint-side speed of the coordinate's drive when that drive is coupled (friction_direction). The rotor
/// inertias IAk of declared drives stay among the base parameters (where the regrouping kept them).
/// The columns of Phi are the base regressor's (Y_b = Y(:, position)) and the friction columns.

#include <limits>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn {

struct BaseParameterSet;  // regressor/symbolic_base.hpp

/// The friction terms identified per active coordinate.
struct FrictionTerms {
  bool viscous = true;  ///< FVk qd_k
  bool coulomb = true;  ///< FCk sign(qd_k)
  bool offset = false;  ///< FOk (a constant torque: gravity compensation error, sensor offset)
  int count() const { return (viscous ? 1 : 0) + (coulomb ? 1 : 0) + (offset ? 1 : 0); }
};

struct IdentifiedParameters {
  std::vector<std::string> names;  ///< base parameters (kept), then FV1 FC1 FO1 FV2 ... (the terms asked for)
  std::vector<int> base;           ///< per kept base parameter: its index in BaseParameterSet::parameters
  std::vector<int> position;       ///< per kept base parameter: its standard column (the regressor's)
  int friction_begin = 0;          ///< index in names of the first friction term (= base.size())
  FrictionTerms friction;
  /// Per parameter: its value from the description (base parameters: BaseParameter::value;
  /// friction: the drive's viscous / coulomb coefficient, offset 0), NaN where the file has none
  /// (friction of a coordinate without a drive).
  std::vector<double> file_values;
  int size() const { return static_cast<int>(names.size()); }
};

/// The parametrization of `model` with its base parameters `base` (symbolic_base_parameters of the
/// same model, file gravity). Throws InputError naming the description file when theta would be
/// empty (no base parameters, e.g. a robot without bodies, drives, payload or springs, and no
/// friction terms); with friction terms alone theta is the friction terms.
IdentifiedParameters identified_parameters(const Model& model, const BaseParameterSet& base,
                                           const FrictionTerms& friction);

/// Phi at one closed state (n1 x theta): tau1 = Phi theta. qd1, qdd1: n1 entries (checked).
Eigen::MatrixXd identification_regressor(const Model& model, const IdentifiedParameters& p, const ClosedState& s,
                                         std::span<const double> qd1, std::span<const double> qdd1);

/// Phi from the standard regressor Y (regressor(), dynamics/closed_chain.hpp) at the same state.
Eigen::MatrixXd identification_columns(const Model& model, const IdentifiedParameters& p, const Eigen::MatrixXd& Y,
                                       std::span<const double> qd1);

/// The friction columns alone (n1 x friction terms), as in identification_regressor. The viscous and
/// Coulomb terms of coordinate k act along its drive's speed (friction_direction): FVk s_k, FCk sign(s_k)
/// with s_k = direction . qd1 (a coupled drive's friction acts on the sum of the joint speeds it turns
/// with), the offset FOk on coordinate k alone.
Eigen::MatrixXd friction_regressor(const Model& model, const FrictionTerms& friction, std::span<const double> qd1);

/// The direction of coordinate k's friction over the active coordinates: its drive's speed (Drive::speed,
/// 1 at k and the coupling ratios / gear ratio at the coordinates it is coupled to), else the unit vector e_k.
Eigen::VectorXd friction_direction(const Model& model, int k);

/// The base parameters of the generated feedforward (xb, BaseParameterSet order) from identified
/// values theta: the kept base parameters take their values, a drive's FVk / FCk the identified
/// friction of that coordinate (its file value when that term was not identified). The offsets
/// FOk have no place in xb (the generated feedforward has no offset term).
std::vector<double> feedforward_base_values(const Model& model, const BaseParameterSet& base,
                                            const IdentifiedParameters& p, const Eigen::VectorXd& theta);

}  // namespace loopdyn
