#pragma once
/// \file compare_command.hpp
/// The `loopdyn compare` command.

#include <cstdint>
#include <string>
#include <vector>

namespace loopdyn::cli {

struct CompareArgs {
  std::string file, variants, report;
  std::vector<std::string> assume;
  int samples = 1000;
  std::uint64_t seed = 1;
  double payload_mass = 0, payload_offset = 0.3, noise = 0.01;
  bool no_timing = false, force = false, as_json = false;
};

/// Runs the study and prints it; returns the exit code (throws InputError / NumericalError).
int run_compare(const CompareArgs& args);

}  // namespace loopdyn::cli
