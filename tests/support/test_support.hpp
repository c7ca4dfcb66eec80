#pragma once
/// \file test_support.hpp
/// Helpers shared by the test binaries (header-only): where the files are, the robot files a
/// parameterised suite runs over, sampling active values, comparing and printing coordinates,
/// generated descriptions, and editing description texts for the loader's error tests.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn::test {

// ---------------------------------------------------------------------------------------------
// Files

/// LOOPDYN_SOURCE_DIR + "/" + rel.
inline std::string source_path(const std::string& rel) { return std::string(LOOPDYN_SOURCE_DIR) + "/" + rel; }

/// The whole text of a file ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// <tmp>/<prefix>_<pid>: a directory for the files of one test process (created when missing).
inline std::filesystem::path process_temp_dir(const std::string& prefix) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("{}_{}", prefix, ::getpid());
  std::filesystem::create_directories(dir);
  return dir;
}

#ifdef LOOPDYN_CLI
/// The exit code (-1: killed by a signal), stdout and stderr of one run of the loopdyn tool.
struct CliRun {
  int code = -1;
  std::string out, err;
};

/// Runs the loopdyn tool (LOOPDYN_CLI) with `args` (shell words, quoted by the caller) in the
/// source directory; stdout and stderr go through numbered files in `dir`.
inline CliRun run_cli(const std::string& args, const std::filesystem::path& dir) {
  static int counter = 0;
  const std::filesystem::path out = dir / fmt::format("out{}.txt", counter);
  const std::filesystem::path err = dir / fmt::format("err{}.txt", counter++);
  const std::string cmd =
      fmt::format("cd '{}' && '{}' {} >'{}' 2>'{}'", LOOPDYN_SOURCE_DIR, LOOPDYN_CLI, args, out.string(), err.string());
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}
#endif

/// The lines of a text, without their line ends.
inline std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) v.push_back(line);
  return v;
}

/// The robot files and fixtures the parameterised suites expect, relative to the source
/// directory: robot_files() lists them even when they are missing, so that deleting or renaming
/// one fails its tests (RobotFileTest, file_exists) instead of dropping them. A new file in
/// robots/ or tests/data/ needs no entry here: the directory scan finds it.
inline const std::vector<std::string>& expected_robot_files() {
  static const std::vector<std::string> files = {
      // robots/
      "robots/fourbar.yaml", "robots/fourbar_rotating_base.yaml", "robots/kr700pa.yaml", "robots/kr700pa_table.yaml",
      "robots/lifting_fourbar.yaml", "robots/mpl800.yaml", "robots/parallelogram.yaml",
      // tests/data/
      "tests/data/bennett.yaml", "tests/data/coupled_wrist.yaml", "tests/data/kr700pa_coupled_axis3.yaml",
      "tests/data/mpl800_dc_domain.yaml", "tests/data/prismatic_fourbar.yaml", "tests/data/slider_crank.yaml"};
  return files;
}

/// robots/*.yaml as found now and the expected robots, sorted; with `with_fixtures` then the
/// fixtures: every tests/data/*.yaml (broken ones live in tests/data/bad/) and the expected ones,
/// sorted. A missing expected file stays in the list (its tests fail). Paths relative to the
/// source directory.
inline std::vector<std::string> robot_files(bool with_fixtures = true) {
  namespace fs = std::filesystem;
  // the *.yaml files of `rel` (a directory of the source tree) and the expected ones under it
  const auto scan = [](const std::string& rel) {
    std::vector<std::string> v;
    const fs::path dir = fs::path(LOOPDYN_SOURCE_DIR) / rel;
    if (fs::is_directory(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file() && e.path().extension() == ".yaml")
          v.push_back(rel + "/" + e.path().filename().string());
    for (const std::string& f : expected_robot_files())
      if (f.rfind(rel + "/", 0) == 0 && std::find(v.begin(), v.end(), f) == v.end()) v.push_back(f);
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<std::string> v = scan("robots");
  if (!with_fixtures) return v;
  const std::vector<std::string> data = scan("tests/data");
  v.insert(v.end(), data.begin(), data.end());
  return v;
}

/// Test name suffix of a parameter from robot_files(): "robots/kr700pa.yaml" -> "kr700pa",
/// "tests/data/bennett.yaml" -> "data_bennett", "generated:spatial7r" -> "generated_spatial7r";
/// any other character than a letter or digit becomes '_'.
inline std::string param_name(const testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  if (s.rfind("robots/", 0) == 0) s = s.substr(7);
  else if (s.rfind("tests/data/", 0) == 0) s = "data_" + s.substr(11);
  else if (s.rfind("generated:", 0) == 0) s = "generated_" + s.substr(10);
  if (s.size() > 5 && s.substr(s.size() - 5) == ".yaml") s.resize(s.size() - 5);
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// ---------------------------------------------------------------------------------------------
// Numbers and coordinates

/// max |m_ij|, 0 for an empty matrix (vectors convert).
inline double max_abs(const Eigen::MatrixXd& m) { return m.size() ? m.cwiseAbs().maxCoeff() : 0.0; }

/// Difference of coordinate i, angles modulo 2 pi.
inline double coord_diff(const Model& m, int i, double a, double b) {
  return m.is_revolute(i) ? std::remainder(a - b, 2 * M_PI) : a - b;
}

/// max over all coordinates of |coord_diff|.
inline double max_coord_diff(const Model& m, const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (int i = 0; i < m.n(); ++i) e = std::max(e, std::abs(coord_diff(m, i, a[i], b[i])));
  return e;
}

/// "(x1, x2, ...)" with `digits` significant digits.
inline std::string show(const std::vector<double>& v, int digits = 17) {
  std::string s;
  for (double x : v) s += fmt::format("{}{:.{}g}", s.empty() ? "" : ", ", x, digits);
  return "(" + s + ")";
}
inline std::string show(const Eigen::VectorXd& v, int digits = 17) {
  return show(std::vector<double>(v.data(), v.data() + v.size()), digits);
}

/// The first n_active entries of q.
inline std::vector<double> active_part(const Model& m, const std::vector<double>& q) {
  return std::vector<double>(q.begin(), q.begin() + m.n_active);
}

/// The point k/n of the way from `from` to `to` (over the first to.size() coordinates).
inline std::vector<double> path_point(const std::vector<double>& from, const std::vector<double>& to, int k, int n) {
  std::vector<double> q(to.size());
  for (size_t i = 0; i < to.size(); ++i) q[i] = from[i] + (to[i] - from[i]) * k / n;
  return q;
}

/// Bounds used for sampling active coordinate i: its limits, else [-pi, pi] (revolute) or
/// q_ref +- 0.05 m (prismatic without limits).
inline std::array<double, 2> bounds(const Model& m, int active_index) {
  const int i = active_index;
  if (m.limits[i]) return *m.limits[i];
  if (m.is_revolute(i)) return {-M_PI, M_PI};
  return {m.q_ref[i] - 0.05, m.q_ref[i] + 0.05};
}

/// n values uniform in [-half, half] (rates, accelerations, random parameter offsets).
inline std::vector<double> uniform(size_t n, double half, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

/// Active values drawn uniformly within bounds(), coordinate by coordinate (one draw each); with
/// `near` > 0 the interval is narrowed to q_ref +- `near`.
inline std::vector<double> sample_q1(const Model& m, std::mt19937_64& rng, double near = 0) {
  std::vector<double> q1(static_cast<size_t>(m.n_active));
  for (int i = 0; i < m.n_active; ++i) {
    auto [lo, hi] = bounds(m, i);
    if (near > 0) {
      lo = std::max(lo, m.q_ref[i] - near);
      hi = std::min(hi, m.q_ref[i] + near);
    }
    q1[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q1;
}

// ---------------------------------------------------------------------------------------------
// Generated descriptions

/// A spatial 7R loop: a serial chain of 7 revolute joints (joint 1 active) whose last frame must
/// coincide with a fixed frame on the base. The fixed frame's MDH parameters are computed here
/// from the chain's pose at chosen joint values q0 (an independent Eigen MDH product and the
/// inverse of T = Rz(beta) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d)), so the reference closes exactly.
/// 6 equations, not planar, no explicit form.
inline std::string spatial_7r_yaml() {
  const double alpha[7] = {0.0, -0.1, 0.5, -0.5, -0.9, 1.5, 0.6};
  const double a[7] = {0.0, 0.35, 0.15, 0.8, 0.65, 0.2, 0.35};
  const double d[7] = {-0.15, -0.3, -0.2, 0.15, -0.2, -0.25, -0.05};
  const double q0[7] = {-0.3, 0.0, 0.5, -1.4, 0.1, 2.0, -2.1};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int j = 0; j < 7; ++j)
    T = T * Eigen::AngleAxisd(alpha[j], Eigen::Vector3d::UnitX()) * Eigen::Translation3d(a[j], 0, 0) *
        Eigen::AngleAxisd(q0[j], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(0, 0, d[j]);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d p = T.translation();
  // R = Rz(beta) Rx(al) Rz(th): R(2,2) = cos al, R(0,2) = sin b sin al, R(1,2) = -cos b sin al,
  // R(2,0) = sin al sin th, R(2,1) = sin al cos th
  const double al = std::acos(R(2, 2));
  const double be = std::atan2(R(0, 2), -R(1, 2));
  const double th = std::atan2(R(2, 0), R(2, 1));
  // p = Rz(beta) (a, -sin al dd, b + cos al dd)
  const Eigen::Vector3d v = Eigen::AngleAxisd(-be, Eigen::Vector3d::UnitZ()) * p;
  const double aa = v.x(), dd = -v.y() / std::sin(al), bb = v.z() - std::cos(al) * dd;
  std::string y = "loopdyn: 1\nname: spatial 7R loop\nframes:\n";
  for (int j = 0; j < 7; ++j)
    y += fmt::format("  - {{id: {}, pred: {}, joint: revolute, active: {}, var: q{}, alpha: {:.17g}, a: {:.17g}, "
                     "d: {:.17g}}}\n",
                     j + 1, j, j == 0 ? "true" : "false", j + 1, alpha[j], a[j], d[j]);
  y += fmt::format("  - {{id: 8, pred: 0, joint: fixed, beta: {:.17g}, b: {:.17g}, alpha: {:.17g}, a: {:.17g}, "
                   "theta: {:.17g}, d: {:.17g}, closes: 7}}\n",
                   be, bb, al, aa, th, dd);
  y += fmt::format("reference: {{q: [{:.17g}], passive: {{", q0[0]);
  for (int j = 1; j < 7; ++j) y += fmt::format("{}q{}: {:.17g}", j > 1 ? ", " : "", j + 1, q0[j]);
  y += "}}\n";
  return y;
}

// ---------------------------------------------------------------------------------------------
// Description texts and the places in them (loader error tests)

/// `text` with the single occurrence of `from` replaced by `to`.
inline std::string with(const std::string& text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << from << "' not in the text";
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "test bug: '" << from << "' occurs twice";
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

/// "LINE:COL" (1-based) of the first character of `token`, searched after `anchor` (the start of
/// the text when empty).
inline std::string place(const std::string& text, const std::string& token, const std::string& anchor = "") {
  const size_t from = anchor.empty() ? 0 : text.find(anchor);
  EXPECT_NE(from, std::string::npos) << "test bug: anchor '" << anchor << "' not in the text";
  const size_t at = text.find(token, from == std::string::npos ? 0 : from);
  EXPECT_NE(at, std::string::npos) << "test bug: '" << token << "' not in the text";
  int line = 1;
  size_t line_start = 0;
  for (size_t i = 0; i < at; ++i)
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  return std::to_string(line) + ":" + std::to_string(at - line_start + 1);
}

/// The frames of the general four-bar of seed Table 2.1 (constants AB, AD, BC, DC), for test
/// descriptions that vary the rest.
inline const std::string kFourBarFrames = R"(frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
)";

/// The InputError message of `load()` (test failure when it succeeds or throws anything else).
template <class Load>
std::string input_error_of(Load&& load, const std::string& what) {
  try {
    load();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected InputError, but " << what << " loaded";
  return "";
}

/// The InputError message of loading `text`.
inline std::string load_error(const std::string& text, const std::string& file = "bad.yaml") {
  return input_error_of([&] { load_model_from_string(text, file); }, "the text\n" + text + "\n");
}

/// The InputError message of loading the file at `path`.
inline std::string file_error(const std::string& path) {
  return input_error_of([&] { load_model(path); }, "'" + path + "'");
}

/// Asserts that loading `text` fails with the one-line message "bad.yaml:WHERE: error: ..."
/// containing every one of `parts`; `where` is "LINE:COL", or "" for an error without a position
/// ("bad.yaml: error: ...").
inline void expect_error(const std::string& text, const std::string& where, const std::vector<std::string>& parts) {
  const std::string msg = load_error(text);
  const std::string prefix = where.empty() ? "bad.yaml: error: " : "bad.yaml:" + where + ": error: ";
  EXPECT_EQ(msg.substr(0, prefix.size()), prefix) << "message: " << msg;
  for (const std::string& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line expected: " << msg;
}

/// Success when the file at `rel` (relative to the source directory) exists, else a failure that
/// names it. Tests write ASSERT_TRUE(file_exists(rel)): a deleted or renamed robot file or
/// fixture fails the tests that need it instead of skipping them.
inline testing::AssertionResult file_exists(const std::string& rel) {
  const std::string path = source_path(rel);
  if (std::filesystem::exists(path)) return testing::AssertionSuccess();
  return testing::AssertionFailure() << rel << " is missing (" << path
                                     << "): restore it, or take it out of the test's file list";
}

/// Tests parametrized over robot files: loads the model; a file that is missing is a failure of
/// that parameter's tests. Derived fixtures that skip further call RobotFileTest::SetUp() first
/// and return if HasFatalFailure() || IsSkipped().
class RobotFileTest : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(file_exists(GetParam()));
    model_ = load_model(source_path(GetParam()));
  }
  Model model_;
};

}  // namespace loopdyn::test
