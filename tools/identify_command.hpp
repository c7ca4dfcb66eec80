#pragma once
/// \file identify_command.hpp
/// `loopdyn identify ROBOT RECORDING[:LOAD]...`: the dynamic parameters of the robot from recordings
/// (OLS, WLS or physically consistent), each with its known load, their relative standard deviations,
/// essential and correlated parameters, the prediction of another recording (--validate), moving and
/// resting samples apart, a quality gate, and the identified values for the PLC (--out) and as a
/// report (--report).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct IdentifyArgs {
  std::string file, method = "wls", friction = "viscous,coulomb", validate, out, report, name, payload;
  std::vector<std::string> recordings;
  double cutoff = 0;
  bool as_json = false, force = false, accept_poor = false, essential = false, quiet = false;
};

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& args);
int run_identify(const IdentifyArgs& args);

}  // namespace loopdyn::cli
