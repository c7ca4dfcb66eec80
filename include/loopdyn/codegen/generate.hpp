#pragma once
/// \file generate.hpp
/// Code generation for the minimal-parameter model: the closed-chain algorithms of loopdyn,
/// traced on the symbolic scalar (expr.hpp), as straight-line programs (program.hpp).
///
/// The programs run the same templated code as the numeric library: the explicit loop
/// solution (detail::solve_triangle, detail::solve_parallelogram), forward kinematics and the
/// implicit residual on Jet2<Sym> (rates), and the RNEA / tree regressor on Sym, projected with
/// W = dq/dq1. The base parameters enter the RNEA directly: with X = (xb at the base columns,
/// 0 elsewhere), Y X = Y_b xb, so the feedforward never forms Y_b.
///
/// Per loop, the passive positions, rates and W come from one of
///   identities: a parallelogram's affine identities (rates are integer combinations);
///   circles:    circle intersection, rates by exact jets of it (theta' = c s' - s c');
///   implicit:   positions as above, rates from h(q) = 0: J_u qd_u = -J_k qd_k and
///               J_u qdd_u = -(J_k qdd_k + Jdot qd), J_u inverted by its adjugate.
/// By default, for each generated function, the formulation with the fewest additions and
/// multiplications is used (the base-parameter map has no kinematics): every combination is
/// traced when there are at most CodegenOptions::exhaustive_limit of them, else a local search
/// changes one loop's formulation at a time (from the cheapest uniform one for the feedforward,
/// from the feedforward's for the other functions) while that lowers the cost, so the number of
/// traces grows linearly with the number of loops. The feedforward counts of all uniform variants
/// are kept.

#include <string>
#include <vector>

#include "loopdyn/codegen/program.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::codegen {

enum class LoopMethod { Identities, Circles, Implicit };

/// "identities", "circles", "implicit".
const char* loop_method_name(LoopMethod m);

struct CodegenOptions {
  /// Formulation per loop (model.loops order); empty: the cheapest feedforward.
  std::vector<LoopMethod> loops;
  /// The base parameters to use (from symbolic_base_parameters of the same model, file
  /// gravity); computed when null.
  const BaseParameterSet* base = nullptr;
  /// Trace every combination of the loops' formulations when there are at most this many (27:
  /// three loops with three formulations each), else search locally, loop by loop.
  int exhaustive_limit = 27;
  /// The payload as a run-time input: the feedforward, mass, coriolis and gravity functions take
  /// payload[10], the standard parameters XX XY XZ YY YZ ZZ MX MY MZ M of the load about the
  /// origin of `payload_frame`, in its axes, added to that frame's body; xb then describes the
  /// robot without the file's `payload:` (base parameters of that model; `base`, when given,
  /// must be of it). A program "payload_box" forms the 10 values from mass, centre of mass and
  /// box sides.
  bool payload_input = false;
  int payload_frame = -1;  ///< -1: the file's payload frame, else the frame of the last active coordinate
  /// The feedforward outputs motor torques tau_m = G^-T tau (n_active, in the order of the drives'
  /// coordinates; G = motor_matrix, dynamics/drive_train.hpp) instead of the joint forces tau, for
  /// drives that take a motor torque feedforward. Needs a drive on every active coordinate
  /// (has_motor_side); InputError otherwise.
  bool motor_torques = false;
};

/// Operation counts of one formulation.
struct Variant {
  std::string name;  ///< "identities", "circles", "implicit", or "mixed"
  std::vector<LoopMethod> loops;
  OpCount feedforward, regressor;
  OpCount feedforward_standard;  ///< the feedforward in all standard parameters (not reduced)
};

struct GeneratedCode {
  /// feedforward, regressor, mass, coriolis, gravity, passive, base_parameters (in this order),
  /// and payload_box with a payload input. A robot without loops has no passive coordinates and
  /// no passive function (its outputs would be empty arrays).
  std::vector<Program> programs;
  std::vector<LoopMethod> loops;                       ///< the formulation of the feedforward
  std::vector<std::vector<LoopMethod>> program_loops;  ///< the formulation of each program
  std::vector<Variant> variants;                       ///< uniform formulations (those available) and the one used
  BaseParameterSet base;                               ///< the base parameters (xb order = base.parameters)
  std::vector<double> base_values;                     ///< xb with the file's inertial data (without its payload
                                                       ///< when the payload is an input)
  int payload_frame = -1;                              ///< the payload input's frame (-1: no payload input)
  OpCount feedforward_without_payload;                 ///< the feedforward's cost without the payload input
  int combinations = 0;                                ///< formulations traced to choose the cheapest feedforward

  const Program& program(const std::string& function) const;
};

/// Generates the programs of `model` (a parallelogram's identities or its circle plan per the
/// formulation). Throws InputError when a loop has no explicit solution of its positions, or when
/// the payload frame does not exist.
GeneratedCode generate_code(const Model& model, const CodegenOptions& options = {});

/// The feedforward tau = Y(q, qd, qdd) A theta for a linear parametrization X = A theta of the
/// standard parameters (a simplified model, model/assumptions.hpp; inputs q, qd, qdd, theta),
/// in the cheapest loop formulation unless options.loops fixes one. `theta` gives the trace values.
Program generate_linear_feedforward(const Model& model, const Eigen::MatrixXd& A, const std::vector<double>& theta,
                                    const CodegenOptions& options = {});

/// The model as the payload input sees it: without the file's payload, with a body (zero
/// parameters) on `frame` when none sits there, so that frame's 10 columns exist.
Model without_payload(const Model& model, int frame);

/// The payload frame of CodegenOptions: `payload_frame`, or the file's payload frame, or the frame
/// of the last active coordinate. Throws InputError for a frame that cannot carry a payload
/// (payload_frame_problem).
int payload_input_frame(const Model& model, const CodegenOptions& options);

/// The frames that can carry a payload: those that move (frames 1..n that are not fixed to the
/// base through fixed frames only), in id order.
std::vector<int> payload_carriers(const Model& model);

/// Why `frame` cannot carry a payload ("" when it can): "the payload frame F is the base ...", "...
/// does not exist ...", "... is fixed to the base ..."; the message lists payload_carriers with
/// their bodies' names.
std::string payload_frame_problem(const Model& model, int frame);

}  // namespace loopdyn::codegen
