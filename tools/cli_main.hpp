#pragma once
// The loopdyn command line as a function (tools/cli_main.cpp): the tool's main calls it, and the
// command-line fuzz target calls it with CliMode::ParseOnly.

#include <iostream>
#include <ostream>

namespace loopdyn::cli {

/// Run: parse and run the command. ParseOnly: parse, validate the options and stop before the command
/// runs (nothing is read or written but the messages).
enum class CliMode { Run, ParseOnly };

/// The tool: parses argv (argv[0] the program name), runs the command and returns the exit code (0 ok,
/// 2 input error, 1 numerical failure). Help, version and error messages go to `out` and `err`; the
/// commands themselves print to std::cout.
int run_cli(int argc, const char* const* argv, CliMode mode = CliMode::Run, std::ostream& out = std::cout,
            std::ostream& err = std::cerr);

}  // namespace loopdyn::cli
