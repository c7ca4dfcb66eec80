/// \file mujoco_bench.cpp
/// What it compares: loopdyn's generated C feedforward (`loopdyn codegen`, ids kr700pa_bench and
/// mpl800_bench as in codegen_bench.cpp) against MuJoCo's inverse dynamics `mj_inverse` on the
/// model `loopdyn export --format mjcf` writes for the same robot (export/mjcf.hpp, MuJoCo 2.2,
/// Debian libmujoco-dev), at the same 64 random states (draw_active_samples, fixed seed).
///
///   BM_GeneratedFeedforward   <id>_feedforward(q1, qd1, qdd1, xb, tau): tau1 of the closed chain from
///                             the active state alone (the loops solved inside)
///   BM_MujocoInverse          qpos, qvel, qacc of all of MuJoCo's coordinates (loopdyn's closed state,
///                             computed before timing) copied into mjData, then mj_inverse: kinematics,
///                             mass matrix, RNE and the loop constraints' forces; it returns the
///                             tree's generalized forces, tau1 = W^T qfrc_inverse needs W on top
///   BM_MujocoInverseNoLoops   the same with the equality constraints disabled (the tree alone)
///
/// mj_inverse is given more (the passive coordinates, rates and accelerations) and returns less
/// (no projection onto the active coordinates) than the feedforward, so the ratio is a lower bound
/// of what a MuJoCo-based feedforward would cost. Before timing, the fixture checks on every sample
/// that W^T qfrc_inverse equals the generated tau1 (relative 1e-8). After the usual table the
/// program prints each benchmark's CPU time and its ratio to BM_GeneratedFeedforward (one run only:
/// never compare across runs).

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include "bench_support.hpp"
#include "kr700pa_bench_feedforward.h"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/export/mjcf.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "mpl800_bench_feedforward.h"

namespace {

constexpr size_t kStates = 64;  // power of two: index wraps with a mask

using Feedforward = int (*)(const double*, const double*, const double*, const double*, double*);
const std::map<std::string, Feedforward> kFeedforward = {{"robots/kr700pa.yaml", kr700pa_bench_feedforward},
                                                         {"robots/mpl800.yaml", mpl800_bench_feedforward}};

struct ModelCase {
  Feedforward feedforward = nullptr;
  std::vector<double> xb;
  std::vector<std::vector<double>> q1, qd1, qdd1;
  std::vector<std::vector<double>> qpos, qvel, qacc;  ///< MuJoCo's coordinates, same states
  mjModel* m = nullptr;
  mjData* d = nullptr;
  size_t n1 = 0;
  ~ModelCase() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

std::unique_ptr<ModelCase> make_case(const std::string& relative_path) {
  auto c = std::make_unique<ModelCase>();
  c->feedforward = kFeedforward.at(relative_path);
  const loopdyn::Model model = loopdyn::bench::load_fixture_model(relative_path);
  const auto base = loopdyn::symbolic_base_parameters(model, loopdyn::GravityCase::File);
  const Eigen::VectorXd xb = loopdyn::base_values(model, base, loopdyn::standard_parameters(model).values);
  c->xb.assign(xb.data(), xb.data() + xb.size());
  c->n1 = static_cast<size_t>(model.n_active);
  // the exported model, through a file (MuJoCo 2.2 loads XML from files)
  const loopdyn::MjcfModel e = loopdyn::export_mjcf(model);
  char name[] = "/tmp/loopdyn_mujoco_bench_XXXXXX";
  const int fd = mkstemp(name);
  if (fd < 0) throw std::runtime_error("cannot create a temporary file");
  const bool written = write(fd, e.xml.data(), e.xml.size()) == static_cast<ssize_t>(e.xml.size());
  close(fd);
  char error[1000] = "";
  c->m = written ? mj_loadXML(name, nullptr, error, sizeof error) : nullptr;
  std::remove(name);
  if (!c->m) throw std::runtime_error(std::string("MuJoCo refuses the exported model: ") + error);
  c->d = mj_makeData(c->m);
  const auto nv = static_cast<size_t>(c->m->nv);
  std::vector<double> tau(c->n1);
  for (const auto& s : loopdyn::bench::draw_active_samples(model, kStates)) {
    const auto st = loopdyn::closed_state(model, s.q1, s.qd1, s.qdd1, loopdyn::KinematicsMethod::TE);
    std::vector<double> qpos(nv), qvel(nv), qacc(nv);
    Eigen::MatrixXd W(static_cast<Eigen::Index>(nv), st.W.cols());
    for (size_t k = 0; k < nv; ++k) {
      const auto i = static_cast<size_t>(e.qpos_coord[k]);
      qpos[k] = st.q[i];
      qvel[k] = st.qd[i];
      qacc[k] = st.qdd[i];
      W.row(static_cast<Eigen::Index>(k)) = st.W.row(static_cast<Eigen::Index>(i));
    }
    std::memcpy(c->d->qpos, qpos.data(), nv * sizeof(double));
    std::memcpy(c->d->qvel, qvel.data(), nv * sizeof(double));
    std::memcpy(c->d->qacc, qacc.data(), nv * sizeof(double));
    mj_inverse(c->m, c->d);
    const Eigen::VectorXd tau_mj = W.transpose() * Eigen::Map<const Eigen::VectorXd>(c->d->qfrc_inverse, c->m->nv);
    c->feedforward(s.q1.data(), s.qd1.data(), s.qdd1.data(), c->xb.data(), tau.data());
    const Eigen::VectorXd tau_gen = Eigen::Map<const Eigen::VectorXd>(tau.data(), tau_mj.size());
    const double dev = (tau_mj - tau_gen).cwiseAbs().maxCoeff() / (1 + tau_gen.cwiseAbs().maxCoeff());
    if (!(dev < 1e-8))
      throw std::runtime_error(
          fmt::format("{}: W^T qfrc_inverse differs from the generated tau1 by {:.3g}", relative_path, dev));
    c->q1.push_back(s.q1);
    c->qd1.push_back(s.qd1);
    c->qdd1.push_back(s.qdd1);
    c->qpos.push_back(qpos);
    c->qvel.push_back(qvel);
    c->qacc.push_back(qacc);
  }
  return c;
}

using MujocoFixture = loopdyn::bench::CaseFixture<ModelCase, make_case>;

class Kr700pa : public MujocoFixture {
 public:
  Kr700pa() : MujocoFixture("robots/kr700pa.yaml") {}
};
class Mpl800 : public MujocoFixture {
 public:
  Mpl800() : MujocoFixture("robots/mpl800.yaml") {}
};

void mujoco_inverse(const ModelCase* c, size_t k) {
  const size_t bytes = static_cast<size_t>(c->m->nv) * sizeof(double);
  std::memcpy(c->d->qpos, c->qpos[k].data(), bytes);
  std::memcpy(c->d->qvel, c->qvel[k].data(), bytes);
  std::memcpy(c->d->qacc, c->qacc[k].data(), bytes);
  mj_inverse(c->m, c->d);
  benchmark::DoNotOptimize(c->d->qfrc_inverse);
  benchmark::ClobberMemory();
}

#define LOOPDYN_MUJOCO_BENCHMARKS(Fixture)                                                                 \
  BENCHMARK_F(Fixture, BM_GeneratedFeedforward)(benchmark::State & state) {                                \
    std::vector<double> tau(c_ ? c_->n1 : 0);                                                              \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) {                           \
      c_->feedforward(c_->q1[k].data(), c_->qd1[k].data(), c_->qdd1[k].data(), c_->xb.data(), tau.data()); \
      benchmark::DoNotOptimize(tau.data());                                                                \
      benchmark::ClobberMemory();                                                                          \
    }                                                                                                      \
  }                                                                                                        \
  BENCHMARK_F(Fixture, BM_MujocoInverse)(benchmark::State & state) {                                       \
    if (c_) c_->m->opt.disableflags = 0;                                                                   \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) mujoco_inverse(c_, k);      \
  }                                                                                                        \
  BENCHMARK_F(Fixture, BM_MujocoInverseNoLoops)(benchmark::State & state) {                                \
    if (c_) c_->m->opt.disableflags = mjDSBL_EQUALITY;                                                     \
    for (size_t k = 0; c_ && state.KeepRunning(); k = (k + 1) & (kStates - 1)) mujoco_inverse(c_, k);      \
    if (c_) c_->m->opt.disableflags = 0;                                                                   \
  }

LOOPDYN_MUJOCO_BENCHMARKS(Kr700pa)
LOOPDYN_MUJOCO_BENCHMARKS(Mpl800)

}  // namespace

int main(int argc, char** argv) {
  loopdyn::bench::RatioTable table{
      "BM_GeneratedFeedforward",
      "CPU time per call, and as a ratio to the same fixture's BM_GeneratedFeedforward:", 32};
  table.pairs = {{"BM_MujocoInverse", "BM_GeneratedFeedforward"},
                 {"BM_MujocoInverseNoLoops", "BM_GeneratedFeedforward"}};
  table.pairs_heading = "MuJoCo mj_inverse / generated feedforward, CPU time, same fixture (this run only):";
  return loopdyn::bench::run_main(argc, argv, table);
}
