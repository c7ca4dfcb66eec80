#include "view_scene.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/errors.hpp"

namespace loopdyn::cli {

using nlohmann::json;

namespace {

const char* loop_kind(const Loop& l) {
  switch (l.cls) {
    case LoopClass::FourBar: return "four-bar";
    case LoopClass::Parallelogram: return "parallelogram";
    case LoopClass::General: break;
  }
  return l.planar ? "planar loop" : "spatial loop";
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

/// The first loop whose closing or target path runs through `frame`, else -1.
int loop_of_path(const Model& m, int frame) {
  for (size_t l = 0; l < m.loops.size(); ++l)
    if (contains(m.loops[l].path_a, frame) || contains(m.loops[l].path_b, frame)) return static_cast<int>(l);
  return -1;
}

int loop_of_joint(const Model& m, int frame) {
  for (size_t l = 0; l < m.loops.size(); ++l)
    if (contains(m.loops[l].joint_frames, frame)) return static_cast<int>(l);
  return -1;
}

/// Rounded to a multiple of `unit` (and -0 to 0), so that the JSON text is short.
double rounded(double v, double unit) {
  const double r = std::round(v / unit) * unit;
  return r == 0 ? 0.0 : r;
}

}  // namespace

Vec3<double> world(const SceneSample& s, const ScenePoint& p) { return s.frames[p.frame].apply(p.local); }

Scene make_scene(const Model& model, const std::vector<double>& t, const std::vector<std::vector<double>>& q1,
                 KinematicsMethod method, const ExplicitOptions& options, const std::string& motion) {
  Scene sc;
  sc.robot = model.name;
  sc.file = model.file;
  sc.motion = motion;
  sc.coord_name = model.coord_name;
  sc.n_active = model.n_active;
  for (int i = 0; i < model.n(); ++i) sc.revolute.push_back(model.is_revolute(i));
  for (const Frame& f : model.frames) {
    std::string label = std::to_string(f.id);
    if (!f.var.empty()) label += " (" + f.var + ")";
    if (f.closes >= 0) label += fmt::format(" (closes {})", f.closes);
    sc.frame_label.push_back(label);
  }
  // the links: per frame j with predecessor p, the MDH path in p's axes: b along z (the rotation
  // beta about z leaves that axis in place), a along the common normal after beta, d along z_j
  for (const Frame& f : model.frames) {
    if (f.pred < 0) continue;
    const double cb = std::cos(f.beta.value), sb = std::sin(f.beta.value);
    const Vec3<double> A{0, 0, f.b.value};
    const Vec3<double> B{f.a.value * cb, f.a.value * sb, f.b.value};
    const int loop = loop_of_path(model, f.id);
    const auto add = [&](ScenePoint a, ScenePoint b, bool slide) {
      sc.segments.push_back({a, b, f.pred, f.id, loop, slide});
    };
    const Vec3<double> zero{0, 0, 0};
    if (std::abs(f.b.value) > 1e-9) add({f.pred, zero}, {f.pred, A}, false);
    if (std::abs(f.a.value) > 1e-9) add({f.pred, A}, {f.pred, B}, false);
    // along the joint axis to the origin of j: fixed in p for a revolute or fixed frame, the
    // stroke for a prismatic one (drawn when it is long enough to see at some sample)
    add({f.pred, B}, {f.id, zero}, f.type == JointType::Prismatic);
  }
  for (const Frame& f : model.frames) {
    if (f.type == JointType::Fixed) continue;
    sc.joints.push_back({f.id, f.var, f.active, f.type == JointType::Prismatic, loop_of_joint(model, f.id)});
  }
  for (const Body& b : model.bodies) {
    const auto& X = b.standard;
    if (X[9] <= 0) continue;
    sc.masses.push_back({b.name, {b.frame, {X[6] / X[9], X[7] / X[9], X[8] / X[9]}}, X[9]});
  }
  if (model.payload && model.payload->standard[9] > 0) {
    const auto& X = model.payload->standard;
    sc.payload = SceneMass{model.payload->name, {model.payload->frame, {X[6] / X[9], X[7] / X[9], X[8] / X[9]}}, X[9]};
  }
  for (const Loop& l : model.loops)
    sc.loops.push_back({l.index + 1, l.closing, l.target, loop_kind(l), l.joint_frames});

  // the motion, solved sample by sample
  std::set<std::string> seen;
  std::vector<double> previous = model.q_ref;
  for (size_t k = 0; k < q1.size(); ++k) {
    PointSolution p;
    try {
      p = solve_point(model, q1[k], {}, {}, method, options, previous);
    } catch (const NumericalError& e) {
      std::string pose;
      for (int i = 0; i < model.n_active; ++i)
        pose += fmt::format("{}{} = {:.6g}", i ? ", " : "", model.coord_name[i], q1[k][i]);
      std::string why = e.what();
      if (why.rfind("error: ", 0) == 0) why = why.substr(7);
      throw NumericalError(fmt::format("error: the loops cannot be solved at sample {} of the motion (t = {:.6g} s; "
                                       "{}): {}",
                                       k + 1, t[k], pose, why));
    }
    for (const std::string& w : p.warnings)
      if (seen.insert(w.substr(0, w.find(':'))).second)
        sc.warnings.push_back(fmt::format("at t = {:.6g} s: {}", t[k], w));
    previous = p.q;
    sc.samples.push_back({t[k], p.q, forward_kinematics(model, p.q)});
  }
  // the extent over the whole motion
  Vec3<double> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const SceneSample& s : sc.samples)
    for (const Pose<double>& T : s.frames)
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], T.p[i]);
        hi[i] = std::max(hi[i], T.p[i]);
      }
  double extent = 0;
  for (int i = 0; i < 3; ++i) extent = std::max(extent, hi[i] - lo[i]);
  sc.size = std::max(extent, 0.1);
  return sc;
}

std::string scene_json(const Scene& sc) {
  json j;
  j["robot"] = sc.robot;
  j["file"] = sc.file;
  j["motion"] = sc.motion;
  j["frames"] = sc.frame_label;
  j["coords"] = sc.coord_name;
  j["n_active"] = sc.n_active;
  j["revolute"] = sc.revolute;
  j["size"] = sc.size;
  j["warnings"] = sc.warnings;
  const auto point = [](const ScenePoint& p) {
    return json::array({p.frame, rounded(p.local.x, 1e-7), rounded(p.local.y, 1e-7), rounded(p.local.z, 1e-7)});
  };
  j["segments"] = json::array();
  for (const SceneSegment& s : sc.segments)
    j["segments"].push_back({{"a", point(s.a)},
                             {"b", point(s.b)},
                             {"body", s.body},
                             {"to", s.to_frame},
                             {"loop", s.loop},
                             {"slide", s.slide}});
  j["joints"] = json::array();
  for (const SceneJoint& q : sc.joints)
    j["joints"].push_back(
        {{"frame", q.frame}, {"var", q.var}, {"active", q.active}, {"prismatic", q.prismatic}, {"loop", q.loop}});
  j["masses"] = json::array();
  for (const SceneMass& m : sc.masses) j["masses"].push_back({{"name", m.name}, {"at", point(m.at)}, {"mass", m.mass}});
  if (sc.payload)
    j["payload"] = {{"name", sc.payload->name}, {"at", point(sc.payload->at)}, {"mass", sc.payload->mass}};
  j["loops"] = json::array();
  for (const SceneLoop& l : sc.loops)
    j["loops"].push_back(
        {{"index", l.index}, {"closing", l.closing}, {"target", l.target}, {"kind", l.kind}, {"joints", l.joints}});
  json t = json::array(), q = json::array(), poses = json::array();
  for (const SceneSample& s : sc.samples) {
    t.push_back(rounded(s.t, 1e-9));
    json qs = json::array();
    for (double v : s.q) qs.push_back(rounded(v, 1e-9));
    q.push_back(qs);
    json ps = json::array();
    for (const Pose<double>& T : s.frames) {
      json e = json::array();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) e.push_back(rounded(T.R.m[r][c], 1e-7));
      for (int i = 0; i < 3; ++i) e.push_back(rounded(T.p[i], 1e-7));
      ps.push_back(e);
    }
    poses.push_back(ps);
  }
  j["t"] = t;
  j["q"] = q;
  j["poses"] = poses;
  return script_json(j);
}

}  // namespace loopdyn::cli
