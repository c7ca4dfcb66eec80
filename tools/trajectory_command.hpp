#pragma once
/// \file trajectory_command.hpp
/// `loopdyn trajectory`: passive coordinates (and, with --torques, the inverse-dynamics forces)
/// along a quintic point-to-point move of the active coordinates.

#include "cli_common.hpp"

namespace loopdyn::cli {

/// The most --steps of `loopdyn trajectory`: the table or the JSON (which holds every point until
/// the end, about 11 kB each for the KR 700 PA type: 220 MB here) grows with them; a step of 0.1 ms
/// over the default 2 s move.
inline constexpr long kMaxTrajectorySteps = 20000;

struct TrajectoryArgs : RobotArgs {
  std::string from, to;
  int steps = 10;
  double duration = 2.0;
  MethodArg method;
  bool torques = false;
};

CLI::App* add_trajectory_command(CLI::App& app, TrajectoryArgs& args);
int run_trajectory(const TrajectoryArgs& args);

}  // namespace loopdyn::cli
