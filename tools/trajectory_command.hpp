#pragma once
/// \file trajectory_command.hpp
/// `loopdyn trajectory`: passive coordinates (and, with --torques, the inverse-dynamics forces)
/// along a quintic point-to-point move of the active coordinates.

#include "cli_common.hpp"

namespace loopdyn::cli {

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
