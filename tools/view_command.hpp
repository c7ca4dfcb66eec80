#pragma once
/// \file view_command.hpp
/// `loopdyn view ROBOT --out DIR [--q ...|--from ... --to ...|--trajectory FILE.csv] [--svg FILE]`:
/// the robot in 3D, in a self-contained HTML page (three.js inlined; works offline from file://)
/// that animates a motion with the passive coordinates from loopdyn's loop solution, and a static
/// SVG sketch at one pose for documents.

#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"

namespace loopdyn::cli {

struct ViewArgs : RobotArgs {
  std::string out, svg, q, from, to, trajectory;
  MethodArg method;
  double duration = 2;
  int steps = 100;
  double azimuth = -55, elevation = 22;
  bool force = false;
};

CLI::App* add_view_command(CLI::App& app, ViewArgs& args);
int run_view(const ViewArgs& args);

}  // namespace loopdyn::cli
