#pragma once
/// \file kinematics_command.hpp
/// `loopdyn kinematics`: passive coordinates (and rates), loop residual and all frame poses at one
/// configuration.

#include "cli_common.hpp"

namespace loopdyn::cli {

struct KinematicsArgs : RobotArgs {
  StateArgs state;
  MethodArg method;
};

CLI::App* add_kinematics_command(CLI::App& app, KinematicsArgs& args);
int run_kinematics(const KinematicsArgs& args);

}  // namespace loopdyn::cli
