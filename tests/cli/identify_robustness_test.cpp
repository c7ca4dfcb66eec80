// The identify command on recordings that cannot be identified as they are (issue 20, items 5, 9,
// 10, 15, 16): each is an input error (exit 2) naming the file and what to do, or a warning, never an
// internal error, a NaN or a silent result; --json errors carry the message.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

namespace fs = std::filesystem;

const fs::path& dir() {
  static const fs::path d = process_temp_dir("loopdyn_identify_robustness");
  return d;
}

/// A motion of the KR 700 PA type within its limits: two sines per axis, 20 s at 100 Hz (t, q1..q4),
/// written to `name` in dir(); `degrees` writes the angles in degrees.
std::string motion(const std::string& name, double scale = 1) {
  std::ofstream out(dir() / name);
  out << "t,q1,q2,q3,q4\n";
  for (int k = 0; k <= 2000; ++k) {
    const double t = 0.01 * k;
    const auto s = [&](double c, double a, double f, double p) { return c + a * std::sin(2 * M_PI * f * t + p); };
    out << fmt::format("{:.2f},{:.15g},{:.15g},{:.15g},{:.15g}\n", t, scale * s(0, 0.8, 0.4, 0.1) + 0.2 * std::sin(t),
                       scale * s(1.18, 0.15, 0.55, 0.5), scale * s(1.18, 0.15, 0.35, 1.5), scale * s(0, 1.0, 0.6, 2));
  }
  return (dir() / name).string();
}

/// The recording of `motion_file` by loopdyn simulate (1 % noise), written to `name`.
std::string recording(const std::string& motion_file, const std::string& name) {
  const std::string path = (dir() / name).string();
  const CliRun r = run_cli(
      fmt::format("simulate robots/kr700pa.yaml '{}' --out '{}' --noise 0.01 --force", motion_file, path), dir());
  EXPECT_EQ(r.code, 0) << r.err;
  return path;
}

/// `path` with every field of the columns whose names start with `prefix` multiplied by `factor`
/// (a column list in the header), written to `name`.
std::string scaled_columns(const std::string& path, const std::string& prefix, double factor, const std::string& name) {
  std::ifstream in(path);
  std::ofstream out(dir() / name);
  std::vector<bool> scale;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') {
      out << line << "\n";
      continue;
    }
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (scale.empty()) {
      for (const std::string& f : fields) scale.push_back(f.rfind(prefix, 0) == 0);
    } else {
      for (size_t i = 0; i < fields.size(); ++i)
        if (scale[i]) fields[i] = fmt::format("{:.17g}", std::stod(fields[i]) * factor);
    }
    for (size_t i = 0; i < fields.size(); ++i) out << (i ? "," : "") << fields[i];
    out << "\n";
  }
  return (dir() / name).string();
}

TEST(IdentifyRobustness, UnidentifiableRecordingsAreInputErrors) {
  const std::string rec = recording(motion("m.csv"), "rec.csv");
  // all-zero torques
  const std::string zero = scaled_columns(rec, "tau_", 0, "zero.csv");
  CliRun r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}'", zero), dir());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("every torque column is zero"), std::string::npos) << r.err;
  // positions in degrees (the motion recorded in degrees)
  const std::string deg = scaled_columns(rec, "q", 180 / M_PI, "deg.csv");
  r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}' --json", deg), dir());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("the positions look like degrees"), std::string::npos) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["error"]["kind"], "input");
  // a cutoff far below the motion: refused at once
  r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}' --cutoff 1e-9", rec), dir());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("too short for the low-pass filter at 1e-09 Hz"), std::string::npos) << r.err;
  // 3 and 11 samples: not an internal error
  for (int keep : {3, 11}) {
    std::ifstream in(rec);
    std::ofstream out(dir() / "few.csv");
    int data = -1;  // the header is line 0 of the data
    for (std::string line; std::getline(in, line) && data < keep;) {
      out << line << "\n";
      if (!line.empty() && line[0] != '#') ++data;
    }
    out.close();
    r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}'", (dir() / "few.csv").string()), dir());
    EXPECT_EQ(r.code, 2) << keep << ": " << r.err;
    EXPECT_NE(r.err.find(fmt::format("{} samples are too few", keep)), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  }
}

TEST(IdentifyRobustness, ValidationAgainstZeroTorquesIsUndefined) {
  const std::string rec = recording(motion("m2.csv"), "rec2.csv");
  const std::string zero = scaled_columns(rec, "tau_", 0, "zero2.csv");
  CliRun r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}' --validate '{}' --json", rec, zero), dir());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const auto& x : j["validation"]["rms_relative"]) EXPECT_TRUE(x.is_null()) << j["validation"].dump();
  for (const auto& x : j["validation"]["rms"]) EXPECT_GT(x.get<double>(), 0);
  r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}' --validate '{}'", rec, zero), dir());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("undefined"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

TEST(IdentifyRobustness, RatesInDegreesAndTorquesInOtherUnitsAreReported) {
  const std::string path = (dir() / "rates.csv").string();
  CliRun r = run_cli(
      fmt::format("simulate robots/kr700pa.yaml '{}' --out '{}' --noise 0.01 --rates --force", motion("m3.csv"), path),
      dir());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string deg = scaled_columns(path, "qd_q2", 180 / M_PI, "rates_deg.csv");
  r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}'", deg), dir());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the recorded qd_q2 is 57.3 times the rate of q2 (degrees instead of radians?)"),
            std::string::npos)
      << r.err;
  const std::string milli = scaled_columns(path, "tau_", 1000, "rates_mNm.csv");
  r = run_cli(fmt::format("identify robots/kr700pa.yaml '{}'", milli), dir());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the recorded torques are 1e+03 times those the description predicts"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace loopdyn::test
