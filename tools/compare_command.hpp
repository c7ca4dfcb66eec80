#pragma once
/// \file compare_command.hpp
/// The `loopdyn compare` command.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct CompareArgs {
  std::string file, variants, report;
  std::vector<std::string> assume;
  int samples = 1000;
  std::uint64_t seed = 1;
  double payload_mass = 0, payload_offset = 0.3, noise = 0.01;
  bool no_timing = false, force = false, as_json = false, quiet = false;
};

/// Adds `loopdyn compare` to `app`; its options fill `args`.
CLI::App* add_compare_command(CLI::App& app, CompareArgs& args);

/// Runs the study and prints it; returns the exit code (throws InputError / NumericalError).
int run_compare(const CompareArgs& args);

}  // namespace loopdyn::cli
