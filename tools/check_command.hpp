#pragma once
/// \file check_command.hpp
/// `loopdyn check`: a description file's frames, bodies, loops (planar/spatial, four-bar/
/// parallelogram, Grashof), mobility and warnings.

#include "cli_common.hpp"

namespace loopdyn::cli {

struct CheckArgs : RobotArgs {};

CLI::App* add_check_command(CLI::App& app, CheckArgs& args);
int run_check(const CheckArgs& args);

}  // namespace loopdyn::cli
