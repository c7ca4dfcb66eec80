#pragma once
/// \file view_scene.hpp
/// What `loopdyn view` draws: the robot as link segments between its frames' origins (the modified
/// Denavit-Hartenberg path b, a, d of each frame), the joint axes (active, passive, cut), the loops,
/// the bodies' centres of mass and the payload, and the poses of every frame along a motion of the
/// active coordinates with the passive coordinates from loopdyn's loop solution. Written as a
/// self-contained HTML page with three.js (view_page) or as a static SVG sketch at one sample
/// (view_svg).

#include <optional>
#include <string>
#include <vector>

#include "loopdyn/kinematics/solve_point.hpp"
#include "loopdyn/math/pose.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn::cli {

/// A point fixed in a frame (its coordinates in that frame's axes, m).
struct ScenePoint {
  int frame = 0;
  Vec3<double> local{0, 0, 0};
};

/// A straight piece of a link, fixed in the body of frame `body` (a slide moves with `b`'s frame).
/// Each frame j contributes up to three: along z of its predecessor p by b (after the rotation
/// beta), along the common normal by a (after alpha), and along its own axis by d (and q, prismatic).
struct SceneSegment {
  ScenePoint a, b;
  int body = 0;        ///< the frame whose body carries it (the predecessor p of the frame it leads to)
  int to_frame = 0;    ///< the frame it leads to
  int loop = -1;       ///< the first loop (index into Model::loops) whose path contains to_frame, else -1
  bool slide = false;  ///< the joint stroke of a prismatic frame
};

/// A joint axis (z of a frame with a joint), or the cut of a loop (a virtual frame).
struct SceneJoint {
  int frame = 0;
  std::string var;  ///< the coordinate name
  bool active = false, prismatic = false;
  int loop = -1;  ///< the first loop the joint belongs to, else -1
};

/// A centre of mass: a body's or the payload's.
struct SceneMass {
  std::string name;
  ScenePoint at;
  double mass = 0;
};

/// One loop: its closing (virtual) frame, the frame it must coincide with, and its class.
struct SceneLoop {
  int index = 0;  ///< 1-based, as loopdyn check numbers them
  int closing = 0, target = 0;
  std::string kind;  ///< "four-bar", "parallelogram", "spatial loop", ...
  std::vector<int> joints;
};

/// The motion's samples: time, all coordinates, every frame's pose in the base frame.
struct SceneSample {
  double t = 0;
  std::vector<double> q;
  std::vector<Pose<double>> frames;
};

struct Scene {
  std::string robot, file;
  std::string motion;                    ///< one line: what the samples are (the reference, a move, a recording)
  std::vector<std::string> frame_label;  ///< per frame: "0", "1 (q1)", "11 (closes 9)"
  std::vector<std::string> coord_name;
  int n_active = 0;
  std::vector<bool> revolute;  ///< per coordinate
  std::vector<SceneSegment> segments;
  std::vector<SceneJoint> joints;
  std::vector<SceneMass> masses;
  std::optional<SceneMass> payload;
  std::vector<SceneLoop> loops;
  std::vector<SceneSample> samples;
  std::vector<std::string> warnings;  ///< of the loop solution (near a singular pose), once per kind
  double size = 1;                    ///< the largest extent of the robot over the motion (m), for the sizes drawn
};

/// The scene of `model` along the active coordinates `q1` (one entry of n_active values per
/// sample at times `t`), the passive ones from solve_point(method, options), each sample
/// continuing from the one before (the first from the reference). Throws NumericalError naming the
/// sample's time and pose when a loop cannot close there.
Scene make_scene(const Model& model, const std::vector<double>& t, const std::vector<std::vector<double>>& q1,
                 KinematicsMethod method, const ExplicitOptions& options, const std::string& motion);

/// The positions of `p` at every sample (base frame).
Vec3<double> world(const SceneSample& s, const ScenePoint& p);

/// The scene's data as JSON text (what the page's script reads), safe inside a <script> element
/// (script_json): positions rounded to 0.1 um and rotations to 1e-7, so that a page of a
/// 2000-sample motion stays a few MB.
std::string scene_json(const Scene& scene);

/// The self-contained HTML page: three.js and its OrbitControls and CSS2DRenderer inlined from
/// `three_dir` (Debian's libjs-three: /usr/share/javascript/three). Throws InputError naming the
/// package when a file is missing.
std::string view_page(const Scene& scene, const std::string& three_dir, const std::string& marker);

/// A static SVG sketch of the sample `k`: an orthographic view from `azimuth` and `elevation`
/// (degrees; z up), links drawn back to front, joints, cuts, centres of mass, frame labels.
std::string view_svg(const Scene& scene, size_t k, double azimuth, double elevation, const std::string& marker);

}  // namespace loopdyn::cli
