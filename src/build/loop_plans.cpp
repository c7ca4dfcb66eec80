// Build steps that classify the loops (four-bar, parallelogram, Grashof) and plan their
// explicit solution (parallelogram identities, circle intersection).

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "build_context.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"

namespace loopdyn::build_detail {

namespace {

/// Unknown state at the reference for comparing branches.
double plan_distance(const BuildContext& ctx, const Loop& L, const CoordState<double>& st) {
  double dmax = 0;
  for (int c : L.solves) {
    if (ctx.m.is_revolute(c)) {
      dmax = std::max(dmax, std::abs(st[c].c - std::cos(ctx.m.q_ref[c])));
      dmax = std::max(dmax, std::abs(st[c].s - std::sin(ctx.m.q_ref[c])));
    } else {
      dmax = std::max(dmax, std::abs(st[c].x - ctx.m.q_ref[c]));
    }
  }
  return dmax;
}

/// The identities of a parallelogram in its parallel mode (Kind::None when the loop is none).
ExplicitPlan parallelogram_plan(const BuildContext& ctx, const Loop& L, const std::vector<bool>& known) {
  if (L.cls != LoopClass::Parallelogram) return {};
  // parallel (not crossed) mode: opposite edge vectors cancel
  std::vector<Vec3<double>> E;
  for (size_t i = 0; i < 4; ++i) E.push_back(L.vertices[(i + 1) % 4].position - L.vertices[i].position);
  const double scale = *std::max_element(L.sides.begin(), L.sides.end());
  if (norm(E[0] + E[2]) > 1e-9 * scale || norm(E[1] + E[3]) > 1e-9 * scale) return {};
  // joint weights w_j = dir * (z_j . n): rotation of the joint about the loop normal
  const auto T0 = forward_kinematics(ctx.m, ctx.m.q_ref);
  const Pose<double> Tinv = T0[L.ancestor].inverse();
  std::map<int, double> w;
  for (const CycleElement& e : L.cycle)
    if (e.is_joint) w[e.frame] = e.dir * dot((Tinv * T0[e.frame]).R.col(2), L.normal);
  // rows: V2+V3, V3+V4, all (opposite links parallel, rotation closure)
  std::vector<std::set<int>> groups = {{1, 2}, {2, 3}, {0, 1, 2, 3}};
  std::vector<int> ucoords, kcoords;
  for (int j : L.joint_frames) (known[ctx.m.frames[j].coord] ? kcoords : ucoords).push_back(ctx.m.frames[j].coord);
  Eigen::Matrix3d Au = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd Ak = Eigen::MatrixXd::Zero(3, static_cast<Eigen::Index>(kcoords.size()));
  for (int r = 0; r < 3; ++r)
    for (int vi : groups[r])
      for (int j : L.vertices[vi].frames) {
        const int c = ctx.m.frames[j].coord;
        auto iu = std::find(ucoords.begin(), ucoords.end(), c);
        if (iu != ucoords.end()) Au(r, iu - ucoords.begin()) += w[j];
        else Ak(r, std::find(kcoords.begin(), kcoords.end(), c) - kcoords.begin()) += w[j];
      }
  if (std::abs(Au.determinant()) < 0.5) return {};
  const Eigen::MatrixXd Sm = -Au.inverse() * Ak;
  ExplicitPlan P;
  P.kind = ExplicitPlan::Kind::Parallelogram;
  P.unknown_coords = ucoords;
  P.known_coords = kcoords;
  for (int u = 0; u < 3; ++u) {
    std::vector<int> row;
    double cu = ctx.m.q_ref[ucoords[u]];
    for (size_t k = 0; k < kcoords.size(); ++k) {
      const double v = Sm(u, static_cast<Eigen::Index>(k));
      if (std::abs(v - std::round(v)) > 1e-9) return {};
      row.push_back(static_cast<int>(std::round(v)));
      cu -= row.back() * ctx.m.q_ref[kcoords[k]];
    }
    // rounding noise of the refined reference: snap to a nearby multiple of pi/2 (|error| < 1e-12)
    const double quarter = std::round(cu / (M_PI / 2));
    if (std::abs(cu - quarter * M_PI / 2) < 1e-12) cu = quarter * M_PI / 2;
    P.S.push_back(row);
    P.c.push_back(cu);
  }
  return P;
}

/// Circle (or circle-line) intersection of the loop's three unknown joints, on the branch that
/// reproduces the reference (Kind::None with the reason when there is none).
ExplicitPlan triangle_plan(const BuildContext& ctx, const Loop& L, const std::vector<bool>& known) {
  ExplicitPlan P;
  P.kind = ExplicitPlan::Kind::CircleCircle;
  int k = 0, prismatic = 0;
  for (size_t i = 0; i < L.cycle.size(); ++i) {
    const CycleElement& e = L.cycle[i];
    if (!e.is_joint || known[ctx.m.frames[e.frame].coord]) continue;
    if (ctx.m.frames[e.frame].type == JointType::Prismatic) {
      P.prismatic = k;
      ++prismatic;
    }
    P.elem[k++] = static_cast<int>(i);
  }
  if (prismatic > 1) {
    ExplicitPlan none;
    none.reason = "two unknown prismatic joints (only circle-circle and circle-line eliminations are implemented)";
    return none;
  }
  if (prismatic == 1) P.kind = ExplicitPlan::Kind::CircleLine;
  P.rotation = P.prismatic == 1 ? 2 : 1;
  // the loop normal in F1 (frame before U1)
  CoordState<double> st = state_from_coordinates(ctx.m, ctx.m.q_ref);
  const Pose<double> F1 = detail::cycle_product(ctx.m, L, st, 0, P.elem[0]);
  P.normal_f1 = F1.R.transpose() * L.normal;
  // branch: the one that reproduces the reference
  double dist[2];
  for (int b = 0; b < 2; ++b) {
    P.branch = b == 0 ? 1 : -1;
    CoordState<double> s2 = st;
    try {
      detail::solve_triangle(ctx.m, L, P, s2);
      dist[b] = plan_distance(ctx, L, s2);
    } catch (const NumericalError&) {
      dist[b] = 1e300;
    }
  }
  P.branch = dist[0] <= dist[1] ? 1 : -1;
  const double best = std::min(dist[0], dist[1]), other = std::max(dist[0], dist[1]);
  P.branch_margin = other;
  if (best > 1e-8) {
    ExplicitPlan none;
    none.reason = fmt::format("the circle intersection does not reproduce the reference (deviation {:.3g})", best);
    return none;
  }
  if (other < 1e-6)
    P.warning = fmt::format("loop {}: the reference is (nearly) a singular pose, both intersection branches coincide "
                            "there (distance {:.3g}); choose a reference away from it",
                            L.index + 1, other);
  return P;
}

/// The explicit solution at the reference reproduces the reference (a self-check of the plans).
void check_plans_at_reference(const Model& m, const ExplicitOptions& options) {
  const std::vector<double> q1(m.q_ref.begin(), m.q_ref.begin() + m.n_active);
  const auto st = solve_explicit(m, q1, ExplicitMode::DE, {}, options);
  for (int c = m.n_active; c < m.n(); ++c)
    LOOPDYN_ASSERT(
        std::abs(st[c].x - m.q_ref[c]) <= 1e-8,
        fmt::format("the explicit solution ({}) misses the reference at {}: {} vs {}",
                    options.parallelogram_identities ? "identities" : "circles", m.coord_name[c], st[c].x, m.q_ref[c]));
}

}  // namespace

void classify_loops(BuildContext& ctx) {
  const auto T0 = forward_kinematics(ctx.m, ctx.m.q_ref);
  for (Loop& L : ctx.m.loops) {
    if (!L.planar) continue;
    bool all_rev = true;
    for (int j : L.joint_frames) all_rev = all_rev && ctx.m.frames[j].type == JointType::Revolute;
    if (!all_rev) continue;
    const Pose<double> Tinv = T0[L.ancestor].inverse();
    std::vector<std::pair<int, Vec3<double>>> piv;
    for (int j : L.joint_frames) {
      Vec3<double> p = (Tinv * T0[j]).p;
      p = p - dot(p, L.normal) * L.normal;
      piv.push_back({j, p});
    }
    // group cyclically consecutive coincident pivots
    const size_t k = piv.size();
    size_t start = 0;
    for (size_t i = 0; i < k; ++i)
      if (norm(piv[i].second - piv[(i + k - 1) % k].second) > kPointTol) {
        start = i;
        break;
      }
    for (size_t r = 0; r < k; ++r) {
      const auto& pv = piv[(start + r) % k];
      if (!L.vertices.empty() && norm(L.vertices.back().position - pv.second) <= kPointTol)
        L.vertices.back().frames.push_back(pv.first);
      else L.vertices.push_back({{pv.first}, pv.second});
    }
    if (L.vertices.size() != 4) continue;
    L.cls = LoopClass::FourBar;
    std::vector<Vec3<double>> E;
    for (size_t i = 0; i < 4; ++i) {
      E.push_back(L.vertices[(i + 1) % 4].position - L.vertices[i].position);
      L.sides.push_back(norm(E.back()));
    }
    const double scale = *std::max_element(L.sides.begin(), L.sides.end());
    const double mis = std::max(std::abs(L.sides[0] - L.sides[2]), std::abs(L.sides[1] - L.sides[3]));
    if (mis <= 1e-9 * scale) {
      L.cls = LoopClass::Parallelogram;
      L.parallelogram_mismatch = mis;
    }
    std::vector<double> s = L.sides;
    std::sort(s.begin(), s.end());
    const double lhs = s[0] + s[3], rhs = s[1] + s[2];
    if (std::abs(lhs - rhs) <= 1e-9 * scale) {
      L.grashof = GrashofClass::ChangePoint;
      L.grashof_detail = "Grashof limit case (change point): l + s = p + q";
    } else if (lhs < rhs) {
      L.grashof = GrashofClass::Grashof;
      L.grashof_detail = "Grashof (l + s < p + q): the shortest link can turn fully";
    } else {
      L.grashof = GrashofClass::NonGrashof;
      L.grashof_detail = "non-Grashof (l + s > p + q): triple rocker, no link turns fully";
    }
  }
}

void plan_loops(BuildContext& ctx) {
  std::vector<bool> known(static_cast<size_t>(ctx.m.n()), false);
  for (int i = 0; i < ctx.m.n_active; ++i) known[i] = true;
  std::vector<bool> done(ctx.m.loops.size(), false);
  bool progress = true;
  while (progress) {
    progress = false;
    for (Loop& L : ctx.m.loops) {
      if (done[L.index]) continue;
      std::vector<int> unknown;
      for (int j : L.joint_frames)
        if (!known[ctx.m.frames[j].coord]) unknown.push_back(ctx.m.frames[j].coord);
      if (!L.planar || static_cast<int>(unknown.size()) != 3) continue;
      L.solves = unknown;
      // a parallelogram gets both plans: its identities and the circle intersection
      const ExplicitPlan identities = parallelogram_plan(ctx, L, known);
      if (identities.kind == ExplicitPlan::Kind::Parallelogram) {
        L.plan = identities;
        L.circle_plan = triangle_plan(ctx, L, known);
      } else {
        L.plan = triangle_plan(ctx, L, known);
        if (!L.plan.warning.empty()) ctx.m.warnings.push_back(L.plan.warning);
      }
      if (L.plan.kind == ExplicitPlan::Kind::None) continue;
      done[L.index] = true;
      ctx.m.explicit_order.push_back(L.index);
      for (int c : unknown) known[c] = true;
      progress = true;
    }
  }
  for (Loop& L : ctx.m.loops) {
    if (done[L.index] || !L.plan.reason.empty()) continue;
    int unknown = 0;
    for (int j : L.joint_frames) unknown += known[ctx.m.frames[j].coord] ? 0 : 1;
    if (!L.planar) L.plan.reason = "a spatial loop (joint axes not all parallel): no circle-intersection form";
    else
      L.plan.reason = fmt::format("{} unknown joints after the other loops are solved (an explicit elimination needs "
                                  "exactly 3)",
                                  unknown);
  }
  ctx.m.has_explicit = ctx.m.explicit_order.size() == ctx.m.loops.size();
  if (!ctx.m.has_explicit) {
    ctx.m.explicit_order.clear();
    return;
  }
  check_plans_at_reference(ctx.m, {});
  if (explicit_form_problem(ctx.m, {false}).empty()) check_plans_at_reference(ctx.m, {false});
}

}  // namespace loopdyn::build_detail
