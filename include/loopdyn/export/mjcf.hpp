#pragma once
/// \file mjcf.hpp
/// A MuJoCo model (MJCF XML, MuJoCo 2.2) of a loopdyn model: the same mechanical system, for
/// simulation and as an independent check of loopdyn's kinematics and dynamics (docs/mujoco.md).
/// Text only: this library does not link MuJoCo (tests/export/mjcf_test.cpp loads the text with it).
///
/// What maps to what:
/// - Every moving frame j becomes a body whose frame is frame j (so MuJoCo's xpos/xmat of that body
///   is loopdyn's T_0_j), with a hinge (revolute) or slide (prismatic) joint named after the
///   coordinate. The body sits at the reference configuration (its pos/quat is T(pred -> j) at
///   Model::q_ref) and the joint's `ref` is q_ref, so MuJoCo's qpos equals loopdyn's coordinate
///   and qpos0 is the closed reference. Fixed frames with mass become bodies without a joint; fixed
///   frames without mass are folded into their parent (a site). Every frame j has a site "frame<j>"
///   with its pose (also the folded ones, see below).
/// - Inertia: the standard parameters of the frame's body (payload merged, as in
///   standard_parameters) as mass, centre of mass and principal axes of the inertia about it
///   (Eigen's SelfAdjointEigenSolver on the tensor scaled by its largest entry):
///   `<inertial pos quat mass diaginertia>`.
/// - Loops: a cut joint that is a passive revolute joint of a massless leaf frame (the target of a
///   `closes:`, or the predecessor of the closing frame) is folded: its coordinate has no MuJoCo
///   joint, and the loop becomes `connect` constraints at points of that joint's axis: one for a
///   planar loop (the axis is normal to the plane, the out-of-plane row is redundant), two (at 0 and
///   1 m along the axis) for a spatial loop. This is exact. Any other loop becomes a `weld` of the
///   closing frame to its target with the exact relative pose (`relpose`).
/// - Drives: armature = gear_ratio^2 rotor_inertia, damping = viscous, frictionloss = coulomb on
///   the active joint (MuJoCo's frictionloss is a soft dry-friction constraint, loopdyn's Coulomb
///   term FC sign(qd); they agree only away from qd = 0). Actuators: a `motor` per active
///   coordinate, gear 1, unlimited, in q1's order, so ctrl = loopdyn's tau1.
/// - Linear springs: a spatial tendon between two sites, stiffness and springlength = free_length.
///   Gas springs have no exact MJCF form: they are left out, with a warning naming them.
/// - Joint ranges from Model::limits (active coordinates; passive ones unlimited), gravity from
///   Model::gravity, keyframe 0 "reference" = q_ref.

#include <array>
#include <string>
#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Simulation settings written into the model (<option>, the equality constraints' softness) and
/// the bounds MuJoCo's compiler needs.
struct MjcfOptions {
  double timestep = 2e-4;          ///< s
  std::string integrator = "RK4";  ///< "Euler", "RK4" or "implicit"
  /// Softness of the loop constraints (MuJoCo solref: time constant s, damping ratio; and solimp:
  /// dmin, dmax, width, midpoint, power). The default is as stiff as MuJoCo 2.2's safety clamp allows
  /// (time constant 2 * timestep; docs/mujoco.md measures it).
  std::array<double, 2> solref{4e-4, 1.0};
  std::array<double, 5> solimp{0.9999, 0.9999, 0.001, 0.5, 2};
  /// MuJoCo refuses a moving body with a principal moment of inertia below 1e-15: smaller moments
  /// (point masses, rods) are raised to this (kg m^2), and a warning names the body.
  double inertia_floor = 1e-10;
  /// A moving body that carries no mass (and none through bodies welded to it) and cannot be folded
  /// gets this mass (kg) at its origin, with inertia_floor; a warning names it.
  double massless_mass = 1e-9;
  /// Comment lines written first in the file (e.g. who generated it; "--" is written as "- -").
  std::vector<std::string> header;
  /// Visual capsules between the frame origins (no collision, no mass).
  bool visual = true;
};

/// How one loop is closed in the MuJoCo model.
struct MjcfLoop {
  enum class Kind { ConnectAtTarget, ConnectAtClosing, Weld };
  int loop = 0;  ///< index into Model::loops
  Kind kind = Kind::Weld;
  int folded_coord = -1;  ///< the coordinate whose joint was folded (connect), else -1
  int connects = 0;       ///< number of connect constraints (1 planar, 2 spatial), 0 for a weld
  std::vector<std::string> equality_names;
};

/// The exported model with its maps.
struct MjcfModel {
  std::string xml;
  /// MuJoCo qpos (= qvel, one dof per joint) index -> loopdyn coordinate index (into q = [q1; q2]).
  std::vector<int> qpos_coord;
  /// loopdyn coordinate -> MuJoCo qpos index, -1 for a folded coordinate.
  std::vector<int> coord_qpos;
  /// Frame id -> the name of the MuJoCo body whose frame it is ("" for a frame that is a site only).
  std::vector<std::string> frame_body;
  /// Frame id -> the site with its pose ("frame<j>"; "" for the base frame 0).
  std::vector<std::string> frame_site;
  std::vector<MjcfLoop> loops;
  /// Approximations and omissions (gas springs left out, raised inertias, massless bodies).
  std::vector<std::string> warnings;
};

/// The deepest nesting of bodies MuJoCo 2.2.2 reads (below the world): its XML reader (tinyxml2)
/// refuses elements nested 100 deep ("Element nesting is too deep"); with <mujoco> and
/// <worldbody> around them, 96 nested bodies load and 97 do not (measured with mj_loadXML).
inline constexpr int kMjcfMaxBodyDepth = 96;

/// Writes the MuJoCo model of `model`. Throws InputError `FILE[:LINE:COL]: error: ...` when a
/// body's inertia cannot be given to MuJoCo (a mass of 0 with non-zero first moments or inertia,
/// or principal moments that violate the triangle inequality beyond rounding), naming the body,
/// and when the bodies would nest deeper than kMjcfMaxBodyDepth (a serial chain of more than 96
/// moving frames), before any text is written. The principal moments come from the inertia about
/// the centre of mass formed without an avoidable cancellation and decomposed in a scaled form; a
/// body whose centre-of-mass shift m |c|^2 dwarfs its own inertia by 1e16 has lost that inertia
/// in its standard parameters: a warning says so.
MjcfModel export_mjcf(const Model& model, const MjcfOptions& options = {});

}  // namespace loopdyn
