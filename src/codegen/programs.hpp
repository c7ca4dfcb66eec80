#pragma once
// The generated functions as straight-line programs: the feedforward (base or standard
// parameters, or a linear parametrization), the minimal regressor, M, c, g, the passive
// kinematics and the standard-to-base map, each traced through the closed-chain kinematics of a
// Tracer (tracer.hpp). Internal to code generation (src/codegen/).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/codegen/program.hpp"
#include "loopdyn/model/parameters.hpp"
#include "tracer.hpp"

namespace loopdyn::codegen::detail {

/// What the generator knows about the model and its base parameters.
struct Context {
  const Model& m;
  const BaseParameterSet& base;
  const std::vector<double>& xb_values;
  const ParameterSet& standard;
  std::string coord_list, passive_list, base_list;
  int payload_body = -1;               ///< index into m.bodies that takes the payload input (-1: none)
  std::vector<double> payload_values;  ///< its trace values
  int payload_frame = -1;
  /// With CodegenOptions::motor_torques: G^-T (n_active x n_active, motor_matrix), else empty.
  Eigen::MatrixXd motor_inverse_transpose{};
};

/// The standard parameter vector with the base parameters at their columns, 0 elsewhere.
struct SplitX {
  Vec bodies;                   ///< 10 per body
  std::vector<Sym> ia, fv, fc;  ///< per drive (0 when regrouped, or without a rotor inertia parameter)
  Vec springs;                  ///< the springs' parameters (K, KL per linear spring, F0 per gas spring)
};

class ProgramBuilder {
 public:
  ProgramBuilder(const Context& cx, const Tracer& tr) : cx(cx), tr(tr) {}

  /// The feedforward tau = Y_b xb; with `standard`, tau = Y x in all standard parameters (for
  /// comparing op counts with tools that do not reduce to the base parameters; counted, not
  /// emitted).
  Program feedforward(bool standard = false) const;

  /// The feedforward for a linear parametrization X = A theta (inputs q, qd, qdd, theta).
  Program feedforward_linear(const Eigen::MatrixXd& A, const std::vector<double>& theta_values) const;

  Program regressor() const;

  enum class Term { Mass, Coriolis, Gravity };
  /// M, c (with drive friction) or g of the closed chain.
  Program term(Term t) const;

  Program passive() const;

  Program base_parameters() const;

  /// payload[10] from mass[1], com[3] and box[3] (a uniform box, sides along the payload frame's
  /// axes, centred at com).
  Program payload_box() const;

 private:
  /// q, qd, qdd as the program's first inputs (trace values: the reference, nonzero rates).
  struct Trajectory {
    Vec q, qd, qdd;
  };

  Program start(std::shared_ptr<Graph>& g, const std::string& fn, const std::string& doc) const;
  std::string q_doc() const { return "active coordinates " + cx.coord_list + " (rad or m)"; }
  std::string xb_doc() const { return "base parameters (order of loopdyn base-params): " + cx.base_list; }
  Trajectory trajectory_inputs(Graph& g, Program& p) const;
  /// The springs' columns of the regressor on the active coordinates: per spring parameter (X
  /// order) n1 entries, dV/dl per unit parameter times dl/dq1 (along the W channels from w_first).
  std::vector<Vec> spring_columns(const Kinematics& k, size_t w_first) const;
  /// The springs' generalized forces W^T dV/dq with the parameters of X.
  Vec spring_forces(const Kinematics& k, size_t w_first, const SplitX& X) const;
  /// With a payload input: the input array payload[10], added to its body's entries of X.
  void add_payload(Graph& g, Program& p, SplitX& X) const;
  /// tau = W^T RNEA(X) + drive terms along the trajectory inputs: the feedforward's body.
  Program finish_feedforward(Program p, const std::shared_ptr<Graph>& g, const Trajectory& t, const SplitX& X) const;

  const Context& cx;
  const Tracer& tr;
};

}  // namespace loopdyn::codegen::detail
