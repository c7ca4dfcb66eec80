/// \file bench_support.hpp
/// What the benchmark programs share: the random sample states (active coordinates within the
/// model's limits, with their rates and accelerations), the per-model fixture that builds its
/// samples once and caches them, the reporter that prints the console table followed by every
/// benchmark's CPU time relative to a baseline benchmark of the same fixture, and main() (with
/// that reporter, or with a program's own: run_main_with).
///
/// A program defines its own sample struct (say `ModelCase`) and `make_case(relative_path)`,
/// derives one fixture per model from `CaseFixture<ModelCase, make_case>`, registers its
/// benchmarks and ends with
///
///   int main(int argc, char** argv) { return loopdyn::bench::run_main(argc, argv, {"Baseline", ...}); }
///
/// Needs LOOPDYN_SOURCE_DIR (the source tree, where the robot files are) from the build.

#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"

#ifndef LOOPDYN_SOURCE_DIR
#error "LOOPDYN_SOURCE_DIR must name the source tree (target_compile_definitions in bench/CMakeLists.txt)"
#endif

namespace loopdyn::bench {

inline constexpr size_t kSamples = 1024;                // power of two: index wraps with a mask
inline constexpr double kPreviousStep = 0.002;          // |q1 - q1_prev| per coordinate (rad or m)
inline constexpr std::uint64_t kSampleSeed = 20260214;  // the same samples on every run

/// The robot file `relative_path` of the source tree (e.g. "robots/kr700pa.yaml").
inline Model load_fixture_model(const std::string& relative_path) {
  return load_model(std::string(LOOPDYN_SOURCE_DIR) + "/" + relative_path);
}

/// One random state of the active coordinates.
struct ActiveSample {
  std::vector<double> q1;       ///< uniform within model.limits ([-pi, pi] where there is none)
  std::vector<double> q1_prev;  ///< q1 one control cycle before: moved by up to kPreviousStep, clamped
  std::vector<double> qd1;      ///< uniform in [-1, 1]
  std::vector<double> qdd1;     ///< uniform in [-2, 2]
};

/// `count` samples of `model`'s active coordinates from a generator seeded with `seed` (per
/// sample and coordinate, in this order: q1, q1_prev, qd1, qdd1).
inline std::vector<ActiveSample> draw_active_samples(const Model& model, size_t count = kSamples,
                                                     std::uint64_t seed = kSampleSeed) {
  const int n1 = model.n_active;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  std::vector<ActiveSample> samples(count);
  for (ActiveSample& s : samples) {
    s.q1.resize(n1);
    s.q1_prev.resize(n1);
    s.qd1.resize(n1);
    s.qdd1.resize(n1);
    for (int i = 0; i < n1; ++i) {
      const auto lim = model.limits[static_cast<size_t>(i)].value_or(std::array<double, 2>{-M_PI, M_PI});
      s.q1[i] = uniform(lim[0], lim[1]);
      s.q1_prev[i] = std::clamp(s.q1[i] + uniform(-kPreviousStep, kPreviousStep), lim[0], lim[1]);
      s.qd1[i] = uniform(-1, 1);
      s.qdd1[i] = uniform(-2, 2);
    }
  }
  return samples;
}

/// Base of the per-model fixtures: fetches the model's case (built by `Make` from the robot file
/// on first use, then cached) before each run. When `Make` throws, every benchmark of that model
/// is skipped with the reason and `c_` is null.
template <class Case, std::unique_ptr<Case> (*Make)(const std::string&)>
class CaseFixture : public benchmark::Fixture {
 public:
  using benchmark::Fixture::SetUp;
  using benchmark::Fixture::TearDown;

  void SetUp(benchmark::State& state) override {
    static std::map<std::string, std::unique_ptr<Case>> cache;
    static std::map<std::string, std::string> failure;
    if (!cache.count(file_) && !failure.count(file_)) {
      try {
        cache[file_] = Make(file_);
      } catch (const std::exception& e) {
        failure[file_] = e.what();
      }
    }
    if (failure.count(file_)) {
      state.SkipWithError(failure[file_].c_str());
      c_ = nullptr;
      return;
    }
    c_ = cache[file_].get();
  }

 protected:
  explicit CaseFixture(std::string file) : file_(std::move(file)) {}
  const Case* c_ = nullptr;

 private:
  std::string file_;
};

/// What the ratio section after the console table says.
struct RatioTable {
  std::string baseline;  ///< the method every fixture's benchmarks are divided by, e.g. "PassiveTE"
  std::string heading;   ///< the line above the section
  int name_width;        ///< width of the "Fixture/Method" column
  /// Optional: pairs (A, B) printed as A / B per fixture after the ratio section, e.g. a library
  /// call over the generated code computing the same quantity.
  std::vector<std::pair<std::string, std::string>> pairs = {};
  std::string pairs_heading = {};
};

/// The console table, followed by every benchmark's CPU time per call and relative to its
/// fixture's `table.baseline` (CPU rather than real time: robust when other processes share the
/// machine). A benchmark whose fixture has no baseline result gets its time alone.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  RatioReporter(OutputOptions options, RatioTable table) : ConsoleReporter(options), table_(std::move(table)) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // with --benchmark_repetitions, the mean replaces the single runs
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "mean") continue;
      const std::string name = r.run_name.function_name;  // "Fixture/Method"
      if (!times_.count(name)) order_.push_back(name);
      times_[name] = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e9;
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (order_.empty()) return;
    std::ostream& out = GetOutputStream();
    out << "\n" << table_.heading << "\n";
    for (const std::string& name : order_) {
      const std::string fixture = name.substr(0, name.find('/'));
      const auto base = times_.find(fixture + "/" + table_.baseline);
      if (base == times_.end()) out << fmt::format("  {:<{}} {:>12.1f} ns\n", name, table_.name_width, times_[name]);
      else
        out << fmt::format("  {:<{}} {:>12.1f} ns  {:>8.2f} x\n", name, table_.name_width, times_[name],
                           times_[name] / base->second);
    }
    std::vector<std::string> fixtures;
    for (const std::string& name : order_) {
      const std::string fixture = name.substr(0, name.find('/'));
      if (name.find('/') != std::string::npos && std::find(fixtures.begin(), fixtures.end(), fixture) == fixtures.end())
        fixtures.push_back(fixture);
    }
    bool heading = false;
    for (const std::string& fixture : fixtures)
      for (const auto& [a, b] : table_.pairs) {
        const auto ta = times_.find(fixture + "/" + a), tb = times_.find(fixture + "/" + b);
        if (ta == times_.end() || tb == times_.end()) continue;
        if (!heading) out << "\n" << table_.pairs_heading << "\n";
        heading = true;
        out << fmt::format("  {:<10} {:<24} / {:<24} {:>8.1f} x\n", fixture, a, b, ta->second / tb->second);
      }
  }

 private:
  RatioTable table_;
  std::vector<std::string> order_;
  std::map<std::string, double> times_;
};

/// The value of `--NAME=VALUE` among the arguments, or `fallback`.
inline std::string flag_value(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  std::string v = fallback;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind(prefix, 0) == 0) v = std::string(argv[i]).substr(prefix.size());
  return v;
}

/// The body of main() with the program's own console reporter: `make(options)` returns it (a
/// benchmark::ConsoleReporter with its summary in Finalize(), e.g. RatioReporter), built with the
/// colour options of --benchmark_color; under --benchmark_format=json|csv the library's own
/// reporter runs instead (no summary then).
template <class MakeReporter>
int run_main_with(int argc, char** argv, MakeReporter&& make) {
  const bool console = flag_value(argc, argv, "benchmark_format", "console") == "console";
  const std::string color = flag_value(argc, argv, "benchmark_color", "auto");
  const bool use_color = color == "auto" ? isatty(fileno(stdout)) != 0
                                         : !(color == "false" || color == "no" || color == "0" || color == "off");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  if (console) {
    auto reporter =
        make(use_color ? benchmark::ConsoleReporter::OO_ColorTabular : benchmark::ConsoleReporter::OO_Tabular);
    benchmark::RunSpecifiedBenchmarks(&reporter);
  } else {
    benchmark::RunSpecifiedBenchmarks();
  }
  benchmark::Shutdown();
  return 0;
}

/// The body of main(): runs the registered benchmarks with a RatioReporter for `table`, or with
/// the library's own reporter under --benchmark_format=json|csv (no ratio section then).
inline int run_main(int argc, char** argv, const RatioTable& table) {
  return run_main_with(
      argc, argv, [&](benchmark::ConsoleReporter::OutputOptions options) { return RatioReporter(options, table); });
}

}  // namespace loopdyn::bench
