#pragma once
/// \file invdyn_command.hpp
/// `loopdyn invdyn`: closed-chain inverse dynamics at one state (generalized forces of the active
/// coordinates; with --terms also M, c, g).

#include "cli_common.hpp"

namespace loopdyn::cli {

struct InvdynArgs : RobotArgs {
  StateArgs state;
  MethodArg method;
  bool terms = false;
};

CLI::App* add_invdyn_command(CLI::App& app, InvdynArgs& args);
int run_invdyn(const InvdynArgs& args);

}  // namespace loopdyn::cli
