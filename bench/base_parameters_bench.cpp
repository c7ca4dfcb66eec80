/// \file base_parameters_bench.cpp
/// What it measures: the time of one base-parameter computation (docs/base_parameters.md) per
/// robot model, with the description's gravity. Unlike the kinematics and dynamics benchmarks
/// these are offline computations of tenths of a second, so every benchmark runs a fixed, small
/// number of calls and reports milliseconds.
///
///   Symbolic          symbolic_base_parameters(model, GravityCase::File): the tree rules and the
///                     closed-loop rules with GiNaC, the stacked regressor, two column analyses
///                     (numeric reference and symbolic survivors), the base expressions and their
///                     values, and the torque check Y_b X_b == Y X at 20 fresh states
///   Numeric           numeric_base_parameters(model): the stacked regressor at default_samples
///                     random states, column scaling, SVD rank and gap, greedy base choice, K
///   StackedRegressor  stacked_regressor(model, File, default_samples(model), 1) alone: the part
///                     of Numeric spent in the closed-chain regressor (the rest is linear algebra)
///
/// After the usual table, the program prints each benchmark's CPU time per call (in ns) and its
/// ratio to the same fixture's Numeric. Before timing, the fixture checks once that the symbolic
/// and the numeric result agree (same count as the numeric rank, Y_b X_b reproduces Y X), so
/// both benchmarks time a computation that succeeds.

#include <memory>
#include <stdexcept>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_support.hpp"
#include "loopdyn/regressor/base_parameters.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace {

using loopdyn::GravityCase;

constexpr int kSymbolicIterations = 5;  // calls per run of Symbolic (about 0.1 to 1 s each)
constexpr int kNumericIterations = 20;  // calls per run of Numeric and StackedRegressor

/// One robot model, checked once; shared by its benchmarks.
struct ModelCase {
  loopdyn::Model model;
  int base = 0;     ///< the base-parameter count (file gravity), for the check only
  int samples = 0;  ///< default_samples(model)
};

/// Loads `relative_path` (from the source tree) and checks that symbolic and numeric agree.
/// Throws std::runtime_error with the reason otherwise.
std::unique_ptr<ModelCase> make_case(const std::string& relative_path) {
  auto c = std::make_unique<ModelCase>();
  c->model = loopdyn::bench::load_fixture_model(relative_path);
  c->samples = loopdyn::default_samples(c->model);
  const loopdyn::BaseParameterSet s = loopdyn::symbolic_base_parameters(c->model, GravityCase::File);
  const loopdyn::NumericBase n = loopdyn::numeric_base_parameters(c->model);
  if (!s.agree || s.base != n.rank)
    throw std::runtime_error(fmt::format("{}: symbolic count {} and numeric rank {} disagree (torque check {:.3g})",
                                         relative_path, s.base, n.rank, s.torque_check));
  c->base = s.base;
  return c;
}

using BaseFixture = loopdyn::bench::CaseFixture<ModelCase, make_case>;

/// KUKA KR 700 PA type: 8 bodies (80 standard parameters), two parallelogram loops.
class Kr700pa : public BaseFixture {
 public:
  Kr700pa() : BaseFixture("robots/kr700pa.yaml") {}
};

/// Yaskawa MPL800 type: 10 bodies (100 standard parameters), three parallelogram loops.
class Mpl800 : public BaseFixture {
 public:
  Mpl800() : BaseFixture("robots/mpl800.yaml") {}
};

// The same benchmarks for every model fixture. `c_` is null when SetUp skipped the run.
#define LOOPDYN_BASE_PARAMETER_BENCHMARKS(Fixture)                                                           \
  BENCHMARK_DEFINE_F(Fixture, Symbolic)(benchmark::State & state) {                                          \
    while (c_ && state.KeepRunning())                                                                        \
      benchmark::DoNotOptimize(loopdyn::symbolic_base_parameters(c_->model, GravityCase::File));             \
  }                                                                                                          \
  BENCHMARK_REGISTER_F(Fixture, Symbolic)->Unit(benchmark::kMillisecond)->Iterations(kSymbolicIterations);   \
  BENCHMARK_DEFINE_F(Fixture, Numeric)(benchmark::State & state) {                                           \
    while (c_ && state.KeepRunning()) benchmark::DoNotOptimize(loopdyn::numeric_base_parameters(c_->model)); \
  }                                                                                                          \
  BENCHMARK_REGISTER_F(Fixture, Numeric)->Unit(benchmark::kMillisecond)->Iterations(kNumericIterations);     \
  BENCHMARK_DEFINE_F(Fixture, StackedRegressor)(benchmark::State & state) {                                  \
    while (c_ && state.KeepRunning())                                                                        \
      benchmark::DoNotOptimize(loopdyn::stacked_regressor(c_->model, GravityCase::File, c_->samples, 1));    \
  }                                                                                                          \
  BENCHMARK_REGISTER_F(Fixture, StackedRegressor)->Unit(benchmark::kMillisecond)->Iterations(kNumericIterations);

LOOPDYN_BASE_PARAMETER_BENCHMARKS(Kr700pa)
LOOPDYN_BASE_PARAMETER_BENCHMARKS(Mpl800)

}  // namespace

// After the table: CPU time per call and as a ratio to the same fixture's Numeric.
int main(int argc, char** argv) {
  return loopdyn::bench::run_main(argc, argv,
                                  {"Numeric", "CPU time per call, and as a ratio to the same fixture's Numeric:", 24});
}
