#pragma once
/// \file regressor_command.hpp
/// `loopdyn regressor`: the regressor Y in the standard inertial parameters at one state, tau = Y X.

#include "cli_common.hpp"

namespace loopdyn::cli {

struct RegressorArgs : RobotArgs {
  StateArgs state;
  MethodArg method;
};

CLI::App* add_regressor_command(CLI::App& app, RegressorArgs& args);
int run_regressor(const RegressorArgs& args);

}  // namespace loopdyn::cli
