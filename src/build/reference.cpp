// Build steps at the reference configuration: loop planarity, Newton refinement of the
// reference, mobility and nearly parallel axes.

#include <algorithm>
#include <cmath>
#include <map>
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
    ctx.fail(ctx.d.reference_loc, fmt::format("the reference is not consistent: starting from its passive values, {}",
                                              std::string(e.what()).substr(7)));
  }
  for (int c = ctx.m.n_active; c < ctx.m.n(); ++c) {
    const double dev = std::abs(q[c] - ctx.m.q_ref[c]);
    if (dev > 0.01)
      ctx.fail(
          ctx.d.reference_loc,
          fmt::format("the reference is not consistent: the loops close with {} = {:.6g}, not at the given {:.6g} "
                      "(difference {:.4g} > 0.01); correct reference.passive (the given values select the assembly "
                      "mode and must lie within 0.01 of the closed configuration)",
                      ctx.m.coord_name[c], q[c], ctx.m.q_ref[c], dev));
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
