// Build steps at the reference configuration: loop planarity, Newton refinement of the
// reference, mobility and nearly parallel axes.

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "build_context.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn::build_detail {

namespace {

/// Plane detection from the joint axes (structural: constant over the loop's motion).
void planarity(const BuildContext& ctx, Loop& L, const std::vector<Pose<double>>& T0) {
  const Pose<double> Tinv = T0[L.ancestor].inverse();
  Vec3<double> n{0, 0, 0};
  bool have = false;
  for (int j : L.joint_frames)
    if (ctx.m.frames[j].type == JointType::Revolute) {
      n = (Tinv * T0[j]).R.col(2);
      have = true;
      break;
    }
  bool planar = have;
  for (int j : L.joint_frames) {
    const Vec3<double> z = (Tinv * T0[j]).R.col(2);
    if (ctx.m.frames[j].type == JointType::Revolute) {
      const double ang = std::asin(std::min(1.0, norm(cross(z, n))));
      if (ang > kParallelTol) planar = false;
    } else if (have && std::abs(dot(z, n)) > kParallelTol) {
      planar = false;
    }
  }
  if (planar) {
    // the closure frames must agree in their out-of-plane pose (constant for a planar loop)
    const Pose<double> Ta = Tinv * T0[L.closing], Tb = Tinv * T0[L.target];
    const double off = std::abs(dot(Ta.p - Tb.p, n));
    const Vec3<double> na = Ta.R.transpose() * n, nb = Tb.R.transpose() * n;
    const double tilt = norm(na - nb);
    if (off > kPointTol || tilt > 1e-9)
      ctx.fail(
          ctx.m.frames[L.closing].loc,
          fmt::format("loop {} (frame {} closes frame {}) can never close: all its joints move in one plane, but the "
                      "two frames are {:.6g} m apart across that plane and tilted by {:.3g} rad out of it; check "
                      "b, d and alpha along the loop",
                      L.index + 1, L.closing, L.target, off, tilt));
  }
  L.planar = planar;
  L.n_eq = planar ? 3 : 6;
  if (planar) {
    L.normal = unit(n);
    Vec3<double> t = std::abs(L.normal.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
    t = t - dot(t, L.normal) * L.normal;
    L.e1 = unit(t);
    L.e2 = cross(L.normal, L.e1);
  }
}

int matrix_rank(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& sv = svd.singularValues();
  const double tol = 1e-9 * std::max(1.0, sv(0));
  return static_cast<int>((sv.array() > tol).count());
}

/// Over-actuation by counting, before Newton tries to close the loops: a loop whose independent
/// closure equations outnumber its passive joints cannot close for general active values, whatever the
/// pose (Newton would only report a residual). Checked per loop, then for all loops together.
void check_actuation(const BuildContext& ctx) {
  const Model& m = ctx.m;
  const Eigen::MatrixXd J = constraint_jacobian(m, m.q_ref);
  int row = 0;
  for (const Loop& L : m.loops) {
    const int rank = matrix_rank(J.middleRows(row, L.n_eq));
    row += L.n_eq;
    std::vector<std::string> active, passive;
    int last_active = 0;
    for (int j : L.joint_frames) {
      const Frame& f = m.frames[j];
      (f.active ? active : passive).push_back(f.var);
      if (f.active) last_active = j;
    }
    if (static_cast<int>(passive.size()) >= rank) continue;
    const int dof = static_cast<int>(L.joint_frames.size()) - rank;
    auto names = [](const std::vector<std::string>& v) {
      std::string s;
      for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
      return s.empty() ? std::string("none") : s;
    };
    ctx.fail(ctx.d.frames[last_active - 1].active_loc,
             fmt::format("loop {} (frame {} closes frame {}) is over-actuated: its {} joints and {} independent "
                         "closure equations leave it {}, but {} of its joints are active ({}) and its {} passive "
                         "joints ({}) cannot satisfy {} equations; make all but {} of {} 'active: false'",
                         L.index + 1, L.closing, L.target, L.joint_frames.size(), rank,
                         counted(dof, "degree of freedom", "degrees of freedom"), active.size(), names(active),
                         passive.size(), names(passive), rank, dof, names(active)));
  }
  const int rank = matrix_rank(J);
  if (m.n_passive < rank)
    ctx.fail(ctx.d.reference_loc,
             fmt::format("the mechanism is over-actuated: its loops have {} independent closure equations but only {} "
                         "passive coordinates to satisfy them; make {} more joint{} of the loops passive",
                         rank, m.n_passive, rank - m.n_passive, rank - m.n_passive == 1 ? "" : "s"));
}

/// Why the given passive values must be near the closed ones, and what the proposal is.
constexpr const char* kModeNote =
    "the given values select the assembly mode and must lie within 0.01 of the closed configuration";

/// q with every revolute passive coordinate moved by whole turns to the value nearest `guess`.
std::vector<double> nearest_turn(const Model& m, std::vector<double> q, const std::vector<double>& guess) {
  constexpr double kTurn = 6.283185307179586;
  for (int c = m.n_active; c < m.n(); ++c)
    if (m.is_revolute(c)) q[c] -= kTurn * std::round((q[c] - guess[c]) / kTurn);
  return q;
}

double passive_distance(const Model& m, const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (int c = m.n_active; c < m.n(); ++c) d = std::max(d, std::abs(a[c] - b[c]));
  return d;
}

/// The closed configuration at the active values q1 nearest the passive values of `guess`, when
/// Newton from `guess` itself fails: Newton from deterministic starts spread around it, more
/// widely until one closes (0.1 to pi rad, 0.1 to 3 times the value's size or 0.1 m for a
/// prismatic coordinate), the nearest of the solutions of the first spread that has any, each
/// revolute value by whole turns nearest the guess. Nothing when none closes.
std::optional<std::vector<double>> nearest_closed(const Model& m, const std::vector<double>& q1,
                                                  const std::vector<double>& guess) {
  std::mt19937_64 rng(1);
  auto uniform = [&rng] { return 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0; };
  for (const double spread : {0.1, 0.3, 1.0, 3.14159}) {
    std::optional<std::vector<double>> best;
    for (int k = 0; k < 64; ++k) {
      std::vector<double> start = guess;
      for (int c = m.n_active; c < m.n(); ++c)
        start[c] += spread * uniform() * (m.is_revolute(c) ? 1.0 : std::max(0.1, std::abs(guess[c])));
      try {
        const std::vector<double> q = nearest_turn(m, newton_passive(m, q1, start), guess);
        if (!best || passive_distance(m, q, guess) < passive_distance(m, *best, guess)) best = q;
      } catch (const NumericalError&) {
      }
    }
    if (best) return best;
  }
  return std::nullopt;
}

/// "rho = 2.09994 (given 2.3)" for each passive coordinate more than `tol` from the reference's value.
std::string deviations(const Model& m, const std::vector<double>& q, double tol) {
  std::string s;
  for (int c = m.n_active; c < m.n(); ++c)
    if (std::abs(q[c] - m.q_ref[c]) > tol)
      s += fmt::format("{}{} = {:.6g} (given {:.6g})", s.empty() ? "" : ", ", m.coord_name[c], q[c], m.q_ref[c]);
  return s;
}

/// The closed reference in the description's syntax, ready to paste over `reference:`.
std::string reference_text(const Model& m, const std::vector<double>& q) {
  std::string active, passive;
  for (int c = 0; c < m.n_active; ++c) active += fmt::format("{}{:.17g}", c ? ", " : "", q[c]);
  for (int c = m.n_active; c < m.n(); ++c)
    passive += fmt::format("{}{}: {:.12g}", c > m.n_active ? ", " : "", m.coord_name[c], q[c]);
  return fmt::format("reference: {{q: [{}], passive: {{{}}}}}", active, passive);
}

}  // namespace

void refine_reference(BuildContext& ctx) {
  const auto T0 = forward_kinematics(ctx.m, ctx.m.q_ref);
  ctx.m.n_constraint_eq = 0;
  for (Loop& L : ctx.m.loops) {
    planarity(ctx, L, T0);
    ctx.m.n_constraint_eq += L.n_eq;
  }
  if (ctx.m.loops.empty()) return;
  check_actuation(ctx);
  const std::vector<double> q1(ctx.m.q_ref.begin(), ctx.m.q_ref.begin() + ctx.m.n_active);
  std::vector<double> q;
  try {
    q = newton_passive(ctx.m, q1, ctx.m.q_ref);
  } catch (const NumericalError& e) {
    // the given values are too far for Newton: the closed configuration nearest them, if any, to paste
    const std::optional<std::vector<double>> near = nearest_closed(ctx.m, q1, ctx.m.q_ref);
    ctx.fail(
        ctx.d.reference_loc,
        fmt::format(
            "the reference is not consistent: starting from its passive values, {}{}", std::string(e.what()).substr(7),
            near ? fmt::format("; the loops close nearest the given values at {} ({}); to paste over the reference: {}",
                               deviations(ctx.m, *near, 0), kModeNote, reference_text(ctx.m, *near))
                 : std::string()));
  }
  if (const std::string far = deviations(ctx.m, q, 0.01); !far.empty()) {
    // the proposal: of the closed configuration Newton reached and those around the given values,
    // the nearest (the assembly mode the given values meant)
    std::vector<double> proposal = nearest_turn(ctx.m, q, ctx.m.q_ref);
    if (const auto near = nearest_closed(ctx.m, q1, ctx.m.q_ref);
        near && passive_distance(ctx.m, *near, ctx.m.q_ref) < passive_distance(ctx.m, proposal, ctx.m.q_ref))
      proposal = *near;
    const std::string off = deviations(ctx.m, proposal, 0.01);
    if (off.empty()) {
      q = proposal;  // Newton had left the assembly mode the given values are near
    } else {
      ctx.fail(
          ctx.d.reference_loc,
          fmt::format("the reference is not consistent: the loops close with {}, more than 0.01 from the given "
                      "value{} ({}); the closed reference nearest the given values, all passive values at once, to "
                      "paste over the reference: {}",
                      off, off.find(',') == std::string::npos ? "" : "s", kModeNote, reference_text(ctx.m, proposal)));
    }
  }
  ctx.m.q_ref = q;
  const auto T = forward_kinematics(ctx.m, q);
  for (const Loop& L : ctx.m.loops) {
    const double err = loop_closure_error(ctx.m, L, T);
    if (err > 1e-9)
      ctx.fail(ctx.d.reference_loc,
               fmt::format("loop {} (frame {} closes frame {}) does not close at the reference: 6-D "
                           "closure error {:.3g} after solving its constraints",
                           L.index + 1, L.closing, L.target, err));
  }
}

void check_mobility(BuildContext& ctx) {
  if (ctx.m.loops.empty()) return;
  const Eigen::MatrixXd J = constraint_jacobian(ctx.m, ctx.m.q_ref);
  ctx.m.constraint_rank = matrix_rank(J);
  ctx.m.passive_rank = matrix_rank(J.rightCols(ctx.m.n_passive));
  if (ctx.m.passive_rank < ctx.m.n_passive)
    ctx.fail(
        ctx.d.reference_loc,
        fmt::format("mobility check failed: the {} independent loop-closure equations determine only {} of the {} "
                    "passive coordinates at the reference (rank J2 = {}); the mechanism has more degrees of freedom "
                    "than active coordinates (or the reference is a singular pose): make a joint active or close "
                    "another loop",
                    ctx.m.constraint_rank, ctx.m.passive_rank, ctx.m.n_passive, ctx.m.passive_rank));
  // The reference selects every loop's assembly mode, so it must be clearly away from a singular pose:
  // the same measure as everywhere (kinematics/implicit_constraints.hpp), with a wider band than
  // the commands' 1e-6 (about 1e-12 rad from a dead point): 1e-4, about 1e-8 rad.
  const double s = singularity_measure(ctx.m, ctx.m.q_ref);
  if (s < kReferenceSingularWarning)
    ctx.m.warnings.push_back(fmt::format(
        "the reference is near a singular pose of {}: singularity measure sigma_min(J2)/sigma_max(J2) = {:.2g} < "
        "{:.0e} (a dead point or change point, where the assembly modes meet); choose a reference away from it",
        most_singular_loop(ctx.m, ctx.m.q_ref), s, kReferenceSingularWarning));
}

void warn_nearly_parallel_axes(BuildContext& ctx) {
  const auto T0 = forward_kinematics(ctx.m, ctx.m.q_ref);
  std::vector<int> joints;
  for (const Frame& f : ctx.m.frames)
    if (f.id > 0 && f.type != JointType::Fixed) joints.push_back(f.id);
  for (size_t i = 0; i < joints.size(); ++i)
    for (size_t k = i + 1; k < joints.size(); ++k) {
      const Vec3<double> zi = T0[joints[i]].R.col(2), zk = T0[joints[k]].R.col(2);
      const double ang = std::asin(std::min(1.0, norm(cross(zi, zk))));
      if (ang > kParallelTol && ang < kNearParallel)
        ctx.m.warnings.push_back(fmt::format(
            "axes of frame {} ({}) and frame {} ({}) are parallel within {:.3g} rad but not exactly: a nearly "
            "degenerate geometry (e.g. rounded angle constants) that can change parameter counts; write the "
            "constants exactly if the axes are meant to be parallel",
            joints[i], ctx.m.frames[joints[i]].var, joints[k], ctx.m.frames[joints[k]].var, ang));
    }
}

}  // namespace loopdyn::build_detail
