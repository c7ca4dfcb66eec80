#pragma once
/// \file workspace.hpp
/// Where the loops close within the limits: for each active coordinate with limits, swept over
/// them with the other active coordinates at the reference, the sub-intervals where every loop
/// closes (by the explicit solution). A double rocker whose limits reach past its dead points, or
/// a loop that cannot close at one end of a range, shows here with the reachable interval.

#include <array>
#include <string>
#include <vector>

#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn {

struct CoordinateWorkspace {
  int coord = 0;                                ///< active coordinate index
  double lo = 0, hi = 0;                        ///< its limits
  std::vector<std::array<double, 2>> closable;  ///< the sub-intervals of [lo, hi] where all loops close
  std::string loop;  ///< the loop that cannot close elsewhere, e.g. "loop 1 (frame 14 closes frame 11)"
  bool complete() const { return closable.size() == 1 && closable[0][0] == lo && closable[0][1] == hi; }
};

/// The workspace of each active coordinate with limits (in coordinate order; none without an
/// explicit form under `options` or without loops). `samples` grid points per range; the ends of
/// the closable intervals are refined by bisection to 1e-12 of the range. Intervals narrower than
/// the grid step can be missed (the grid is the resolution).
std::vector<CoordinateWorkspace> limits_workspace(const Model& model, const ExplicitOptions& options = {},
                                                  int samples = 2001);

/// One warning per coordinate whose limits reach outside a loop's workspace, with the reachable
/// interval(s), e.g. "the limits [-0.785, 0.262] of q2 reach outside the workspace of loop 1
/// (frame 14 closes frame 11): it closes only for q2 in [-0.55873, 0.262] (the other active
/// coordinates at the reference)".
std::vector<std::string> workspace_warnings(const Model& model, const ExplicitOptions& options = {});

/// A pose of the box spanned by the active coordinates' limits, and where it lies in the box.
struct LimitsBoxPose {
  std::vector<double> q1;  ///< the active coordinates (those without limits at the reference)
  /// "phi = 3.14159 (upper limit), q2 = 0.2 (lower limit): a corner of the limits box" (also "on an
  /// edge of", "inside"; with one coordinate "phi = 0.5 (between its limits)"); coordinates at the
  /// reference are left out of the list
  std::string where;
};

/// The poses at which the limits box is sampled: every combination of m levels per coordinate with
/// limits (its limits and m - 2 points between, m = max(2, floor(max_poses^(1/k))) for k limited
/// coordinates), so the corners, points on every edge and an interior grid: 1024 levels for one
/// coordinate, 32 x 32 for two, 5^4 for four, the corners alone from 7 coordinates on (the first
/// max_poses of them from 11 on). Coordinates without limits stay at the reference. Deterministic,
/// in lexicographic order of the levels.
std::vector<LimitsBoxPose> limits_box_poses(const Model& model, int max_poses = 1024);

/// One warning per loop that does not close at some poses of limits_box_poses (explicit solution;
/// none without an explicit form, without loops or with fewer than two coordinates with limits,
/// where workspace_warnings' sweeps cover the box), naming how many of the poses fail and the
/// first of them with where it lies, e.g. "the limits box reaches outside the workspace of loop 1
/// (frame 6 closes frame 5): it does not close at 96 of 1024 sampled poses (corners, edges and an
/// interior grid), the first th1 = 3.14159 (upper limit), th2 = 0 (lower limit): a corner of the
/// limits box; a motion through such poses (...) fails there: narrow the limits".
std::vector<std::string> box_workspace_warnings(const Model& model, const ExplicitOptions& options = {});

/// A warning when the limits include a singular pose of a loop (sigma_min / sigma_max of J2 below
/// kSingularWarning where the loops close: a dead point or a parallelogram's change point inside
/// the limits, which load passes and invdyn then fails at): each limited coordinate swept over
/// `samples` points with the others at the reference, and the limits box of limits_box_poses; the
/// minimum of the measure refined around the sampled local minima by golden section, coordinate
/// by coordinate, to 1e-13 of the range. The warning names the loop, the measure and the pose, e.g.
/// "the limits include a singular pose of loop 1 (frame 5 closes frame 4): sigma_min / sigma_max
/// of J2 falls to 3.1e-14 at phi = 0 (...)". None without loops or an explicit form under `options`.
/// Singular poses narrower than the grid between two samples that both look regular can be missed.
std::vector<std::string> singular_pose_warnings(const Model& model, const ExplicitOptions& options = {},
                                                int samples = 257);

}  // namespace loopdyn
