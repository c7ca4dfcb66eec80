// loopdyn view: the scene against an independent modified-DH product (Eigen), the loops closed at
// every sample, the page's data read back, the page and the sketch in headless Chromium, and the
// command line.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "loopdyn/build/load_model.hpp"
#include "support/browser.hpp"
#include "support/test_support.hpp"
#include "view_scene.hpp"

namespace loopdyn::test {
namespace {

namespace fs = std::filesystem;
using cli::Scene;

fs::path temp_dir() { return process_temp_dir("loopdyn_view_test"); }

CliRun run(const std::string& args) { return run_cli(args, temp_dir()); }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

/// T(pred -> j) from the frame's parameters, independently of loopdyn's Pose:
/// Rz(beta) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d), theta += q + offset (revolute) or d += q + offset.
Eigen::Isometry3d mdh(const Frame& f, double q) {
  double theta = f.theta.value, d = f.d.value;
  if (f.type == JointType::Revolute) theta += q + f.offset.value;
  if (f.type == JointType::Prismatic) d += q + f.offset.value;
  return Eigen::Isometry3d(Eigen::AngleAxisd(f.beta.value, Eigen::Vector3d::UnitZ())) *
         Eigen::Translation3d(0, 0, f.b.value) * Eigen::AngleAxisd(f.alpha.value, Eigen::Vector3d::UnitX()) *
         Eigen::Translation3d(f.a.value, 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
         Eigen::Translation3d(0, 0, d);
}

Eigen::Vector3d eig(const Vec3<double>& v) { return {v.x, v.y, v.z}; }

/// A short move from the reference towards a random pose, shrunk until every loop closes along it.
std::vector<std::vector<double>> closing_move(const Model& m, std::mt19937_64& rng, int steps) {
  const std::vector<double> ref = active_part(m, m.q_ref);
  for (double near = 0.4; near > 1e-3; near /= 2) {
    const std::vector<double> goal = sample_q1(m, rng, near);
    std::vector<std::vector<double>> q1;
    for (int k = 0; k <= steps; ++k) q1.push_back(path_point(ref, goal, k, steps));
    try {
      std::vector<double> prev = m.q_ref;
      for (const auto& q : q1) prev = solve_point(m, q, {}, {}, default_method(m), {}, prev).q;
      return q1;
    } catch (const NumericalError&) {
    }
  }
  return {ref};
}

class SceneTest : public testing::TestWithParam<std::string> {};

// Every frame pose of the scene equals the independent MDH product over the scene's coordinates;
// the links lead from the predecessor's origin by b along its z, by a along the rotated x and along
// the frame's own axis to its origin; every loop is closed at every sample; the centres of mass sit
// at MX/M, MY/M, MZ/M of their frames.
TEST_P(SceneTest, MatchesAnIndependentMdhProductAndClosesTheLoops) {
  const Model m = load_model(source_path(GetParam()));
  std::mt19937_64 rng(7);
  const auto q1 = closing_move(m, rng, 8);
  std::vector<double> t;
  for (size_t k = 0; k < q1.size(); ++k) t.push_back(0.1 * static_cast<double>(k));
  const Scene sc = cli::make_scene(m, t, q1, default_method(m), {}, "test move");
  ASSERT_EQ(sc.samples.size(), q1.size());
  double worst_frame = 0, worst_link = 0, worst_loop = 0, worst_mass = 0;
  for (const auto& s : sc.samples) {
    std::vector<Eigen::Isometry3d> T(m.frames.size(), Eigen::Isometry3d::Identity());
    for (size_t j = 1; j < m.frames.size(); ++j) {
      const Frame& f = m.frames[j];
      T[j] = T[f.pred] * mdh(f, f.coord >= 0 ? s.q[f.coord] : 0.0);
      const auto& P = s.frames[j];
      for (int r = 0; r < 3; ++r) {
        worst_frame = std::max(worst_frame, std::abs(T[j].translation()[r] - P.p[r]));
        for (int c = 0; c < 3; ++c) worst_frame = std::max(worst_frame, std::abs(T[j].linear()(r, c) - P.R.m[r][c]));
      }
    }
    // the links of each frame form a path from its predecessor's origin to its own
    for (size_t j = 1; j < m.frames.size(); ++j) {
      const Frame& f = m.frames[j];
      Eigen::Vector3d at = T[f.pred].translation();
      const Eigen::Vector3d A = T[f.pred] * Eigen::Vector3d(0, 0, f.b.value);
      const Eigen::Isometry3d TB = T[f.pred] * Eigen::AngleAxisd(f.beta.value, Eigen::Vector3d::UnitZ()) *
                                   Eigen::Translation3d(0, 0, f.b.value) *
                                   Eigen::AngleAxisd(f.alpha.value, Eigen::Vector3d::UnitX()) *
                                   Eigen::Translation3d(f.a.value, 0, 0);
      std::vector<Eigen::Vector3d> corners = {A, TB.translation(), T[j].translation()};
      size_t next = 0;
      for (const auto& g : sc.segments) {
        if (g.to_frame != f.id) continue;
        const Eigen::Vector3d a = eig(cli::world(s, g.a)), b = eig(cli::world(s, g.b));
        worst_link = std::max(worst_link, (a - at).norm());
        // the segment ends at one of the path's corners, in order
        while (next < corners.size() && (corners[next] - b).norm() > 1e-9) ++next;
        ASSERT_LT(next, corners.size()) << "frame " << f.id << ": a link ends off its MDH path";
        at = b;
      }
      worst_link = std::max(worst_link, (at - T[j].translation()).norm());
      // the last piece runs along z_j
      const Eigen::Vector3d last = T[j].translation() - TB.translation();
      worst_link = std::max(worst_link, last.cross(T[j].linear().col(2)).norm());
    }
    for (const Loop& l : m.loops)
      worst_loop = std::max(worst_loop, (T[l.closing].matrix() - T[l.target].matrix()).cwiseAbs().maxCoeff());
    size_t i = 0;
    for (const Body& b : m.bodies) {
      if (b.standard[9] <= 0) continue;
      const Eigen::Vector3d c =
          T[b.frame] * (Eigen::Vector3d(b.standard[6], b.standard[7], b.standard[8]) / b.standard[9]);
      worst_mass = std::max(worst_mass, (c - eig(cli::world(s, sc.masses.at(i++).at))).norm());
    }
  }
  EXPECT_LT(worst_frame, 1e-12);
  EXPECT_LT(worst_link, 1e-12);
  EXPECT_LT(worst_loop, 1e-9);
  EXPECT_LT(worst_mass, 1e-12);
  // the joints and the loops as the model has them
  size_t joints = 0;
  for (const Frame& f : m.frames) joints += f.type != JointType::Fixed;
  EXPECT_EQ(sc.joints.size(), joints);
  ASSERT_EQ(sc.loops.size(), m.loops.size());
  for (size_t l = 0; l < m.loops.size(); ++l) {
    EXPECT_EQ(sc.loops[l].closing, m.loops[l].closing);
    EXPECT_EQ(sc.loops[l].target, m.loops[l].target);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, SceneTest, testing::ValuesIn(robot_files()), param_name);

// The page's JSON read back: the samples' coordinates and poses within the rounding the page uses.
TEST(ViewPage, CarriesTheSceneWithinItsRounding) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  std::mt19937_64 rng(3);
  const auto q1 = closing_move(m, rng, 5);
  std::vector<double> t(q1.size());
  for (size_t k = 0; k < t.size(); ++k) t[k] = 0.25 * static_cast<double>(k);
  const Scene sc = cli::make_scene(m, t, q1, default_method(m), {}, "test move");
  const nlohmann::json j = nlohmann::json::parse(cli::scene_json(sc));
  ASSERT_EQ(j.at("poses").size(), sc.samples.size());
  double worst = 0;
  for (size_t k = 0; k < sc.samples.size(); ++k) {
    EXPECT_NEAR(j.at("t")[k].get<double>(), t[k], 1e-9);
    for (size_t i = 0; i < sc.samples[k].q.size(); ++i)
      worst = std::max(worst, std::abs(j.at("q")[k][i].get<double>() - sc.samples[k].q[i]));
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const auto& e = j.at("poses")[k][f];
      const auto& P = sc.samples[k].frames[f];
      for (int r = 0; r < 3; ++r) {
        worst = std::max(worst, std::abs(e[9 + r].get<double>() - P.p[r]));
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(e[3 * r + c].get<double>() - P.R.m[r][c]));
      }
    }
  }
  EXPECT_LE(worst, 0.5e-7 + 1e-15);  // rounded to 1e-7 (positions in m: 0.1 um)
  EXPECT_EQ(j.at("segments").size(), sc.segments.size());
  EXPECT_EQ(j.at("loops").size(), 2u);
  EXPECT_EQ(j.at("masses").size(), m.bodies.size());
}

// The page of the KR 700 PA type along a move, in a real browser: no console message at all, the
// script ran to the end over every sample, the loops it shows are closed, its meshes are there, and
// the screenshot shows the robot (not a blank canvas) in its colours: the red of the active joints
// and the colours of both loops. What the page shows, not its pixels: those change with the
// Chromium version (3.1 % of them between two Debian updates); scripts/screenshots.sh regenerates
// the picture in docs/images.
TEST(ViewPage, RendersInChromiumWithoutConsoleMessages) {
  if (skip_without_browser()) GTEST_SKIP() << "no browser installed";
  const fs::path dir = temp_dir() / "page";
  // the command of the images in docs/view.md
  const CliRun r = run(fmt::format("view robots/kr700pa.yaml --out '{0}' --svg '{0}/view_kr700pa.svg' --from "
                                   "0,1.2,1.1,0 --to 1.5,0.9,1.4,1 --steps 40",
                                   dir.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path page = dir / "kr700pa.html";
  ASSERT_TRUE(fs::exists(page));
  const PageLoad load = load_page(page, fs::path(LOOPDYN_BINARY_DIR) / "view_kr700pa.png");
  ASSERT_TRUE(load.ok) << load.failure;
  EXPECT_TRUE(load.console.empty()) << load.console.front();
  std::smatch mt;
  ASSERT_TRUE(std::regex_search(load.dom, mt, std::regex("data-ready=\"1\""))) << "the page's script did not finish";
  ASSERT_TRUE(std::regex_search(load.dom, mt, std::regex("data-samples=\"(\\d+)\"")));
  EXPECT_EQ(std::stoi(mt[1]), 41);
  ASSERT_TRUE(std::regex_search(load.dom, mt, std::regex("data-closure=\"([^\"]+)\"")));
  EXPECT_LT(std::stod(mt[1]), 1e-6);  // the data are rounded to 1e-7
  ASSERT_TRUE(std::regex_search(load.dom, mt, std::regex("data-meshes=\"(\\d+)\"")));
  EXPECT_GT(std::stoi(mt[1]), 30);
  EXPECT_FALSE(has(load.dom, "id=\"error\">")) << "the page shows an error";
  // drawn: the robot and the panel over a plain background, in many colours (shaded links)
  EXPECT_EQ(load.shot.width, 1200);
  EXPECT_EQ(load.shot.height, 800);
  EXPECT_GT(load.shot.drawn_fraction(), 0.05);
  EXPECT_GT(load.shot.distinct_colors(), 40);
  // the colour families of what is drawn (tools/view_page.cpp): active joints and cuts red, loop 1
  // orange, loop 2 violet; each covers thousands of pixels of the 1200 x 800 shot (Chromium 156:
  // 2162, 5590, 5765), none is a third loop's green
  for (const auto& [rgb, what] : {std::pair<std::uint32_t, const char*>{0xc92a2a, "the active joints' and cuts' red"},
                                  {0xe8590c, "loop 1's orange"},
                                  {0x7048e8, "loop 2's violet"}})
    EXPECT_GT(load.shot.pixels_of_hue(rgb), 100u) << what << " is not in the screenshot";
  EXPECT_LT(load.shot.pixels_of_hue(0x2f9e44), 100u) << "a third loop's green (the robot has two loops)";
  // the sketch in the docs is today's (loopdyn's own text, after its first line, the marker with
  // the version); the screenshot in the docs is refreshed by scripts/screenshots.sh, not compared
  const auto after_marker = [](const std::string& t) { return t.substr(std::min(t.size(), t.find('\n'))); };
  EXPECT_EQ(after_marker(slurp(dir / "view_kr700pa.svg")),
            after_marker(slurp(source_path("docs/images/view_kr700pa.svg"))))
      << "docs/images/view_kr700pa.svg is stale: regenerate it with bash scripts/screenshots.sh";
}

// The sketch: well-formed SVG (xmllint), one line per link piece that is longer than a pixel, the
// cuts and the joints drawn, and not blank in the browser.
TEST(ViewSvg, IsWellFormedAndDrawsTheRobot) {
  const fs::path svg = temp_dir() / "kr700pa.svg";
  const CliRun r = run(fmt::format("view robots/kr700pa.yaml --svg '{}'", svg.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string text = slurp(svg);
  ASSERT_TRUE(has(text, "Generated by loopdyn"));
  if (std::system("command -v xmllint >/dev/null 2>&1") == 0)
    EXPECT_EQ(std::system(fmt::format("xmllint --noout '{}'", svg.string()).c_str()), 0);
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  size_t lines = 0, circles = 0;
  for (size_t at = text.find("<line "); at != std::string::npos; at = text.find("<line ", at + 1)) ++lines;
  for (size_t at = text.find("<circle "); at != std::string::npos; at = text.find("<circle ", at + 1)) ++circles;
  EXPECT_GE(lines, m.frames.size() - 1);
  // a circle per revolute joint, a ring per cut, a dot per body
  EXPECT_EQ(circles, 10 + m.loops.size() + m.bodies.size());
  EXPECT_TRUE(has(text, "cut 11 \u2261 9"));
  if (skip_without_browser()) return;  // the checks of the text above ran
  const PageLoad load = load_page(svg, {}, 900, 680, 500);
  ASSERT_TRUE(load.ok) << load.failure;
  EXPECT_TRUE(load.console.empty()) << load.console.front();
  EXPECT_GT(load.shot.drawn_fraction(), 0.02);
}

TEST(ViewCli, WritesThePageAndRefusesForeignFiles) {
  const fs::path dir = temp_dir() / "cli";
  CliRun r =
      run(fmt::format("view robots/fourbar.yaml --out '{}' --svg '{}/s.svg' --json", dir.string(), dir.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("samples").get<int>(), 1);
  EXPECT_EQ(j.at("files").size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "fourbar.html"));
  // rewriting its own files is fine; a user's file is not overwritten without --force
  r = run(fmt::format("view robots/fourbar.yaml --out '{}'", dir.string()));
  EXPECT_EQ(r.code, 0) << r.err;
  std::ofstream(dir / "fourbar.html") << "<html>mine</html>\n";
  r = run(fmt::format("view robots/fourbar.yaml --out '{}'", dir.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--force")) << r.err;
  EXPECT_EQ(slurp(dir / "fourbar.html"), "<html>mine</html>\n");
  r = run(fmt::format("view robots/fourbar.yaml --out '{}' --force", dir.string()));
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(ViewCli, ClearErrors) {
  const fs::path dir = temp_dir() / "errors";
  CliRun r = run("view robots/kr700pa.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--out DIR")) << r.err;
  r = run(fmt::format("view robots/kr700pa.yaml --out '{}' --from 0,1.2,1.1,0", dir.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--to")) << r.err;
  r = run(fmt::format("view robots/kr700pa.yaml --out '{}' --q 0,1,1", dir.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "--q")) << r.err;
  r = run(fmt::format("view robots/kr700pa.yaml --out '{}' --q 0,1 --to 1,1", dir.string()));
  EXPECT_EQ(r.code, 2);
  // a move out of a loop's workspace (that fixture's A-B-C-D cannot close for q2 < -0.5587):
  // numerical failure naming the sample, and no page
  r = run(fmt::format("view tests/data/mpl800_dc_domain.yaml --out '{}' --to=0,-1.5,0,0 --steps 4", dir.string()));
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(has(r.err, "error: the loops cannot be solved at sample 3 of the motion (t = 1 s; q1 = 0, q2 = -0.75"))
      << r.err;
  EXPECT_TRUE(has(r.err, "cannot close")) << r.err;
  // a recording without the active coordinates' columns
  const fs::path csv = temp_dir() / "motion.csv";
  std::ofstream(csv) << "t,q1,q2,q3\n0,0,1.5,1.5\n0.01,0,1.5,1.5\n";
  r = run(fmt::format("view robots/kr700pa.yaml --out '{}' --trajectory '{}'", dir.string(), csv.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(has(r.err, "q4")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "kr700pa.html"));
}

// A recording animates: its samples become the page's, thinned to at most 3000.
TEST(ViewCli, AnimatesARecording) {
  const fs::path dir = temp_dir() / "recording";
  const fs::path csv = temp_dir() / "move.csv";
  {
    std::ofstream o(csv);
    o << "t,q1,q2,q3,q4\n";
    for (int k = 0; k <= 200; ++k)
      o << fmt::format("{},{},{},{},{}\n", 0.01 * k, 0.005 * k, 1.2 - 0.001 * k, 1.1 + 0.001 * k, -0.003 * k);
  }
  const CliRun r =
      run(fmt::format("view robots/kr700pa.yaml --out '{}' --trajectory '{}' --json", dir.string(), csv.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("samples").get<int>(), 201);
  // 7001 samples: one in 3 shown (at most 3000), and the page says so
  {
    std::ofstream o(csv);
    o << "t,q1,q2,q3,q4\n";
    for (int k = 0; k <= 7000; ++k) o << fmt::format("{},{},1.2,1.1,{}\n", 0.001 * k, 0.5 * std::sin(0.001 * k), 0.3);
  }
  const CliRun thin =
      run(fmt::format("view robots/kr700pa.yaml --out '{}' --trajectory '{}' --json", dir.string(), csv.string()));
  ASSERT_EQ(thin.code, 0) << thin.err;
  const nlohmann::json j = nlohmann::json::parse(thin.out);
  EXPECT_EQ(j.at("samples").get<int>(), 2334);
  EXPECT_TRUE(has(j.at("motion").get<std::string>(), "7001 samples recorded, one in 3 shown")) << j.at("motion");
  EXPECT_TRUE(has(slurp(dir / "kr700pa.html"), "one in 3 shown"));
}

}  // namespace
}  // namespace loopdyn::test
