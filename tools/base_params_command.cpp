#include "base_params_command.hpp"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_base_params_command(CLI::App& app, BaseParamsArgs& args) {
  CLI::App* c =
      add_robot_command(app, "base-params",
                        "Base (minimal) inertial parameters: numeric rank (SVD of a stacked regressor, QR for "
                        "the regrouping) and symbolic regrouping (Khalil & Bennis, GiNaC), checked against "
                        "each other",
                        args);
  c->add_option("--gravity", args.gravity, "file (the description's gravity) or general (any direction)")
      ->check(one_of({"file", "general"}, "gravity case"));
  c->add_option("--method", args.method, "numeric, symbolic or both (default both)")
      ->check(one_of({"numeric", "symbolic", "both"}, "method"));
  return c;
}

namespace {

/// "MX2 + 0.5*MX3" for a numeric base parameter.
std::string numeric_expression(const NumericBase& b, const std::vector<std::string>& names, size_t i) {
  std::string s = names[static_cast<size_t>(b.base[i])];
  for (size_t d = 0; d < b.dependent.size(); ++d) {
    const double k = b.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
    if (std::abs(k) < 1e-12) continue;
    const std::string factor = std::abs(std::abs(k) - 1) < 1e-15 ? "" : fmt::format("{:.12g}*", std::abs(k));
    s += fmt::format(" {} {}{}", k < 0 ? "-" : "+", factor, names[static_cast<size_t>(b.dependent[d])]);
  }
  return s;
}

}  // namespace

int run_base_params(const BaseParamsArgs& a) {
  const Model model = load_model(a.file);
  const ExplicitOptions eo = a.explicit_options();
  const std::string& method_s = a.method;
  const GravityCase gravity = a.gravity == "general" ? GravityCase::General : GravityCase::File;
  const ParameterSet P = standard_parameters(model);
  const bool symbolic = method_s != "numeric";
  NumericBase num;
  BaseParameterSet sym;
  if (symbolic) {
    sym = symbolic_base_parameters(model, gravity, 1, eo);
    num = sym.numeric;
  } else {
    NumericBaseOptions o;
    o.gravity = gravity;
    o.explicit_options = eo;
    num = numeric_base_parameters(model, o);
  }
  // the list in X_b order: symbolic when computed, else numeric
  struct Row {
    std::string name, expression;
    double value;
    int position;
    bool numeric;
  };
  std::vector<Row> rows;
  if (symbolic) {
    for (const BaseParameter& b : sym.parameters)
      rows.push_back({b.name, expression_text(sym, b), b.value, b.position, b.numeric});
  } else {
    const Eigen::VectorXd xb = base_values(num, P.values);
    for (size_t i = 0; i < num.base.size(); ++i) {
      std::string name = P.names[static_cast<size_t>(num.base[i])];
      const std::string expr = numeric_expression(num, P.names, i);
      if (expr != name) name.insert(name.find_first_of("0123456789"), "R");  // regrouped
      rows.push_back({name, expr, xb[static_cast<Eigen::Index>(i)], num.base[i], true});
    }
  }
  const int base = symbolic ? sym.base : num.rank;
  const bool agree = symbolic ? sym.agree : true;
  const std::vector<std::string>& warnings = num.warnings;
  const std::vector<std::string> notes = symbolic ? sym.notes : std::vector<std::string>{};
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["gravity"] = gravity == GravityCase::File ? "file" : "general";
    j["method"] = method_s;
    j["standard"] = num.standard;
    j["base"] = base;
    j["numeric_rank"] = num.rank;
    j["singular_value_gap"] = std::isfinite(num.gap) ? json(num.gap) : json("inf");
    j["gap_clear"] = num.clear;
    j["agree"] = agree;
    if (symbolic) {
      j["after_tree_rules"] = sym.after_tree_rules;
      j["loop_rule_eliminations"] = sym.loop_rule_eliminations;
      j["torque_check"] = sym.torque_check;
    }
    json ps = json::array();
    for (const Row& r : rows)
      ps.push_back({{"name", r.name},
                    {"expression", r.expression},
                    {"value", r.value},
                    {"standard_column", P.names[static_cast<size_t>(r.position)]},
                    {"numeric_coefficients", r.numeric}});
    j["parameters"] = ps;
    j["notes"] = notes;
    j["warnings"] = warnings;
    std::cout << j.dump(2) << "\n";
    return agree ? 0 : 1;
  }
  std::cout << fmt::format("{}: base (minimal) inertial parameters, gravity {}, method {}\n\n", model.name,
                           gravity == GravityCase::File ? "of the file" : "general (any direction)", method_s);
  // table like seed Table 4.10: a row per body, the base parameter standing at each position
  std::cout << fmt::format("  {:>3}", "j");
  static const char* cols[10] = {"XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"};
  for (const char* c : cols) std::cout << fmt::format(" {:>7}", c + std::string("_j"));
  std::cout << "\n";
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    std::cout << fmt::format("  {:>3}", model.bodies[b].frame);
    for (int k = 0; k < 10; ++k) {
      std::string cell = "0";
      for (const Row& r : rows)
        if (r.position == static_cast<int>(10 * b + k)) cell = r.name;
      std::cout << fmt::format(" {:>7}", cell);
    }
    std::cout << "\n";
  }
  std::cout << fmt::format("\n  {} standard -> {} base parameters (numeric rank {}, singular-value gap {:.3g}{})\n",
                           num.standard, base, num.rank, num.gap, num.clear ? "" : ", NOT CLEAR");
  if (symbolic)
    std::cout << fmt::format("  symbolic: {} left by the tree rules, {} removed by the closed-loop rules (cut joints, "
                             "parallel links), {} with a nonzero regressor column, {} after the remaining loop "
                             "dependencies; agrees with the numeric rank: {}; max |Y_b X_b - Y X| / |Y X| = {:.2g}\n",
                             sym.after_tree_rules, sym.loop_rule_eliminations, sym.after_elimination, sym.base,
                             agree ? "yes" : "NO", sym.torque_check);
  std::cout << "\n";
  for (const Row& r : rows)
    std::cout << fmt::format("  {:<7} = {}{}\n           = {}\n", r.name, r.expression,
                             r.numeric && symbolic ? "   [numeric loop coefficients]" : "", fmt_num(r.value));
  if (!notes.empty()) {
    std::cout << "\nnotes:\n";
    for (const auto& n : notes) std::cout << "  " << n << "\n";
  }
  print_warnings(warnings);
  return agree ? 0 : 1;
}

}  // namespace loopdyn::cli
