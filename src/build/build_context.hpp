#pragma once
// The state of one build_model run, shared by its steps (src/build/*.cpp): the description, the
// model under construction and the geometric tolerances. Internal to the build area.

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "loopdyn/build/build_model.hpp"
#include "loopdyn/math/pose.hpp"

namespace loopdyn::build_detail {

constexpr double kParallelTol = 1e-12;  // axes parallel "exactly" (rad)
constexpr double kNearParallel = 1e-4;  // axes parallel within this but not exactly: warn
constexpr double kPointTol = 1e-9;      // coincident pivots (m)

struct BuildContext {
  const Description& d;
  Model m;
  /// A length that suggests another unit (warn_units): every later error names it, since such a
  /// length is the likely cause of a loop that cannot close or a singular pose.
  std::string unit_hint;

  /// Throws InputError "FILE:LINE:COL: error: msg".
  [[noreturn]] void fail(SourceLoc loc, const std::string& msg) const;
};

inline Pose<double> rz(double a) {
  Pose<double> t;
  t.R = rot_z(std::cos(a), std::sin(a));
  return t;
}
inline Pose<double> rx(double a) {
  Pose<double> t;
  t.R = rot_x(std::cos(a), std::sin(a));
  return t;
}
inline Pose<double> tz(double d) { return trans_z(d); }
inline Pose<double> tx(double a) {
  Pose<double> t;
  t.p.x = a;
  return t;
}
inline double norm(const Vec3<double>& v) { return std::sqrt(dot(v, v)); }
inline Vec3<double> unit(const Vec3<double>& v) { return (1.0 / norm(v)) * v; }

// Topology (topology.cpp), in build order.
void read_frames(BuildContext& ctx);     ///< frames, coordinates (active first), transforms
void read_bodies(BuildContext& ctx);     ///< bodies (one per frame), physical plausibility warnings
void read_drives(BuildContext& ctx);     ///< payload and drives
void warn_units(BuildContext& ctx);      ///< lengths above 100 m or below 1e-6 m (another unit?)
void find_loops(BuildContext& ctx);      ///< loops from the `closes:` frames, closure cycles
void read_reference(BuildContext& ctx);  ///< the reference configuration as written
void read_limits(BuildContext& ctx);     ///< limits of the active coordinates
void read_springs(BuildContext& ctx);    ///< springs: the frames they name (springs.cpp)

// Springs at the reference and at the limits' poses: distinct points, gas volume left (springs.cpp).
void check_springs(BuildContext& ctx);
// Gas springs at the poses of the limits box (kinematics/workspace.hpp: corners, edges, interior
// grid), after the loop plans (springs.cpp): gas volume left everywhere within the limits.
void check_springs_in_limits(BuildContext& ctx);

// The reference configuration (reference.cpp).
void refine_reference(BuildContext& ctx);           ///< planarity, Newton refinement, closure check
void check_mobility(BuildContext& ctx);             ///< rank of J2 at the reference
void warn_nearly_parallel_axes(BuildContext& ctx);  ///< axes parallel within 1e-4 but not exactly

// Loop classes and explicit plans (loop_plans.cpp).
void classify_loops(BuildContext& ctx);  ///< four-bar, parallelogram, Grashof class
void plan_loops(BuildContext& ctx);      ///< explicit plans in a solvable order

}  // namespace loopdyn::build_detail
