#include "cli_common.hpp"

#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/model/errors.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <ginac/ginac.h>

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_robot_command(CLI::App& app, const char* name, const char* help, RobotArgs& args) {
  CLI::App* c = app.add_subcommand(name, help);
  c->add_option("ROBOT", args.file, "description file (YAML, see docs/format.md)")->required();
  c->add_flag("--json", args.as_json, "machine-readable output");
  // --loops as in codegen (there one formulation per loop; here one explicit form for all loops), --circles
  // the older spelling of --loops circles.
  CLI::Option* loops =
      c->add_option_function<std::string>(
           "--loops", [&args](const std::string& v) { args.circles = v == "circles"; },
           "explicit form of the parallelograms: identities (default) or circles (circle intersection like general "
           "four-bars; a cross-check of both explicit forms)")
          ->check(one_of({"identities", "circles"}, "formulation"));
  c->add_flag("--circles", args.circles, "the same as --loops circles")->excludes(loops);
  return c;
}

namespace {

std::string listing(const std::vector<std::string>& values) {
  std::string s;
  for (size_t i = 0; i < values.size(); ++i) s += (i == 0 ? "" : (i + 1 == values.size() ? " or " : ", ")) + values[i];
  return s;
}

}  // namespace

CLI::Validator one_of(const std::vector<std::string>& values, const std::string& what) {
  return CLI::Validator(
      [values, what](std::string& v) -> std::string {
        for (const std::string& ok : values)
          if (v == ok) return "";
        return fmt::format("'{}' is not a {}; use {}", excerpt(v), what, listing(values));
      },
      "", "one of");
}

namespace {

/// An integer option's text: "" when it is an integer in [min, max], else what is wrong (not an
/// integer, e.g. 1e3 or 2.5; below min; above max, at most the int range, with `why`).
std::string integer_problem(const std::string& text, long long min, long long max, const std::string& why) {
  const size_t first = text.find_first_not_of(" \t"), last = text.find_last_not_of(" \t");
  const std::string v = first == std::string::npos ? "" : text.substr(first, last - first + 1);
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  const bool whole = !v.empty() && end == v.c_str() + v.size();
  if (!whole) return fmt::format("must be an integer (at least {}), got '{}'", min, excerpt(v));
  if (errno == ERANGE || x > max)
    return fmt::format("must be at most {}{}, got {}", max, why.empty() ? "" : " (" + why + ")", excerpt(v));
  if (x < min) return fmt::format("must be at least {}, got {}", min, x);
  return "";
}

}  // namespace

CLI::Validator at_least(int min) {
  return CLI::Validator(
      [min](std::string& v) {
        return integer_problem(v, min, std::numeric_limits<int>::max(), "the largest integer option value");
      },
      "", "at least");
}

CLI::Validator count_in(long min, long max, const std::string& why) {
  return CLI::Validator([min, max, why](std::string& v) { return integer_problem(v, min, max, why); }, "", "count");
}

namespace {

/// A validator of a number: `problem(x)` says what is wrong with it ("" when nothing); text that
/// is no number is left to CLI11's conversion.
CLI::Validator number_check(std::function<std::string(double)> problem, const std::string& name) {
  return CLI::Validator(
      [problem](std::string& v) -> std::string {
        try {
          size_t used = 0;
          const double x = std::stod(v, &used);
          if (used == v.size() && !std::isfinite(x)) return fmt::format("must be a finite number, got {}", excerpt(v));
          if (used == v.size()) return problem(x);
        } catch (const std::exception&) {
        }
        return "";
      },
      "", name);
}

}  // namespace

CLI::Validator positive(const std::string& unit) {
  return number_check(
      [unit](double x) {
        return x > 0 && std::isfinite(x) ? "" : fmt::format("must be a positive number of {}, got {}", unit, x);
      },
      "positive");
}

CLI::Validator positive_at_most(double max, const std::string& unit, const std::string& why) {
  return number_check(
      [max, unit, why](double x) {
        if (!(x > 0)) return fmt::format("must be a positive number of {}, got {}", unit, x);
        return x <= max ? std::string() : fmt::format("must be at most {} {} ({}), got {}", max, unit, why, x);
      },
      "positive, at most");
}

CLI::Validator int_range(int min, int max, const std::string& why) {
  return CLI::Validator([min, max, why](std::string& v) { return integer_problem(v, min, max, why); }, "",
                        "integer range");
}

CLI::Validator not_negative(const std::string& text) {
  return number_check([text](double x) { return x >= 0 ? std::string() : text; }, "not negative");
}

CLI::Validator non_empty(const std::string& what) {
  return CLI::Validator(
      [what](std::string& v) { return v.empty() ? "must not be empty (" + what + ")" : std::string(); }, "",
      "non-empty");
}

CLI::Validator unsigned_integer() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        bool digits = !v.empty() && v.size() <= 20;
        for (char ch : v) digits = digits && ch >= '0' && ch <= '9';
        if (digits) {
          errno = 0;
          const unsigned long long x = std::strtoull(v.c_str(), nullptr, 10);
          if (errno == 0 && x <= std::numeric_limits<std::uint64_t>::max()) return "";
        }
        return fmt::format("must be an integer from 0 to {}, got {}", std::numeric_limits<std::uint64_t>::max(),
                           excerpt(v));
      },
      "", "unsigned integer");
}

KinematicsMethod MethodArg::resolve(const Model& model, const ExplicitOptions& options) const {
  if (text == "te") return KinematicsMethod::TE;
  if (text == "de") return KinematicsMethod::DE;
  if (text == "ic") return KinematicsMethod::IC;
  return default_method(model, options);
}

CLI::Validator friction_list() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        if (v == "none") return "";
        for (const std::string& w : split_list(v))
          if (w != "viscous" && w != "coulomb" && w != "offset")
            return fmt::format("'{}' is not a friction term; use viscous, coulomb, offset (comma-separated) or none",
                               excerpt(w));
        return "";
      },
      "", "friction terms");
}

FrictionTerms parse_friction(const std::string& text) {
  FrictionTerms f{false, false, false};
  if (text == "none") return f;
  for (const std::string& w : split_list(text)) {
    if (w == "viscous") f.viscous = true;
    if (w == "coulomb") f.coulomb = true;
    if (w == "offset") f.offset = true;
  }
  return f;
}

void add_method_option(CLI::App* command, MethodArg& method) {
  command
      ->add_option(
          "--method", method.text,
          "te (trigonometric elimination), de (direct elimination, atan2) or ic (implicit, Newton); default te "
          "when every loop has an explicit form, else ic")
      ->check(one_of({"te", "de", "ic"}, "method"));
}

void require_explicit(const Model& model, KinematicsMethod method, const ExplicitOptions& options) {
  if (method == KinematicsMethod::IC) return;
  const std::string why = explicit_form_problem(model, options);
  if (!why.empty()) throw InputError("error: --method te/de: no explicit form: " + why + "; use --method ic");
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> parts(1);
  for (char ch : text) {
    if (ch == ',') parts.emplace_back();
    else if (ch != ' ') parts.back() += ch;
  }
  return parts;
}

std::vector<double> parse_vector(const std::string& text, size_t n, const std::string& flag) {
  const std::vector<std::string> parts = split_list(text);
  if (parts.size() != n)
    throw InputError(fmt::format("error: {}: expected {} values, got {} (comma-separated, e.g. {} 0,1.2,1.3,0)", flag,
                                 n, parts.size(), flag));
  std::vector<double> v;
  GiNaC::symtab table;
  table["pi"] = GiNaC::Pi;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    std::string lower;
    for (char ch : p) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      throw InputError(
          fmt::format("error: {}: value {} is '{}': NaN and Inf are not allowed", flag, i + 1, excerpt(p)));
    double x = NAN;
    try {
      GiNaC::parser reader(table, true);
      const GiNaC::ex e = GiNaC::evalf(reader(p));
      if (GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_real())
        x = GiNaC::ex_to<GiNaC::numeric>(e).to_double();
    } catch (const std::exception&) {
    }
    if (!std::isfinite(x))
      throw InputError(fmt::format("error: {}: value {} '{}' is not a number (numbers or expressions like pi/2)", flag,
                                   i + 1, excerpt(p)));
    v.push_back(x);
  }
  return v;
}

void add_state_options(CLI::App* command, StateArgs& state, MethodArg& method, const char* rates_help) {
  command->add_option("--q", state.q, "active coordinates, comma-separated (rad, m)")->required();
  command->add_option("--qd", state.qd, std::string("active velocities ") + rates_help);
  command->add_option("--qdd", state.qdd, std::string("active accelerations ") + rates_help);
  add_method_option(command, method);
}

ActiveState read_state(const Model& model, const StateArgs& state) {
  const auto n1 = static_cast<size_t>(model.n_active);
  ActiveState in;
  in.q1 = parse_vector(state.q, n1, "--q");
  in.qd1 = state.qd.empty() ? std::vector<double>(n1, 0.0) : parse_vector(state.qd, n1, "--qd");
  in.qdd1 = state.qdd.empty() ? std::vector<double>(n1, 0.0) : parse_vector(state.qdd, n1, "--qdd");
  return in;
}

std::string named_overflow(const std::string& options, const OverflowError& e) {
  const std::string m = e.what();
  return fmt::format("error: {}: {}", options, m.rfind("error: ", 0) == 0 ? m.substr(7) : m);
}

std::string overflowing_options(const ActiveState& in) {
  double v = 0, a = 0;
  for (double x : in.qd1) v = std::max(v, std::abs(x));
  for (double x : in.qdd1) a = std::max(a, std::abs(x));
  // orders of magnitude, qd1 counted twice (it enters squared)
  const double lv = v > 0 ? 2 * std::log10(v) : -1e300, la = a > 0 ? std::log10(a) : -1e300;
  if (std::abs(lv - la) < 1) return "--qd and --qdd";
  return lv > la ? "--qd" : "--qdd";
}

void throw_not_finite_result(const Model& model, const StateSolution& st, const std::string& what) {
  try {
    throw_not_finite(model, st.s.q, st.in.qd1, st.in.qdd1, what);
  } catch (const OverflowError& e) {
    throw OverflowError(named_overflow(overflowing_options(st.in), e));
  }
}

StateSolution solve_state(const Model& model, const RobotArgs& robot, const StateArgs& state, const MethodArg& method) {
  const ExplicitOptions eo = robot.explicit_options();
  StateSolution r;
  r.method = method.resolve(model, eo);
  r.in = read_state(model, state);
  require_explicit(model, r.method, eo);
  try {
    r.s = closed_state(model, r.in.q1, r.in.qd1, r.in.qdd1, r.method, {}, eo);
  } catch (const OverflowError& e) {  // rates that overflow (closed_state, throw_not_finite): name the option
    throw OverflowError(named_overflow(overflowing_options(r.in), e));
  } catch (const NumericalError&) {
    // TE and DE fail at a dead point on the rates: name the singular pose as IC does
    if (r.method != KinematicsMethod::IC) {
      const ExplicitMode mode = r.method == KinematicsMethod::TE ? ExplicitMode::TE : ExplicitMode::DE;
      const std::vector<double> q = explicit_solution(model, r.in.q1, mode, eo).q;
      check_singularity(model, q);
    }
    throw;
  }
  r.warnings = limit_warnings(model, r.in.q1);
  // the same singularity criterion for every method (TE and DE do not need J2 themselves)
  if (const std::string w = check_singularity(model, r.s.q); !w.empty()) r.warnings.push_back(w);
  return r;
}

std::vector<std::string> limit_warnings(const Model& model, const std::vector<double>& q1) {
  constexpr size_t kListed = 5;  // then one line for the rest
  std::vector<std::string> w;
  size_t outside = 0;
  for (int i = 0; i < model.n_active; ++i)
    if (model.limits[i] && (q1[i] < (*model.limits[i])[0] || q1[i] > (*model.limits[i])[1]))
      if (++outside <= kListed)
        w.push_back(fmt::format("{} = {:.6g} lies outside its limits [{:.6g}, {:.6g}]", model.coord_name[i], q1[i],
                                (*model.limits[i])[0], (*model.limits[i])[1]));
  if (outside > kListed)
    w.push_back(fmt::format("and {} more active coordinates lie outside their limits (of {})", outside - kListed,
                            model.n_active));
  return w;
}

json named(const Model& model, const std::vector<double>& v, bool passive) {
  json j = json::object();
  if (v.empty()) return j;
  for (int i = passive ? model.n_active : 0; i < (passive ? model.n() : model.n_active); ++i)
    j[model.coord_name[i]] = v[i];
  return j;
}

json matrix_json(const Eigen::MatrixXd& A) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < A.cols(); ++j) r.push_back(A(i, j));
    rows.push_back(r);
  }
  return rows;
}

std::string fmt_num(double v, double scale) {
  if (std::abs(v) < 5e-16 || std::abs(v) < 1e-13 * scale) v = 0;  // rounding noise of a sum of large terms
  return fmt::format("{:.12g}", v);
}

double scale_of(const Eigen::MatrixXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

std::string unit_of(const Model& model, int coord) { return model.is_revolute(coord) ? "N m" : "N"; }

std::string default_id(const std::string& file) {
  std::string stem = std::filesystem::path(file).stem().string(), id;
  for (char ch : stem) {
    const char c = std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    if (c == '_' && (id.empty() || id.back() == '_')) continue;
    id += c;
  }
  while (!id.empty() && id.back() == '_') id.pop_back();
  if (id.empty() || !std::isalpha(static_cast<unsigned char>(id[0]))) id = "robot" + (id.empty() ? "" : "_" + id);
  if (id.size() > 40) id.resize(40);
  while (!id.empty() && id.back() == '_') id.pop_back();
  return id;
}

void print_warnings(const std::vector<std::string>& warnings) {
  constexpr size_t kPrinted = 10;
  for (size_t i = 0; i < warnings.size() && i < kPrinted; ++i) std::cerr << "warning: " << warnings[i] << "\n";
  if (warnings.size() > kPrinted)
    std::cerr << fmt::format("warning: and {} more warnings (--json lists them all)\n", warnings.size() - kPrinted);
}

std::string json_text(const nlohmann::json& j, int indent) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace loopdyn::cli
