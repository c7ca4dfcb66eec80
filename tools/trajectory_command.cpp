#include "trajectory_command.hpp"
#include "cli_common.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn::cli {

using nlohmann::json;

CLI::App* add_trajectory_command(CLI::App& app, TrajectoryArgs& args) {
  CLI::App* c = add_robot_command(
      app, "trajectory", "Passive coordinates along a quintic point-to-point move of the active coordinates", args);
  c->add_option("--from", args.from, "start, comma-separated (default: the reference)");
  c->add_option("--to", args.to, "end, comma-separated")->required();
  c->add_option("--steps", args.steps, "number of intervals (default 10, at most 20000)")
      ->check(count_in(1, kMaxTrajectorySteps, "one table row or JSON point per step"));
  c->add_option("--duration", args.duration, "duration in s (default 2)")->check(positive("seconds"));
  add_method_option(c, args.method);
  c->add_flag("--torques", args.torques, "also the closed-chain inverse-dynamics torques of the active coordinates");
  return c;
}

namespace {

/// max |h| of all loop-closure equations (0 for a robot without loops).
double max_residual(const Model& model, const std::vector<double>& q) {
  const Eigen::VectorXd h = constraint_residual(model, q);
  return h.size() ? h.cwiseAbs().maxCoeff() : 0.0;
}

}  // namespace

int run_trajectory(const TrajectoryArgs& a) {
  const Model model = load_model(a.file);
  const ExplicitOptions eo = a.explicit_options();
  const KinematicsMethod method = a.method.resolve(model, eo);
  const auto n1 = static_cast<size_t>(model.n_active);
  const int steps = a.steps;
  const double duration = a.duration;
  const std::vector<double> qa = a.from.empty()
                                     ? std::vector<double>(model.q_ref.begin(), model.q_ref.begin() + model.n_active)
                                     : parse_vector(a.from, n1, "--from");
  const std::vector<double> qb = parse_vector(a.to, n1, "--to");
  std::vector<std::string> warnings = limit_warnings(model, qa);
  for (const auto& w : limit_warnings(model, qb)) warnings.push_back(w);
  bool near_singular = false;
  const Eigen::VectorXd X = standard_parameters(model).values;
  // quintic point-to-point law: s = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero rate and acceleration at both ends)
  std::vector<double> prev = model.q_ref;
  json points = json::array();
  if (!a.as_json) {
    std::cout << fmt::format("{}: point-to-point move in {} s, {} steps, by {}\n\n", model.name, duration, steps,
                             method_name(method));
    std::string head = fmt::format("{:>7}", "t");
    for (int i = 0; i < model.n(); ++i) head += fmt::format(" {:>10}", model.coord_name[i]);
    if (a.torques)
      for (int i = 0; i < model.n_active; ++i) head += fmt::format(" {:>11}", "tau_" + model.coord_name[i]);
    std::cout << head << fmt::format(" {:>9}\n", "max|h|");
  }
  require_explicit(model, method, eo);
  {  // the quintic's peak rate 1.875 d / T and acceleration 5.774 d / T^2 (d the largest step) must be numbers
    double d = 0;
    for (size_t i = 0; i < n1; ++i) d = std::max(d, std::abs(qb[i] - qa[i]));
    if (d > 0 && !(std::isfinite(5.774 * d / (duration * duration)) && duration * duration > 0))
      throw InputError(fmt::format("error: --duration {}: a move of {:.6g} in that time has accelerations beyond the "
                                   "double range ({:.3g} / T^2); give a duration of a physical size",
                                   duration, d, 5.774 * d));
  }
  // start with a continuation from the reference to the first point
  for (int k = 0; k <= steps; ++k) {
    const double tau = static_cast<double>(k) / steps, t = tau * duration;
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    const double sd = 30 * tau * tau * (1 - tau) * (1 - tau) / duration;
    const double sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / (duration * duration);
    std::vector<double> q1(n1), qd1(n1), qdd1(n1);
    for (size_t i = 0; i < n1; ++i) {
      q1[i] = qa[i] + s * (qb[i] - qa[i]);
      qd1[i] = sd * (qb[i] - qa[i]);
      qdd1[i] = sdd * (qb[i] - qa[i]);
    }
    PointSolution p;
    Eigen::VectorXd torque;
    try {
      if (a.torques) {  // the closed state carries the kinematics too
        const ClosedState cs = closed_state(model, q1, qd1, qdd1, method, prev, eo);
        torque = inverse_dynamics(model, X, cs, qd1, qdd1);
        const double s = model.loops.empty() ? 1.0 : singularity_measure(model, cs.q);
        if (!torque.allFinite()) throw_not_finite(model, cs.q, qd1, qdd1, "torques");
        p = {cs.q, cs.qd, cs.qdd, max_residual(model, cs.q), s, {}};
        if (const std::string w = check_singularity(model, cs.q, s); !w.empty()) p.warnings.push_back(w);
      } else {
        p = solve_point(model, q1, qd1, qdd1, method, eo, prev);
      }
    } catch (const OverflowError& e) {  // the move's rates come from --duration
      throw OverflowError(named_overflow(fmt::format("--duration {} (at t = {:.6g} s of the move)", duration, t), e));
    }
    if (!p.warnings.empty() && !near_singular) {  // once, where the move first comes near it
      near_singular = true;
      warnings.push_back(fmt::format("at t = {:.6g} s: {}", t, p.warnings.front()));
    }
    prev = p.q;
    if (a.as_json) {
      points.push_back({{"t", t},
                        {"active", named(model, p.q, false)},
                        {"passive", named(model, p.q, true)},
                        {"active_d", named(model, p.qd, false)},
                        {"passive_d", named(model, p.qd, true)},
                        {"active_dd", named(model, p.qdd, false)},
                        {"passive_dd", named(model, p.qdd, true)},
                        {"residual", p.residual}});
      if (a.torques) points.back()["tau"] = std::vector<double>(torque.data(), torque.data() + torque.size());
    } else {
      std::string line = fmt::format("{:>7.3f}", t);
      for (int i = 0; i < model.n(); ++i) line += fmt::format(" {:>10.6f}", std::abs(p.q[i]) < 5e-7 ? 0.0 : p.q[i]);
      if (a.torques)
        for (Eigen::Index i = 0; i < torque.size(); ++i)
          line += fmt::format(" {:>11.2f}", std::abs(torque[i]) < 0.005 ? 0.0 : torque[i]);
      std::cout << line << fmt::format(" {:>9.1e}\n", p.residual);
    }
  }
  if (a.as_json) {
    std::cout << json_text(json({{"robot", model.name},
                                 {"method", method_name(method)},
                                 {"duration", duration},
                                 {"points", points},
                                 {"warnings", warnings}}))
              << "\n";
  }
  print_warnings(warnings);
  return 0;
}

}  // namespace loopdyn::cli
