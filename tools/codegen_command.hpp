#pragma once
/// \file codegen_command.hpp
/// The `loopdyn codegen` command.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct CodegenArgs {
  std::string file, lang = "c", out, name, loops, variant;
  std::vector<std::string> assume;
  bool real32 = false, force = false, as_json = false, payload_input = false, motor_torques = false;
  int payload_frame = -1;
};

/// Adds `loopdyn codegen` to `app`; its options fill `args`.
CLI::App* add_codegen_command(CLI::App& app, CodegenArgs& args);

/// Generates and writes the files; returns the exit code (throws InputError / NumericalError).
int run_codegen(const CodegenArgs& args);

}  // namespace loopdyn::cli
