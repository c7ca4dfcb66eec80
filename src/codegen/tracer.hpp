#pragma once
// The closed-chain kinematics traced on the symbolic scalar: the loops' passive positions, rates
// and W = dq/dq1 by one formulation per loop (identities, circle intersection, implicit). Internal
// to code generation (src/codegen/).

#include <vector>

#include "loopdyn/codegen/expr.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/math/jet.hpp"

namespace loopdyn::codegen::detail {

using J = Jet2<Sym>;
using Vec = std::vector<Sym>;

/// A direction of differentiation through the loops: d1, d2 per coordinate (time derivatives
/// along a trajectory, or d1 = column k of W with d2 = 0).
struct Channel {
  Vec d1, d2;
};

/// The closed-chain kinematics, traced.
struct Kinematics {
  CoordState<Sym> st;  ///< positions ((c, s) of revolute coordinates)
  Vec angle;           ///< coordinate values (passive angles: see passive_angle)
  std::vector<Channel> channels;
};

class Tracer {
 public:
  Tracer(const Model& m, std::vector<LoopMethod> methods) : m_(m), methods_(std::move(methods)) {}

  /// Solves the loops for the positions and for each channel (d1, d2 of the active
  /// coordinates given; the passive ones are filled in).
  Kinematics kinematics(const Vec& q1, std::vector<Channel> channels) const;

  /// Jets of the coordinates (d1, d2 of the channel), all or those marked in `only`.
  CoordState<J> jet_state(const CoordState<Sym>& st, const Channel& c, const std::vector<bool>& only = {}) const;

 private:
  /// The angle of a passive revolute joint solved by intersection, within pi of its reference
  /// value: q_ref + atan2(sin(q - q_ref), cos(q - q_ref)).
  Sym passive_angle(int coord, const JointValue<Sym>& v) const;

  void identity_rates(const ExplicitPlan& P, Channel& c) const;

  void circle_rates(const Loop& loop, const ExplicitPlan& plan, const CoordState<Sym>& st, Channel& c) const;

  /// h of one loop on jets of the coordinates it depends on.
  std::vector<J> residual(const Loop& loop, const CoordState<Sym>& st, const Channel& c) const;

  void implicit_rates(const Loop& loop, const CoordState<Sym>& st, Channel& c) const;

  const Model& m_;
  std::vector<LoopMethod> methods_;
};

}  // namespace loopdyn::codegen::detail
