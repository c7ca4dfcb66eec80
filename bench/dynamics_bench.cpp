/// \file dynamics_bench.cpp
/// What it measures: the time of the closed-chain dynamics of a serial-hybrid robot, per
/// kinematics method, on one robot model per fixture. Every benchmark cycles through the same
/// 1024 random states, drawn with a fixed seed: q1 uniformly within the model's active limits
/// (model.limits; [-pi, pi] where a coordinate has none), rates qd1 in [-1, 1] and accelerations
/// qdd1 in [-2, 2] (rad/s, rad/s^2 or m/s, m/s^2). X is the model's standard parameter vector
/// (standard_parameters: bodies, payload and drives as the file gives them).
///
///   InvDynIC      closed_state(IC) + inverse_dynamics: Newton from the solution of the previous
///                 control cycle (q1 moved by up to 0.002 per coordinate, i.e. 2 rad/s at 1 kHz),
///                 W = [E; B], B = -J2^-1 J1, then tau1 = W^T tau_o (open-tree RNEA)
///   InvDynTE      the same with W and Wdot qd1 from the explicit TE solution on jets
///                 (closed_state evaluates TE n1 + 2 times: q, the n1 columns of W, Wdot qd1)
///   InvDynDE      the same with direct elimination (atan2)
///   RegressorIC   closed_state(IC) + regressor: Y = W^T Y_o (n1 x p, p = 10 per body + 3 per drive)
///   RegressorTE   closed_state(TE) + regressor
///   TermsTE       closed_state(TE) + dynamics_terms: M = W^T M_o W, c, g (M_o by n RNEA calls)
///   TreeRNEA      the open-tree RNEA alone at a known closed state: tree_rnea on all n coordinates
///                 (state_from_coordinates included), the building block of every row above
///   ForwardTE     closed_state(TE) + forward_dynamics: qdd1 = M^-1 (tau1 - c - g) by Cholesky
///
/// After the usual table, the program prints each benchmark's CPU time per call and its ratio to
/// the same fixture's InvDynTE. Before timing, the fixture checks on every sample that IC, TE
/// and DE give the same torques, that Y X reproduces them, that M qdd1 + c + g does, and that
/// forward dynamics returns qdd1 from them (so every method solves the same problem).

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_support.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/rnea.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"

namespace {

using loopdyn::KinematicsMethod;

using loopdyn::bench::kSamples;
constexpr double kTolerance = 1e-8;  // relative agreement required by the checks

/// One robot model with its sample states; built once per model and shared by its benchmarks.
struct ModelCase {
  loopdyn::Model model;
  Eigen::VectorXd X;                               ///< standard parameters (bodies, payload, drives)
  std::vector<double> Xb;                          ///< the body part of X (what tree_rnea takes)
  std::vector<std::vector<double>> q1, qd1, qdd1;  ///< active coordinates, rates, accelerations
  std::vector<std::vector<double>> q_prev;         ///< closed configuration one control cycle before
  std::vector<std::vector<double>> q, qd, qdd;     ///< closed state, all coordinates (from TE)
  std::vector<Eigen::VectorXd> tau;                ///< tau1 at the sample (TE), input of ForwardTE
};

double relative_deviation(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

/// Loads `relative_path` (from the source tree), draws the samples and checks that the methods
/// agree on each. Throws std::runtime_error with the reason otherwise.
std::unique_ptr<ModelCase> make_case(const std::string& relative_path) {
  auto c = std::make_unique<ModelCase>();
  c->model = loopdyn::bench::load_fixture_model(relative_path);
  const loopdyn::Model& m = c->model;
  const int n1 = m.n_active;
  c->X = loopdyn::standard_parameters(m).values;
  c->Xb.assign(c->X.data(), c->X.data() + 10 * static_cast<Eigen::Index>(m.bodies.size()));
  const auto samples = loopdyn::bench::draw_active_samples(m);
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& [q1, q1_prev, qd1, qdd1] = samples[k];
    const auto prev = loopdyn::explicit_solution(m, q1_prev, loopdyn::ExplicitMode::DE);
    const auto te = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE);
    const auto de = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::DE);
    const auto ic = loopdyn::closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC, prev.q);
    const Eigen::VectorXd tau_te = loopdyn::inverse_dynamics(m, c->X, te, qd1, qdd1);
    const Eigen::VectorXd tau_de = loopdyn::inverse_dynamics(m, c->X, de, qd1, qdd1);
    const Eigen::VectorXd tau_ic = loopdyn::inverse_dynamics(m, c->X, ic, qd1, qdd1);
    const Eigen::VectorXd tau_y_te = loopdyn::regressor(m, te, qd1, qdd1) * c->X;
    const Eigen::VectorXd tau_y_ic = loopdyn::regressor(m, ic, qd1, qdd1) * c->X;
    const auto terms = loopdyn::dynamics_terms(m, c->X, te, qd1);
    const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(qdd1.data(), n1);
    const Eigen::VectorXd tau_terms = terms.M * a + terms.c + terms.g;
    const auto te0 = loopdyn::closed_state(m, q1, qd1, std::vector<double>(n1, 0.0), KinematicsMethod::TE);
    const Eigen::VectorXd qdd_fd = loopdyn::forward_dynamics(m, c->X, te0, qd1, tau_te);
    const std::array<std::pair<const char*, double>, 6> checks{{
        {"DE torques", relative_deviation(tau_de, tau_te)},
        {"IC torques", relative_deviation(tau_ic, tau_te)},
        {"TE regressor Y X", relative_deviation(tau_y_te, tau_te)},
        {"IC regressor Y X", relative_deviation(tau_y_ic, tau_te)},
        {"M qdd1 + c + g", relative_deviation(tau_terms, tau_te)},
        {"forward dynamics qdd1", relative_deviation(qdd_fd, a)},
    }};
    for (const auto& [what, dev] : checks)
      if (!(dev <= kTolerance))
        throw std::runtime_error(fmt::format("{}: sample {}: {} deviate from TE inverse dynamics by {:.3g} (relative)",
                                             relative_path, k, what, dev));
    c->q1.push_back(q1);
    c->qd1.push_back(qd1);
    c->qdd1.push_back(qdd1);
    c->q_prev.push_back(prev.q);
    c->q.push_back(te.q);
    c->qd.push_back(te.qd);
    c->qdd.push_back(te.qdd);
    c->tau.push_back(tau_te);
  }
  return c;
}

/// Base of the per-model fixtures: fetches the model's (cached) case before each run.
using DynamicsFixture = loopdyn::bench::CaseFixture<ModelCase, make_case>;

/// KUKA KR 700 PA type: 4 active, 6 passive coordinates, two parallelogram loops, 8 bodies.
class Kr700pa : public DynamicsFixture {
 public:
  Kr700pa() : DynamicsFixture("robots/kr700pa.yaml") {}
};

/// Yaskawa MPL800 type: 4 active, 9 passive coordinates, three parallelogram loops, 10 bodies.
class Mpl800 : public DynamicsFixture {
 public:
  Mpl800() : DynamicsFixture("robots/mpl800.yaml") {}
};

// The same benchmarks for every model fixture. `c_` is null when SetUp skipped the run.
#define LOOPDYN_DYNAMICS_BENCHMARKS(Fixture)                                                                         \
  BENCHMARK_F(Fixture, InvDynIC)(benchmark::State & state) {                                                         \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s =                                                                                                 \
          loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::IC, c_->q_prev[k]); \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, InvDynTE)(benchmark::State & state) {                                                         \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::TE);     \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, InvDynDE)(benchmark::State & state) {                                                         \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::DE);     \
      benchmark::DoNotOptimize(loopdyn::inverse_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->qdd1[k]));             \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, RegressorIC)(benchmark::State & state) {                                                      \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s =                                                                                                 \
          loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::IC, c_->q_prev[k]); \
      benchmark::DoNotOptimize(loopdyn::regressor(c_->model, s, c_->qd1[k], c_->qdd1[k]));                           \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, RegressorTE)(benchmark::State & state) {                                                      \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::TE);     \
      benchmark::DoNotOptimize(loopdyn::regressor(c_->model, s, c_->qd1[k], c_->qdd1[k]));                           \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, TermsTE)(benchmark::State & state) {                                                          \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], c_->qdd1[k], KinematicsMethod::TE);     \
      benchmark::DoNotOptimize(loopdyn::dynamics_terms(c_->model, c_->X, s, c_->qd1[k]));                            \
    }                                                                                                                \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, TreeRNEA)(benchmark::State & state) {                                                         \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1))                                      \
      benchmark::DoNotOptimize(loopdyn::tree_rnea(c_->model, c_->Xb,                                                 \
                                                  loopdyn::state_from_coordinates(c_->model, c_->q[k]), c_->qd[k],   \
                                                  c_->qdd[k], c_->model.gravity));                                   \
  }                                                                                                                  \
  BENCHMARK_F(Fixture, ForwardTE)(benchmark::State & state) {                                                        \
    const std::vector<double> zero(c_ ? static_cast<size_t>(c_->model.n_active) : 0, 0.0);                           \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kSamples - 1)) {                                    \
      const auto s = loopdyn::closed_state(c_->model, c_->q1[k], c_->qd1[k], zero, KinematicsMethod::TE);            \
      benchmark::DoNotOptimize(loopdyn::forward_dynamics(c_->model, c_->X, s, c_->qd1[k], c_->tau[k]));              \
    }                                                                                                                \
  }

LOOPDYN_DYNAMICS_BENCHMARKS(Kr700pa)
LOOPDYN_DYNAMICS_BENCHMARKS(Mpl800)

}  // namespace

// After the table: CPU time per call and as a ratio to the same fixture's InvDynTE.
int main(int argc, char** argv) {
  return loopdyn::bench::run_main(
      argc, argv, {"InvDynTE", "CPU time per call, and as a ratio to the same fixture's InvDynTE:", 24});
}
