#include "regressor_command.hpp"
#include "cli_common.hpp"

#include <iostream>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_regressor_command(CLI::App& app, RegressorArgs& args) {
  CLI::App* c = add_robot_command(app, "regressor", "Regressor Y in the standard inertial parameters: tau = Y X", args);
  add_state_options(c, args.state, args.method, "(default 0)");
  return c;
}

int run_regressor(const RegressorArgs& a) {
  const Model model = load_model(a.file);
  const StateSolution st = solve_state(model, a, a.state, a.method);
  const auto& [in, method, s, warnings] = st;
  const ParameterSet P = standard_parameters(model);
  const Eigen::MatrixXd Y = regressor(model, s, in.qd1, in.qdd1);
  if (!Y.allFinite()) throw_not_finite_result(model, st, "regressor entries");
  print_warnings(warnings);
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["method"] = method_name(method);
    j["rows"] = Y.rows();
    j["cols"] = Y.cols();
    std::vector<double> flat;
    for (Eigen::Index i = 0; i < Y.rows(); ++i)
      for (Eigen::Index k = 0; k < Y.cols(); ++k) flat.push_back(Y(i, k));
    j["Y"] = flat;
    j["parameter_names"] = P.names;
    j["parameters"] = std::vector<double>(P.values.data(), P.values.data() + P.values.size());
    j["warnings"] = warnings;
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format(
      "{}: regressor tau1 = Y X by {}: {} x {} ({} standard parameters of {} bodies{}{}; columns that "
      "are zero here are omitted)\n\n",
      model.name, method_name(method), Y.rows(), Y.cols(), 10 * model.bodies.size(), model.bodies.size(),
      model.drives.empty() ? "" : fmt::format(", {} drive parameters", 3 * model.drives.size()),
      model.springs.empty()
          ? ""
          : fmt::format(", {} spring parameters", Y.cols() - 10 * static_cast<Eigen::Index>(model.bodies.size()) -
                                                      3 * static_cast<Eigen::Index>(model.drives.size())));
  std::string head = fmt::format("  {:<6} {:>14}", "param", "value");
  for (int i = 0; i < model.n_active; ++i) head += fmt::format(" {:>14}", "Y:" + model.coord_name[i]);
  std::cout << head << "\n";
  for (Eigen::Index k = 0; k < Y.cols(); ++k) {
    if (Y.col(k).cwiseAbs().maxCoeff() == 0) continue;
    std::string row = fmt::format("  {:<6} {:>14}", P.names[static_cast<size_t>(k)], fmt_num(P.values[k]));
    for (Eigen::Index i = 0; i < Y.rows(); ++i) row += fmt::format(" {:>14}", fmt_num(Y(i, k)));
    std::cout << row << "\n";
  }
  const Eigen::VectorXd tau = Y * P.values;
  std::string t = "\n  tau = Y X:";
  for (Eigen::Index i = 0; i < tau.size(); ++i) t += fmt::format(" {}", fmt_num(tau[i]));
  std::cout << t << "\n";
  return 0;
}

}  // namespace loopdyn::cli
