#include "base_params_command.hpp"

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "assume_option.hpp"
#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "loopdyn/study/variant_base.hpp"
#include "progress.hpp"
#include "report.hpp"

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
  // --reduction, not --method: the other commands' --method chooses the loop-closure kinematics (te, de, ic);
  // --method stays accepted as the older spelling.
  CLI::Option* reduction =
      c->add_option("--reduction", args.method,
                    "how the base parameters are found: numeric, symbolic or both (default both, checked against "
                    "each other)")
          ->check(one_of({"numeric", "symbolic", "both"}, "reduction"));
  c->add_option("--method", args.method, "the older spelling of --reduction")
      ->check(one_of({"numeric", "symbolic", "both"}, "reduction"))
      ->excludes(reduction);
  c->add_flag("--quiet", args.quiet, "no progress line on a terminal (it is never written when stderr is no terminal)");
  c->add_option("--variant", args.variant,
                "the base parameters of a simplified model: a variant of loopdyn compare (massless-rods, "
                "thin-plates+symmetric, ...), the set loopdyn codegen --variant generates");
  c->add_option("--assume", args.assume,
                "with --variant: more declarations FRAME:KIND (as in loopdyn compare), comma-separated or repeated");
  return c;
}

/// `base-params --variant`: the numeric base of the reduced regressor Y A (study/variant_base.hpp).
int run_variant_base(const BaseParamsArgs& a, Model model) {
  if (a.gravity != "file")
    throw InputError("error: --variant uses the file's gravity (as loopdyn compare and codegen --variant); drop "
                     "--gravity general");
  add_assume_options(model, a.assume);
  check_assumptions_used(a.assume, {a.variant}, "--variant");
  check_variants_declared(model, {a.variant});
  Progress progress("base-params", a.quiet);
  progress.update("base parameters of the variant " + a.variant);
  const study::VariantBase vb = study::variant_base(model, a.variant);
  progress.done();
  const NumericBase& nb = vb.numeric;
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["variant"] = vb.variant.name;
    j["description"] = vb.variant.description;
    j["gravity"] = "file";
    j["parameters_of_the_variant"] = vb.map.names.size();
    j["base"] = nb.rank;
    j["symbolic_rank"] = vb.rank_symbolic;
    j["agree"] = nb.rank == vb.rank_symbolic;
    j["singular_value_gap"] = std::isfinite(nb.gap) ? json(nb.gap) : json("inf");
    j["gap_clear"] = nb.clear;
    json ps = json::array();
    for (size_t k = 0; k < vb.names.size(); ++k)
      ps.push_back({{"name", vb.names[k]},
                    {"expression", vb.expressions[k]},
                    {"value", vb.values[static_cast<Eigen::Index>(k)]}});
    j["parameters"] = ps;
    j["warnings"] = nb.warnings;
    std::cout << json_text(j) << "\n";
    return nb.rank == vb.rank_symbolic ? 0 : 1;
  }
  std::cout << fmt::format("{}: base parameters of the simplified model '{}' ({}), gravity of the file\n\n", model.name,
                           vb.variant.name, vb.variant.description);
  std::cout << fmt::format(
      "  {} parameters of the variant -> {} base parameters (numeric rank {}, singular-value gap {:.3g}{}; rank of "
      "the symbolic regrouping composed with the assumptions: {}, {})\n\n",
      vb.map.names.size(), nb.rank, nb.rank, nb.gap, nb.clear ? "" : ", NOT CLEAR", vb.rank_symbolic,
      nb.rank == vb.rank_symbolic ? "agrees" : "DISAGREES");
  for (size_t k = 0; k < vb.names.size(); ++k)
    std::cout << fmt::format("  {:<7} = {}\n           = {}\n", vb.names[k], vb.expressions[k],
                             fmt_num(vb.values[static_cast<Eigen::Index>(k)]));
  print_warnings(nb.warnings);
  return nb.rank == vb.rank_symbolic ? 0 : 1;
}

int run_base_params(const BaseParamsArgs& a) {
  if (!a.variant.empty()) return run_variant_base(a, load_model(a.file));
  if (!a.assume.empty()) throw InputError("error: --assume applies with --variant (the full model has no assumptions)");
  const Model model = load_model(a.file);
  const ExplicitOptions eo = a.explicit_options();
  const std::string& method_s = a.method;
  const GravityCase gravity = a.gravity == "general" ? GravityCase::General : GravityCase::File;
  const ParameterSet P = standard_parameters(model);
  const bool symbolic = method_s != "numeric";
  NumericBase num;
  BaseParameterSet sym;
  Progress progress("base-params", a.quiet);
  progress.update(symbolic ? "numeric rank and symbolic regrouping" : "numeric rank");
  if (symbolic) {
    sym = symbolic_base_parameters(model, gravity, 1, eo);
    num = sym.numeric;
  } else {
    NumericBaseOptions o;
    o.gravity = gravity;
    o.explicit_options = eo;
    num = numeric_base_parameters(model, o);
  }
  progress.done();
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
      rows.push_back({base_name(num, P.names, i), base_expression(num, P.names, i), xb[static_cast<Eigen::Index>(i)],
                      num.base[i], true});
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
    j["method"] = method_s;  // the older key, kept for scripts
    j["reduction"] = method_s;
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
    std::cout << json_text(j) << "\n";
    return agree ? 0 : 1;
  }
  std::cout << fmt::format("{}: base (minimal) inertial parameters, gravity {}, reduction {}\n\n", model.name,
                           gravity == GravityCase::File ? "of the file" : "general (any direction)", method_s);
  // table like seed Table 4.10: a row per body, the base parameter standing at each position
  std::cout << fmt::format("  {:>3}", "j");
  const auto& cols = kStandardKinds;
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
    std::cout << fmt::format("  {:<7} = {}{}\n           = {}\n", r.name, wrap_expression(r.expression, 12),
                             r.numeric && symbolic ? "   [numeric loop coefficients]" : "", fmt_num(r.value));
  if (!notes.empty()) {
    std::cout << "\nnotes:\n";
    for (const auto& n : notes) std::cout << "  " << n << "\n";
  }
  print_warnings(warnings);
  return agree ? 0 : 1;
}

}  // namespace loopdyn::cli
