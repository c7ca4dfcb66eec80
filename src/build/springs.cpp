// Build steps for the springs: the frames they name, and their length and gas volume at the
// reference configuration and at the poses of the limits.

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "build_context.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/spring_geometry.hpp"
#include "loopdyn/kinematics/workspace.hpp"
#include "loopdyn/model/spring_law.hpp"

namespace loopdyn::build_detail {

void read_springs(BuildContext& ctx) {
  const int last = static_cast<int>(ctx.m.frames.size()) - 1;
  for (const auto& spec : ctx.d.springs) {
    const Spring& s = spec.spring;
    for (const auto& [end, loc, key] :
         {std::tuple{s.from, spec.from_frame_loc, "from"}, std::tuple{s.to, spec.to_frame_loc, "to"}})
      if (end.frame < 0 || end.frame > last)
        ctx.fail(loc, fmt::format("spring '{}': {}.frame {} does not exist (frames are 0..{}, 0 the base)", s.name, key,
                                  end.frame, last));
    ctx.m.springs.push_back(s);
  }
}

namespace {

/// The gas volume at length l, or the error naming the pose.
void check_gas_volume(const BuildContext& ctx, const Spring& s, double l, const std::string& pose,
                      const char* more = "") {
  if (s.law != Spring::Law::Gas) return;
  const double u = gas_volume(s, l);
  if (!(u > 0))
    ctx.fail(s.loc, fmt::format("gas spring '{}' has no gas volume left at {}: its length there is {:.6g} m and "
                                "volume - area*(reference_length - l) = {:.6g} m^3 <= 0 (it reaches 0 at l = {:.6g} "
                                "m); increase 'volume' or decrease 'area' or 'reference_length'{}",
                                s.name, pose, l, u, s.reference_length - s.volume / s.area, more));
}

}  // namespace

void check_springs(BuildContext& ctx) {
  if (ctx.m.springs.empty()) return;
  const auto T0 = forward_kinematics(ctx.m, ctx.m.q_ref);
  for (Spring& s : ctx.m.springs) {
    const Vec3<double> d = spring_point(s.to, T0) - spring_point(s.from, T0);
    s.length_ref = norm(d);
    if (!(s.length_ref > 1e-9))
      ctx.fail(s.loc, fmt::format("spring '{}': its two points coincide at the reference (length {:.3g} m); a spring "
                                  "needs two distinct points (check from/to)",
                                  s.name, s.length_ref));
    check_gas_volume(ctx, s, s.length_ref, "the reference");
  }
  // the poses of the limits (one active coordinate at a limit, the others at the reference),
  // where the loops close on the reference branch; poses that do not close are left out
  const std::vector<double> q1_ref(ctx.m.q_ref.begin(), ctx.m.q_ref.begin() + ctx.m.n_active);
  for (int i = 0; i < ctx.m.n_active; ++i) {
    if (!ctx.m.limits[static_cast<size_t>(i)]) continue;
    for (int side = 0; side < 2; ++side) {
      std::vector<double> q1 = q1_ref;
      q1[static_cast<size_t>(i)] = (*ctx.m.limits[static_cast<size_t>(i)])[static_cast<size_t>(side)];
      std::vector<double> q;
      try {
        q = ctx.m.loops.empty() ? ctx.m.q_ref : assemble(ctx.m, q1);
        if (ctx.m.loops.empty()) q[static_cast<size_t>(i)] = q1[static_cast<size_t>(i)];
      } catch (const NumericalError&) {
        continue;
      }
      const auto T = forward_kinematics(ctx.m, q);
      for (const Spring& s : ctx.m.springs) {
        const double l = norm(spring_point(s.to, T) - spring_point(s.from, T));
        const std::string pose =
            fmt::format("the {} limit {} = {:.6g} (others at the reference)", side == 0 ? "lower" : "upper",
                        ctx.m.coord_name[static_cast<size_t>(i)], q1[static_cast<size_t>(i)]);
        if (!(l > 1e-9))
          ctx.fail(s.loc, fmt::format("spring '{}': its two points coincide at {}; a spring needs two distinct points",
                                      s.name, pose));
        check_gas_volume(ctx, s, l, pose);
      }
    }
  }
}

void check_springs_in_limits(BuildContext& ctx) {
  const auto gas = std::find_if(ctx.m.springs.begin(), ctx.m.springs.end(),
                                [](const Spring& s) { return s.law == Spring::Law::Gas; });
  if (gas == ctx.m.springs.end()) return;
  // the poses of the limits box (corners, edges, interior grid), where the loops close on the
  // reference branch (explicit solution; else continuation from the reference); others are left out.
  // Per gas spring the pose of least gas volume, named when nothing is left there.
  struct Worst {
    double volume = HUGE_VAL, length = 0;
    std::string where;
  };
  std::vector<Worst> worst(ctx.m.springs.size());
  for (const LimitsBoxPose& pose : limits_box_poses(ctx.m)) {
    std::vector<double> q;
    try {
      if (ctx.m.loops.empty()) {
        q = ctx.m.q_ref;
        std::copy(pose.q1.begin(), pose.q1.end(), q.begin());
      } else {
        q = ctx.m.has_explicit ? explicit_solution(ctx.m, pose.q1, ExplicitMode::TE).q : assemble(ctx.m, pose.q1);
      }
    } catch (const NumericalError&) {
      continue;
    }
    const auto T = forward_kinematics(ctx.m, q);
    for (size_t k = 0; k < ctx.m.springs.size(); ++k) {
      const Spring& s = ctx.m.springs[k];
      if (s.law != Spring::Law::Gas) continue;
      const double l = norm(spring_point(s.to, T) - spring_point(s.from, T)), u = gas_volume(s, l);
      if (u < worst[k].volume) worst[k] = {u, l, pose.where};
    }
  }
  for (size_t k = 0; k < ctx.m.springs.size(); ++k)
    if (!worst[k].where.empty())
      check_gas_volume(ctx, ctx.m.springs[k], worst[k].length,
                       worst[k].where + ", the least gas volume of the poses "
                                        "sampled within the limits",
                       ", or narrow the limits (the spring runs out of stroke within them)");
}

}  // namespace loopdyn::build_detail
