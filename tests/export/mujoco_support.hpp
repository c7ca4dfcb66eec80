#pragma once
/// \file mujoco_support.hpp
/// What the MuJoCo checks of the export share (header-only): loading an exported model into
/// MuJoCo, setting its state from a loopdyn closed state through the export's map, the loop
/// constraints' residual, and the open-loop simulation of a palletizing cycle driven by loopdyn's
/// feedforward.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/export/mjcf.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/study/trajectories.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {

/// A loaded MuJoCo model with one data workspace.
struct Mj {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  Mj() = default;
  Mj(const Mj&) = delete;
  Mj& operator=(const Mj&) = delete;
  ~Mj() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

inline std::filesystem::path mujoco_temp_dir() { return process_temp_dir("loopdyn_mjcf_test"); }

/// MuJoCo's model of `xml` (written to a file: MuJoCo 2.2 loads XML from files); null with a test
/// failure that shows MuJoCo's message.
inline std::unique_ptr<Mj> load_mujoco(const std::string& xml, const std::string& name) {
  const std::filesystem::path file = mujoco_temp_dir() / (name + ".xml");
  std::ofstream(file) << xml;
  char error[1000] = "";
  auto mj = std::make_unique<Mj>();
  mj->m = mj_loadXML(file.c_str(), nullptr, error, sizeof error);
  if (!mj->m) {
    ADD_FAILURE() << "MuJoCo refuses " << file << ": " << error << "\n" << xml;
    return nullptr;
  }
  EXPECT_STREQ(error, "") << "MuJoCo warns about " << file;
  mj->d = mj_makeData(mj->m);
  return mj;
}

/// qpos, qvel, qacc of MuJoCo from a closed state (through the export's map).
inline void set_state(const MjcfModel& e, mjData* d, const ClosedState& s) {
  for (size_t k = 0; k < e.qpos_coord.size(); ++k) {
    const auto c = static_cast<size_t>(e.qpos_coord[k]);
    d->qpos[k] = s.q[c];
    d->qvel[k] = s.qd.empty() ? 0.0 : s.qd[c];
    d->qacc[k] = s.qdd.empty() ? 0.0 : s.qdd[c];
  }
}

/// max |efc_pos| of the equality rows (the loop constraints' residual, m) as of the last mj_forward.
inline double equality_residual(const mjData* d) {
  double r = 0;
  for (int i = 0; i < d->nefc; ++i)
    if (d->efc_type[i] == mjCNSTR_EQUALITY) r = std::max(r, std::abs(d->efc_pos[i]));
  return r;
}

/// One open-loop run along a palletizing cycle.
struct CycleRun {
  double duration = 0;       ///< s
  double open_loop_2s = 0;   ///< max |q - q_cycle| (rad, m) of the open-loop run over its first 2 s
  double open_loop_max = 0;  ///< ... over the whole cycle
  double windowed_max = 0;   ///< the same of the run restarted from loopdyn's state every `window` s
  double residual_max = 0;   ///< largest loop residual (m) of the restarted run
};

/// Drives MuJoCo's model of `rel` with loopdyn's feedforward along study::palletizing_cycle:
/// ctrl = tau1 (bodies, payload, drives, springs; method TE) at the middle of each step (the cycle
/// is sampled at half the timestep), from the cycle's closed initial state at rest. Two runs side by
/// side: one open loop over the whole cycle, one restarted from loopdyn's closed state every
/// `window` s. Prints the deviation over time (max over MuJoCo's coordinates of |q - q_cycle| per
/// 0.5 s) and returns its maxima.
inline CycleRun simulate_cycle(const std::string& rel, const MjcfOptions& o, double window, bool print = true) {
  const Model model = load_model(source_path(rel));
  const MjcfModel e = export_mjcf(model, o);
  const auto open = load_mujoco(e.xml, param_name({rel, 0}) + "_sim");
  CycleRun r;
  if (!open) return r;
  mjData* restarted = mj_makeData(open->m);
  study::PalletizingOptions po;
  po.dt = o.timestep / 2;
  const study::Trajectory tr = study::palletizing_cycle(model, po);
  const Eigen::VectorXd X = standard_parameters(model).values;
  const auto state_at = [&](size_t k, const std::vector<double>& previous) {
    return closed_state(model, tr.q[k], tr.qd[k], tr.qdd[k], KinematicsMethod::TE, previous);
  };
  ClosedState s = state_at(0, {});
  for (mjData* d : {open->d, restarted}) {
    set_state(e, d, s);
    mj_forward(open->m, d);
  }
  const size_t steps = (tr.t.size() - 1) / 2;
  r.duration = static_cast<double>(steps) * o.timestep;
  const auto window_steps = static_cast<size_t>(std::lround(window / o.timestep));
  const auto report_steps = static_cast<size_t>(std::lround(0.5 / o.timestep));
  if (print)
    std::cout << fmt::format(
        "{}: palletizing cycle {:.2f} s, MuJoCo {} timestep {:g} s, solref {:g} {:g}, solimp "
        "{:g} {:g} {:g}\n      t   open loop max|dq|   restarted every {:g} s   loop residual (m)\n",
        model.name, r.duration, o.integrator, o.timestep, o.solref[0], o.solref[1], o.solimp[0], o.solimp[1],
        o.solimp[2], window);
  double row_open = 0, row_windowed = 0, row_residual = 0;
  const auto deviation = [&](const mjData* d) {
    double dq = 0;
    for (size_t j = 0; j < e.qpos_coord.size(); ++j)
      dq = std::max(dq, std::abs(d->qpos[j] - s.q[static_cast<size_t>(e.qpos_coord[j])]));
    return dq;
  };
  for (size_t k = 0; k < steps; ++k) {
    if (k > 0 && k % window_steps == 0) {
      set_state(e, restarted, s);
      mj_forward(open->m, restarted);
    }
    const ClosedState mid = state_at(2 * k + 1, s.q);
    const Eigen::VectorXd tau = inverse_dynamics(model, X, mid, tr.qd[2 * k + 1], tr.qdd[2 * k + 1]);
    for (mjData* d : {open->d, restarted}) {
      for (int i = 0; i < model.n_active; ++i) d->ctrl[i] = tau[i];
      mj_step(open->m, d);
    }
    s = state_at(2 * k + 2, mid.q);
    const double t = static_cast<double>(k + 1) * o.timestep;
    const double dq_open = deviation(open->d), dq_windowed = deviation(restarted);
    const double res = equality_residual(restarted);  // of the state at the start of the step
    row_open = std::max(row_open, dq_open);
    row_windowed = std::max(row_windowed, dq_windowed);
    row_residual = std::max(row_residual, res);
    if (t <= 2.0 + 1e-9) r.open_loop_2s = std::max(r.open_loop_2s, dq_open);
    r.open_loop_max = std::max(r.open_loop_max, dq_open);
    r.windowed_max = std::max(r.windowed_max, dq_windowed);
    r.residual_max = std::max(r.residual_max, res);
    if (print && ((k + 1) % report_steps == 0 || k + 1 == steps)) {
      std::cout << fmt::format("  {:5.2f}   {:9.2e}           {:9.2e}                {:9.2e}\n", t, row_open,
                               row_windowed, row_residual);
      row_open = row_windowed = row_residual = 0;
    }
  }
  mj_deleteData(restarted);
  return r;
}

}  // namespace loopdyn::test
