#pragma once
/// \file excite_command.hpp
/// The `loopdyn excite` command: an exciting trajectory for identification (docs/excitation.md).

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace loopdyn::cli {

struct ExciteArgs {
  std::string file, out, criterion = "d", velocity, acceleration, friction = "viscous,coulomb", lang, name;
  double duration = 0, base_frequency = 0, sample_rate = 100, margin = 0.05, singular = 0.005, max_time = 0,
         max_condition = 1e6;
  int harmonics = 5, criterion_samples = 200, starts = 4, max_evaluations = 1500;
  std::uint64_t seed = 1;
  bool force = false, as_json = false, quiet = false;
};

/// Adds `loopdyn excite` to `app`; its options fill `args`.
CLI::App* add_excite_command(CLI::App& app, ExciteArgs& args);

/// Designs the excitation, writes the CSV (and the trajectory function with --lang) and prints the
/// figures; returns the exit code (throws InputError / NumericalError).
int run_excite(const ExciteArgs& args);

}  // namespace loopdyn::cli
