#include "loopdyn/kinematics/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <regex>

#include <fmt/format.h>

#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/model/errors.hpp"

namespace loopdyn {

namespace {

/// Whether every loop closes at q1 (explicit solution); `why` gets the failure's loop.
bool closes(const Model& model, std::vector<double>& q1, const ExplicitOptions& options, std::string* why) {
  try {
    const ExplicitSolution s = explicit_solution(model, q1, ExplicitMode::TE, options);
    for (double x : s.q)
      if (!std::isfinite(x)) return false;
    return true;
  } catch (const NumericalError& e) {
    if (why && why->empty()) {
      static const std::regex loop(R"(loop \d+ \(frame \d+ closes frame \d+\))");
      std::smatch m;
      const std::string text = e.what();
      if (std::regex_search(text, m, loop)) *why = m.str();
    }
    return false;
  }
}

/// s(q) (sigma_min / sigma_max of J2) at the active values q1 where every loop closes (explicit
/// solution), else nothing; `loop` gets the most singular loop.
std::optional<double> closed_measure(const Model& model, const std::vector<double>& q1, const ExplicitOptions& options,
                                     std::string* loop = nullptr) {
  try {
    const ExplicitSolution s = explicit_solution(model, q1, ExplicitMode::TE, options);
    for (double x : s.q)
      if (!std::isfinite(x)) return std::nullopt;
    if (loop) *loop = most_singular_loop(model, s.q);
    return singularity_measure(model, s.q);
  } catch (const NumericalError&) {
    return std::nullopt;
  }
}

/// The smallest s along coordinate c of q1 in [a, b] (golden section to 1e-13 of `range`; where a
/// loop does not close counts as not singular), the pose in q1.
double golden_minimum(const Model& model, std::vector<double>& q1, int c, double a, double b, double range,
                      const ExplicitOptions& options) {
  const auto f = [&](double x) {
    q1[static_cast<size_t>(c)] = x;
    return closed_measure(model, q1, options).value_or(std::numeric_limits<double>::infinity());
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int k = 0; k < 200 && b - a > 1e-13 * range; ++k) {
    if (f1 <= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  const double x = f1 <= f2 ? x1 : x2;
  const double v = f(x);
  return v;
}

}  // namespace

std::vector<CoordinateWorkspace> limits_workspace(const Model& model, const ExplicitOptions& options, int samples) {
  std::vector<CoordinateWorkspace> out;
  if (model.loops.empty() || !explicit_form_problem(model, options).empty()) return out;
  samples = std::max(samples, 3);
  const std::vector<double> ref(model.q_ref.begin(), model.q_ref.begin() + model.n_active);
  for (int c = 0; c < model.n_active; ++c) {
    const auto& lim = model.limits[static_cast<size_t>(c)];
    if (!lim) continue;
    CoordinateWorkspace w;
    w.coord = c;
    w.lo = (*lim)[0];
    w.hi = (*lim)[1];
    std::vector<double> q1 = ref;
    const auto at = [&](double x, std::string* why) {
      q1[static_cast<size_t>(c)] = x;
      return closes(model, q1, options, why);
    };
    // the boundary between a closable a and a non-closable b
    const auto edge = [&](double a, double b) {
      for (int k = 0; k < 80 && std::abs(b - a) > 1e-12 * std::max(1.0, w.hi - w.lo); ++k) {
        const double mid = 0.5 * (a + b);
        (at(mid, nullptr) ? a : b) = mid;
      }
      return a;
    };
    const double step = (w.hi - w.lo) / (samples - 1);
    double prev_x = w.lo;
    bool prev = at(w.lo, &w.loop);
    double start = w.lo;
    for (int k = 1; k < samples; ++k) {
      const double x = k == samples - 1 ? w.hi : w.lo + step * k;
      const bool now = at(x, &w.loop);
      if (now && !prev) start = edge(x, prev_x);
      if (!now && prev) w.closable.push_back({start, edge(prev_x, x)});
      prev = now;
      prev_x = x;
    }
    if (prev) w.closable.push_back({start, w.hi});
    out.push_back(w);
  }
  return out;
}

std::vector<std::string> workspace_warnings(const Model& model, const ExplicitOptions& options) {
  std::vector<std::string> out;
  for (const CoordinateWorkspace& w : limits_workspace(model, options)) {
    if (w.complete()) continue;
    const std::string& name = model.coord_name[static_cast<size_t>(w.coord)];
    const std::string where = w.loop.empty() ? "a loop" : w.loop;
    if (w.closable.empty()) {
      out.push_back(fmt::format("the limits [{:.6g}, {:.6g}] of {} lie outside the workspace of {}: it closes nowhere "
                                "in them (the other active coordinates at the reference)",
                                w.lo, w.hi, name, where));
      continue;
    }
    std::string ranges;
    for (const auto& r : w.closable)
      ranges += fmt::format("{}[{:.6g}, {:.6g}]", ranges.empty() ? "" : " and ", r[0], r[1]);
    out.push_back(fmt::format("the limits [{:.6g}, {:.6g}] of {} reach outside the workspace of {}: it closes only for "
                              "{} in {} (the other active coordinates at the reference); narrow the limits",
                              w.lo, w.hi, name, where, name, ranges));
  }
  return out;
}

std::vector<LimitsBoxPose> limits_box_poses(const Model& model, int max_poses) {
  const std::vector<double> ref(model.q_ref.begin(), model.q_ref.begin() + model.n_active);
  std::vector<int> limited;
  for (int c = 0; c < model.n_active; ++c)
    if (model.limits[static_cast<size_t>(c)]) limited.push_back(c);
  const auto k = static_cast<int>(limited.size());
  if (k == 0) return {{ref, "the reference (no coordinate has limits)"}};
  max_poses = std::max(max_poses, 2);
  int m = std::max(2, static_cast<int>(std::floor(std::pow(static_cast<double>(max_poses), 1.0 / k) + 1e-9)));
  std::vector<LimitsBoxPose> out;
  std::vector<int> level(static_cast<size_t>(k), 0);
  while (static_cast<int>(out.size()) < max_poses) {
    LimitsBoxPose p;
    p.q1 = ref;
    std::string list;
    int inside = 0;
    for (int i = 0; i < k; ++i) {
      const int c = limited[static_cast<size_t>(i)];
      const auto& lim = *model.limits[static_cast<size_t>(c)];
      const int l = level[static_cast<size_t>(i)];
      const double x = l == 0 ? lim[0] : (l == m - 1 ? lim[1] : lim[0] + (lim[1] - lim[0]) * l / (m - 1));
      p.q1[static_cast<size_t>(c)] = x;
      inside += (l != 0 && l != m - 1) ? 1 : 0;
      list += fmt::format("{}{} = {:.6g}{}", list.empty() ? "" : ", ", model.coord_name[static_cast<size_t>(c)], x,
                          l == 0 ? " (lower limit)" : (l == m - 1 ? " (upper limit)" : ""));
    }
    if (k == 1) p.where = list + (inside == 0 ? "" : " (between its limits)");
    else
      p.where = list + (inside == 0 ? ": a corner of the limits box"
                                    : (inside == 1 ? ": on an edge of the limits box" : ": inside the limits box"));
    out.push_back(std::move(p));
    int i = k - 1;  // the next combination (lexicographic)
    while (i >= 0 && ++level[static_cast<size_t>(i)] == m) level[static_cast<size_t>(i--)] = 0;
    if (i < 0) break;
  }
  return out;
}

std::vector<std::string> box_workspace_warnings(const Model& model, const ExplicitOptions& options) {
  std::vector<std::string> out;
  if (model.loops.empty() || !explicit_form_problem(model, options).empty()) return out;
  int limited = 0;
  for (const auto& l : model.limits) limited += l ? 1 : 0;
  if (limited < 2) return out;
  const std::vector<LimitsBoxPose> poses = limits_box_poses(model);
  int failed = 0;
  std::string first, loop;
  for (const LimitsBoxPose& p : poses) {
    std::vector<double> q1 = p.q1;
    std::string why;
    if (closes(model, q1, options, &why)) continue;
    if (failed++ == 0) {
      first = p.where;
      loop = why.empty() ? "a loop" : why;
    }
  }
  if (failed > 0)
    out.push_back(fmt::format("the limits box reaches outside the workspace of {}: it does not close at {} of {} "
                              "sampled poses (corners, edges and an interior grid), the first {}; a motion through "
                              "such poses (a trajectory of compare or excite, a recording) fails there: narrow the "
                              "limits",
                              loop, failed, poses.size(), first));
  return out;
}

std::vector<std::string> singular_pose_warnings(const Model& model, const ExplicitOptions& options, int samples) {
  std::vector<std::string> out;
  if (model.loops.empty() || !explicit_form_problem(model, options).empty()) return out;
  samples = std::max(samples, 3);
  // the poses sampled: the limits box (corners, edges, an interior grid), and along each limited
  // coordinate a finer sweep; around the least singular-looking sample of each, the minimum of s
  // refined coordinate by coordinate (golden section between the neighbouring grid points)
  struct Start {
    std::vector<double> q1;
    std::vector<double> step;  ///< per active coordinate: the grid step around the sample (0: fixed)
  };
  std::vector<Start> starts;
  const std::vector<double> ref(model.q_ref.begin(), model.q_ref.begin() + model.n_active);
  for (int c = 0; c < model.n_active; ++c) {
    const auto& lim = model.limits[static_cast<size_t>(c)];
    if (!lim) continue;
    const double lo = (*lim)[0], hi = (*lim)[1], h = (hi - lo) / (samples - 1);
    std::vector<double> q1 = ref;
    std::vector<double> s(static_cast<size_t>(samples), std::numeric_limits<double>::infinity());
    for (int k = 0; k < samples; ++k) {
      q1[static_cast<size_t>(c)] = k == samples - 1 ? hi : lo + h * k;
      s[static_cast<size_t>(k)] = closed_measure(model, q1, options).value_or(s[static_cast<size_t>(k)]);
    }
    std::vector<std::pair<double, int>> minima;  // the sweep's local minima (a plateau is none)
    for (int k = 0; k < samples; ++k) {
      const auto at = [&](int j) { return s[static_cast<size_t>(std::clamp(j, 0, samples - 1))]; };
      const double here = at(k), left = at(k - 1), right = at(k + 1);
      if (std::isfinite(here) && here <= left && here <= right && (here < left || here < right))
        minima.emplace_back(here, k);
    }
    std::sort(minima.begin(), minima.end());
    if (minima.size() > 4) minima.resize(4);  // the 4 deepest
    for (const auto& [value, k] : minima) {
      Start st{ref, std::vector<double>(static_cast<size_t>(model.n_active), 0.0)};
      st.q1[static_cast<size_t>(c)] = k == samples - 1 ? hi : lo + h * k;
      st.step[static_cast<size_t>(c)] = h;
      starts.push_back(std::move(st));
    }
  }
  int limited = 0;
  for (const auto& l : model.limits) limited += l ? 1 : 0;
  if (limited >= 2) {
    const std::vector<LimitsBoxPose> poses = limits_box_poses(model);
    const LimitsBoxPose* best = nullptr;
    double low = std::numeric_limits<double>::infinity();
    for (const LimitsBoxPose& p : poses)
      if (const auto s = closed_measure(model, p.q1, options); s && *s < low) {
        low = *s;
        best = &p;
      }
    if (best) {
      const int m = std::max(2, static_cast<int>(std::floor(std::pow(1024.0, 1.0 / limited) + 1e-9)));
      Start st{best->q1, std::vector<double>(static_cast<size_t>(model.n_active), 0.0)};
      for (int c = 0; c < model.n_active; ++c)
        if (const auto& lim = model.limits[static_cast<size_t>(c)])
          st.step[static_cast<size_t>(c)] = ((*lim)[1] - (*lim)[0]) / (m - 1);
      starts.push_back(std::move(st));
    }
  }
  // refined: the most singular pose over all starts
  double worst = std::numeric_limits<double>::infinity();
  std::vector<double> pose;
  for (Start& st : starts) {
    double s = std::numeric_limits<double>::infinity();
    // rounds over the coordinates until a round gains less than 1 % (at most 12: a narrow valley
    // across the coordinates' directions converges slowly, a singular pose fast)
    for (int round = 0, gained = 1; round < 12 && gained; ++round) {
      const double before = s;
      for (int c = 0; c < model.n_active; ++c) {
        const double h = st.step[static_cast<size_t>(c)];
        if (h <= 0) continue;
        const auto& lim = *model.limits[static_cast<size_t>(c)];
        const double x = st.q1[static_cast<size_t>(c)];
        std::vector<double> q1 = st.q1;
        const double v =
            golden_minimum(model, q1, c, std::max(lim[0], x - h), std::min(lim[1], x + h), lim[1] - lim[0], options);
        if (v <= s) {
          s = v;
          st.q1 = q1;
        }
      }
      gained = std::isinf(before) || s < 0.99 * before ? 1 : 0;
    }
    if (s < worst) {
      worst = s;
      pose = st.q1;
    }
  }
  if (!(worst < kSingularWarning)) return out;
  std::string loop, where;
  (void)closed_measure(model, pose, options, &loop);
  for (int c = 0; c < model.n_active; ++c) {
    const auto& lim = model.limits[static_cast<size_t>(c)];
    if (!lim) continue;
    // a refined 1e-15 shown as the 0 it is (the refinement's resolution is 1e-13 of the range)
    const double x = pose[static_cast<size_t>(c)];
    where += fmt::format("{}{} = {:.6g}", where.empty() ? "" : ", ", model.coord_name[static_cast<size_t>(c)],
                         std::abs(x) < 1e-12 * ((*lim)[1] - (*lim)[0]) ? 0.0 : x);
  }
  out.push_back(fmt::format(
      "the limits include a singular pose of {}: sigma_min / sigma_max of J2 falls to {:.2g} at {}{} (links collinear: "
      "a dead point or a parallelogram's change point, where the assembly modes meet); invdyn, simulate and the "
      "generated code fail at it and amplify the passive rates near it, and a motion through it may change the "
      "assembly mode: narrow the limits to keep clear of it",
      loop, worst, where, limited < model.n_active ? " (the other active coordinates at the reference)" : ""));
  return out;
}

}  // namespace loopdyn
