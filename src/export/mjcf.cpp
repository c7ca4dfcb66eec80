#include "loopdyn/export/mjcf.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/inertia.hpp"
#include "loopdyn/model/markup.hpp"
#include "loopdyn/model/parameters.hpp"

namespace loopdyn {

namespace {

using P = Pose<double>;

/// How a frame appears in the MuJoCo model.
enum class FrameKind {
  Body,          // a body (with its joint for a moving frame)
  Site,          // a fixed frame without mass: a site on the body of its predecessor
  FoldedTarget,  // the massless leaf frame of a cut joint that a loop's target carries: at its closing frame
  FoldedPred,    // the massless frame of a cut joint just before the closing frame: at the target
};

/// Where a frame is in the MuJoCo model: on the body of frame `body` (0: the world), at pose L in it.
struct Placement {
  int body = 0;
  P L;
};

/// The shortest text that reads back as exactly v (fmt's default for double).
std::string num(double v) {
  if (v == 0) return "0";  // also -0
  return fmt::format("{}", v);
}

std::string vec(const Vec3<double>& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); }

Eigen::Matrix3d eigen_of(const Mat3<double>& R) {
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = R(i, j);
  return M;
}

/// "w x y z" of a rotation matrix (w >= 0).
std::string quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string quat(const Mat3<double>& R) { return quat(eigen_of(R)); }

/// pos="..." quat="..." of a pose (quat left out for the identity rotation).
std::string pose_attributes(const P& T) {
  std::string s = fmt::format("pos=\"{}\"", vec(T.p));
  bool identity = true;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) identity = identity && T.R(i, j) == (i == j ? 1.0 : 0.0);
  if (!identity) s += fmt::format(" quat=\"{}\"", quat(T.R));
  return s;
}

/// Text that may stand inside <!-- -->: no "--", no trailing '-'.
std::string comment_text(std::string s) {
  for (size_t at; (at = s.find("--")) != std::string::npos;) s.replace(at, 2, "- -");
  if (!s.empty() && s.back() == '-') s += ' ';
  return s;
}

bool is_zero(const std::array<double, 10>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return v == 0; });
}

/// The inertia tensor about the centre of mass from the 10 standard parameters x (mass x[9] > 0):
/// J_C = J_O - (|MS|^2 E - MS c^T), c = MS / M, each entry one subtraction of the shift MS_i c_j
/// (no |c|^2 formed first, no overflow for huge masses), and `rounding`, the uncertainty of J_C's
/// principal moments that the terms which cancel leave: J_O holds 16 digits of the larger of the
/// origin's inertia and the shift m |c|^2, so a body whose shift is 1e24 times its own inertia (1e25
/// kg at 0.1 m with moments of 0.01 kg m^2) has lost that inertia in its standard parameters.
Eigen::Matrix3d inertia_about_com(const std::array<double, 10>& x, double& rounding) {
  const Eigen::Matrix3d JO = tensor_of(x.data());
  const Eigen::Vector3d MS(x[6], x[7], x[8]);
  const Eigen::Vector3d c = MS / x[9];
  const double shift = MS.dot(c);  // m |c|^2
  Eigen::Matrix3d J;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) J(i, k) = JO(i, k) - ((i == k ? shift : 0.0) - MS[i] * c[k]);
  J = 0.5 * (J + J.transpose());
  // a few ulps per entry (the stored J_O, the product, the subtraction), 3 entries per row
  rounding = 16 * std::numeric_limits<double>::epsilon() * std::max(JO.cwiseAbs().maxCoeff(), std::abs(shift));
  return J;
}

/// The eigen-decomposition of a symmetric 3x3 tensor scaled by its largest entry first (any
/// magnitude a body may have, from grams to planets, decomposes alike); moments ascending.
void principal_axes(const Eigen::Matrix3d& J, Eigen::Vector3d& moments, Eigen::Matrix3d& axes) {
  const double s = J.cwiseAbs().maxCoeff();
  if (!(s > 0)) {
    moments.setZero();
    axes.setIdentity();
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J / s);
  moments = s * es.eigenvalues();
  axes = es.eigenvectors();
}

/// Mass, centre of mass, principal axes and moments of a body's standard parameters.
struct Inertial {
  double m = 0;
  Vec3<double> c;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
};

}  // namespace

MjcfModel export_mjcf(const Model& model, const MjcfOptions& o) {
  if (o.integrator != "Euler" && o.integrator != "RK4" && o.integrator != "implicit")
    throw InputError(
        fmt::format("error: MuJoCo integrator '{}' is not known; use Euler, RK4 or implicit", excerpt(o.integrator)));
  if (!(o.timestep > 0)) throw InputError(fmt::format("error: the timestep must be positive, got {}", o.timestep));
  const int N = static_cast<int>(model.frames.size()) - 1;
  MjcfModel out;

  // the standard parameters per frame (payload merged, as the dynamics uses them)
  const Eigen::VectorXd X = standard_parameters(model).values;
  std::vector<std::array<double, 10>> params(static_cast<size_t>(N + 1));
  std::vector<std::string> body_label(static_cast<size_t>(N + 1));
  std::vector<size_t> body_of(static_cast<size_t>(N + 1), 0);  // the model's body on a frame (for its place)
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const int f = model.bodies[b].frame;
    for (int k = 0; k < 10; ++k) params[f][k] = X[static_cast<Eigen::Index>(10 * b + k)];
    body_label[f] = model.bodies[b].name;
    body_of[f] = b;
  }
  std::vector<bool> massive(static_cast<size_t>(N + 1), false);
  for (int j = 1; j <= N; ++j) massive[j] = !is_zero(params[j]);
  std::vector<std::vector<int>> children(static_cast<size_t>(N + 1));
  for (int j = 1; j <= N; ++j) children[model.frames[j].pred].push_back(j);
  const auto& F = model.frames;
  const auto foldable_joint = [&](int j) {
    return j > 0 && F[j].type == JointType::Revolute && !F[j].active && !massive[j];
  };

  // 1. how each loop is cut: fold a massless leaf revolute cut joint, else weld
  std::vector<FrameKind> kind(static_cast<size_t>(N + 1), FrameKind::Body);
  for (int j = 1; j <= N; ++j)
    if (F[j].type == JointType::Fixed && !massive[j]) kind[j] = FrameKind::Site;
  std::vector<int> fold_loop_of(static_cast<size_t>(N + 1), -1);
  for (const Loop& loop : model.loops) {
    MjcfLoop ml;
    ml.loop = loop.index;
    const int C = loop.closing, T = loop.target, Pc = F[C].pred;
    if (foldable_joint(T) && children[T].empty() && kind[T] == FrameKind::Body) {
      ml.kind = MjcfLoop::Kind::ConnectAtTarget;
      ml.folded_coord = F[T].coord;
      kind[T] = FrameKind::FoldedTarget;
      fold_loop_of[T] = static_cast<int>(out.loops.size());
    } else if (foldable_joint(Pc) && Pc != T && !massive[C] && children[Pc] == std::vector<int>{C} &&
               kind[Pc] == FrameKind::Body && (T == 0 || kind[T] == FrameKind::Body || kind[T] == FrameKind::Site)) {
      ml.kind = MjcfLoop::Kind::ConnectAtClosing;
      ml.folded_coord = F[Pc].coord;
      kind[Pc] = FrameKind::FoldedPred;
      fold_loop_of[Pc] = static_cast<int>(out.loops.size());
    } else {
      ml.kind = MjcfLoop::Kind::Weld;
    }
    if (ml.kind != MjcfLoop::Kind::Weld) ml.connects = loop.planar ? 1 : 2;
    out.loops.push_back(ml);
  }

  // 2. where each frame is: its body and its pose in that body (folded frames: exact when closed)
  std::vector<std::optional<Placement>> placed(static_cast<size_t>(N + 1));
  std::function<Placement(int)> place = [&](int j) -> Placement {
    if (j == 0) return {};
    if (placed[j]) return *placed[j];
    Placement p;
    switch (kind[j]) {
      case FrameKind::Body: p = {j, P::identity()}; break;
      case FrameKind::Site: {
        const Placement q = place(F[j].pred);
        p = {q.body, q.L * F[j].pre};
        break;
      }
      case FrameKind::FoldedTarget: {
        const Loop& loop = model.loops[static_cast<size_t>(out.loops[static_cast<size_t>(fold_loop_of[j])].loop)];
        p = place(loop.closing);
        break;
      }
      case FrameKind::FoldedPred: {
        const Loop& loop = model.loops[static_cast<size_t>(out.loops[static_cast<size_t>(fold_loop_of[j])].loop)];
        const Placement t = place(loop.target);
        p = {t.body, t.L * F[loop.closing].pre.inverse()};
        break;
      }
    }
    placed[j] = p;
    return p;
  };

  // 3. the bodies: parent, pose in the parent at the reference, names
  const CoordState<double> st_ref = state_from_coordinates(model, std::span<const double>(model.q_ref));
  std::vector<int> mj_parent(static_cast<size_t>(N + 1), -1);
  std::vector<P> local(static_cast<size_t>(N + 1));
  std::vector<std::vector<int>> mj_children(static_cast<size_t>(N + 1));
  std::set<std::string> used_names = {"world"};
  out.frame_body.assign(static_cast<size_t>(N + 1), "");
  out.frame_body[0] = "world";
  for (int j = 1; j <= N; ++j) {
    if (kind[j] != FrameKind::Body) continue;
    const Placement q = place(F[j].pred);
    mj_parent[j] = q.body;
    local[j] = q.L * frame_transform(F[j], st_ref);
    mj_children[q.body].push_back(j);
    std::string name = body_label[j].empty() ? fmt::format("frame{}", j) : body_label[j];
    if (used_names.count(name)) name += fmt::format(" (frame {})", j);
    for (int k = 2; used_names.count(name); ++k) name = fmt::format("frame{}_{}", j, k);
    used_names.insert(name);
    out.frame_body[j] = name;
  }
  // MuJoCo's XML reader (tinyxml2 in MuJoCo 2.2.2) refuses elements nested 100 deep ("Element
  // nesting is too deep"): below <mujoco> and <worldbody>, 96 nested bodies load, 97 do not
  // (measured with mj_loadXML; tests/export/mjcf_test.cpp loads a chain of 96)
  {
    std::vector<int> depth(static_cast<size_t>(N + 1), 0);
    std::vector<int> stack{0};
    int deepest = 0;
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      for (int c : mj_children[j]) {
        depth[c] = depth[j] + 1;
        if (depth[c] > depth[deepest]) deepest = c;
        stack.push_back(c);
      }
    }
    if (depth[deepest] > kMjcfMaxBodyDepth)
      throw InputError(located_message(
          model.file, {},
          fmt::format("the MuJoCo model would nest {} bodies (frame {} is {} bodies deep below the world), more than "
                      "the {} MuJoCo 2.2 reads: its XML reader refuses elements nested more deeply ('Element nesting "
                      "is too deep'); a chain this long cannot be exported to MuJoCo",
                      depth[deepest], deepest, depth[deepest], kMjcfMaxBodyDepth)));
  }
  out.frame_site.assign(static_cast<size_t>(N + 1), "");
  for (int j = 1; j <= N; ++j) out.frame_site[j] = fmt::format("frame{}", j);

  // 4. inertial data: principal axes about the centre of mass
  std::vector<std::optional<Inertial>> inertial(static_cast<size_t>(N + 1));
  for (int j = 1; j <= N; ++j) {
    if (kind[j] != FrameKind::Body || !massive[j]) continue;
    const auto& x = params[j];
    const std::string who = fmt::format("body '{}' (frame {})", out.frame_body[j], j);
    if (!(x[9] > 0))
      throw InputError(located_message(
          model.file, model.bodies[body_of[j]].loc,
          fmt::format("{} has mass 0 but non-zero first moments or inertia (standard parameters {}): MuJoCo needs a "
                      "positive mass for them; correct the body's inertial data",
                      who, fmt::join(x, ", "))));
    Inertial in;
    in.m = x[9];
    in.c = {x[6] / x[9], x[7] / x[9], x[8] / x[9]};
    double rounding = 0;
    principal_axes(inertia_about_com(x, rounding), in.moments, in.axes);
    if (in.axes.determinant() < 0) in.axes.col(2) *= -1;
    const double tol = std::max(1e-9 * std::max(in.moments.cwiseAbs().maxCoeff(), o.inertia_floor), rounding);
    if (in.moments[0] < -tol || in.moments[0] + in.moments[1] < in.moments[2] - tol)
      throw InputError(located_message(
          model.file, model.bodies[body_of[j]].loc,
          fmt::format("{}: its inertia about the centre of mass (principal moments {:.6g}, {:.6g}, {:.6g} kg m^2) is "
                      "not physically possible, and MuJoCo refuses it; correct the body's inertia (each moment at "
                      "most the sum of the other two)",
                      who, in.moments[0], in.moments[1], in.moments[2])));
    // rounding: a rod or plate exactly at the triangle limit, a moment within the rounding of 0
    for (int k = 0; k < 3; ++k) in.moments[k] = std::max(in.moments[k], 0.0);
    if (in.moments[0] + in.moments[1] < in.moments[2]) in.moments[2] = in.moments[0] + in.moments[1];
    // worse than 0.1 % (a thin rod's zero moment with an ordinary mass is exact to far below the floor)
    if (rounding > o.inertia_floor && rounding > 1e-3 * in.moments[0])
      out.warnings.push_back(fmt::format(
          "{}: its inertia about the centre of mass is {} in its standard parameters: the shift m |c|^2 = {:.3g} kg "
          "m^2 from the frame origin to the centre of mass leaves the principal moments known to +-{:.2g} kg m^2 "
          "only (16 digits), and they come out as {:.3g}, {:.3g}, {:.3g} kg m^2; the dynamics of the body is nearly "
          "that of its mass at the centre of mass (check the mass: {:g} kg)",
          who, in.moments[0] < rounding ? "lost to rounding" : "uncertain",
          in.m * (in.c.x * in.c.x + in.c.y * in.c.y + in.c.z * in.c.z), rounding, in.moments[0], in.moments[1],
          in.moments[2], in.m));
    std::vector<std::string> raised;
    for (int k = 0; k < 3; ++k)
      if (in.moments[k] < o.inertia_floor) {
        raised.push_back(fmt::format("{:.3g}", in.moments[k]));
        in.moments[k] = o.inertia_floor;
      }
    if (!raised.empty())
      out.warnings.push_back(fmt::format(
          "{}: principal moment(s) {} kg m^2 raised to {:g} kg m^2 (MuJoCo needs positive moments of moving bodies)",
          who, fmt::join(raised, ", "), o.inertia_floor));
    inertial[j] = in;
  }
  // a moving body needs mass, its own or through the bodies welded to it
  std::function<double(int)> welded_mass = [&](int j) {
    double m = inertial[j] ? inertial[j]->m : 0.0;
    for (int c : mj_children[j])
      if (F[c].type == JointType::Fixed) m += welded_mass(c);
    return m;
  };
  for (int j = 1; j <= N; ++j)
    if (kind[j] == FrameKind::Body && F[j].type != JointType::Fixed && welded_mass(j) == 0) {
      Inertial in;
      in.m = o.massless_mass;
      in.moments.setConstant(o.inertia_floor);
      inertial[j] = in;
      out.warnings.push_back(fmt::format(
          "frame {} ({}) moves but carries no mass and its joint cannot be folded into a loop constraint: MuJoCo "
          "needs mass there, so it has {:g} kg and {:g} kg m^2 at its origin",
          j, F[j].var, o.massless_mass, o.inertia_floor));
    }

  // 5. sites on each body: the frames, the spring ends
  struct SiteSpec {
    std::string name;
    P L;
  };
  std::vector<std::vector<SiteSpec>> sites(static_cast<size_t>(N + 1));
  for (int j = 1; j <= N; ++j) {
    const Placement p = place(j);
    sites[p.body].push_back({out.frame_site[j], p.L});
  }
  std::vector<const Spring*> tendons;
  for (const Spring& s : model.springs) {
    if (s.law == Spring::Law::Gas) {
      out.warnings.push_back(fmt::format(
          "gas spring '{}' is left out: MuJoCo has no force law F0 (V / (V - A (l_ref - l)))^n (its tendon springs are "
          "linear); the MuJoCo model lacks its force (apply it with mjcb_passive or through loopdyn's torques)",
          s.name));
      continue;
    }
    tendons.push_back(&s);
    for (const auto& [end, suffix] : {std::pair{&s.from, "from"}, std::pair{&s.to, "to"}}) {
      const Placement p = place(end->frame);
      P at = p.L;
      at.p = p.L.apply(end->point);
      at.R = Mat3<double>::identity();
      sites[p.body].push_back({fmt::format("spring {} {}", s.name, suffix), at});
    }
  }

  // a size for the visual capsules
  const auto T_ref = forward_kinematics(model, std::span<const double>(model.q_ref));
  double extent = 0;
  for (const auto& T : T_ref) extent = std::max(extent, std::sqrt(dot(T.p, T.p)));
  const double radius = std::max(0.005, 0.015 * extent);

  // 6. the XML
  std::ostringstream x;
  for (const std::string& line : o.header) x << "<!-- " << comment_text(line) << " -->\n";
  x << fmt::format("<mujoco model=\"{}\">\n", xml_escaped(model.name));
  // the maps, as comments
  std::vector<int> qpos_coord;
  std::function<void(int)> order = [&](int j) {
    if (j > 0 && F[j].type != JointType::Fixed) qpos_coord.push_back(F[j].coord);
    for (int c : mj_children[j]) order(c);
  };
  order(0);
  out.qpos_coord = qpos_coord;
  out.coord_qpos.assign(static_cast<size_t>(model.n()), -1);
  for (size_t k = 0; k < qpos_coord.size(); ++k) out.coord_qpos[qpos_coord[k]] = static_cast<int>(k);
  {
    std::vector<std::string> names;
    for (int c : qpos_coord) names.push_back(model.coord_name[c]);
    x << "  <!-- qpos (= qvel) order: " << comment_text(fmt::format("{}", fmt::join(names, " "))) << " -->\n";
  }
  for (const MjcfLoop& ml : out.loops) {
    const Loop& loop = model.loops[static_cast<size_t>(ml.loop)];
    const std::string what =
        ml.kind == MjcfLoop::Kind::Weld
            ? "weld of the closing frame to its target"
            : fmt::format("the cut joint {} (frame {}) folded: {} connect constraint{} on its axis",
                          model.coord_name[ml.folded_coord], model.coord_frame[ml.folded_coord], ml.connects,
                          ml.connects > 1 ? "s" : "");
    x << "  <!-- "
      << comment_text(fmt::format("loop {} (frame {} closes frame {}, {}): {}", loop.index + 1, loop.closing,
                                  loop.target, loop.planar ? "planar" : "spatial", what))
      << " -->\n";
  }
  // The drives. One whose speed is its own joint's (no coupling) is that joint's armature
  // (IA = gear_ratio^2 rotor_inertia), damping (FV) and frictionloss (FC). A coupled drive's speed
  // s = speed . qd1 is a fixed tendon's velocity (coefficients speed): its FV and FC are the
  // tendon's damping and frictionloss, exact; its IA acts as IA speed speed^T on the active
  // coordinates, which MuJoCo 2.2.2 (no tendon armature) can only take on the diagonal: the joint
  // armatures get IA speed_a^2, the cross terms IA speed_a speed_b are left out (a warning says how
  // large they are).
  const auto coupled = [&](const Drive& d) {
    for (int a = 0; a < model.n_active; ++a)
      if (a != d.coord && d.speed[static_cast<size_t>(a)] != 0) return true;
    return false;
  };
  std::vector<double> armature(static_cast<size_t>(model.n_active), 0.0), damping(armature), friction(armature);
  std::vector<const Drive*> coupled_drives;
  for (const Drive& d : model.drives) {
    const double ia = d.gear_ratio * d.gear_ratio * d.rotor_inertia;
    if (!coupled(d)) {
      armature[static_cast<size_t>(d.coord)] += ia;
      damping[static_cast<size_t>(d.coord)] += d.viscous;
      friction[static_cast<size_t>(d.coord)] += d.coulomb;
      continue;
    }
    coupled_drives.push_back(&d);
    double cross = 0;
    for (int a = 0; a < model.n_active; ++a) {
      const double sa = d.speed[static_cast<size_t>(a)];
      armature[static_cast<size_t>(a)] += ia * sa * sa;
      for (int b = 0; b < model.n_active; ++b)
        if (b != a) cross = std::max(cross, std::abs(ia * sa * d.speed[static_cast<size_t>(b)]));
    }
    if (cross != 0)
      out.warnings.push_back(fmt::format(
          "the drive of '{}' is coupled: its rotor inertia ({:.6g} kg m^2 at the joint) enters MuJoCo 2.2.2 on the "
          "diagonal only (joint armature), the cross terms of up to {:.6g} kg m^2 between the coupled joints are "
          "left out (MuJoCo 2.2.2 has no tendon armature); its friction is exact (a fixed tendon's damping and "
          "frictionloss)",
          model.coord_name[static_cast<size_t>(d.coord)], ia, cross));
  }
  for (const std::string& w : out.warnings) x << "  <!-- warning: " << comment_text(w) << " -->\n";
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"false\" boundmass=\"0\" "
       "boundinertia=\"0\" settotalmass=\"-1\" fusestatic=\"false\"/>\n";
  x << fmt::format("  <option timestep=\"{}\" integrator=\"{}\" gravity=\"{}\">\n", num(o.timestep), o.integrator,
                   vec(model.gravity));
  x << "    <flag contact=\"disable\"/>\n  </option>\n";
  const std::string soft =
      fmt::format("solref=\"{} {}\" solimp=\"{} {} {} {} {}\"", num(o.solref[0]), num(o.solref[1]), num(o.solimp[0]),
                  num(o.solimp[1]), num(o.solimp[2]), num(o.solimp[3]), num(o.solimp[4]));

  const auto write_sites_and_geoms = [&](int j, const std::string& indent) {
    for (const SiteSpec& s : sites[j])
      x << fmt::format("{}<site name=\"{}\" {} size=\"{}\"/>\n", indent, xml_escaped(s.name), pose_attributes(s.L),
                       num(radius * 1.5));
    if (!o.visual || j == 0) return;
    std::vector<Vec3<double>> ends;
    for (const SiteSpec& s : sites[j]) ends.push_back(s.L.p);
    for (int c : mj_children[j]) ends.push_back(local[c].p);
    for (const auto& e : ends)
      if (std::sqrt(dot(e, e)) > 1e-6)
        x << fmt::format("{}<geom type=\"capsule\" fromto=\"0 0 0 {}\" size=\"{}\" contype=\"0\" conaffinity=\"0\" "
                         "group=\"1\"/>\n",
                         indent, vec(e), num(radius));
  };
  std::function<void(int, int)> write_body = [&](int j, int depth) {
    const std::string in(static_cast<size_t>(2 * depth + 2), ' ');
    const Frame& f = F[j];
    x << fmt::format("{}<body name=\"{}\" {}>\n", in, xml_escaped(out.frame_body[j]), pose_attributes(local[j]));
    if (f.type != JointType::Fixed) {
      const P jp = f.post.inverse();  // the joint axis in frame j: z of the frame before the motion
      const int c = f.coord;
      std::string attrs = fmt::format(
          "name=\"{}\" type=\"{}\" pos=\"{}\" axis=\"{}\" ref=\"{}\"", xml_escaped(model.coord_name[c]),
          f.type == JointType::Revolute ? "hinge" : "slide", vec(jp.p), vec(jp.R.col(2)), num(model.q_ref[c]));
      if (f.active && model.limits[c])
        attrs +=
            fmt::format(" limited=\"true\" range=\"{} {}\"", num((*model.limits[c])[0]), num((*model.limits[c])[1]));
      else attrs += " limited=\"false\"";
      if (f.active) {
        const auto a = static_cast<size_t>(c);
        if (armature[a] != 0) attrs += fmt::format(" armature=\"{}\"", num(armature[a]));
        if (damping[a] != 0) attrs += fmt::format(" damping=\"{}\"", num(damping[a]));
        if (friction[a] != 0) attrs += fmt::format(" frictionloss=\"{}\"", num(friction[a]));
      }
      x << fmt::format("{}  <joint {}/>\n", in, attrs);
    }
    if (inertial[j]) {
      const Inertial& I = *inertial[j];
      x << fmt::format("{}  <inertial pos=\"{}\" quat=\"{}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>\n", in, vec(I.c),
                       quat(I.axes), num(I.m), num(I.moments[0]), num(I.moments[1]), num(I.moments[2]));
    }
    write_sites_and_geoms(j, in + "  ");
    for (int c : mj_children[j]) write_body(c, depth + 1);
    x << in << "</body>\n";
  };
  x << "  <worldbody>\n";
  write_sites_and_geoms(0, "    ");
  for (int c : mj_children[0]) write_body(c, 1);
  x << "  </worldbody>\n";

  if (!tendons.empty() || !coupled_drives.empty()) {
    x << "  <tendon>\n";
    for (const Drive* d : coupled_drives) {
      x << fmt::format("    <fixed name=\"{}\"{}{}>\n",
                       xml_escaped("drive " + model.coord_name[static_cast<size_t>(d->coord)]),
                       d->viscous != 0 ? fmt::format(" damping=\"{}\"", num(d->viscous)) : "",
                       d->coulomb != 0 ? fmt::format(" frictionloss=\"{}\"", num(d->coulomb)) : "");
      for (int a = 0; a < model.n_active; ++a)
        if (d->speed[static_cast<size_t>(a)] != 0)
          x << fmt::format("      <joint joint=\"{}\" coef=\"{}\"/>\n",
                           xml_escaped(model.coord_name[static_cast<size_t>(a)]),
                           num(d->speed[static_cast<size_t>(a)]));
      x << "    </fixed>\n";
    }
    for (const Spring* s : tendons) {
      x << fmt::format("    <spatial name=\"{}\" stiffness=\"{}\" springlength=\"{}\" limited=\"false\">\n",
                       xml_escaped(s->name), num(s->stiffness), num(s->free_length));
      x << fmt::format("      <site site=\"{}\"/>\n      <site site=\"{}\"/>\n",
                       xml_escaped(fmt::format("spring {} from", s->name)),
                       xml_escaped(fmt::format("spring {} to", s->name)));
      x << "    </spatial>\n";
    }
    x << "  </tendon>\n";
  }

  // 7. the loops
  if (!out.loops.empty()) x << "  <equality>\n";
  const auto body_attr = [&](const char* key, int body) {
    return body == 0 ? std::string() : fmt::format(" {}=\"{}\"", key, xml_escaped(out.frame_body[body]));
  };
  for (MjcfLoop& ml : out.loops) {
    const Loop& loop = model.loops[static_cast<size_t>(ml.loop)];
    const int C = loop.closing, T = loop.target;
    const std::string base = fmt::format("loop{}", loop.index + 1);
    if (ml.kind == MjcfLoop::Kind::Weld) {
      Placement b1 = place(C), b2 = place(T);
      if (b1.body == 0) std::swap(b1, b2);
      LOOPDYN_ASSERT(b1.body != b2.body, fmt::format("loop {}: both frames on one MuJoCo body", loop.index + 1));
      const P rel = b1.L * b2.L.inverse();  // pose of body2 in body1 when the loop is closed
      ml.equality_names.push_back(base);
      x << fmt::format("    <weld name=\"{}\"{}{} relpose=\"{} {}\" anchor=\"{}\" {}/>\n", base,
                       body_attr("body1", b1.body), body_attr("body2", b2.body), vec(rel.p), quat(rel.R), vec(b2.L.p),
                       soft);
      continue;
    }
    // the axis of the folded joint, seen from both sides
    const int J = ml.kind == MjcfLoop::Kind::ConnectAtTarget ? T : F[C].pred;
    const Placement side1 = place(F[J].pred);
    const P in1 = side1.L * F[J].pre;  // the frame before the joint's motion, on side 1
    const Placement side2 = ml.kind == MjcfLoop::Kind::ConnectAtTarget ? place(C) : place(T);
    const P in2 = ml.kind == MjcfLoop::Kind::ConnectAtTarget ? side2.L * F[J].post.inverse()
                                                             : side2.L * (F[J].post * F[C].pre).inverse();
    for (int k = 0; k < ml.connects; ++k) {
      const Vec3<double> s{0, 0, static_cast<double>(k)};
      const std::string name = ml.connects == 1 ? base : fmt::format("{}_axis{}", base, k);
      ml.equality_names.push_back(name);
      if (side1.body != 0)
        x << fmt::format("    <connect name=\"{}\"{}{} anchor=\"{}\" {}/>\n", name, body_attr("body1", side1.body),
                         body_attr("body2", side2.body), vec(in1.apply(s)), soft);
      else
        x << fmt::format("    <connect name=\"{}\"{} anchor=\"{}\" {}/>\n", name, body_attr("body1", side2.body),
                         vec(in2.apply(s)), soft);
    }
  }
  if (!out.loops.empty()) x << "  </equality>\n";

  // 8. actuators on the active coordinates, the reference as keyframe 0
  if (model.n_active > 0) {
    x << "  <actuator>\n";
    for (int i = 0; i < model.n_active; ++i)
      x << fmt::format("    <motor name=\"{0}\" joint=\"{0}\" gear=\"1\" ctrllimited=\"false\"/>\n",
                       xml_escaped(model.coord_name[i]));
    x << "  </actuator>\n";
  }
  std::vector<std::string> key;
  for (int c : qpos_coord) key.push_back(num(model.q_ref[c]));
  x << fmt::format("  <keyframe>\n    <key name=\"reference\" time=\"0\" qpos=\"{}\"/>\n  </keyframe>\n",
                   fmt::join(key, " "));
  x << "</mujoco>\n";
  out.xml = x.str();
  return out;
}

}  // namespace loopdyn
