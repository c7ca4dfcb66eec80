// libFuzzer target: the command-line parser (tools/cli_main.hpp, run_cli with CliMode::ParseOnly:
// every subcommand's options and validators, "did you mean", --json errors). The input is split
// at newlines into arguments. Nothing runs after the parsing, so no file is read or written.
// Every input must give an exit code 0 or 2 without an exception.

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_main.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 4096) return 0;
  std::vector<std::string> args{"loopdyn"};
  std::string cur;
  for (size_t i = 0; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  if (args.size() > 64) return 0;
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code =
      loopdyn::cli::run_cli(static_cast<int>(argv.size()), argv.data(), loopdyn::cli::CliMode::ParseOnly, out, err);
  if (code != 0 && code != 2) throw std::logic_error("run_cli (parse only) returned " + std::to_string(code));
  return 0;
}
