#include "invdyn_command.hpp"
#include "cli_common.hpp"

#include <iostream>
#include <optional>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_invdyn_command(CLI::App& app, InvdynArgs& args) {
  CLI::App* c = add_robot_command(app, "invdyn",
                                  "Closed-chain inverse dynamics: generalized forces tau of the active coordinates "
                                  "(bodies, payload, drives)",
                                  args);
  add_state_options(c, args.state, args.method, "(default 0)");
  c->add_flag("--terms", args.terms,
              "also the mass matrix M, Coriolis/centrifugal c and gravity g (tau = M qdd + c + g; g includes the "
              "springs, also shown apart)");
  return c;
}

int run_invdyn(const InvdynArgs& a) {
  const Model model = load_model(a.file);
  const StateSolution st = solve_state(model, a, a.state, a.method);
  const auto& [in, method, s, warnings] = st;
  const ParameterSet P = standard_parameters(model);
  const Eigen::VectorXd tau = inverse_dynamics(model, P.values, s, in.qd1, in.qdd1);
  if (!tau.allFinite()) throw_not_finite_result(model, st, "torques");
  std::optional<DynamicsTerms> t;
  if (a.terms) t = dynamics_terms(model, P.values, s, in.qd1);
  if (t && !(t->M.allFinite() && t->c.allFinite() && t->g.allFinite()))
    throw_not_finite_result(model, st, "terms M, c, g");
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["method"] = method_name(method);
    j["coordinates"] = std::vector<std::string>(model.coord_name.begin(), model.coord_name.begin() + model.n_active);
    j["tau"] = std::vector<double>(tau.data(), tau.data() + tau.size());
    if (t) {
      j["M"] = matrix_json(t->M);
      j["c"] = std::vector<double>(t->c.data(), t->c.data() + t->c.size());
      j["g"] = std::vector<double>(t->g.data(), t->g.data() + t->g.size());
      if (!model.springs.empty())  // their part of g
        j["springs"] = std::vector<double>(t->springs.data(), t->springs.data() + t->springs.size());
    }
    j["warnings"] = warnings;
    std::cout << json_text(j) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: closed-chain inverse dynamics by {} (generalized forces of the active coordinates)\n\n", model.name,
        method_name(method));
    const bool springs = t && !model.springs.empty();
    if (springs) std::cout << "  g: gravity and springs (the position-dependent forces); springs: their part of g\n\n";
    std::cout << fmt::format("  {:<8} {:>16} {:>16} {:>16} {:>18} {:<4}{}{}\n", "coord", "q", "qd", "qdd", "tau",
                             "unit", t ? fmt::format(" {:>18} {:>18}", "c", "g") : "",
                             springs ? fmt::format(" {:>18}", "springs") : "");
    const double st = scale_of(tau), sc = t ? scale_of(t->c) : 0, sg = t ? scale_of(t->g) : 0;
    for (int i = 0; i < model.n_active; ++i)
      std::cout << fmt::format("  {:<8} {:>16} {:>16} {:>16} {:>18} {:<4}{}{}\n", model.coord_name[i],
                               fmt_num(in.q1[i]), fmt_num(in.qd1[i]), fmt_num(in.qdd1[i]), fmt_num(tau[i], st),
                               unit_of(model, i),
                               t ? fmt::format(" {:>18} {:>18}", fmt_num(t->c[i], sc), fmt_num(t->g[i], sg)) : "",
                               springs ? fmt::format(" {:>18}", fmt_num(t->springs[i], sg)) : "");
    if (t) {
      std::cout << "\n  M (mass matrix of the closed chain):\n";
      for (Eigen::Index i = 0; i < t->M.rows(); ++i) {
        std::string row = "   ";
        for (Eigen::Index k = 0; k < t->M.cols(); ++k)
          row += fmt::format(" {:>16}", fmt_num(t->M(i, k), scale_of(t->M)));
        std::cout << row << "\n";
      }
    }
  }
  print_warnings(warnings);
  return 0;
}

}  // namespace loopdyn::cli
