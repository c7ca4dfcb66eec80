#include "kinematics_command.hpp"

#include <iostream>

#include <fmt/format.h>

#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "report.hpp"

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_kinematics_command(CLI::App& app, KinematicsArgs& args) {
  CLI::App* c = add_robot_command(
      app, "kinematics", "Passive coordinates (and rates), loop residual and all frame poses at one configuration",
      args);
  add_state_options(c, args.state, args.method, "(optional; --qdd needs --qd)");
  return c;
}

int run_kinematics(const KinematicsArgs& a) {
  const Model model = load_model(a.file);
  const ExplicitOptions eo = a.explicit_options();
  const auto n1 = static_cast<size_t>(model.n_active);
  const std::vector<double> q1 = parse_vector(a.state.q, n1, "--q");
  std::vector<double> qd1, qdd1;
  if (!a.state.qd.empty()) qd1 = parse_vector(a.state.qd, n1, "--qd");
  if (!a.state.qdd.empty()) {
    if (qd1.empty())
      throw InputError("error: --qdd needs --qd as well (the accelerations of the passive joints depend on both)");
    qdd1 = parse_vector(a.state.qdd, n1, "--qdd");
  }
  const bool rates = !qd1.empty(), accelerations = !qdd1.empty();
  const KinematicsMethod method = a.method.resolve(model, eo);
  require_explicit(model, method, eo);
  const PointSolution p = [&] {
    try {
      return solve_point(model, q1, qd1, qdd1, method, eo);
    } catch (const OverflowError& e) {  // rates of absurd size: name the option
      throw OverflowError(named_overflow(overflowing_options({q1, qd1, qdd1}), e));
    }
  }();
  const auto T0 = forward_kinematics(model, p.q);
  std::vector<std::string> warnings = limit_warnings(model, q1);
  warnings.insert(warnings.end(), p.warnings.begin(), p.warnings.end());
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["method"] = method_name(method);
    j["active"] = named(model, p.q, false);
    j["passive"] = named(model, p.q, true);
    if (rates) {
      j["active_d"] = named(model, p.qd, false);
      j["passive_d"] = named(model, p.qd, true);
    }
    if (accelerations) {
      j["active_dd"] = named(model, p.qdd, false);
      j["passive_dd"] = named(model, p.qdd, true);
    }
    j["residual"] = p.residual;
    json frames = json::object();
    for (size_t k = 0; k < T0.size(); ++k) frames[std::to_string(k)] = row_major(T0[k]);
    j["frames"] = frames;
    j["warnings"] = warnings;
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: kinematics by {}\n", model.name,
                           method == KinematicsMethod::TE   ? "trigonometric elimination (te)"
                           : method == KinematicsMethod::DE ? "direct elimination (de)"
                                                            : "implicit constraints, Newton (ic)");
  std::cout << fmt::format("\n  {:<8} {:>18} {:>18} {:>18}\n", "coord", "q", rates ? "qd" : "",
                           accelerations ? "qdd" : "");
  for (int i = 0; i < model.n(); ++i) {
    if (i == model.n_active) std::cout << "  passive:\n";
    std::cout << fmt::format("  {:<8} {:>18} {:>18} {:>18}\n", model.coord_name[i], fmt_num(p.q[i]),
                             rates ? fmt_num(p.qd[i]) : "", accelerations ? fmt_num(p.qdd[i]) : "");
  }
  std::cout << fmt::format("\nloop residual max|h| = {:.3g}\n\nframe poses T_0_j (rotation rows | origin):\n",
                           p.residual);
  for (size_t k = 1; k < T0.size(); ++k) {
    const auto& T = T0[k];
    for (int r = 0; r < 3; ++r)
      std::cout << fmt::format("  {:>4} [{:>10.6f} {:>10.6f} {:>10.6f} | {:>10.6f}]\n", r == 0 ? std::to_string(k) : "",
                               T.R(r, 0), T.R(r, 1), T.R(r, 2), T.p[r]);
  }
  print_warnings(warnings);
  return 0;
}

}  // namespace loopdyn::cli
