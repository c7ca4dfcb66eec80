/// \file kinematics_bench.cpp
/// What it measures: the time to obtain the passive coordinates q2 (and their rates) of a
/// serial-hybrid robot from its active coordinates q1, per method, on one robot model per
/// fixture. Every benchmark cycles through the same 1024 random poses q1, drawn uniformly within
/// the model's active limits (model.limits; [-pi, pi] where a coordinate has none), with random
/// rates qd1 in [-1, 1] and accelerations qdd1 in [-2, 2] (rad/s, rad/s^2 or m/s, m/s^2).
///
///   PassiveTE                q2 by trigonometric elimination / parallelogram identities in
///                            (cos, sin) form: solve_explicit<double>(model, q1, TE)
///   PassiveDE                the same with angles (atan2, angle sums): ExplicitMode::DE
///   PassiveNewtonPrevious    implicit form, Newton on h(q1, q2) = 0 started from the solution
///                            of the previous control cycle (q1 moved by up to 0.002 per
///                            coordinate, i.e. 2 rad/s at 1 kHz): newton_passive(model, q1, q_prev)
///   PassiveAssembleReference the same without a previous solution: continuation from the
///                            reference in steps of at most 0.05: assemble(model, q1). (A single
///                            Newton solve from the reference is no valid method here: on some
///                            poses within the limits it converges to the other assembly mode.)
///   RatesExplicitTE          q2, qd2, qdd2 by evaluating TE on second-order jets:
///                            explicit_solution(model, q1, qd1, qdd1, TE)
///   RatesImplicit            qd2 = B qd1, qdd2 = B qdd1 + Bdot qd1 at a known closed q:
///                            implicit_rates(model, q, qd1, &qdd1) (no position solve)
///   RatesImplicitWithNewton  the full implicit pipeline comparable to RatesExplicitTE:
///                            newton_passive from the previous cycle, then implicit_rates
///
/// After the usual table, the program prints each benchmark's CPU time as a ratio to the same
/// fixture's PassiveTE (the explicit baseline). Before timing, the fixture checks that TE, DE
/// and Newton agree on every sample (so all methods stay on the reference assembly mode).

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_support.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/math/span.hpp"

namespace {

using loopdyn::bench::kSamples;

/// One robot model with its sample poses; built once per model and shared by its benchmarks.
struct ModelCase {
  loopdyn::Model model;
  std::vector<std::vector<double>> q1, qd1, qdd1;  ///< active coordinates, rates, accelerations
  std::vector<Eigen::VectorXd> qd1_e, qdd1_e;      ///< the same as Eigen vectors (implicit API)
  std::vector<std::vector<double>> q;              ///< closed configuration [q1; q2] at q1
  std::vector<std::vector<double>> q_prev;         ///< closed configuration one control cycle before
};

double angle_difference(double a, double b) { return std::remainder(a - b, 2 * M_PI); }

/// Loads `relative_path` (from the source tree), draws the samples and checks that TE, DE and
/// Newton agree on each. Throws std::runtime_error with the reason otherwise.
std::unique_ptr<ModelCase> make_case(const std::string& relative_path) {
  auto c = std::make_unique<ModelCase>();
  c->model = loopdyn::bench::load_fixture_model(relative_path);
  const loopdyn::Model& m = c->model;
  const int n1 = m.n_active;
  const auto samples = loopdyn::bench::draw_active_samples(m);
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& [q1, q1_prev, qd1, qdd1] = samples[k];
    const auto de = loopdyn::explicit_solution(m, q1, loopdyn::ExplicitMode::DE);
    const auto te = loopdyn::explicit_solution(m, q1, loopdyn::ExplicitMode::TE);
    const auto prev = loopdyn::explicit_solution(m, q1_prev, loopdyn::ExplicitMode::DE);
    const auto newton = loopdyn::newton_passive(m, q1, prev.q);
    const auto assembled = loopdyn::assemble(m, q1);
    for (int i = n1; i < m.n(); ++i) {
      auto diff = [&](double a, double b) { return m.is_revolute(i) ? angle_difference(a, b) : a - b; };
      const double dev = std::max({std::abs(diff(te.q[i], de.q[i])), std::abs(diff(newton[i], de.q[i])),
                                   std::abs(diff(assembled[i], de.q[i]))});
      if (dev > 1e-9)
        throw std::runtime_error(fmt::format("{}: methods disagree at sample {} on {}: DE {}, TE {}, Newton {}, "
                                             "assemble {}",
                                             relative_path, k, m.coord_name[i], de.q[i], te.q[i], newton[i],
                                             assembled[i]));
    }
    c->q1.push_back(q1);
    c->qd1.push_back(qd1);
    c->qdd1.push_back(qdd1);
    c->qd1_e.push_back(Eigen::Map<const Eigen::VectorXd>(qd1.data(), n1));
    c->qdd1_e.push_back(Eigen::Map<const Eigen::VectorXd>(qdd1.data(), n1));
    c->q.push_back(de.q);
    c->q_prev.push_back(prev.q);
  }
  return c;
}

/// Base of the per-model fixtures: fetches the model's (cached) case before each run.
using KinematicsFixture = loopdyn::bench::CaseFixture<ModelCase, make_case>;

/// KUKA KR 700 PA type: 4 active, 6 passive coordinates, two parallelogram loops.
class Kr700pa : public KinematicsFixture {
 public:
  Kr700pa() : KinematicsFixture("robots/kr700pa.yaml") {}
};

/// General four-bar (Grashof crank-rocker): one loop solved by circle intersection.
class FourBar : public KinematicsFixture {
 public:
  FourBar() : KinematicsFixture("robots/fourbar.yaml") {}
};

// The same benchmarks for every model fixture. `c_` is null when SetUp skipped the run.
#define LOOPDYN_KINEMATICS_BENCHMARKS(Fixture)                                                                     \
  BENCHMARK_F(Fixture, PassiveTE)(benchmark::State & state) {                                                      \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(loopdyn::solve_explicit<double>(c_->model, c_->q1[k], loopdyn::ExplicitMode::TE));  \
  }                                                                                                                \
  BENCHMARK_F(Fixture, PassiveDE)(benchmark::State & state) {                                                      \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(loopdyn::solve_explicit<double>(c_->model, c_->q1[k], loopdyn::ExplicitMode::DE));  \
  }                                                                                                                \
  BENCHMARK_F(Fixture, PassiveNewtonPrevious)(benchmark::State & state) {                                          \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(loopdyn::newton_passive(c_->model, c_->q1[k], c_->q_prev[k]));                      \
  }                                                                                                                \
  BENCHMARK_F(Fixture, PassiveAssembleReference)(benchmark::State & state) {                                       \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(loopdyn::assemble(c_->model, c_->q1[k]));                                           \
  }                                                                                                                \
  BENCHMARK_F(Fixture, RatesExplicitTE)(benchmark::State & state) {                                                \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(                                                                                    \
          loopdyn::explicit_solution(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], loopdyn::ExplicitMode::TE));   \
  }                                                                                                                \
  BENCHMARK_F(Fixture, RatesImplicit)(benchmark::State & state) {                                                  \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                    \
      benchmark::DoNotOptimize(loopdyn::implicit_rates(c_->model, c_->q[k], loopdyn::as_span(c_->qd1_e[k]),        \
                                                       loopdyn::as_span(c_->qdd1_e[k])));                          \
  }                                                                                                                \
  BENCHMARK_F(Fixture, RatesImplicitWithNewton)(benchmark::State & state) {                                        \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                  \
      const auto q = loopdyn::newton_passive(c_->model, c_->q1[k], c_->q_prev[k]);                                 \
      benchmark::DoNotOptimize(                                                                                    \
          loopdyn::implicit_rates(c_->model, q, loopdyn::as_span(c_->qd1_e[k]), loopdyn::as_span(c_->qdd1_e[k]))); \
    }                                                                                                              \
  }

LOOPDYN_KINEMATICS_BENCHMARKS(Kr700pa)
LOOPDYN_KINEMATICS_BENCHMARKS(FourBar)

}  // namespace

// After the table: CPU time per call and as a ratio to the same fixture's PassiveTE.
int main(int argc, char** argv) {
  return loopdyn::bench::run_main(argc, argv, {"PassiveTE", "Ratios (CPU time / the same fixture's PassiveTE):", 36});
}
