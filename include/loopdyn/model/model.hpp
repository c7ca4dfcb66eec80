#pragma once
/// \file model.hpp
/// The robot model: frames in modified Denavit-Hartenberg notation (Khalil-Kleinfinger), the
/// bodies on them, the closed loops found from the `closes:` frames, and the consistent
/// reference configuration. Built once by `build_model` (build/build_model.hpp) and never changed
/// by an algorithm. Numeric only: the geometry's symbolic expressions (GiNaC) are kept apart, in
/// `SymbolicGeometry` (model/symbolic_geometry.hpp), so that this header needs no GiNaC.
///
/// Coordinates: the full vector q = [q1; q2] holds the active (minimal) coordinates q1 in frame
/// order, then the passive coordinates q2 in frame order. `Frame::coord` indexes into it.
/// Transform of frame j (seed eq. 2.3-2.4):
///   T(pred->j) = Rz(beta) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d),
///   revolute: theta := theta + q + offset; prismatic: d := d + q + offset.
/// loopdyn splits it as T = Pre * Motion(q) * Post with Motion = Rz(q) (revolute) or Tz(q)
/// (prismatic), so every algorithm sees the joint variable in one place.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "loopdyn/math/pose.hpp"
#include "loopdyn/model/errors.hpp"

namespace loopdyn {

enum class JointType { Revolute, Prismatic, Fixed };

/// A geometric quantity: its value and the expression as written (in the constants' names, as
/// the symbolic geometry prints it; "0" when not given). The expression itself is in
/// SymbolicGeometry::frames.
struct Param {
  double value = 0;
  std::string text = "0";
};

/// A named constant of the description (its symbol and expression: SymbolicGeometry::constants).
struct Constant {
  std::string name;
  double value = 0;
  SourceLoc loc;
  bool used = false;  ///< referenced by a frame parameter or another used constant
};

struct SymbolicGeometry;  // model/symbolic_geometry.hpp

struct Frame {
  int id = 0;
  int pred = -1;  ///< predecessor frame v(j); -1 only for the base frame 0
  JointType type = JointType::Fixed;
  bool active = false;
  std::string var;  ///< coordinate name (empty for fixed frames)
  Param offset, beta, b, alpha, a, theta, d;
  int closes = -1;         ///< for a virtual frame: the id of the frame it must coincide with
  int coord = -1;          ///< index into q = [q1; q2], -1 for fixed frames
  Pose<double> pre, post;  ///< T(pred->j) = pre * Motion(q) * post
  SourceLoc loc;
};

/// The 10 standard inertial parameters of one body about its frame origin, in Khalil's order
/// XX XY XZ YY YZ ZZ MX MY MZ M (seed eq. 2.27). Tensor entries: off-diagonals are
/// -integral(x y dm). Units kg m^2, kg m, kg.
/// A simplifying assumption a body may be given (`assume:` in the file, docs/format.md); applied
/// only by a comparison variant that names its kind (see model/assumptions.hpp).
struct Assumption {
  enum class Kind { ThinPlate, SlenderRod, PointMass, Symmetric, ComOnAxis, MasslessRod };
  Kind kind = Kind::Symmetric;
  Vec3<double> p1{0, 0, 0};  ///< thin plate: centre; slender rod: one end; point mass: position
  Vec3<double> p2{0, 0, 0};  ///< slender rod: the other end
  double a = 0, b = 0;       ///< thin plate: side lengths along the two in-plane axes
  int axis = 2;              ///< thin plate: normal; centre of mass on an axis: that axis (0 x, 1 y, 2 z)
  SourceLoc loc;
};

struct Body {
  int frame = 0;
  std::string name;
  std::array<double, 10> standard{};
  std::vector<Assumption> assumptions;  ///< declared (not applied) simplifications
  /// Bounds for the physically consistent identification (`bounds:` in the file): the mass range
  /// (kg) and per axis of the body frame a range of the centre of mass (m); none when not given.
  std::optional<std::array<double, 2>> mass_bounds;
  std::array<std::optional<std::array<double, 2>>, 3> com_bounds;
  SourceLoc loc;
};

/// A drive train: the motor of an active coordinate, possibly coupled to others (`drives:` in the
/// description, docs/format.md#drives). The motor angle is theta_k = sum_j G_kj (q1_j - zero_j): row k
/// of G has gear_ratio at the drive's own coordinate and the coupling ratios at the others. The
/// drive's joint-side speed is s_k = theta_dot_k / gear_ratio = speed . qd1 (speed = row k of G
/// divided by gear_ratio: 1 at its own coordinate, coupling / gear_ratio at the others); its rotor
/// inertia IA_k = gear_ratio^2 rotor_inertia and its friction FV_k, FC_k act on s_k:
///   tau1 += speed (IA_k speed . qdd1 + FV_k s_k + FC_k sign(s_k)).
/// Without coupling speed is the unit vector of the coordinate: tau_k += IA qdd_k + FV qd_k + FC sign(qd_k).
struct Drive {
  int coord = -1;         ///< the active coordinate the drive is named after (its own)
  double gear_ratio = 1;  ///< motor angle per joint angle of its own coordinate; the sign is the motor's direction
  /// further active coordinates the motor turns with: (coordinate, motor angle per joint angle)
  std::vector<std::pair<int, double>> coupling;
  double zero = 0;                ///< the own coordinate's value at motor angle 0 (the encoder zero)
  bool has_rotor_inertia = true;  ///< false: `rotor_inertia` left out, no rotor inertia parameter (friction only)
  double rotor_inertia = 0, viscous = 0, coulomb = 0;  ///< kg m^2 (motor side); joint side N m s/rad, N m
  double torque_constant = 0;                          ///< N m/A on the motor side; 0: not given
  std::vector<double> speed;                           ///< ds_k/dq1, n_active entries (set by build_model)
  SourceLoc loc;
};

/// A payload rigidly attached to a frame (merged into that frame's body for the dynamics).
struct Payload {
  int frame = 0;
  std::string name = "payload";
  std::array<double, 10> standard{};  ///< about the frame origin, in the frame's coordinates
  SourceLoc loc;
};

/// A spring between two points (weight compensation, issue 12): the force acts along the line
/// between `from` and `to`, of length l = |p_to - p_from| (base coordinates). Potential:
///   linear: V = 1/2 k (l - l0)^2 (k = stiffness, l0 = free_length);
///   gas (hydropneumatic, pushes the points apart):
///     F(l) = F0 f(l),  f(l) = (volume / (volume - area (reference_length - l)))^exponent,
///     so that F(reference_length) = F0 = force; V = -integral F dl (zero at reference_length).
/// The gas volume volume - area (reference_length - l) must stay positive.
struct SpringEnd {
  int frame = 0;                ///< 0: the base; else the frame the point is fixed in
  Vec3<double> point{0, 0, 0};  ///< in the frame's axes (m)
};

struct Spring {
  enum class Law { Linear, Gas };
  std::string name;  ///< an identifier: the parameters are K_name, KL_name (linear), F_name (gas)
  Law law = Law::Linear;
  SpringEnd from, to;
  double stiffness = 0, free_length = 0;                                       ///< linear: N/m, m
  double force = 0, reference_length = 0, area = 0, volume = 0, exponent = 1;  ///< gas: N, m, m^2, m^3, -
  double length_ref = 0;  ///< l at the model's reference configuration (set by build_model)
  SourceLoc loc;
};

enum class LoopClass { FourBar, Parallelogram, General };
enum class GrashofClass { NotApplicable, Grashof, ChangePoint, NonGrashof };

/// One element of a loop's closure cycle: a constant transform or the motion of one joint,
/// traversed forwards (+1: Motion(q)) or towards the root (-1: Motion(-q)).
struct CycleElement {
  bool is_joint = false;
  Pose<double> T;  ///< constant transform (when !is_joint)
  int frame = -1;  ///< joint frame (when is_joint)
  int dir = 1;
};

/// A pivot of a planar loop: where one or more loop joints meet, in the loop's ancestor frame.
struct Vertex {
  std::vector<int> frames;
  Vec3<double> position;  ///< at the reference configuration
};

/// How a loop's passive coordinates are obtained in explicit form.
struct ExplicitPlan {
  enum class Kind { None, CircleCircle, CircleLine, Parallelogram };
  Kind kind = Kind::None;
  std::string reason;               ///< why there is no explicit form (Kind::None)
  std::string warning;              ///< e.g. a reference (nearly) at a singular pose of the intersection
  std::array<int, 3> elem{};        ///< cycle indices of the three unknown joints U1, U2, U3
  int prismatic = -1;               ///< which of U1..U3 is prismatic (CircleLine), else -1
  int rotation = 1;                 ///< which of U1..U3 follows from the rotation closure
  int branch = 1;                   ///< sign of the intersection chosen at the reference
  Vec3<double> normal_f1{0, 0, 1};  ///< loop normal in the frame F1 before U1
  double branch_margin = 0;         ///< distance between the two intersection points at the reference
  // Parallelogram identities: q_u = c_u + sum_k S(u,k) q_k, S integer.
  std::vector<int> unknown_coords, known_coords;
  std::vector<std::vector<int>> S;
  std::vector<double> c;
};

struct Loop {
  int index = 0;
  int closing = 0;                  ///< the virtual frame with `closes:`
  int target = 0;                   ///< the frame it must coincide with
  int ancestor = 0;                 ///< nearest common predecessor of both
  std::vector<int> path_a, path_b;  ///< frames from the ancestor (exclusive) to closing / target
  std::vector<CycleElement> cycle;  ///< T_anc->closing * (T_anc->target)^-1 = I when closed
  std::vector<int> joint_frames;    ///< moving joints of the loop in cycle order
  bool planar = false;
  int n_eq = 6;                 ///< 3 (planar: h_tx, h_ty, h_r) or 6 (spatial)
  Vec3<double> normal, e1, e2;  ///< plane normal and in-plane basis, ancestor frame
  LoopClass cls = LoopClass::General;
  std::vector<Vertex> vertices;       ///< planar revolute loops: distinct pivots in cycle order
  std::vector<double> sides;          ///< |V1V2|, |V2V3|, ... (four-bars)
  double parallelogram_mismatch = 0;  ///< max | |opposite side| difference | (parallelograms)
  GrashofClass grashof = GrashofClass::NotApplicable;
  std::string grashof_detail;
  std::vector<int> solves;  ///< passive coordinates this loop determines (explicit order)
  ExplicitPlan plan;        ///< the explicit plan (a parallelogram's identities where it has them)
  /// A parallelogram solved by its identities (plan.kind == Parallelogram) can also be solved by
  /// circle intersection like any four-bar: that plan, computed once with the model (Kind::None
  /// with a reason when the intersection does not reproduce the reference). Unused otherwise.
  /// Chosen at run time by ExplicitOptions (kinematics/explicit_constraints.hpp).
  ExplicitPlan circle_plan;
};

struct Model {
  std::string name;
  std::string file;  ///< the description file, for messages
  Vec3<double> gravity{0, 0, -9.81};
  std::vector<Constant> constants;
  std::vector<Frame> frames;  ///< frames[j] has id j; frames[0] is the base
  std::vector<Body> bodies;
  std::vector<Drive> drives;  ///< in active-coordinate order (of their own coordinates)
  std::optional<Payload> payload;
  std::vector<Spring> springs;          ///< in file order
  std::vector<int> coord_frame;         ///< coordinate index -> frame id
  std::vector<std::string> coord_name;  ///< coordinate index -> name
  int n_active = 0, n_passive = 0;
  std::vector<double> q_ref;        ///< consistent reference, all coordinates (refined by Newton)
  std::vector<double> q_ref_given;  ///< passive values as written in the file
  std::vector<std::optional<std::array<double, 2>>> limits;  ///< per active coordinate
  std::vector<Loop> loops;
  std::vector<int> explicit_order;  ///< loops in an order solvable one after another
  bool has_explicit = false;        ///< every loop has an explicit form (with its `plan`)
  int n_constraint_eq = 0, constraint_rank = 0, passive_rank = 0;
  std::vector<std::string> warnings;  ///< with the loops' `plan` warnings (model_warnings for other plans)
  /// The geometry as expressions in the constants' symbols (shared, never changed).
  std::shared_ptr<const SymbolicGeometry> symbolic;

  int n() const { return n_active + n_passive; }
  /// Coordinate index of a name, or -1.
  int coord_index(const std::string& name) const;
  bool is_revolute(int coord) const { return frames[coord_frame[coord]].type == JointType::Revolute; }
};

}  // namespace loopdyn
