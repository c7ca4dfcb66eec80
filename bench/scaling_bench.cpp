/// \file scaling_bench.cpp
/// What it measures: how the offline computations grow with the size of the robot, on the
/// generated stack of N parallelograms (tests/support/parallelogram_stack.hpp: N active and 3N
/// passive coordinates, N parallelogram loops, 3N bodies, 3N base parameters with its gravity).
/// The model of a size (its parallelograms with both plans, identities and circle intersection) is
/// built once, before the first timed call.
///
///   BaseParameters      symbolic_base_parameters(model, GravityCase::File): tree and closed-loop
///                       rules with GiNaC, including the numeric method; N = 1, 2, 4, 8, 16
///   GenerateCode        codegen::generate_code(model) as `loopdyn codegen` calls it: the
///                       base parameters computed inside, the cheapest loop formulation searched
///                       (every one of the 3^N combinations for N <= 3, else loop by loop);
///                       N = 1, 2, 3, 4, 8, 16
///   GenerateSearch      the same with the base parameters given (CodegenOptions::base): the
///                       generation and its search alone; N = 1, 2, 3, 4, 8, 16
///   GenerateIdentities  one fixed formulation, every loop by its identities (as
///                       `--loops identities`), base parameters given: no search, the floor a
///                       linear search approaches; N = 1, 2, 4, 8, 16
///
/// Every benchmark runs a fixed, small number of calls (milliseconds) and then checks its last
/// result: 3N base parameters that agree with the numeric rank; for the generation also all seven
/// programs and the traced formulations: 3^N for N <= 3, at most 4N + 1 beyond (none when fixed). A failed check turns
/// the line into an error. The counters show the base-parameter count and the formulations traced.
///
/// After the usual table, the program prints per benchmark and N the CPU time per call with the
/// ratios t(N)/t(N-1) and t(N)/t(N/2) (where those sizes ran) and log2 t(N)/t(N/2): about p for a
/// cost growing like N^p, while t(N)/t(N-1) tending to a constant c > 1 shows growth like c^N
/// (3 or more for the search over 3^N formulations). Times and ratios are only comparable within
/// one run of this program (same machine, same load, same build).

#include <cmath>
#include <cstdlib>
#include <exception>
#include <initializer_list>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_support.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "parallelogram_stack.hpp"

namespace {

using loopdyn::GravityCase;
using loopdyn::codegen::LoopMethod;

/// The stack of n stages as `loopdyn codegen` loads it.
struct StackCase {
  loopdyn::Model model;
};

/// The stack of n stages, built on first use and cached.
const StackCase& stack(int n) {
  static std::map<int, std::unique_ptr<StackCase>> cache;
  std::unique_ptr<StackCase>& c = cache[n];
  if (!c) {
    auto made = std::make_unique<StackCase>();
    const std::string text = loopdyn::test::parallelogram_stack_yaml(n);
    const std::string file = fmt::format("parallelogram_stack_{}.yaml", n);
    made->model = loopdyn::load_model_from_string(text, file);
    c = std::move(made);
  }
  return *c;
}

/// The stack for the benchmark's N (state.range(0)); null, after SkipWithError, when it cannot be
/// built.
const StackCase* stack_of(benchmark::State& state) {
  try {
    return &stack(static_cast<int>(state.range(0)));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

void BM_BaseParameters(benchmark::State& state) {
  const StackCase* s = stack_of(state);
  if (!s) return;
  const int n = s->model.n_active;
  loopdyn::BaseParameterSet b;
  for (auto _ : state) {
    b = loopdyn::symbolic_base_parameters(s->model, GravityCase::File);
    benchmark::DoNotOptimize(b);
  }
  state.counters["base"] = b.base;
  if (!b.agree || b.base != 3 * n)
    state.SkipWithError(fmt::format("{} stages: {} base parameters (numeric rank {}, agree {}), expected {}", n, b.base,
                                    b.numeric.rank, b.agree, 3 * n)
                            .c_str());
}

/// The generation for the benchmark's N; `search`: the cheapest formulation (the CLI's default),
/// else every loop by its identities; `base`: the base parameters given (computed once, outside
/// the timing), else computed in every call.
void generate(benchmark::State& state, bool search, bool base) {
  const StackCase* s = stack_of(state);
  if (!s) return;
  const int n = s->model.n_active;
  loopdyn::codegen::CodegenOptions options;
  if (!search) options.loops.assign(static_cast<size_t>(n), LoopMethod::Identities);
  const loopdyn::BaseParameterSet given =
      base ? loopdyn::symbolic_base_parameters(s->model, GravityCase::File) : loopdyn::BaseParameterSet{};
  if (base) options.base = &given;
  loopdyn::codegen::GeneratedCode g;
  for (auto _ : state) {
    g = loopdyn::codegen::generate_code(s->model, options);
    benchmark::DoNotOptimize(g);
  }
  const int exhaustive = static_cast<int>(std::lround(std::pow(3.0, n)));
  const bool traced_ok =
      !search ? g.combinations == 0 : (n <= 3 ? g.combinations == exhaustive : g.combinations <= 4 * n + 1);
  state.counters["base"] = static_cast<double>(g.base.parameters.size());
  state.counters["traced"] = g.combinations;
  if (g.programs.size() != 7 || !g.base.agree || g.base.parameters.size() != static_cast<size_t>(3 * n) || !traced_ok)
    state.SkipWithError(fmt::format("{} stages: {} programs, {} base parameters (agree {}), {} formulations traced; "
                                    "expected 7, {}, true, {}",
                                    n, g.programs.size(), g.base.parameters.size(), g.base.agree, g.combinations, 3 * n,
                                    !search ? "0" : (n <= 3 ? std::to_string(exhaustive) : "at most 4N + 1"))
                            .c_str());
}

void BM_GenerateCode(benchmark::State& state) { generate(state, true, false); }
void BM_GenerateSearch(benchmark::State& state) { generate(state, true, true); }
void BM_GenerateIdentities(benchmark::State& state) { generate(state, false, true); }

/// One size of a benchmark and its number of calls.
struct Size {
  int n;
  int iterations;
};

void register_sizes(const char* name, void (*fn)(benchmark::State&), std::initializer_list<Size> sizes) {
  for (const Size& s : sizes)
    benchmark::RegisterBenchmark(name, fn)
        ->Arg(s.n)
        ->ArgName("N")
        ->Iterations(s.iterations)
        ->Unit(benchmark::kMillisecond);
}

/// The console table, followed by the growth section: per benchmark and N the CPU time per call
/// (CPU rather than real time: robust when other processes share the machine), t(N)/t(N-1),
/// t(N)/t(N/2) and log2 of the latter.
class ScalingReporter : public benchmark::ConsoleReporter {
 public:
  explicit ScalingReporter(OutputOptions options) : ConsoleReporter(options) {}

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // with --benchmark_repetitions, the mean replaces the single runs
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "mean") continue;
      const std::string& args = r.run_name.args;  // "N:4"
      const int n = std::atoi(args.substr(args.find(':') + 1).c_str());
      const std::string& name = r.run_name.function_name;
      if (!ms_.count(name)) order_.push_back(name);
      ms_[name][n] = r.GetAdjustedCPUTime() / benchmark::GetTimeUnitMultiplier(r.time_unit) * 1e3;
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (order_.empty()) return;
    std::ostream& out = GetOutputStream();
    out << "\nGrowth with the number of stages N (CPU time per call, this run only):\n";
    out << fmt::format("  {:<22} {:>3} {:>12} {:>12} {:>12} {:>17}\n", "benchmark", "N", "ms/call", "t(N)/t(N-1)",
                       "t(N)/t(N/2)", "log2 t(N)/t(N/2)");
    for (const std::string& name : order_) {
      const std::map<int, double>& t = ms_[name];
      bool first = true;
      for (const auto& [n, ms] : t) {
        const auto prev = t.find(n - 1), half = n % 2 == 0 ? t.find(n / 2) : t.end();
        const std::string r1 = prev == t.end() ? "-" : fmt::format("{:.2f}", ms / prev->second);
        const std::string r2 = half == t.end() ? "-" : fmt::format("{:.2f}", ms / half->second);
        const std::string p = half == t.end() ? "-" : fmt::format("{:.2f}", std::log2(ms / half->second));
        out << fmt::format("  {:<22} {:>3} {:>12.1f} {:>12} {:>12} {:>17}\n", first ? name : "", n, ms, r1, r2, p);
        first = false;
      }
    }
  }

 private:
  std::vector<std::string> order_;
  std::map<std::string, std::map<int, double>> ms_;  ///< benchmark -> N -> ms per call
};

}  // namespace

int main(int argc, char** argv) {
  register_sizes("BaseParameters", BM_BaseParameters, {{1, 5}, {2, 5}, {4, 3}, {8, 2}, {16, 1}});
  register_sizes("GenerateCode", BM_GenerateCode, {{1, 5}, {2, 3}, {3, 2}, {4, 2}, {8, 1}, {16, 1}});
  register_sizes("GenerateSearch", BM_GenerateSearch, {{1, 5}, {2, 3}, {3, 2}, {4, 2}, {8, 1}, {16, 1}});
  register_sizes("GenerateIdentities", BM_GenerateIdentities, {{1, 5}, {2, 5}, {4, 3}, {8, 2}, {16, 1}});
  return loopdyn::bench::run_main_with(
      argc, argv, [](benchmark::ConsoleReporter::OutputOptions options) { return ScalingReporter(options); });
}
