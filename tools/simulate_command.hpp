#pragma once
/// \file simulate_command.hpp
/// `loopdyn simulate ROBOT MOTION --out RECORDING.csv`: a recording made by the model itself along a
/// motion (e.g. from loopdyn excite), with quantised positions, torque noise and friction: a
/// stand-in for the real robot when trying the identification workflow. `--motor-side` writes what
/// the drives measure (motor angles and torques, quantised motor encoders).

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct SimulateArgs {
  std::string file, motion, out, viscous, coulomb, offset;
  double noise = 0.01, quantization = 0;
  std::uint64_t seed = 1;
  bool rates = false, force = false, motor_side = false;
};

CLI::App* add_simulate_command(CLI::App& app, SimulateArgs& args);
int run_simulate(const SimulateArgs& args);

}  // namespace loopdyn::cli
