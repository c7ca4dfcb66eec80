// Build steps that read the description: frames, bodies, drives and payload, loops (closure
// cycles), reference configuration and limits.

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "build_context.hpp"
#include "loopdyn/model/inertia.hpp"
#include "loopdyn/model/parameters.hpp"

namespace loopdyn::build_detail {

namespace {

bool is_identity(const Pose<double>& T) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(T.p[i]) > 0) return false;
    for (int j = 0; j < 3; ++j)
      if (std::abs(T.R(i, j) - (i == j ? 1.0 : 0.0)) > 0) return false;
  }
  return true;
}

std::string frame_range(const BuildContext& ctx) { return fmt::format("frames are 0..{}", ctx.m.frames.size() - 1); }

/// Warning (not an error: identified parameter sets may violate it) when the inertia about the
/// centre of mass is not that of a real body.
void check_physical(BuildContext& ctx, const std::string& name, int frame, const std::array<double, 10>& X,
                    SourceLoc loc) {
  const auto& kNames = kStandardKinds;
  for (int k = 0; k < 10; ++k)
    if (!(std::abs(X[k]) <= kMaxStandardParameter))
      ctx.fail(loc, fmt::format("body '{}' (frame {}): its mass, centre of mass and inertia give the standard "
                                "parameter {} = {:.3g}, beyond {:.0e}: the dynamics would overflow. Give mass in kg, "
                                "lengths in m and inertia in kg m^2 (docs/format.md)",
                                name, frame, kNames[k], X[k], kMaxStandardParameter));
  const double M = X[9];
  if (!(M > 0)) return;
  if (M > 1e5)
    ctx.m.warnings.push_back(fmt::format("body '{}' (frame {}): mass {:.4g} kg, more than 100 t; masses are in kg "
                                         "(is it given in grams?)",
                                         name, frame, M));
  const Vec3<double> c{X[6] / M, X[7] / M, X[8] / M};
  const double cc = dot(c, c);
  Eigen::Matrix3d I;
  I << X[0], X[1], X[2], X[1], X[3], X[4], X[2], X[4], X[5];
  Eigen::Matrix3d Sc;
  Sc << cc - c.x * c.x, -c.x * c.y, -c.x * c.z, -c.x * c.y, cc - c.y * c.y, -c.y * c.z, -c.x * c.z, -c.y * c.z,
      cc - c.z * c.z;
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I - M * Sc).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, ev.cwiseAbs().maxCoeff());
  if (ev(0) < -tol || ev(0) + ev(1) < ev(2) - tol)
    ctx.m.warnings.push_back(
        fmt::format("body '{}' (frame {}): the inertia about its centre of mass (principal moments "
                    "{:.4g}, {:.4g}, {:.4g}) is not physically possible",
                    name, frame, ev(0), ev(1), ev(2)));
}

std::string active_names(const BuildContext& ctx) {
  std::string s;
  for (int i = 0; i < ctx.m.n_active; ++i) s += (i ? ", " : "") + ctx.m.coord_name[i];
  return s;
}

std::vector<int> chain(const BuildContext& ctx, int f) {  // f, pred(f), ..., 0
  std::vector<int> c;
  for (int j = f; j >= 0; j = ctx.m.frames[j].pred) {
    c.push_back(j);
    if (j == 0) break;
  }
  return c;
}

}  // namespace

void read_frames(BuildContext& ctx) {
  ctx.m.frames.resize(ctx.d.frames.size() + 1);
  ctx.m.frames[0].id = 0;
  std::map<std::string, int> vars;
  for (const auto& spec : ctx.d.frames) {
    Frame f = spec.frame;
    if (f.pred < 0 || f.pred >= f.id)
      ctx.fail(spec.pred_loc,
               fmt::format("frame {} 'pred: {}' names no earlier frame (a predecessor is 0 or an earlier "
                           "frame: 0..{})",
                           f.id, f.pred, f.id - 1));
    if (f.type == JointType::Fixed) {
      if (f.active)
        ctx.fail(spec.active_loc, fmt::format("frame {} is fixed and cannot be active; remove 'active'", f.id));
      if (!f.var.empty())
        ctx.fail(spec.var_loc, fmt::format("frame {} is fixed and has no coordinate; remove 'var: {}'", f.id, f.var));
      if (!spec.expressions.offset.is_zero())
        ctx.fail(f.loc, fmt::format("frame {} is fixed and has no coordinate to offset; put a constant angle into "
                                    "'theta' (or a distance into 'd') instead of 'offset'",
                                    f.id));
    } else {
      if (f.var.empty())
        ctx.fail(f.loc, fmt::format("frame {} is a {} joint and needs 'var: NAME' (its coordinate)", f.id,
                                    f.type == JointType::Revolute ? "revolute" : "prismatic"));
      if (vars.count(f.var))
        ctx.fail(spec.var_loc,
                 fmt::format("coordinate '{}' of frame {} is already the coordinate of frame {}; names must "
                             "be unique",
                             f.var, f.id, vars[f.var]));
      vars[f.var] = f.id;
      if (f.closes >= 0)
        ctx.fail(spec.closes_loc,
                 fmt::format("frame {} closes a loop and must be 'joint: fixed' (a virtual frame), not a "
                             "moving joint",
                             f.id));
    }
    // T = Rz(beta) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d) = pre * Motion * post
    const Pose<double> K = rz(f.beta.value) * tz(f.b.value) * rx(f.alpha.value) * tx(f.a.value);
    if (f.type == JointType::Revolute) {
      f.pre = K * rz(f.theta.value + f.offset.value);
      f.post = tz(f.d.value);
    } else if (f.type == JointType::Prismatic) {
      f.pre = K * rz(f.theta.value) * tz(f.d.value + f.offset.value);
      f.post = Pose<double>::identity();
    } else {
      f.pre = K * rz(f.theta.value) * tz(f.d.value);
      f.post = Pose<double>::identity();
    }
    ctx.m.frames[f.id] = f;
  }
  for (const auto& spec : ctx.d.frames) {
    const Frame& f = spec.frame;
    if (f.closes != -1 && (f.closes < 0 || f.closes == f.id || f.closes >= static_cast<int>(ctx.m.frames.size())))
      ctx.fail(spec.closes_loc, fmt::format("frame {} 'closes: {}' names no other frame ({})", f.id, f.closes,
                                            f.closes == f.id ? "a frame cannot close onto itself" : frame_range(ctx)));
  }
  // coordinates: active in frame order, then passive in frame order
  for (int pass = 0; pass < 2; ++pass)
    for (Frame& f : ctx.m.frames)
      if (f.id > 0 && f.type != JointType::Fixed && f.active == (pass == 0)) {
        f.coord = static_cast<int>(ctx.m.coord_frame.size());
        ctx.m.coord_frame.push_back(f.id);
        ctx.m.coord_name.push_back(f.var);
        (pass == 0 ? ctx.m.n_active : ctx.m.n_passive)++;
      }
  if (ctx.m.n_active == 0)
    ctx.fail(ctx.d.frames.front().frame.loc, "no frame is 'active: true': a robot needs at least one "
                                             "active (minimal) coordinate");
}

void read_bodies(BuildContext& ctx) {
  std::map<int, size_t> seen;
  for (size_t i = 0; i < ctx.d.bodies.size(); ++i) {
    const Body& b = ctx.d.bodies[i];
    if (b.frame < 1 || b.frame >= static_cast<int>(ctx.m.frames.size()))
      ctx.fail(ctx.d.body_frame_locs[i],
               fmt::format("body '{}' sits on frame {}, which does not exist (moving frames are "
                           "1..{})",
                           b.name, b.frame, ctx.m.frames.size() - 1));
    if (seen.count(b.frame))
      ctx.fail(b.loc, fmt::format("frame {} already carries body '{}'; one body per frame (merge their inertial data)",
                                  b.frame, ctx.d.bodies[seen[b.frame]].name));
    seen[b.frame] = i;
    check_physical(ctx, b.name, b.frame, b.standard, b.loc);
    ctx.m.bodies.push_back(b);
  }
  std::sort(ctx.m.bodies.begin(), ctx.m.bodies.end(), [](const Body& a, const Body& b) { return a.frame < b.frame; });
}

void warn_units(BuildContext& ctx) {
  // one warning per kind, naming the first offender: a file in millimetres has many such lengths
  auto suspicious = [](double v) { return std::abs(v) > 100 || (v != 0 && std::abs(v) < 1e-6); };
  for (const Frame& f : ctx.m.frames) {
    const std::pair<const char*, const Param*> lengths[] = {{"b", &f.b}, {"a", &f.a}, {"d", &f.d}};
    for (const auto& [key, p] : lengths)
      if (suspicious(p->value)) {
        ctx.unit_hint = fmt::format(
            "frame {}: {} = {:.6g} m; lengths are in metres, and one {} suggests another unit (millimetres?)", f.id,
            key, p->value, std::abs(p->value) > 100 ? "above 100 m" : "below 1e-6 m");
        ctx.m.warnings.push_back(ctx.unit_hint);
        return;
      }
  }
  for (const Body& b : ctx.m.bodies) {
    const double M = b.standard[9];
    if (!(M > 0)) continue;
    const double c =
        std::sqrt(b.standard[6] * b.standard[6] + b.standard[7] * b.standard[7] + b.standard[8] * b.standard[8]) / M;
    if (c > 100) {
      ctx.unit_hint = fmt::format("body '{}' (frame {}): centre of mass {:.6g} m from its frame; lengths are in "
                                  "metres (millimetres?)",
                                  b.name, b.frame, c);
      ctx.m.warnings.push_back(ctx.unit_hint);
      return;
    }
  }
}

void read_drives(BuildContext& ctx) {
  ctx.m.payload = ctx.d.payload;
  if (ctx.m.payload)
    check_physical(ctx, ctx.m.payload->name, ctx.m.payload->frame, ctx.m.payload->standard, ctx.m.payload->loc);
  if (ctx.m.payload && (ctx.m.payload->frame < 1 || ctx.m.payload->frame >= static_cast<int>(ctx.m.frames.size())))
    ctx.fail(ctx.d.payload_frame_loc, fmt::format("payload.frame {} does not exist (moving frames are 1..{})",
                                                  ctx.m.payload->frame, ctx.m.frames.size() - 1));
  if (ctx.m.payload) {
    // a payload on a frame without a body: give the frame a body (zero parameters of its own),
    // so the payload's columns exist in the regressor
    const bool has = std::any_of(ctx.m.bodies.begin(), ctx.m.bodies.end(),
                                 [&](const Body& b) { return b.frame == ctx.m.payload->frame; });
    if (!has) {
      Body b;
      b.frame = ctx.m.payload->frame;
      b.name = "payload carrier";
      b.loc = ctx.m.payload->loc;
      ctx.m.bodies.push_back(b);
      std::sort(ctx.m.bodies.begin(), ctx.m.bodies.end(),
                [](const Body& x, const Body& y) { return x.frame < y.frame; });
    }
  }
  std::vector<bool> seen(static_cast<size_t>(ctx.m.n_active), false);
  for (const auto& spec : ctx.d.drives) {
    const int c = ctx.m.coord_index(spec.coord);
    if (c < 0 || c >= ctx.m.n_active)
      ctx.fail(spec.drive.loc,
               fmt::format("drives: '{}' is no active coordinate (drives act on active coordinates: {})", spec.coord,
                           active_names(ctx)));
    if (seen[c]) ctx.fail(spec.drive.loc, fmt::format("drives: coordinate '{}' has two drives", spec.coord));
    seen[c] = true;
    Drive dr = spec.drive;
    dr.coord = c;
    dr.speed.assign(static_cast<size_t>(ctx.m.n_active), 0.0);
    dr.speed[static_cast<size_t>(c)] = 1;
    for (size_t i = 0; i < spec.coupling.size(); ++i) {
      const auto& [name, ratio] = spec.coupling[i];
      const int j = ctx.m.coord_index(name);
      if (j < 0 || j >= ctx.m.n_active)
        ctx.fail(spec.coupling_locs[i],
                 fmt::format("drives: the coupling of '{}' names '{}', which is no active coordinate (active: {})",
                             spec.coord, name, active_names(ctx)));
      if (j == c)
        ctx.fail(spec.coupling_locs[i],
                 fmt::format("drives: the coupling of '{}' names its own coordinate; its ratio is gear_ratio", name));
      if (dr.speed[static_cast<size_t>(j)] != 0)
        ctx.fail(spec.coupling_locs[i], fmt::format("drives: the coupling of '{}' names '{}' twice", spec.coord, name));
      dr.coupling.emplace_back(j, ratio);
      dr.speed[static_cast<size_t>(j)] = ratio / dr.gear_ratio;
    }
    ctx.m.drives.push_back(dr);
  }
  std::sort(ctx.m.drives.begin(), ctx.m.drives.end(), [](const Drive& a, const Drive& b) { return a.coord < b.coord; });
  // with a motor on every active coordinate the motor angles theta = G (q1 - zero) must determine
  // the joints (a recording of motor angles is converted by G^-1)
  if (!ctx.m.drives.empty() && static_cast<int>(ctx.m.drives.size()) == ctx.m.n_active) {
    const int n1 = ctx.m.n_active;
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n1, n1);
    for (int k = 0; k < n1; ++k)
      for (int j = 0; j < n1; ++j)
        G(k, j) = ctx.m.drives[static_cast<size_t>(k)].gear_ratio *
                  ctx.m.drives[static_cast<size_t>(k)].speed[static_cast<size_t>(j)];
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(G);
    const Eigen::VectorXd sv = svd.singularValues();
    if (!(sv[n1 - 1] > 1e-12 * sv[0]))
      ctx.fail(ctx.m.drives.front().loc,
               "drives: the couplings make two motors turn alike (the matrix of motor angle per joint angle is "
               "singular): the motor angles cannot tell the joints apart; check the coupling ratios");
  }
}

void find_loops(BuildContext& ctx) {
  for (const Frame& f : ctx.m.frames) {
    if (f.closes < 0) continue;
    Loop L;
    L.index = static_cast<int>(ctx.m.loops.size());
    L.closing = f.id;
    L.target = f.closes;
    const auto ca = chain(ctx, L.closing), cb = chain(ctx, L.target);
    const std::set<int> sa(ca.begin(), ca.end());
    for (int j : cb)
      if (sa.count(j)) {
        L.ancestor = j;
        break;
      }
    for (int j : ca) {
      if (j == L.ancestor) break;
      L.path_a.insert(L.path_a.begin(), j);
    }
    for (int j : cb) {
      if (j == L.ancestor) break;
      L.path_b.insert(L.path_b.begin(), j);
    }
    // closure cycle: down path a, then up path b
    auto push_const = [&](const Pose<double>& T) {
      if (is_identity(T)) return;
      if (!L.cycle.empty() && !L.cycle.back().is_joint) L.cycle.back().T = L.cycle.back().T * T;
      else L.cycle.push_back({false, T, -1, 1});
    };
    for (int j : L.path_a) {
      const Frame& g = ctx.m.frames[j];
      push_const(g.pre);
      if (g.type != JointType::Fixed) {
        L.cycle.push_back({true, {}, j, 1});
        L.joint_frames.push_back(j);
      }
      push_const(g.post);
    }
    for (auto it = L.path_b.rbegin(); it != L.path_b.rend(); ++it) {
      const Frame& g = ctx.m.frames[*it];
      push_const(g.post.inverse());
      if (g.type != JointType::Fixed) {
        L.cycle.push_back({true, {}, *it, -1});
        L.joint_frames.push_back(*it);
      }
      push_const(g.pre.inverse());
    }
    if (L.joint_frames.empty())
      ctx.fail(f.loc, fmt::format("frame {} 'closes: {}': no joint moves between the two frames, so this is no loop; "
                                  "remove 'closes' or make a joint on the way passive",
                                  L.closing, L.target));
    ctx.m.loops.push_back(L);
  }
  // every passive coordinate must sit in a loop
  for (int c = ctx.m.n_active; c < ctx.m.n(); ++c) {
    const int fr = ctx.m.coord_frame[c];
    bool found = false;
    for (const Loop& L : ctx.m.loops)
      found = found || std::find(L.joint_frames.begin(), L.joint_frames.end(), fr) != L.joint_frames.end();
    if (!found)
      ctx.fail(ctx.m.frames[fr].loc,
               fmt::format("passive coordinate '{}' (frame {}) lies in no closed loop, so nothing "
                           "determines it: make it 'active: true' or close a loop through it",
                           ctx.m.coord_name[c], fr));
  }
}

void read_reference(BuildContext& ctx) {
  ctx.m.q_ref.assign(static_cast<size_t>(ctx.m.n()), 0.0);
  if (!ctx.d.has_reference) {
    if (!ctx.m.loops.empty())
      ctx.fail({}, "missing 'reference: {q: [...], passive: {...}}': a robot with closed loops needs one consistent "
                   "configuration that selects the assembly mode of every loop");
    ctx.m.q_ref_given = ctx.m.q_ref;
    return;
  }
  if (static_cast<int>(ctx.d.reference_q.size()) != ctx.m.n_active) {
    std::string names;
    for (int i = 0; i < ctx.m.n_active; ++i) names += (i ? ", " : "") + ctx.m.coord_name[i];
    ctx.fail(ctx.d.reference_q_loc, fmt::format("reference.q: expected {} values ({}), got {}", ctx.m.n_active, names,
                                                ctx.d.reference_q.size()));
  }
  for (int i = 0; i < ctx.m.n_active; ++i) ctx.m.q_ref[i] = ctx.d.reference_q[i];
  std::vector<bool> given(static_cast<size_t>(ctx.m.n()), false);
  for (const auto& v : ctx.d.reference_passive) {
    const int c = ctx.m.coord_index(v.name);
    if (c < 0) ctx.fail(v.loc, fmt::format("reference.passive: '{}' is no coordinate of this robot", v.name));
    if (c < ctx.m.n_active)
      ctx.fail(v.loc, fmt::format("reference.passive: '{}' is an active coordinate; give it in reference.q", v.name));
    ctx.m.q_ref[c] = v.value;
    given[c] = true;
  }
  std::string missing;
  for (int c = ctx.m.n_active; c < ctx.m.n(); ++c)
    if (!given[c]) missing += (missing.empty() ? "" : ", ") + ctx.m.coord_name[c];
  if (!missing.empty())
    ctx.fail(ctx.d.reference_loc, fmt::format("reference.passive misses {}: give every passive coordinate at the "
                                              "reference (approximate values select the assembly mode)",
                                              missing));
  ctx.m.q_ref_given = ctx.m.q_ref;
}

void read_limits(BuildContext& ctx) {
  ctx.m.limits.assign(static_cast<size_t>(ctx.m.n_active), std::nullopt);
  for (const auto& l : ctx.d.limits) {
    const int c = ctx.m.coord_index(l.name);
    if (c < 0 || c >= ctx.m.n_active)
      ctx.fail(l.loc, fmt::format("limits: '{}' is no active coordinate (limits are given for active coordinates{})",
                                  l.name, c >= 0 ? "; it is passive" : ""));
    ctx.m.limits[c] = std::array<double, 2>{l.lo, l.hi};
    if (ctx.m.q_ref[c] < l.lo || ctx.m.q_ref[c] > l.hi)
      ctx.m.warnings.push_back(fmt::format("reference {} = {:.6g} lies outside its limits [{:.6g}, {:.6g}]", l.name,
                                           ctx.m.q_ref[c], l.lo, l.hi));
  }
}

}  // namespace loopdyn::build_detail
