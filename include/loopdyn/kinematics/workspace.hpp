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

}  // namespace loopdyn
