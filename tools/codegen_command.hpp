#pragma once
/// \file codegen_command.hpp
/// The `loopdyn codegen` command.

#include <string>

namespace loopdyn::cli {

struct CodegenArgs {
  std::string file, lang = "c", out, name, loops;
  bool real32 = false, force = false, as_json = false;
};

/// Generates and writes the files; returns the exit code (throws InputError / NumericalError).
int run_codegen(const CodegenArgs& args);

}  // namespace loopdyn::cli
