#pragma once
/// \file export_command.hpp
/// `loopdyn export ROBOT --format mjcf --out FILE.xml`: the robot as a MuJoCo model (MJCF), the
/// same mechanical system with its loops as equality constraints (export/mjcf.hpp, docs/mujoco.md).

#include <string>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct ExportArgs {
  std::string file, format, out, integrator = "RK4";
  double timestep = 2e-4;
  bool force = false, as_json = false;
};

CLI::App* add_export_command(CLI::App& app, ExportArgs& args);
int run_export(const ExportArgs& args);

}  // namespace loopdyn::cli
