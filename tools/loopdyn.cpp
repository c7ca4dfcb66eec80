// loopdyn command-line tool: one subcommand per *_command.cpp (check, kinematics, trajectory,
// invdyn, regressor, base-params, codegen, compare, excite, simulate,
// identify); this file parses the command line and maps
// every failure to one message and an exit code.
//
// Exit codes: 0 success, 2 input error (file or command line), 1 numerical failure
// (e.g. a loop that cannot close at the requested pose).

#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "base_params_command.hpp"
#include "check_command.hpp"
#include "codegen_command.hpp"
#include "compare_command.hpp"
#include "excite_command.hpp"
#include "identify_command.hpp"
#include "invdyn_command.hpp"
#include "kinematics_command.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/version.hpp"
#include "regressor_command.hpp"
#include "simulate_command.hpp"
#include "trajectory_command.hpp"

int main(int argc, char** argv) {
  using namespace loopdyn::cli;
  CLI::App app{
      "loopdyn: exact kinematics and dynamics of serial-hybrid robots with closed loops (four-bars, parallelograms)\n"
      "from modified Denavit-Hartenberg description files. Exit codes: 0 ok, 2 input error,\n"
      "1 numerical failure. Vectors are comma-separated; --flag=-0.5,... for a leading minus."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("loopdyn ") + loopdyn::version());

  CheckArgs check;
  KinematicsArgs kinematics;
  TrajectoryArgs trajectory;
  InvdynArgs invdyn;
  RegressorArgs regressor;
  BaseParamsArgs base_params;
  CodegenArgs codegen;
  CompareArgs compare;
  ExciteArgs excite;
  SimulateArgs simulate;
  IdentifyArgs identify;
  const std::vector<std::pair<CLI::App*, std::function<int()>>> commands = {
      {add_check_command(app, check), [&] { return run_check(check); }},
      {add_kinematics_command(app, kinematics), [&] { return run_kinematics(kinematics); }},
      {add_trajectory_command(app, trajectory), [&] { return run_trajectory(trajectory); }},
      {add_invdyn_command(app, invdyn), [&] { return run_invdyn(invdyn); }},
      {add_regressor_command(app, regressor), [&] { return run_regressor(regressor); }},
      {add_base_params_command(app, base_params), [&] { return run_base_params(base_params); }},
      {add_codegen_command(app, codegen), [&] { return run_codegen(codegen); }},
      {add_compare_command(app, compare), [&] { return run_compare(compare); }},
      {add_excite_command(app, excite), [&] { return run_excite(excite); }},
      {add_simulate_command(app, simulate), [&] { return run_simulate(simulate); }},
      {add_identify_command(app, identify), [&] { return run_identify(identify); }},
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ValidationError& e) {
    // loopdyn's validators (cli_common.hpp) say what is wrong and what to use; CLI11 puts the
    // option's name first, unless the message names it itself
    std::string m = e.what();
    const auto colon = m.find(": ");
    if (colon != std::string::npos && m.compare(colon + 2, 2, "--") == 0) m = m.substr(colon + 2);
    std::cerr << "error: " << m << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\nRun 'loopdyn --help' or 'loopdyn COMMAND --help'.\n";
    return 2;
  }
  try {
    for (const auto& [command, run] : commands)
      if (command->parsed()) return run();
  } catch (const loopdyn::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const loopdyn::NumericalError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
