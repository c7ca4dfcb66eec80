#pragma once
/// \file compare.hpp
/// The comparison of simplifying assumptions (loopdyn compare): per variant the base-parameter
/// count, the cost of the generated feedforward, the model error after a least-squares fit to
/// the full model, the sensitivity to parameter uncertainty (Monte Carlo identification) and the
/// condition number of the identification regressor.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "loopdyn/codegen/program.hpp"
#include "loopdyn/model/model.hpp"
#include "loopdyn/study/trajectories.hpp"

namespace loopdyn::study {

/// How long one call of a generated feedforward takes: `feedforward` has the inputs q, qd, qdd,
/// theta (codegen::generate_linear_feedforward); it is called along `cycle` with `theta`.
/// Returns nanoseconds per call and says in `how` how they were measured.
using FeedforwardTimer = std::function<double(const codegen::Program& feedforward, const Trajectory& cycle,
                                              const std::vector<double>& theta, std::string& how)>;

/// The library's timer: the straight-line program interpreted by codegen::evaluate along the
/// cycle (no compiler, no files), best of 3 runs of at least 20 ms.
double time_interpreted(const codegen::Program& feedforward, const Trajectory& cycle, const std::vector<double>& theta,
                        std::string& how);

/// Calls `call(k)` for every sample k of `samples` samples, repeated for at least 20 ms, three
/// times; the best time per call in nanoseconds (for FeedforwardTimer implementations).
double best_time_per_call(size_t samples, const std::function<void(size_t)>& call);

struct CompareOptions {
  std::vector<std::string> variants;  ///< empty: "full" and one per assumption kind declared in the file
  int samples = 1000;                 ///< Monte Carlo samples
  std::uint64_t seed = 1;
  double payload_mass = 0;      ///< kg carried at the flange during the study (0: none)
  double payload_offset = 0.3;  ///< its centre of mass this far below the flange origin (m, along gravity)
  int payload_frame = -1;       ///< -1: the frame of the last active coordinate
  /// The payload is a uniform box of these sides (m) along the flange frame's axes.
  Vec3<double> payload_box{1.2, 0.8, 0.5};
  double noise = 0.01;           ///< torque noise: std. deviation as a fraction of each joint's RMS torque
  double mass_spread = 0.10;     ///< uniform +-10 % per body
  double com_spread = 0.010;     ///< uniform +-10 mm per axis and body
  double inertia_spread = 0.20;  ///< uniform +-20 % per body (the inertia about the centre of mass, scaled)
  double drive_spread = 0.20;    ///< uniform +-20 % per drive parameter (IA, FV, FC)
  bool time_calls = true;        ///< measure the generated feedforward's time per call
  /// How to measure it (e.g. compiled with a C compiler, as `loopdyn compare` does); empty:
  /// time_interpreted.
  FeedforwardTimer time_feedforward;
  /// Called with (done, total) during the Monte Carlo (progress bar).
  std::function<void(int, int)> progress;
};

struct VariantResult {
  std::string name;                     ///< "full", "thin-plates", ...
  std::string description;              ///< which assumption on which body
  int parameters = 0;                   ///< identifiable parameters before reduction (columns of Y A)
  int base = 0;                         ///< base parameters (numeric rank of the reduced regressor)
  int base_symbolic = 0;                ///< rank from the symbolic regrouping composed with the assumptions
  std::vector<std::string> base_names;  ///< the base parameters' names
  int ops_add = 0, ops_mul = 0, ops_div = 0, ops_fcn = 0;  ///< generated feedforward
  double ops_ratio = 1;                                    ///< (add + mul) / full's
  double time_ns = 0;                                      ///< generated feedforward, time per call
  double time_ratio = 1;                                   ///< / full's
  std::vector<double> rms_error, max_error;  ///< per joint, palletizing cycle, fitted to the full model (N m)
  std::vector<double> rms_error_exciting, max_error_exciting;  ///< the same on the exciting trajectory
  double rms_relative = 0;          ///< RMS error / RMS torque, all joints, palletizing cycle
  std::vector<double> sensitivity;  ///< per Monte Carlo sample: relative RMS prediction error
  double sensitivity_median = 0, sensitivity_p95 = 0;
  double condition = 0;                  ///< of the column-scaled base regressor on the exciting trajectory
  std::vector<std::vector<double>> tau;  ///< fitted torques along the palletizing cycle [sample][joint]
};

struct CompareResult {
  std::string robot;
  std::vector<std::string> joints;  ///< active coordinate names
  Trajectory cycle, exciting;
  std::vector<std::vector<double>> tau_full;   ///< full-model torques along the cycle [sample][joint]
  std::vector<double> rms_torque, max_torque;  ///< of tau_full per joint (N m)
  std::vector<VariantResult> variants;         ///< variants[0] is "full"
  CompareOptions options;
  std::string timing_note;  ///< how time_ns was measured
  double seconds = 0;
};

/// Runs the study. Throws InputError for unknown variants or assumptions that cannot apply.
CompareResult compare_variants(const Model& model, const CompareOptions& options);

}  // namespace loopdyn::study
