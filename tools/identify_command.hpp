#pragma once
/// \file identify_command.hpp
/// `loopdyn identify ROBOT RECORDING`: the dynamic parameters from a recording of the robot (OLS,
/// WLS or physically consistent), their relative standard deviations, the prediction of another
/// recording (--validate), and the identified values for the PLC (--out) and as a report (--report).

#include <string>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct IdentifyArgs {
  std::string file, recording, method = "wls", friction = "viscous,coulomb", validate, out, report, name;
  double cutoff = 0;
  bool as_json = false, force = false;
};

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& args);
int run_identify(const IdentifyArgs& args);

}  // namespace loopdyn::cli
