#pragma once
/// \file base_params_command.hpp
/// `loopdyn base-params`: base (minimal) inertial parameters, numeric and symbolic, checked against
/// each other.

#include "cli_common.hpp"

namespace loopdyn::cli {

struct BaseParamsArgs : RobotArgs {
  std::string gravity = "file", method = "both", variant;
  std::vector<std::string> assume;
  bool quiet = false;
};

CLI::App* add_base_params_command(CLI::App& app, BaseParamsArgs& args);
int run_base_params(const BaseParamsArgs& args);

}  // namespace loopdyn::cli
