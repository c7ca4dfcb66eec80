#pragma once
/// \file cli_common.hpp
/// What the commands of the `loopdyn` tool share: the options every robot command has (ROBOT,
/// --json, --loops), option validators whose messages name the option, state vectors from the
/// command line, the kinematics method, and number formatting.

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/identification/parametrization.hpp"
#include "loopdyn/kinematics/solve_point.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn::cli {

/// ROBOT, --json and --loops (alias --circles): the options of every command that reads one description file.
struct RobotArgs {
  std::string file;
  bool as_json = false;
  bool circles = false;
  /// The explicit solution's choice: parallelograms by circle intersection with --loops circles.
  ExplicitOptions explicit_options() const { return ExplicitOptions{!circles}; }
};

/// Adds a subcommand with ROBOT, --json and --loops (--circles).
CLI::App* add_robot_command(CLI::App& app, const char* name, const char* help, RobotArgs& args);

// Validators. Their message follows the option's name ("--method: 'x' is not a method; ...");
// a message that begins with an option name itself ("--samples 0: need at least 1") is printed
// as it is (main).
/// One of `values`; else "'X' is not a WHAT; use a, b or c".
CLI::Validator one_of(const std::vector<std::string>& values, const std::string& what);
/// An integer >= `min` (and within the int range); else "must be at least MIN, got X", "must be an
/// integer (at least MIN), got '1e3'" or "must be at most 2147483647 (...), got X".
CLI::Validator at_least(int min);
/// A count in [min, max] (refused before anything is allocated per unit); else "must be at least
/// MIN, got X", "must be at most MAX (WHY), got X" or "must be an integer (at least MIN), got 'X'".
CLI::Validator count_in(long min, long max, const std::string& why);
/// A positive finite number; else "must be a positive number of UNIT, got X".
CLI::Validator positive(const std::string& unit);
/// A positive finite number at most `max`; else "must be a positive number of UNIT, got X" or
/// "must be at most MAX UNIT (WHY), got X".
CLI::Validator positive_at_most(double max, const std::string& unit, const std::string& why);
/// An integer in [min, max]; else "must be at least MIN, got X", "must be at most MAX (WHY), got X" or
/// "must be an integer (at least MIN), got 'X'".
CLI::Validator int_range(int min, int max, const std::string& why);
/// A number >= 0 (not NaN); else the message `text` as it is (it names the option).
CLI::Validator not_negative(const std::string& text);
/// A non-empty text (paths, names): "" is refused with "must not be empty (WHAT)".
CLI::Validator non_empty(const std::string& what);
/// An unsigned integer (seeds): digits only, within 64 bits; else "must be an integer from 0 to
/// 18446744073709551615, got X".
CLI::Validator unsigned_integer();
/// --friction of excite and identify: viscous, coulomb, offset (comma-separated) or none; else
/// "'X' is not a friction term; use ...".
CLI::Validator friction_list();
/// The friction terms of a text that friction_list() accepted.
FrictionTerms parse_friction(const std::string& text);

/// --method: te, de or ic; empty: the model's default (TE with an explicit form, else IC).
struct MethodArg {
  std::string text;
  KinematicsMethod resolve(const Model& model, const ExplicitOptions& options) const;
};
/// Adds --method with its validator.
void add_method_option(CLI::App* command, MethodArg& method);

/// Throws the command line's InputError when TE/DE is asked for a model without an explicit form
/// (under the options), naming the loops.
void require_explicit(const Model& model, KinematicsMethod method, const ExplicitOptions& options);

/// "a,b,c" (numbers or expressions such as pi/2) into exactly n values; `flag` names the option.
std::vector<double> parse_vector(const std::string& text, size_t n, const std::string& flag);

/// "a, b,c" -> {"a", "b", "c"}: comma-separated command-line lists, spaces dropped, empty entries
/// kept (so that "1,,2" counts three values).
std::vector<std::string> split_list(const std::string& text);

/// --q, --qd, --qdd of a state (--qd, --qdd default to 0).
struct StateArgs {
  std::string q, qd, qdd;
};
/// Adds --q (required), --qd, --qdd and --method.
void add_state_options(CLI::App* command, StateArgs& state, MethodArg& method, const char* rates_help);

/// The active state from the command line (qd1, qdd1 zero when not given).
struct ActiveState {
  std::vector<double> q1, qd1, qdd1;
};
ActiveState read_state(const Model& model, const StateArgs& state);

/// The closed chain at the command line's state, by its method: what invdyn and regressor
/// start from.
struct StateSolution {
  ActiveState in;
  KinematicsMethod method = KinematicsMethod::TE;
  ClosedState s;
  std::vector<std::string> warnings;  ///< outside the limits, near a singular pose (check_singularity)
};
StateSolution solve_state(const Model& model, const RobotArgs& robot, const StateArgs& state, const MethodArg& method);

/// The options that overflow a result that is not finite at a pose that is not singular: "--qd",
/// "--qdd" or "--qd and --qdd" (qd1 enters squared, so 1e200 rad/s overflows before qdd1 = 1e200).
std::string overflowing_options(const ActiveState& in);
/// "error: OPTIONS: " + the message of `e` (without its own "error: "): the options that overflowed.
std::string named_overflow(const std::string& options, const OverflowError& e);
/// Throws the error for `what` ("torques", "regressor") not finite at the solved state: the
/// singular-pose NumericalError at a singular pose, else an OverflowError naming overflowing_options.
[[noreturn]] void throw_not_finite_result(const Model& model, const StateSolution& st, const std::string& what);

/// "q1 = 4 lies outside its limits [...]" for each coordinate of q1 outside its limits, the first
/// 5 of them, then "and N more active coordinates lie outside their limits (of M)".
std::vector<std::string> limit_warnings(const Model& model, const std::vector<double>& q1);

/// {name: value} of the active (or passive) entries of v (all coordinates); {} when v is empty.
nlohmann::json named(const Model& model, const std::vector<double>& v, bool passive);

/// A matrix as a list of rows.
nlohmann::json matrix_json(const Eigen::MatrixXd& A);

/// 12 significant digits; rounding noise (|v| < 5e-16, or below 1e-13 of `scale`) printed as 0.
/// `j` as text, indented by `indent` spaces (-1: one line). Text that is not valid UTF-8 (a file name,
/// an option value) is written with U+FFFD in place of the invalid bytes instead of throwing.
std::string json_text(const nlohmann::json& j, int indent = 2);

std::string fmt_num(double v, double scale = 0);

/// The largest |entry| (0 for an empty matrix).
double scale_of(const Eigen::MatrixXd& v);

/// "N m" for a revolute coordinate, "N" for a prismatic one.
std::string unit_of(const Model& model, int coord);

/// A default prefix of generated names from a file name: letters, digits and single '_' (an IEC
/// 61131-3 identifier), "robot_..." when it does not start with a letter, at most 40 characters.
std::string default_id(const std::string& file);

/// Prints "warning: W" for each warning to stderr, the first 10, then "warning: and N more
/// warnings (--json lists them all)".
void print_warnings(const std::vector<std::string>& warnings);

}  // namespace loopdyn::cli
