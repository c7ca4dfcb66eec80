#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/model/description.hpp"

namespace loopdyn {

int Model::coord_index(const std::string& nm) const {
  for (size_t i = 0; i < coord_name.size(); ++i)
    if (coord_name[i] == nm) return static_cast<int>(i);
  return -1;
}

namespace {

constexpr double kParallelTol = 1e-12;  // axes parallel "exactly" (rad)
constexpr double kNearParallel = 1e-4;  // axes parallel within this but not exactly: warn
constexpr double kPointTol = 1e-9;      // coincident pivots (m)

Pose<double> rz(double a) { Pose<double> t; t.R = rot_z(std::cos(a), std::sin(a)); return t; }
Pose<double> rx(double a) { Pose<double> t; t.R = rot_x(std::cos(a), std::sin(a)); return t; }
Pose<double> tz(double d) { return trans_z(d); }
Pose<double> tx(double a) { Pose<double> t; t.p.x = a; return t; }

double norm(const Vec3<double>& v) { return std::sqrt(dot(v, v)); }
Vec3<double> unit(const Vec3<double>& v) { return (1.0 / norm(v)) * v; }

bool is_identity(const Pose<double>& T) {
  for (int i = 0; i < 3; ++i) {
    if (std::abs(T.p[i]) > 0) return false;
    for (int j = 0; j < 3; ++j)
      if (std::abs(T.R(i, j) - (i == j ? 1.0 : 0.0)) > 0) return false;
  }
  return true;
}

class Builder {
 public:
  Builder(const Description& d, const BuildOptions& o) : d_(d), opt_(o) {}

  Model build() {
    m_.name = d_.name;
    m_.file = d_.file;
    m_.gravity = d_.gravity;
    m_.constants = d_.constants;
    frames();
    bodies();
    drives();
    loops();
    reference();
    limits();
    refine_reference();
    mobility();
    axis_warnings();
    classify();
    explicit_plans();
    constant_usage();
    return std::move(m_);
  }

 private:
  [[noreturn]] void fail(SourceLoc loc, const std::string& msg) const {
    throw InputError(located_message(d_.file, loc, msg));
  }
  std::string frame_range() const { return fmt::format("frames are 0..{}", m_.frames.size() - 1); }

  void frames() {
    m_.frames.resize(d_.frames.size() + 1);
    m_.frames[0].id = 0;
    std::map<std::string, int> vars;
    for (const auto& spec : d_.frames) {
      Frame f = spec.frame;
      if (f.pred < 0 || f.pred >= f.id)
        fail(spec.pred_loc, fmt::format("frame {} 'pred: {}' names no earlier frame (a predecessor is 0 or an earlier "
                                        "frame: 0..{})",
                                        f.id, f.pred, f.id - 1));
      if (f.type == JointType::Fixed) {
        if (f.active) fail(spec.active_loc, fmt::format("frame {} is fixed and cannot be active; remove 'active'", f.id));
        if (!f.var.empty())
          fail(spec.var_loc, fmt::format("frame {} is fixed and has no coordinate; remove 'var: {}'", f.id, f.var));
        if (!f.offset.expr.is_zero())
          fail(f.loc, fmt::format("frame {} is fixed and has no coordinate to offset; put a constant angle into "
                                  "'theta' (or a distance into 'd') instead of 'offset'",
                                  f.id));
      } else {
        if (f.var.empty())
          fail(f.loc, fmt::format("frame {} is a {} joint and needs 'var: NAME' (its coordinate)", f.id,
                                  f.type == JointType::Revolute ? "revolute" : "prismatic"));
        if (vars.count(f.var))
          fail(spec.var_loc, fmt::format("coordinate '{}' of frame {} is already the coordinate of frame {}; names must "
                                         "be unique",
                                         f.var, f.id, vars[f.var]));
        vars[f.var] = f.id;
        if (f.closes >= 0)
          fail(spec.closes_loc, fmt::format("frame {} closes a loop and must be 'joint: fixed' (a virtual frame), not a "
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
      m_.frames[f.id] = f;
    }
    for (const auto& spec : d_.frames) {
      const Frame& f = spec.frame;
      if (f.closes != -1 && (f.closes < 0 || f.closes == f.id || f.closes >= static_cast<int>(m_.frames.size())))
        fail(spec.closes_loc, fmt::format("frame {} 'closes: {}' names no other frame ({})", f.id, f.closes,
                                          f.closes == f.id ? "a frame cannot close onto itself" : frame_range()));
    }
    // coordinates: active in frame order, then passive in frame order
    for (int pass = 0; pass < 2; ++pass)
      for (Frame& f : m_.frames)
        if (f.id > 0 && f.type != JointType::Fixed && f.active == (pass == 0)) {
          f.coord = static_cast<int>(m_.coord_frame.size());
          m_.coord_frame.push_back(f.id);
          m_.coord_name.push_back(f.var);
          (pass == 0 ? m_.n_active : m_.n_passive)++;
        }
    if (m_.n_active == 0) fail(d_.frames.front().frame.loc, "no frame is 'active: true': a robot needs at least one "
                                                            "active (minimal) coordinate");
  }

  /// Warning (not an error: identified parameter sets may violate it) when the inertia about the
  /// centre of mass is not that of a real body.
  void check_physical(const std::string& name, int frame, const std::array<double, 10>& X) {
    const double M = X[9];
    if (!(M > 0)) return;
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
      m_.warnings.push_back(fmt::format("body '{}' (frame {}): the inertia about its centre of mass (principal moments "
                                        "{:.4g}, {:.4g}, {:.4g}) is not physically possible",
                                        name, frame, ev(0), ev(1), ev(2)));
  }

  void bodies() {
    std::map<int, size_t> seen;
    for (size_t i = 0; i < d_.bodies.size(); ++i) {
      const Body& b = d_.bodies[i];
      if (b.frame < 1 || b.frame >= static_cast<int>(m_.frames.size()))
        fail(d_.body_frame_locs[i], fmt::format("body '{}' sits on frame {}, which does not exist (moving frames are "
                                                "1..{})",
                                                b.name, b.frame, m_.frames.size() - 1));
      if (seen.count(b.frame))
        fail(b.loc, fmt::format("frame {} already carries body '{}'; one body per frame (merge their inertial data)",
                                b.frame, d_.bodies[seen[b.frame]].name));
      seen[b.frame] = i;
      check_physical(b.name, b.frame, b.standard);
      m_.bodies.push_back(b);
    }
    std::sort(m_.bodies.begin(), m_.bodies.end(), [](const Body& a, const Body& b) { return a.frame < b.frame; });
  }

  void drives() {
    m_.payload = d_.payload;
    if (m_.payload) check_physical(m_.payload->name, m_.payload->frame, m_.payload->standard);
    if (m_.payload && (m_.payload->frame < 1 || m_.payload->frame >= static_cast<int>(m_.frames.size())))
      fail(d_.payload_frame_loc, fmt::format("payload.frame {} does not exist (moving frames are 1..{})",
                                             m_.payload->frame, m_.frames.size() - 1));
    if (m_.payload) {
      // a payload on a frame without a body: give the frame a body (zero parameters of its own),
      // so the payload's columns exist in the regressor
      const bool has = std::any_of(m_.bodies.begin(), m_.bodies.end(), [&](const Body& b) { return b.frame == m_.payload->frame; });
      if (!has) {
        Body b;
        b.frame = m_.payload->frame;
        b.name = "payload carrier";
        b.loc = m_.payload->loc;
        m_.bodies.push_back(b);
        std::sort(m_.bodies.begin(), m_.bodies.end(), [](const Body& x, const Body& y) { return x.frame < y.frame; });
      }
    }
    std::vector<bool> seen(static_cast<size_t>(m_.n_active), false);
    for (const auto& spec : d_.drives) {
      const int c = m_.coord_index(spec.coord);
      if (c < 0 || c >= m_.n_active)
        fail(spec.drive.loc, fmt::format("drives: '{}' is no active coordinate (drives act on active coordinates: {})",
                                         spec.coord, active_names()));
      if (seen[c]) fail(spec.drive.loc, fmt::format("drives: coordinate '{}' has two drives", spec.coord));
      seen[c] = true;
      Drive dr = spec.drive;
      dr.coord = c;
      m_.drives.push_back(dr);
    }
    std::sort(m_.drives.begin(), m_.drives.end(), [](const Drive& a, const Drive& b) { return a.coord < b.coord; });
  }

  std::string active_names() const {
    std::string s;
    for (int i = 0; i < m_.n_active; ++i) s += (i ? ", " : "") + m_.coord_name[i];
    return s;
  }

  std::vector<int> chain(int f) const {  // f, pred(f), ..., 0
    std::vector<int> c;
    for (int j = f; j >= 0; j = m_.frames[j].pred) {
      c.push_back(j);
      if (j == 0) break;
    }
    return c;
  }

  void loops() {
    for (const Frame& f : m_.frames) {
      if (f.closes < 0) continue;
      Loop L;
      L.index = static_cast<int>(m_.loops.size());
      L.closing = f.id;
      L.target = f.closes;
      const auto ca = chain(L.closing), cb = chain(L.target);
      const std::set<int> sa(ca.begin(), ca.end());
      for (int j : cb)
        if (sa.count(j)) { L.ancestor = j; break; }
      for (int j : ca) { if (j == L.ancestor) break; L.path_a.insert(L.path_a.begin(), j); }
      for (int j : cb) { if (j == L.ancestor) break; L.path_b.insert(L.path_b.begin(), j); }
      // closure cycle: down path a, then up path b
      auto push_const = [&](const Pose<double>& T) {
        if (is_identity(T)) return;
        if (!L.cycle.empty() && !L.cycle.back().is_joint) L.cycle.back().T = L.cycle.back().T * T;
        else L.cycle.push_back({false, T, -1, 1});
      };
      for (int j : L.path_a) {
        const Frame& g = m_.frames[j];
        push_const(g.pre);
        if (g.type != JointType::Fixed) {
          L.cycle.push_back({true, {}, j, 1});
          L.joint_frames.push_back(j);
        }
        push_const(g.post);
      }
      for (auto it = L.path_b.rbegin(); it != L.path_b.rend(); ++it) {
        const Frame& g = m_.frames[*it];
        push_const(g.post.inverse());
        if (g.type != JointType::Fixed) {
          L.cycle.push_back({true, {}, *it, -1});
          L.joint_frames.push_back(*it);
        }
        push_const(g.pre.inverse());
      }
      if (L.joint_frames.empty())
        fail(f.loc, fmt::format("frame {} 'closes: {}': no joint moves between the two frames, so this is no loop; "
                                "remove 'closes' or make a joint on the way passive",
                                L.closing, L.target));
      m_.loops.push_back(L);
    }
    // every passive coordinate must sit in a loop
    for (int c = m_.n_active; c < m_.n(); ++c) {
      const int fr = m_.coord_frame[c];
      bool found = false;
      for (const Loop& L : m_.loops)
        found = found || std::find(L.joint_frames.begin(), L.joint_frames.end(), fr) != L.joint_frames.end();
      if (!found)
        fail(m_.frames[fr].loc, fmt::format("passive coordinate '{}' (frame {}) lies in no closed loop, so nothing "
                                            "determines it: make it 'active: true' or close a loop through it",
                                            m_.coord_name[c], fr));
    }
  }

  void reference() {
    m_.q_ref.assign(static_cast<size_t>(m_.n()), 0.0);
    if (!d_.has_reference) {
      if (!m_.loops.empty())
        fail({}, "missing 'reference: {q: [...], passive: {...}}': a robot with closed loops needs one consistent "
                 "configuration that selects the assembly mode of every loop");
      m_.q_ref_given = m_.q_ref;
      return;
    }
    if (static_cast<int>(d_.reference_q.size()) != m_.n_active) {
      std::string names;
      for (int i = 0; i < m_.n_active; ++i) names += (i ? ", " : "") + m_.coord_name[i];
      fail(d_.reference_q_loc, fmt::format("reference.q: expected {} values ({}), got {}", m_.n_active, names,
                                           d_.reference_q.size()));
    }
    for (int i = 0; i < m_.n_active; ++i) m_.q_ref[i] = d_.reference_q[i];
    std::vector<bool> given(static_cast<size_t>(m_.n()), false);
    for (const auto& v : d_.reference_passive) {
      const int c = m_.coord_index(v.name);
      if (c < 0) fail(v.loc, fmt::format("reference.passive: '{}' is no coordinate of this robot", v.name));
      if (c < m_.n_active)
        fail(v.loc, fmt::format("reference.passive: '{}' is an active coordinate; give it in reference.q", v.name));
      m_.q_ref[c] = v.value;
      given[c] = true;
    }
    std::string missing;
    for (int c = m_.n_active; c < m_.n(); ++c)
      if (!given[c]) missing += (missing.empty() ? "" : ", ") + m_.coord_name[c];
    if (!missing.empty())
      fail(d_.reference_loc, fmt::format("reference.passive misses {}: give every passive coordinate at the "
                                         "reference (approximate values select the assembly mode)",
                                         missing));
    m_.q_ref_given = m_.q_ref;
  }

  void limits() {
    m_.limits.assign(static_cast<size_t>(m_.n_active), std::nullopt);
    for (const auto& l : d_.limits) {
      const int c = m_.coord_index(l.name);
      if (c < 0 || c >= m_.n_active)
        fail(l.loc, fmt::format("limits: '{}' is no active coordinate (limits are given for active coordinates{})",
                                l.name, c >= 0 ? "; it is passive" : ""));
      m_.limits[c] = std::array<double, 2>{l.lo, l.hi};
      if (m_.q_ref[c] < l.lo || m_.q_ref[c] > l.hi)
        m_.warnings.push_back(fmt::format("reference {} = {:.6g} lies outside its limits [{:.6g}, {:.6g}]", l.name,
                                          m_.q_ref[c], l.lo, l.hi));
    }
  }

  /// Plane detection from the joint axes (structural: constant over the loop's motion).
  void planarity(Loop& L, const std::vector<Pose<double>>& T0) {
    const Pose<double> Tinv = T0[L.ancestor].inverse();
    Vec3<double> n{0, 0, 0};
    bool have = false;
    for (int j : L.joint_frames)
      if (m_.frames[j].type == JointType::Revolute) {
        n = (Tinv * T0[j]).R.col(2);
        have = true;
        break;
      }
    bool planar = have;
    for (int j : L.joint_frames) {
      const Vec3<double> z = (Tinv * T0[j]).R.col(2);
      if (m_.frames[j].type == JointType::Revolute) {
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
        fail(m_.frames[L.closing].loc,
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

  void refine_reference() {
    const auto T0 = forward_kinematics(m_, m_.q_ref);
    m_.n_constraint_eq = 0;
    for (Loop& L : m_.loops) {
      planarity(L, T0);
      m_.n_constraint_eq += L.n_eq;
    }
    if (m_.loops.empty()) return;
    const std::vector<double> q1(m_.q_ref.begin(), m_.q_ref.begin() + m_.n_active);
    std::vector<double> q;
    try {
      q = newton_passive(m_, q1, m_.q_ref);
    } catch (const NumericalError& e) {
      fail(d_.reference_loc, fmt::format("the reference is not consistent: starting from its passive values, {}",
                                         std::string(e.what()).substr(7)));
    }
    for (int c = m_.n_active; c < m_.n(); ++c) {
      const double dev = std::abs(q[c] - m_.q_ref[c]);
      if (dev > 0.01)
        fail(d_.reference_loc,
             fmt::format("the reference is not consistent: the loops close with {} = {:.6g}, not at the given {:.6g} "
                         "(difference {:.4g} > 0.01); correct reference.passive (the given values select the assembly "
                         "mode and must lie within 0.01 of the closed configuration)",
                         m_.coord_name[c], q[c], m_.q_ref[c], dev));
    }
    m_.q_ref = q;
    const auto T = forward_kinematics(m_, q);
    for (const Loop& L : m_.loops) {
      const double err = loop_closure_error(m_, L, T);
      if (err > 1e-9)
        fail(d_.reference_loc, fmt::format("loop {} (frame {} closes frame {}) does not close at the reference: 6-D "
                                           "closure error {:.3g} after solving its constraints",
                                           L.index + 1, L.closing, L.target, err));
    }
  }

  void mobility() {
    if (m_.loops.empty()) return;
    const Eigen::MatrixXd J = constraint_jacobian(m_, m_.q_ref);
    auto rank = [](const Eigen::MatrixXd& A) {
      if (A.size() == 0) return 0;
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
      const auto& sv = svd.singularValues();
      const double tol = 1e-9 * std::max(1.0, sv(0));
      return static_cast<int>((sv.array() > tol).count());
    };
    m_.constraint_rank = rank(J);
    m_.passive_rank = rank(J.rightCols(m_.n_passive));
    if (m_.passive_rank < m_.n_passive)
      fail(d_.reference_loc,
           fmt::format("mobility check failed: the {} independent loop-closure equations determine only {} of the {} "
                       "passive coordinates at the reference (rank J2 = {}); the mechanism has more degrees of freedom "
                       "than active coordinates (or the reference is a singular pose): make a joint active or close "
                       "another loop",
                       m_.constraint_rank, m_.passive_rank, m_.n_passive, m_.passive_rank));
  }

  void axis_warnings() {
    const auto T0 = forward_kinematics(m_, m_.q_ref);
    std::vector<int> joints;
    for (const Frame& f : m_.frames)
      if (f.id > 0 && f.type != JointType::Fixed) joints.push_back(f.id);
    for (size_t i = 0; i < joints.size(); ++i)
      for (size_t k = i + 1; k < joints.size(); ++k) {
        const Vec3<double> zi = T0[joints[i]].R.col(2), zk = T0[joints[k]].R.col(2);
        const double ang = std::asin(std::min(1.0, norm(cross(zi, zk))));
        if (ang > kParallelTol && ang < kNearParallel)
          m_.warnings.push_back(fmt::format(
              "axes of frame {} ({}) and frame {} ({}) are parallel within {:.3g} rad but not exactly: a nearly "
              "degenerate geometry (e.g. rounded angle constants) that can change parameter counts; write the "
              "constants exactly if the axes are meant to be parallel",
              joints[i], m_.frames[joints[i]].var, joints[k], m_.frames[joints[k]].var, ang));
      }
  }

  void classify() {
    const auto T0 = forward_kinematics(m_, m_.q_ref);
    for (Loop& L : m_.loops) {
      if (!L.planar) continue;
      bool all_rev = true;
      for (int j : L.joint_frames) all_rev = all_rev && m_.frames[j].type == JointType::Revolute;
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
        if (norm(piv[i].second - piv[(i + k - 1) % k].second) > kPointTol) { start = i; break; }
      for (size_t r = 0; r < k; ++r) {
        const auto& pv = piv[(start + r) % k];
        if (!L.vertices.empty() && norm(L.vertices.back().position - pv.second) <= kPointTol)
          L.vertices.back().frames.push_back(pv.first);
        else
          L.vertices.push_back({{pv.first}, pv.second});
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

  /// Unknown state at the reference for comparing branches.
  double plan_distance(const Loop& L, const CoordState<double>& st) const {
    double dmax = 0;
    for (int c : L.solves) {
      if (m_.is_revolute(c)) {
        dmax = std::max(dmax, std::abs(st[c].c - std::cos(m_.q_ref[c])));
        dmax = std::max(dmax, std::abs(st[c].s - std::sin(m_.q_ref[c])));
      } else {
        dmax = std::max(dmax, std::abs(st[c].x - m_.q_ref[c]));
      }
    }
    return dmax;
  }

  bool parallelogram_plan(Loop& L, const std::vector<bool>& known) {
    if (L.cls != LoopClass::Parallelogram) return false;
    // parallel (not crossed) mode: opposite edge vectors cancel
    std::vector<Vec3<double>> E;
    for (size_t i = 0; i < 4; ++i) E.push_back(L.vertices[(i + 1) % 4].position - L.vertices[i].position);
    const double scale = *std::max_element(L.sides.begin(), L.sides.end());
    if (norm(E[0] + E[2]) > 1e-9 * scale || norm(E[1] + E[3]) > 1e-9 * scale) return false;
    // joint weights w_j = dir * (z_j . n): rotation of the joint about the loop normal
    const auto T0 = forward_kinematics(m_, m_.q_ref);
    const Pose<double> Tinv = T0[L.ancestor].inverse();
    std::map<int, double> w;
    for (const CycleElement& e : L.cycle)
      if (e.is_joint) w[e.frame] = e.dir * dot((Tinv * T0[e.frame]).R.col(2), L.normal);
    // rows: V2+V3, V3+V4, all (opposite links parallel, rotation closure)
    std::vector<std::set<int>> groups = {{1, 2}, {2, 3}, {0, 1, 2, 3}};
    std::vector<int> ucoords, kcoords;
    for (int j : L.joint_frames) (known[m_.frames[j].coord] ? kcoords : ucoords).push_back(m_.frames[j].coord);
    Eigen::Matrix3d Au = Eigen::Matrix3d::Zero();
    Eigen::MatrixXd Ak = Eigen::MatrixXd::Zero(3, static_cast<Eigen::Index>(kcoords.size()));
    for (int r = 0; r < 3; ++r)
      for (int vi : groups[r])
        for (int j : L.vertices[vi].frames) {
          const int c = m_.frames[j].coord;
          auto iu = std::find(ucoords.begin(), ucoords.end(), c);
          if (iu != ucoords.end()) Au(r, iu - ucoords.begin()) += w[j];
          else Ak(r, std::find(kcoords.begin(), kcoords.end(), c) - kcoords.begin()) += w[j];
        }
    if (std::abs(Au.determinant()) < 0.5) return false;
    const Eigen::MatrixXd Sm = -Au.inverse() * Ak;
    ExplicitPlan P;
    P.kind = ExplicitPlan::Kind::Parallelogram;
    P.unknown_coords = ucoords;
    P.known_coords = kcoords;
    for (int u = 0; u < 3; ++u) {
      std::vector<int> row;
      double cu = m_.q_ref[ucoords[u]];
      for (size_t k = 0; k < kcoords.size(); ++k) {
        const double v = Sm(u, static_cast<Eigen::Index>(k));
        if (std::abs(v - std::round(v)) > 1e-9) return false;
        row.push_back(static_cast<int>(std::round(v)));
        cu -= row.back() * m_.q_ref[kcoords[k]];
      }
      // rounding noise of the refined reference: snap to a nearby multiple of pi/2 (|error| < 1e-12)
      const double quarter = std::round(cu / (M_PI / 2));
      if (std::abs(cu - quarter * M_PI / 2) < 1e-12) cu = quarter * M_PI / 2;
      P.S.push_back(row);
      P.c.push_back(cu);
    }
    L.plan = P;
    return true;
  }

  void triangle_plan(Loop& L, const std::vector<bool>& known) {
    ExplicitPlan P;
    P.kind = ExplicitPlan::Kind::CircleCircle;
    int k = 0, prismatic = 0;
    for (size_t i = 0; i < L.cycle.size(); ++i) {
      const CycleElement& e = L.cycle[i];
      if (!e.is_joint || known[m_.frames[e.frame].coord]) continue;
      if (m_.frames[e.frame].type == JointType::Prismatic) {
        P.prismatic = k;
        ++prismatic;
      }
      P.elem[k++] = static_cast<int>(i);
    }
    if (prismatic > 1) {
      L.plan.reason = "two unknown prismatic joints (only circle-circle and circle-line eliminations are implemented)";
      return;
    }
    if (prismatic == 1) P.kind = ExplicitPlan::Kind::CircleLine;
    P.rotation = P.prismatic == 1 ? 2 : 1;
    // the loop normal in F1 (frame before U1)
    CoordState<double> st = state_from_coordinates(m_, m_.q_ref);
    const Pose<double> F1 = detail::cycle_product(m_, L, st, 0, P.elem[0]);
    P.normal_f1 = F1.R.transpose() * L.normal;
    // branch: the one that reproduces the reference
    double dist[2];
    for (int b = 0; b < 2; ++b) {
      P.branch = b == 0 ? 1 : -1;
      L.plan = P;
      CoordState<double> s2 = st;
      try {
        detail::solve_triangle(m_, L, s2);
        dist[b] = plan_distance(L, s2);
      } catch (const NumericalError&) {
        dist[b] = 1e300;
      }
    }
    P.branch = dist[0] <= dist[1] ? 1 : -1;
    const double best = std::min(dist[0], dist[1]), other = std::max(dist[0], dist[1]);
    P.branch_margin = other;
    L.plan = P;
    if (best > 1e-8) {
      L.plan = ExplicitPlan{};
      L.plan.reason = fmt::format("the circle intersection does not reproduce the reference (deviation {:.3g})", best);
      return;
    }
    if (other < 1e-6)
      m_.warnings.push_back(fmt::format("loop {}: the reference is (nearly) a singular pose, both intersection "
                                        "branches coincide there (distance {:.3g}); choose a reference away from it",
                                        L.index + 1, other));
  }

  void explicit_plans() {
    std::vector<bool> known(static_cast<size_t>(m_.n()), false);
    for (int i = 0; i < m_.n_active; ++i) known[i] = true;
    std::vector<bool> done(m_.loops.size(), false);
    bool progress = true;
    while (progress) {
      progress = false;
      for (Loop& L : m_.loops) {
        if (done[L.index]) continue;
        std::vector<int> unknown;
        for (int j : L.joint_frames)
          if (!known[m_.frames[j].coord]) unknown.push_back(m_.frames[j].coord);
        if (!L.planar || static_cast<int>(unknown.size()) != 3) continue;
        L.solves = unknown;
        if (!opt_.parallelogram_identities || !parallelogram_plan(L, known)) triangle_plan(L, known);
        if (L.plan.kind == ExplicitPlan::Kind::None) continue;
        done[L.index] = true;
        m_.explicit_order.push_back(L.index);
        for (int c : unknown) known[c] = true;
        progress = true;
      }
    }
    for (Loop& L : m_.loops) {
      if (done[L.index] || !L.plan.reason.empty()) continue;
      int unknown = 0;
      for (int j : L.joint_frames) unknown += known[m_.frames[j].coord] ? 0 : 1;
      if (!L.planar) L.plan.reason = "a spatial loop (joint axes not all parallel): no circle-intersection form";
      else
        L.plan.reason = fmt::format("{} unknown joints after the other loops are solved (an explicit elimination needs "
                                    "exactly 3)",
                                    unknown);
    }
    m_.has_explicit = m_.explicit_order.size() == m_.loops.size();
    if (!m_.has_explicit) {
      m_.explicit_order.clear();
      return;
    }
    // self-check at the reference: the explicit solution reproduces it
    const std::vector<double> q1(m_.q_ref.begin(), m_.q_ref.begin() + m_.n_active);
    const auto st = solve_explicit(m_, q1, ExplicitMode::DE);
    for (int c = m_.n_active; c < m_.n(); ++c)
      if (std::abs(st[c].x - m_.q_ref[c]) > 1e-8)
        throw std::logic_error(fmt::format("explicit solution misses the reference at {}: {} vs {}", m_.coord_name[c],
                                           st[c].x, m_.q_ref[c]));
  }

  void constant_usage() {
    std::vector<GiNaC::ex> used;
    for (const Frame& f : m_.frames)
      for (const Param* p : {&f.offset, &f.beta, &f.b, &f.alpha, &f.a, &f.theta, &f.d}) used.push_back(p->expr);
    for (auto it = m_.constants.rbegin(); it != m_.constants.rend(); ++it) {
      for (const auto& e : used)
        if (e.has(it->symbol)) { it->used = true; break; }
      if (it->used) used.push_back(it->expr);
    }
  }

  const Description& d_;
  BuildOptions opt_;
  Model m_;
};

}  // namespace

Model build_model(const Description& d, const BuildOptions& options) { return Builder(d, options).build(); }

}  // namespace loopdyn
