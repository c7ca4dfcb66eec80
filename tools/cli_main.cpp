// The loopdyn command line: one subcommand per *_command.cpp (check, kinematics, trajectory,
// invdyn, regressor, base-params, codegen, compare, excite, simulate, identify, view, export); run_cli parses the
// command line and maps every failure to one message and an exit code (tools/loopdyn.cpp is its
// main; tests/fuzz/fuzz_cli.cpp fuzzes the parsing).
//
// Exit codes: 0 success, 2 input error (file or command line), 1 numerical failure
// (e.g. a loop that cannot close at the requested pose). With --json an error is also written to
// stdout as {"error": {"message", "file", "line", "column", "kind": "input" | "numeric"}}
// (absent fields omitted).

#include "cli_main.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "base_params_command.hpp"
#include "check_command.hpp"
#include "codegen_command.hpp"
#include "compare_command.hpp"
#include "excite_command.hpp"
#include "export_command.hpp"
#include "identify_command.hpp"
#include "invdyn_command.hpp"
#include "kinematics_command.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/version.hpp"
#include "owned_files.hpp"
#include "regressor_command.hpp"
#include "simulate_command.hpp"
#include "trajectory_command.hpp"
#include "view_command.hpp"

namespace loopdyn::cli {

namespace {

/// Levenshtein distance (for "did you mean").
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The place of an error message: "FILE:LINE:COL: error: MESSAGE", "FILE: error: MESSAGE" or
/// "error: MESSAGE". FILE is what comes before the first ": error: " when it holds no line break
/// and no ": " (a prefix such as "rec.csv: sample 5 (t = 1 s)" is a sentence, not a file name);
/// LINE and COL are the digits of its last two ":N" parts. A linear scan: messages may quote user
/// text of any length.
struct ErrorPlace {
  std::string file;  ///< empty: none
  long line = 0, column = 0;
  std::string message;
};

/// The digits of text[from, to) as a number, or -1 when the range is empty, not all digits or too long.
long digits_value(const std::string& text, size_t from, size_t to) {
  if (from >= to || to - from > 9) return -1;
  long v = 0;
  for (size_t i = from; i < to; ++i) {
    if (text[i] < '0' || text[i] > '9') return -1;
    v = 10 * v + (text[i] - '0');
  }
  return v;
}

ErrorPlace error_place(const std::string& text) {
  static const std::string kError = "error: ", kMark = ": error: ";
  ErrorPlace p;
  p.message = text;
  if (text.compare(0, kError.size(), kError) == 0) {
    p.message = text.substr(kError.size());
    return p;
  }
  const size_t at = text.find(kMark);
  if (at == std::string::npos || at == 0) return p;
  const std::string head = text.substr(0, at);
  if (head.find('\n') != std::string::npos || head.find(": ") != std::string::npos) return p;
  p.message = text.substr(at + kMark.size());
  p.file = head;
  // FILE:LINE:COL
  const size_t c2 = head.rfind(':');
  if (c2 == std::string::npos || c2 == 0) return p;
  const size_t c1 = head.rfind(':', c2 - 1);
  if (c1 == std::string::npos || c1 == 0) return p;
  const long line = digits_value(head, c1 + 1, c2), column = digits_value(head, c2 + 1, head.size());
  if (line < 0 || column < 0) return p;
  p.file = head.substr(0, c1);
  p.line = line;
  p.column = column;
  return p;
}

/// A message of CLI11 (which quotes the command line) with every word (a run without spaces) longer
/// than 60 characters shortened by excerpt().
std::string with_short_words(const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    size_t j = text.find(' ', i);
    if (j == std::string::npos) j = text.size();
    out += excerpt(std::string_view(text).substr(i, j - i));
    if (j < text.size()) out += ' ';
    i = j + 1;
  }
  return out;
}

/// Reports an error on stderr (as it is) and, with --json, on stdout as a JSON object with the
/// place (error_place); returns `code`.
int report_error(const std::string& text, int code, bool json, std::ostream& out, std::ostream& err) {
  err << text << "\n";
  if (!json) return code;
  const ErrorPlace p = error_place(text);
  nlohmann::json e = nlohmann::json::object();
  if (!p.file.empty()) e["file"] = p.file;
  if (p.line > 0) {
    e["line"] = p.line;
    e["column"] = p.column;
  }
  e["message"] = p.message;
  e["kind"] = code == 2 ? "input" : "numeric";
  out << json_text(nlohmann::json{{"error", e}}) << "\n";
  return code;
}

/// The files a parsed command reads: the value of every positional argument and option that names
/// an existing file (not a directory), except the output options (--out, --report, --svg). Flags
/// take no value. Taking every value rather than a list of input options keeps a new input option
/// from slipping through; a value that merely happens to name a file only matters if an output is
/// that very file.
std::vector<InputFile> input_files_of(const CLI::App& command) {
  std::vector<InputFile> files;
  for (const CLI::Option* o : command.get_options()) {
    if (o->get_type_size_max() == 0) continue;  // a flag
    const std::string name = o->get_name();
    if (name == "--out" || name == "--report" || name == "--svg") continue;
    for (const std::string& v : o->results()) {
      std::error_code ec;
      const std::filesystem::file_status st = std::filesystem::status(v, ec);
      if (!ec && std::filesystem::exists(st) && !std::filesystem::is_directory(st)) files.push_back({name, v});
    }
  }
  return files;
}

}  // namespace

int run_cli(int argc, const char* const* argv, CliMode mode, std::ostream& out, std::ostream& err) {
  bool json = false;
  for (int i = 1; i < argc; ++i) json = json || std::strcmp(argv[i], "--json") == 0;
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
  ExportArgs export_args;
  ViewArgs view;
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
      {add_export_command(app, export_args), [&] { return run_export(export_args); }},
      {add_view_command(app, view), [&] { return run_view(view); }},
  };

  // a mistyped command: name the closest one
  if (argc > 1 && argv[1][0] != '-') {
    const std::string given = argv[1];
    std::string names, best;
    size_t best_d = 3;  // suggest within an edit distance of 2
    bool known = false;
    for (const auto& [command, run] : commands) {
      const std::string& n = command->get_name();
      known = known || n == given;
      names += (names.empty() ? "" : ", ") + n;
      const size_t d = edit_distance(given, n);
      if (d < best_d) {
        best_d = d;
        best = n;
      }
    }
    if (!known)
      return report_error(fmt::format("error: unknown command '{}'{} The commands: {} (loopdyn --help)", excerpt(given),
                                      best.empty() ? "." : fmt::format("; did you mean '{}'?", best), names),
                          2, json, out, err);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e, out, err);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e, out, err);
  } catch (const CLI::ValidationError& e) {
    // loopdyn's validators (cli_common.hpp) say what is wrong and what to use; CLI11 puts the
    // option's name first, unless the message names it itself
    std::string m = with_short_words(e.what());
    const auto colon = m.find(": ");
    if (colon != std::string::npos && m.compare(colon + 2, 2, "--") == 0) m = m.substr(colon + 2);
    return report_error("error: " + m, 2, json, out, err);
  } catch (const CLI::ParseError& e) {
    const std::string m = with_short_words(e.what());
    if (json) return report_error("error: " + m, 2, json, out, err);
    err << "error: " << m << "\nRun 'loopdyn --help' or 'loopdyn COMMAND --help'.\n";
    return 2;
  }
  if (mode == CliMode::ParseOnly) return 0;
  try {
    for (const auto& [command, run] : commands)
      if (command->parsed()) {
        set_input_files(input_files_of(*command));  // no output may be one of them (owned_files.hpp)
        return run();
      }
  } catch (const loopdyn::InputError& e) {
    return report_error(e.what(), 2, json, out, err);
  } catch (const loopdyn::NumericalError& e) {
    return report_error(e.what(), 1, json, out, err);
  } catch (const std::exception& e) {
    return report_error(std::string("error: internal error: ") + e.what(), 1, json, out, err);
  }
  return 0;
}

}  // namespace loopdyn::cli
