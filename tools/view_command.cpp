#include "view_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/version.hpp"
#include "owned_files.hpp"
#include "view_scene.hpp"

namespace loopdyn::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// At most this many samples go into a page (a longer motion is thinned evenly; the page of a
/// 13-frame robot takes about 1 kB per sample) ...
constexpr size_t kMaxPageSamples = 3000;
/// ... and at most this many frame poses (samples x frames: about 100 bytes each, 12 MB), so that
/// a robot of 10 000 frames gets a page of a few samples instead of gigabytes.
constexpr size_t kMaxPagePoses = 120000;

/// The most samples a page of `m` holds: kMaxPageSamples, fewer for a robot of more than 40 frames.
size_t max_page_samples(const Model& m) {
  return std::max<size_t>(1, std::min(kMaxPageSamples, kMaxPagePoses / std::max<size_t>(1, m.frames.size())));
}

std::string three_dir() {
  const char* env = std::getenv("LOOPDYN_THREE_DIR");
  return env && *env ? env : "/usr/share/javascript/three";
}

/// "q1 = 0, q2 = 1.5708" of an active pose; past 8 coordinates "..., q8 = 0 and 9992 more".
std::string pose_text(const Model& m, const std::vector<double>& q1) {
  constexpr int kListed = 8;
  std::string s;
  for (int i = 0; i < m.n_active && i < kListed; ++i)
    s += fmt::format("{}{} = {:.6g}", i ? ", " : "", m.coord_name[i], q1[i]);
  if (m.n_active > kListed) s += fmt::format(" and {} more", m.n_active - kListed);
  return s;
}

}  // namespace

CLI::App* add_view_command(CLI::App& app, ViewArgs& a) {
  CLI::App* c = add_robot_command(
      app, "view",
      "The robot in 3D: a self-contained HTML page (three.js; opens offline) with links, joint axes, frames, the "
      "loops and their cuts, centres of mass and the payload, animating a move or a recording with loopdyn's loop "
      "solution; --svg: a static sketch at one pose",
      a);
  c->add_option("--out", a.out, "directory for the page (ROBOT.html; created when missing)")
      ->check(non_empty("a directory"));
  c->add_option("--svg", a.svg, "also (or only) a static SVG sketch of the first pose into this file")
      ->check(non_empty("an SVG file"));
  CLI::Option* q = c->add_option("--q", a.q,
                                 "one pose of the active coordinates, comma-separated (default: the "
                                 "reference)");
  CLI::Option* from = c->add_option("--from", a.from,
                                    "start of a quintic move, comma-separated (default: the "
                                    "reference)");
  CLI::Option* to = c->add_option("--to", a.to, "end of a quintic move, comma-separated");
  c->add_option("--duration", a.duration, "duration of the move in s (default 2)")->check(positive("seconds"));
  c->add_option("--steps", a.steps,
                "intervals of the move (default 100; more than a page holds, at most 3000 samples, are shown at "
                "that many)")
      ->check(at_least(1));
  CLI::Option* traj =
      c->add_option("--trajectory", a.trajectory,
                    "a motion to animate: CSV (or .mat) with t and the active coordinates, the format of identify "
                    "and simulate (other columns are ignored)")
          ->check(non_empty("a CSV file"));
  q->excludes(from)->excludes(to)->excludes(traj);
  traj->excludes(from)->excludes(to);
  from->needs(to);
  c->add_option("--azimuth", a.azimuth, "the SVG's view direction about z, degrees (default -55)");
  c->add_option("--elevation", a.elevation, "the SVG's view elevation, degrees (default 22)");
  add_method_option(c, a.method);
  c->add_flag("--force", a.force, "overwrite files loopdyn did not write");
  return c;
}

int run_view(const ViewArgs& a) {
  if (a.out.empty() && a.svg.empty())
    throw InputError("error: view writes a page (--out DIR) or a sketch (--svg FILE): give at least one");
  if (!std::isfinite(a.azimuth) || !std::isfinite(a.elevation) || std::abs(a.elevation) > 90)
    throw InputError(fmt::format("error: --azimuth {} --elevation {}: need finite angles in degrees, the elevation "
                                 "within [-90, 90]",
                                 a.azimuth, a.elevation));
  const Model model = load_model(a.file);
  const ExplicitOptions eo = a.explicit_options();
  const KinematicsMethod method = a.method.resolve(model, eo);
  require_explicit(model, method, eo);
  // every target checked before the work and before writing any
  const std::string page_name = default_id(a.file) + ".html";
  if (!a.out.empty()) check_owned_files("--out", a.out, {page_name}, a.force);
  if (!a.svg.empty()) check_owned_file("--svg", a.svg, a.force);
  const auto n1 = static_cast<size_t>(model.n_active);
  const std::vector<double> ref(model.q_ref.begin(), model.q_ref.begin() + model.n_active);

  std::vector<double> t;
  std::vector<std::vector<double>> q1;
  std::string motion;
  std::vector<std::string> warnings;
  const size_t max_samples = max_page_samples(model);
  if (!a.to.empty()) {
    const std::vector<double> qa = a.from.empty() ? ref : parse_vector(a.from, n1, "--from");
    const std::vector<double> qb = parse_vector(a.to, n1, "--to");
    warnings = limit_warnings(model, qa);
    for (const auto& w : limit_warnings(model, qb)) warnings.push_back(w);
    // more steps than a page holds: the same move at fewer, evenly spaced samples (both ends kept)
    const int steps = std::min(a.steps, std::max(1, static_cast<int>(max_samples) - 1));
    // the quintic of loopdyn trajectory: s = 10 tau^3 - 15 tau^4 + 6 tau^5
    for (int k = 0; k <= steps; ++k) {
      const double tau = static_cast<double>(k) / steps;
      const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      std::vector<double> q(n1);
      for (size_t i = 0; i < n1; ++i) q[i] = qa[i] + s * (qb[i] - qa[i]);
      t.push_back(tau * a.duration);
      q1.push_back(q);
    }
    motion =
        fmt::format("quintic move in {:.6g} s from {} to {}{}", a.duration, pose_text(model, qa), pose_text(model, qb),
                    steps < a.steps ? fmt::format("; --steps {} shown at {} steps, the most a page of this robot "
                                                  "holds ({} samples)",
                                                  a.steps, steps, max_samples)
                                    : "");
  } else if (!a.trajectory.empty()) {
    RecordingOptions ro;
    ro.torques = false;
    const Recording r = read_recording(model, a.trajectory, ro);
    const size_t n = static_cast<size_t>(r.samples());
    const size_t stride = (n + max_samples - 1) / max_samples;
    for (size_t k = 0; k < n; k += stride) {
      t.push_back(r.t[static_cast<Eigen::Index>(k)]);
      std::vector<double> q(n1);
      for (size_t i = 0; i < n1; ++i) q[i] = r.q(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i));
      q1.push_back(q);
    }
    // the sample count follows in the summary line; a thinned recording says so here
    motion = fmt::format("{} ({:.6g} s{})", fs::path(a.trajectory).filename().string(), r.t[r.samples() - 1] - r.t[0],
                         stride > 1 ? fmt::format("; {} samples recorded, one in {} shown", n, stride) : "");
    for (const std::string& w : r.warnings) warnings.push_back(w);
    for (const std::string& note : r.notes) warnings.push_back(a.trajectory + ": " + note);
    for (size_t k = 0; k < q1.size(); ++k)
      if (const auto w = limit_warnings(model, q1[k]); !w.empty()) {
        warnings.push_back(fmt::format("at t = {:.6g} s (the first sample outside the limits): {}", t[k], w.front()));
        break;
      }
  } else {
    const std::vector<double> q = a.q.empty() ? ref : parse_vector(a.q, n1, "--q");
    warnings = limit_warnings(model, q);
    t.push_back(0);
    q1.push_back(q);
    motion = a.q.empty() ? "the reference configuration: " + pose_text(model, q) : "the pose " + pose_text(model, q);
  }
  const Scene scene = make_scene(model, t, q1, method, eo, motion);
  for (const std::string& w : scene.warnings) warnings.push_back(w);
  const std::string marker =
      fmt::format("{} {} (loopdyn view); regenerate instead of editing", kOwnedFileMarker, version());
  json files = json::array();
  std::string page_written, svg_written;
  if (!a.out.empty()) {
    const std::string page = view_page(scene, three_dir(), marker);
    page_written = write_owned_files("--out", a.out, {{page_name, page}}, a.force).front();
    files.push_back({{"file", page_written}, {"bytes", page.size()}, {"kind", "page"}});
  }
  if (!a.svg.empty()) {
    const std::string svg = view_svg(scene, 0, a.azimuth, a.elevation, marker);
    svg_written = write_owned_file("--svg", a.svg, svg, a.force).front();
    files.push_back({{"file", svg_written}, {"bytes", svg.size()}, {"kind", "svg"}});
  }
  if (a.as_json) {
    std::cout << json_text({{"robot", model.name},
                            {"method", method_name(method)},
                            {"motion", motion},
                            {"samples", scene.samples.size()},
                            {"files", files},
                            {"warnings", warnings}})
              << "\n";
  } else {
    std::cout << fmt::format("{}: {} ({} sample{}, by {})\n", model.name, motion, scene.samples.size(),
                             scene.samples.size() == 1 ? "" : "s", method_name(method));
    if (!page_written.empty())
      std::cout << fmt::format("  3D view: {} (open it in a browser; it needs no network)\n", page_written);
    if (!svg_written.empty()) std::cout << fmt::format("  sketch:  {}\n", svg_written);
  }
  print_warnings(warnings);
  return 0;
}

}  // namespace loopdyn::cli
