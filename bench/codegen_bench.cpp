/// \file codegen_bench.cpp
/// What it compares: the C that `loopdyn codegen` generates (built by bench/CMakeLists.txt with
/// loopdyn_generate_c as ids kr700pa_bench and mpl800_bench, compiled as strict C99 and linked
/// as a static library) against the library's numeric path for the same quantity, on one robot
/// model per fixture. Every benchmark cycles through the same 64 random states, drawn with a
/// fixed seed (draw_active_samples: q1 uniformly within the model's active limits, qd1 in
/// [-1, 1], qdd1 in [-2, 2]). X is the model's standard parameter vector, xb its base
/// parameters (symbolic_base_parameters with the file's gravity, base_values of X): what the
/// generated functions take.
///
///   BM_GeneratedFeedforward  <id>_feedforward(q1, qd1, qdd1, xb, tau): tau1 of the closed chain
///   BM_LibraryInvDynIC       closed_state(IC) + inverse_dynamics: Newton from the solution of the
///                            previous control cycle (q1 moved by up to 0.002 per coordinate, as
///                            in dynamics_bench.cpp), W = [E; B], tau1 = W^T tau_o
///   BM_LibraryInvDynTE       the same with W and Wdot qd1 from the explicit TE solution on jets
///   BM_LibraryInvDynDE       the same with direct elimination (atan2)
///   BM_GeneratedRegressor    <id>_regressor(q1, qd1, qdd1, Y): the minimal regressor Y_b (n1 x b)
///   BM_LibraryRegressorTE    closed_state(TE) + regressor + base_regressor(base, Y)
///   BM_GeneratedMass         <id>_mass(q1, xb, M)
///   BM_GeneratedGravity      <id>_gravity(q1, xb, g)
///   BM_GenerateCode          the whole generation for the KR 700 PA from its file,
///                            load_model + codegen::generate_code (base parameters, every
///                            loop formulation traced, the cheapest kept): milliseconds, 3 calls
///
/// After the usual table, the program prints each benchmark's CPU time per call and its ratio to
/// the same fixture's BM_GeneratedFeedforward, then the library / generated ratios per fixture
/// (InvDynIC, InvDynTE, InvDynDE over the generated feedforward; RegressorTE over the generated
/// regressor). Times and ratios are only comparable within one run of this program (same
/// machine, same load, same build); read the ratios of one run, never across runs or programs.
/// Before timing, the fixture checks on every sample that the generated feedforward, regressor,
/// mass matrix and gravity equal the library's (and IC, TE, DE agree), so both sides compute the
/// same thing.

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_support.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

#include "kr700pa_bench_feedforward.h"
#include "kr700pa_bench_gravity.h"
#include "kr700pa_bench_mass.h"
#include "kr700pa_bench_regressor.h"
#include "mpl800_bench_feedforward.h"
#include "mpl800_bench_gravity.h"
#include "mpl800_bench_mass.h"
#include "mpl800_bench_regressor.h"

namespace {

using loopdyn::KinematicsMethod;

constexpr size_t kStates = 64;          // power of two: index wraps with a mask
constexpr double kTolerance = 1e-8;     // relative agreement required by the checks
constexpr int kGenerateIterations = 3;  // calls per run of BM_GenerateCode (about 0.5 s each)

/// The compiled functions of one robot (generated headers in the build tree).
struct GeneratedC {
  int (*feedforward)(const double*, const double*, const double*, const double*, double*);
  int (*regressor)(const double*, const double*, const double*, double*);
  int (*mass)(const double*, const double*, double*);
  int (*gravity)(const double*, const double*, double*);
};

const std::map<std::string, GeneratedC> kGenerated = {
    {"robots/kr700pa.yaml",
     {kr700pa_bench_feedforward, kr700pa_bench_regressor, kr700pa_bench_mass, kr700pa_bench_gravity}},
    {"robots/mpl800.yaml", {mpl800_bench_feedforward, mpl800_bench_regressor, mpl800_bench_mass, mpl800_bench_gravity}},
};

/// One robot model with its sample states and compiled functions; built once per model.
struct ModelCase {
  loopdyn::Model model;
  loopdyn::BaseParameterSet base;
  GeneratedC gen{};
  Eigen::VectorXd X;                               ///< standard parameters (bodies, payload, drives)
  std::vector<double> xb;                          ///< base parameters of X, in the order of base.parameters
  size_t n1 = 0, nb = 0;                           ///< active coordinates, base parameters
  std::vector<std::vector<double>> q1, qd1, qdd1;  ///< active coordinates, rates, accelerations
  std::vector<std::vector<double>> q_prev;         ///< closed configuration one control cycle before
};

/// max |a - b| / (floor + max |b|).
double relative_deviation(const std::vector<double>& a, const Eigen::VectorXd& b, double floor = 1.0) {
  if (static_cast<Eigen::Index>(a.size()) != b.size()) return INFINITY;
  double e = 0;
  for (Eigen::Index i = 0; i < b.size(); ++i) e = std::max(e, std::abs(a[static_cast<size_t>(i)] - b[i]));
  return e / (floor + b.cwiseAbs().maxCoeff());
}

/// Row-major entries of m (the generated functions' layout).
Eigen::VectorXd row_major(const Eigen::MatrixXd& m) {
  Eigen::VectorXd v(m.size());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v[i * m.cols() + j] = m(i, j);
  return v;
}

/// Loads `relative_path` (from the source tree), computes its base parameters, draws the samples
/// and checks that the generated functions and the library agree on each. Throws
/// std::runtime_error with the reason otherwise.
std::unique_ptr<ModelCase> make_case(const std::string& relative_path) {
  const auto found = kGenerated.find(relative_path);
  if (found == kGenerated.end()) throw std::runtime_error(relative_path + ": no generated C linked for this file");
  auto c = std::make_unique<ModelCase>();
  c->gen = found->second;
  c->model = loopdyn::bench::load_fixture_model(relative_path);
  const loopdyn::Model& m = c->model;
  c->base = loopdyn::symbolic_base_parameters(m, loopdyn::GravityCase::File);
  c->X = loopdyn::standard_parameters(m).values;
  const Eigen::VectorXd xb = loopdyn::base_values(m, c->base, c->X);
  c->xb.assign(xb.data(), xb.data() + xb.size());
  c->n1 = static_cast<size_t>(m.n_active);
  c->nb = c->base.parameters.size();
  const auto samples = loopdyn::bench::draw_active_samples(m, kStates);
  std::vector<double> tau(c->n1), Y(c->n1 * c->nb), M(c->n1 * c->n1), g(c->n1);
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& [q1, q1_prev, qd1, qdd1] = samples[k];
    const auto prev = loopdyn::explicit_solution(m, q1_prev, loopdyn::ExplicitMode::DE);
    const auto te = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE);
    const auto de = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::DE);
    const auto ic = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC, prev.q);
    const Eigen::VectorXd tau_te = loopdyn::inverse_dynamics(m, c->X, te, qd1, qdd1);
    const Eigen::VectorXd tau_de = loopdyn::inverse_dynamics(m, c->X, de, qd1, qdd1);
    const Eigen::VectorXd tau_ic = loopdyn::inverse_dynamics(m, c->X, ic, qd1, qdd1);
    const Eigen::MatrixXd Yb = loopdyn::base_regressor(c->base, loopdyn::regressor(m, te, qd1, qdd1));
    const auto terms = loopdyn::dynamics_terms(m, c->X, te, qd1);
    c->gen.feedforward(q1.data(), qd1.data(), qdd1.data(), c->xb.data(), tau.data());
    c->gen.regressor(q1.data(), qd1.data(), qdd1.data(), Y.data());
    c->gen.mass(q1.data(), c->xb.data(), M.data());
    c->gen.gravity(q1.data(), c->xb.data(), g.data());
    const std::vector<double> vde(tau_de.data(), tau_de.data() + tau_de.size());
    const std::vector<double> vic(tau_ic.data(), tau_ic.data() + tau_ic.size());
    const std::array<std::pair<const char*, double>, 6> checks{{
        {"DE torques", relative_deviation(vde, tau_te)},
        {"IC torques", relative_deviation(vic, tau_te)},
        {"generated feedforward", relative_deviation(tau, tau_te)},
        {"generated regressor", relative_deviation(Y, row_major(Yb))},
        {"generated mass matrix", relative_deviation(M, row_major(terms.M))},
        {"generated gravity", relative_deviation(g, terms.g)},
    }};
    for (const auto& [what, dev] : checks)
      if (!(dev <= kTolerance))
        throw std::runtime_error(fmt::format("{}: sample {}: {} deviate from the library (TE) by {:.3g} (relative)",
                                             relative_path, k, what, dev));
    c->q1.push_back(q1);
    c->qd1.push_back(qd1);
    c->qdd1.push_back(qdd1);
    c->q_prev.push_back(prev.q);
  }
  return c;
}

/// Base of the per-model fixtures: fetches the model's (cached) case before each run.
using CodegenFixture = loopdyn::bench::CaseFixture<ModelCase, make_case>;

/// KUKA KR 700 PA type: 4 active, 6 passive coordinates, two parallelogram loops, 8 bodies.
class Kr700pa : public CodegenFixture {
 public:
  Kr700pa() : CodegenFixture("robots/kr700pa.yaml") {}
};

/// Yaskawa MPL800 type: 4 active, 9 passive coordinates, three parallelogram loops, 10 bodies.
class Mpl800 : public CodegenFixture {
 public:
  Mpl800() : CodegenFixture("robots/mpl800.yaml") {}
};

// The same benchmarks for every model fixture. `c_` is null when SetUp skipped the run. The
// generated functions write into buffers allocated once per run; the library returns new
// Eigen objects (its interface), so their allocation is part of its time.
#define LOOPDYN_CODEGEN_BENCHMARKS(Fixture)                                                                          \
  BENCHMARK_F(Fixture, BM_GeneratedFeedforward)(benchmark::State & state) {                                          \
    std::vector<double> tau(c_ ? c_->n1 : 0);                                                                        \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      c_->gen.feedforward(c_->q1[k].data(), c_->qd1[k].data(), c_->qdd1[k].data(), c_->xb.data(), tau.data());       \
      benchmark::DoNotOptimize(tau.data());                                                                          \
      benchmark::ClobberMemory();                                                                                    \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_LibraryInvDynIC)(benchmark::State & state) {                                               \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      const auto s =                                                                                                 \
          loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::IC, c_->q_prev[k]); \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_LibraryInvDynTE)(benchmark::State & state) {                                               \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::TE);     \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_LibraryInvDynDE)(benchmark::State & state) {                                               \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::DE);     \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_GeneratedRegressor)(benchmark::State & state) {                                            \
    std::vector<double> Y(c_ ? c_->n1 * c_->nb : 0);                                                                 \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      c_->gen.regressor(c_->q1[k].data(), c_->qd1[k].data(), c_->qdd1[k].data(), Y.data());                          \
      benchmark::DoNotOptimize(Y.data());                                                                            \
      benchmark::ClobberMemory();                                                                                    \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_LibraryRegressorTE)(benchmark::State & state) {                                            \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::TE);     \
      benchmark::DoNotOptimize(                                                                                      \
          loopdyn::base_regressor(c_->base, loopdyn::regressor(c_->model, s, c_->qd1[k], c_->qdd1[k])));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_GeneratedMass)(benchmark::State & state) {                                                 \
    std::vector<double> M(c_ ? c_->n1 * c_->n1 : 0);                                                                 \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      c_->gen.mass(c_->q1[k].data(), c_->xb.data(), M.data());                                                       \
      benchmark::DoNotOptimize(M.data());                                                                            \
      benchmark::ClobberMemory();                                                                                    \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, BM_GeneratedGravity)(benchmark::State & state) {                                              \
    std::vector<double> g(c_ ? c_->n1 : 0);                                                                          \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                                     \
      c_->gen.gravity(c_->q1[k].data(), c_->xb.data(), g.data());                                                    \
      benchmark::DoNotOptimize(g.data());                                                                            \
      benchmark::ClobberMemory();                                                                                    \
    }                                                                                                                \
  }

LOOPDYN_CODEGEN_BENCHMARKS(Kr700pa)
LOOPDYN_CODEGEN_BENCHMARKS(Mpl800)

/// The whole generation for the KR 700 PA from its file (what `loopdyn codegen` does before
/// emitting): no fixture, its time is printed alone.
void BM_GenerateCode(benchmark::State& state) {
  const std::string path = std::string(LOOPDYN_SOURCE_DIR) + "/robots/kr700pa.yaml";
  for (auto _ : state) {
    auto code = loopdyn::codegen::generate_code(loopdyn::load_model(path));
    benchmark::DoNotOptimize(code);
  }
}
BENCHMARK(BM_GenerateCode)->Unit(benchmark::kMillisecond)->Iterations(kGenerateIterations);

}  // namespace

int main(int argc, char** argv) {
  loopdyn::bench::RatioTable table{
      "BM_GeneratedFeedforward",
      "CPU time per call, and as a ratio to the same fixture's BM_GeneratedFeedforward:", 32};
  table.pairs = {{"BM_LibraryInvDynIC", "BM_GeneratedFeedforward"},
                 {"BM_LibraryInvDynTE", "BM_GeneratedFeedforward"},
                 {"BM_LibraryInvDynDE", "BM_GeneratedFeedforward"},
                 {"BM_LibraryRegressorTE", "BM_GeneratedRegressor"}};
  table.pairs_heading = "Library / generated C, CPU time, same fixture (this run only):";
  return loopdyn::bench::run_main(argc, argv, table);
}
