// loopdyn command-line tool: check a robot description, solve its loop-closure kinematics,
// closed-chain inverse dynamics and regressor.
//
// Exit codes: 0 success, 2 input error (file or command line), 1 numerical failure
// (e.g. a loop that cannot close at the requested pose).

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <ginac/ginac.h>
#include <nlohmann/json.hpp>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "codegen_command.hpp"
#include "compare_command.hpp"
#include "report.hpp"

using nlohmann::json;

namespace loopdyn::cli {
namespace {

/// Parses "a,b,c" (numbers or expressions such as pi/2) into exactly n values.
std::vector<double> parse_vector(const std::string& text, size_t n, const std::string& flag) {
  const std::vector<std::string> parts = split_list(text);
  if (parts.size() != n)
    throw InputError(fmt::format("error: {}: expected {} values, got {} (comma-separated, e.g. {} 0,1.2,1.3,0)", flag, n,
                                 parts.size(), flag));
  std::vector<double> v;
  GiNaC::symtab table;
  table["pi"] = GiNaC::Pi;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    std::string lower;
    for (char ch : p) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      throw InputError(fmt::format("error: {}: value {} is '{}': NaN and Inf are not allowed", flag, i + 1, p));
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
                                   i + 1, p));
    v.push_back(x);
  }
  return v;
}

enum class Method { Default, TE, DE, IC };

Method parse_method(const std::string& s) {
  if (s.empty()) return Method::Default;
  if (s == "te") return Method::TE;
  if (s == "de") return Method::DE;
  if (s == "ic") return Method::IC;
  throw InputError(fmt::format("error: --method: '{}' is not a method; use te, de or ic", s));
}

const char* method_name(Method m) {
  switch (m) {
    case Method::TE: return "te";
    case Method::DE: return "de";
    default: return "ic";
  }
}

Method resolve(const Model& model, Method m, const ExplicitOptions& eo) {
  if (m == Method::Default) return explicit_form_problem(model, eo).empty() ? Method::TE : Method::IC;
  return m;
}

std::vector<std::string> limit_warnings(const Model& model, const std::vector<double>& q1) {
  std::vector<std::string> w;
  for (int i = 0; i < model.n_active; ++i)
    if (model.limits[i] && (q1[i] < (*model.limits[i])[0] || q1[i] > (*model.limits[i])[1]))
      w.push_back(fmt::format("{} = {:.6g} lies outside its limits [{:.6g}, {:.6g}]", model.coord_name[i], q1[i],
                              (*model.limits[i])[0], (*model.limits[i])[1]));
  return w;
}

KinematicsMethod dyn_method(Method m) {
  return m == Method::TE ? KinematicsMethod::TE : (m == Method::DE ? KinematicsMethod::DE : KinematicsMethod::IC);
}

/// max |h| of all loop-closure equations (0 for a robot without loops).
double max_residual(const Model& model, const std::vector<double>& q) {
  const Eigen::VectorXd h = constraint_residual(model, q);
  return h.size() ? h.cwiseAbs().maxCoeff() : 0.0;
}

/// Passive solution at one point, by the chosen method.
struct Point {
  std::vector<double> q, qd, qdd;  // all coordinates; qd/qdd empty without rates
  double residual = 0;
};

Point solve_point(const Model& model, Method method, const std::vector<double>& q1, const std::vector<double>* qd1,
                  const std::vector<double>* qdd1, const std::vector<double>* previous, const ExplicitOptions& eo) {
  Point p;
  if (method == Method::IC) {
    p.q = assemble(model, q1, previous);
    if (qd1) {
      const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(qd1->data(), model.n_active);
      Eigen::VectorXd a;
      if (qdd1) a = Eigen::Map<const Eigen::VectorXd>(qdd1->data(), model.n_active);
      const ImplicitRates r = implicit_rates(model, p.q, &v, qdd1 ? &a : nullptr);
      p.qd.assign(qd1->begin(), qd1->end());
      for (int i = 0; i < model.n_passive; ++i) p.qd.push_back(r.qd2[i]);
      if (qdd1) {
        p.qdd.assign(qdd1->begin(), qdd1->end());
        for (int i = 0; i < model.n_passive; ++i) p.qdd.push_back(r.qdd2[i]);
      }
    }
  } else {
    const ExplicitSolution s =
        explicit_solution(model, q1, method == Method::TE ? ExplicitMode::TE : ExplicitMode::DE, qd1, qdd1, previous, eo);
    p.q = s.q;
    p.qd = s.qd;
    p.qdd = s.qdd;
  }
  p.residual = max_residual(model, p.q);
  for (double x : p.q)
    if (!std::isfinite(x)) throw NumericalError("error: the solution is not finite here (singular pose)");
  for (const auto* v : {&p.qd, &p.qdd})
    for (double x : *v)
      if (!std::isfinite(x)) throw NumericalError("error: the passive rates are not finite here (singular pose)");
  return p;
}

json named(const Model& model, const std::vector<double>& v, bool passive) {
  json j = json::object();
  if (v.empty()) return j;
  for (int i = passive ? model.n_active : 0; i < (passive ? model.n() : model.n_active); ++i) j[model.coord_name[i]] = v[i];
  return j;
}

std::string fmt_num(double v, double scale = 0) {
  if (std::abs(v) < 5e-16 || std::abs(v) < 1e-13 * scale) v = 0;  // rounding noise of a sum of large terms
  return fmt::format("{:.12g}", v);
}

double scale_of(const Eigen::MatrixXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

int run_check(const std::string& file, bool as_json, const ExplicitOptions& eo) {
  const Model model = load_model(file);
  if (as_json) std::cout << check_json(model, eo).dump(2) << "\n";
  else std::cout << check_text(model, eo);
  return 0;
}

int run_kinematics(const std::string& file, const std::string& qs, const std::string& qds, const std::string& qdds,
                   const std::string& ms, bool as_json, const ExplicitOptions& eo) {
  const Model model = load_model(file);
  Method method = parse_method(ms);
  const auto n1 = static_cast<size_t>(model.n_active);
  const std::vector<double> q1 = parse_vector(qs, n1, "--q");
  std::optional<std::vector<double>> qd1, qdd1;
  if (!qds.empty()) qd1 = parse_vector(qds, n1, "--qd");
  if (!qdds.empty()) {
    if (!qd1) throw InputError("error: --qdd needs --qd as well (the accelerations of the passive joints depend on both)");
    qdd1 = parse_vector(qdds, n1, "--qdd");
  }
  method = resolve(model, method, eo);
  const Point p = solve_point(model, method, q1, qd1 ? &*qd1 : nullptr, qdd1 ? &*qdd1 : nullptr, nullptr, eo);
  const auto T0 = forward_kinematics(model, p.q);
  std::vector<std::string> warnings = limit_warnings(model, q1);
  if (as_json) {
    json j;
    j["robot"] = model.name;
    j["method"] = method_name(method);
    j["active"] = named(model, p.q, false);
    j["passive"] = named(model, p.q, true);
    if (qd1) {
      j["active_d"] = named(model, p.qd, false);
      j["passive_d"] = named(model, p.qd, true);
    }
    if (qdd1) {
      j["active_dd"] = named(model, p.qdd, false);
      j["passive_dd"] = named(model, p.qdd, true);
    }
    j["residual"] = p.residual;
    json frames = json::object();
    for (size_t k = 0; k < T0.size(); ++k) frames[std::to_string(k)] = row_major(T0[k]);
    j["frames"] = frames;
    j["warnings"] = warnings;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: kinematics by {}\n", model.name,
                           method == Method::TE ? "trigonometric elimination (te)"
                                                : (method == Method::DE ? "direct elimination (de)" : "implicit constraints, Newton (ic)"));
  std::cout << fmt::format("\n  {:<8} {:>18} {:>18} {:>18}\n", "coord", "q", qd1 ? "qd" : "", qdd1 ? "qdd" : "");
  for (int i = 0; i < model.n(); ++i) {
    if (i == model.n_active) std::cout << "  passive:\n";
    std::cout << fmt::format("  {:<8} {:>18} {:>18} {:>18}\n", model.coord_name[i], fmt_num(p.q[i]),
                             qd1 ? fmt_num(p.qd[i]) : "", qdd1 ? fmt_num(p.qdd[i]) : "");
  }
  std::cout << fmt::format("\nloop residual max|h| = {:.3g}\n\nframe poses T_0_j (rotation rows | origin):\n", p.residual);
  for (size_t k = 1; k < T0.size(); ++k) {
    const auto& T = T0[k];
    for (int r = 0; r < 3; ++r)
      std::cout << fmt::format("  {:>4} [{:>10.6f} {:>10.6f} {:>10.6f} | {:>10.6f}]\n", r == 0 ? std::to_string(k) : "",
                               T.R(r, 0), T.R(r, 1), T.R(r, 2), T.p[r]);
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

int run_trajectory(const std::string& file, const std::string& from, const std::string& to, int steps, double duration,
                   const std::string& ms, bool torques, bool as_json, const ExplicitOptions& eo) {
  const Model model = load_model(file);
  Method method = resolve(model, parse_method(ms), eo);
  const auto n1 = static_cast<size_t>(model.n_active);
  if (steps < 1) throw InputError(fmt::format("error: --steps: must be at least 1, got {}", steps));
  if (!(duration > 0) || !std::isfinite(duration))
    throw InputError(fmt::format("error: --duration: must be a positive number of seconds, got {}", duration));
  const std::vector<double> qa =
      from.empty() ? std::vector<double>(model.q_ref.begin(), model.q_ref.begin() + model.n_active)
                   : parse_vector(from, n1, "--from");
  const std::vector<double> qb = parse_vector(to, n1, "--to");
  std::vector<std::string> warnings = limit_warnings(model, qa);
  for (const auto& w : limit_warnings(model, qb)) warnings.push_back(w);
  const Eigen::VectorXd X = standard_parameters(model).values;
  // quintic point-to-point law: s = 10 tau^3 - 15 tau^4 + 6 tau^5 (zero rate and acceleration at both ends)
  std::vector<double> prev = model.q_ref;
  json points = json::array();
  if (!as_json) {
    std::cout << fmt::format("{}: point-to-point move in {} s, {} steps, by {}\n\n", model.name, duration, steps,
                             method_name(method));
    std::string head = fmt::format("{:>7}", "t");
    for (int i = 0; i < model.n(); ++i) head += fmt::format(" {:>10}", model.coord_name[i]);
    if (torques)
      for (int i = 0; i < model.n_active; ++i) head += fmt::format(" {:>11}", "tau_" + model.coord_name[i]);
    std::cout << head << fmt::format(" {:>9}\n", "max|h|");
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
    Point p;
    Eigen::VectorXd torque;
    if (torques) {  // the closed state carries the kinematics too
      const ClosedState cs = closed_state(model, q1, qd1, qdd1, dyn_method(method), &prev, eo);
      torque = inverse_dynamics(model, X, cs, qd1, qdd1);
      p = {cs.q, cs.qd, cs.qdd, max_residual(model, cs.q)};
    } else {
      p = solve_point(model, method, q1, &qd1, &qdd1, &prev, eo);
    }
    prev = p.q;
    if (as_json) {
      points.push_back({{"t", t},
                        {"active", named(model, p.q, false)},
                        {"passive", named(model, p.q, true)},
                        {"active_d", named(model, p.qd, false)},
                        {"passive_d", named(model, p.qd, true)},
                        {"active_dd", named(model, p.qdd, false)},
                        {"passive_dd", named(model, p.qdd, true)},
                        {"residual", p.residual}});
      if (torques) points.back()["tau"] = std::vector<double>(torque.data(), torque.data() + torque.size());
    } else {
      std::string line = fmt::format("{:>7.3f}", t);
      for (int i = 0; i < model.n(); ++i) line += fmt::format(" {:>10.6f}", std::abs(p.q[i]) < 5e-7 ? 0.0 : p.q[i]);
      if (torques)
        for (Eigen::Index i = 0; i < torque.size(); ++i) line += fmt::format(" {:>11.2f}", std::abs(torque[i]) < 0.005 ? 0.0 : torque[i]);
      std::cout << line << fmt::format(" {:>9.1e}\n", p.residual);
    }
  }
  if (as_json) {
    std::cout << json({{"robot", model.name}, {"method", method_name(method)}, {"duration", duration},
                       {"points", points}, {"warnings", warnings}})
                     .dump(2)
              << "\n";
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

struct DynInput {
  std::vector<double> q1, qd1, qdd1;
};

DynInput read_state(const Model& model, const std::string& qs, const std::string& qds, const std::string& qdds) {
  const auto n1 = static_cast<size_t>(model.n_active);
  DynInput in;
  in.q1 = parse_vector(qs, n1, "--q");
  in.qd1 = qds.empty() ? std::vector<double>(n1, 0.0) : parse_vector(qds, n1, "--qd");
  in.qdd1 = qdds.empty() ? std::vector<double>(n1, 0.0) : parse_vector(qdds, n1, "--qdd");
  return in;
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

std::string unit_of(const Model& model, int coord) { return model.is_revolute(coord) ? "N m" : "N"; }

int run_invdyn(const std::string& file, const std::string& qs, const std::string& qds, const std::string& qdds,
               const std::string& ms, bool terms, bool as_json, const ExplicitOptions& eo) {
  const Model model = load_model(file);
  const Method method = resolve(model, parse_method(ms), eo);
  const DynInput in = read_state(model, qs, qds, qdds);
  const ParameterSet P = standard_parameters(model);
  const ClosedState s = closed_state(model, in.q1, in.qd1, in.qdd1, dyn_method(method), nullptr, eo);
  const Eigen::VectorXd tau = inverse_dynamics(model, P.values, s, in.qd1, in.qdd1);
  if (!tau.allFinite()) throw NumericalError("error: the torques are not finite here (singular pose)");
  std::optional<DynamicsTerms> t;
  if (terms) t = dynamics_terms(model, P.values, s, in.qd1);
  const std::vector<std::string> warnings = limit_warnings(model, in.q1);
  if (as_json) {
    json j;
    j["robot"] = model.name;
    j["method"] = method_name(method);
    j["coordinates"] = std::vector<std::string>(model.coord_name.begin(), model.coord_name.begin() + model.n_active);
    j["tau"] = std::vector<double>(tau.data(), tau.data() + tau.size());
    if (t) {
      j["M"] = matrix_json(t->M);
      j["c"] = std::vector<double>(t->c.data(), t->c.data() + t->c.size());
      j["g"] = std::vector<double>(t->g.data(), t->g.data() + t->g.size());
    }
    j["warnings"] = warnings;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("{}: closed-chain inverse dynamics by {} (generalized forces of the active coordinates)\n\n",
                             model.name, method_name(method));
    std::cout << fmt::format("  {:<8} {:>16} {:>16} {:>16} {:>18} {:<4}{}\n", "coord", "q", "qd", "qdd", "tau", "unit",
                             t ? fmt::format(" {:>18} {:>18}", "c", "g") : "");
    const double st = scale_of(tau), sc = t ? scale_of(t->c) : 0, sg = t ? scale_of(t->g) : 0;
    for (int i = 0; i < model.n_active; ++i)
      std::cout << fmt::format("  {:<8} {:>16} {:>16} {:>16} {:>18} {:<4}{}\n", model.coord_name[i], fmt_num(in.q1[i]),
                               fmt_num(in.qd1[i]), fmt_num(in.qdd1[i]), fmt_num(tau[i], st), unit_of(model, i),
                               t ? fmt::format(" {:>18} {:>18}", fmt_num(t->c[i], sc), fmt_num(t->g[i], sg)) : "");
    if (t) {
      std::cout << "\n  M (mass matrix of the closed chain):\n";
      for (Eigen::Index i = 0; i < t->M.rows(); ++i) {
        std::string row = "   ";
        for (Eigen::Index k = 0; k < t->M.cols(); ++k) row += fmt::format(" {:>16}", fmt_num(t->M(i, k), scale_of(t->M)));
        std::cout << row << "\n";
      }
    }
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

int run_regressor(const std::string& file, const std::string& qs, const std::string& qds, const std::string& qdds,
                  const std::string& ms, bool as_json, const ExplicitOptions& eo) {
  const Model model = load_model(file);
  const Method method = resolve(model, parse_method(ms), eo);
  const DynInput in = read_state(model, qs, qds, qdds);
  const ParameterSet P = standard_parameters(model);
  const ClosedState s = closed_state(model, in.q1, in.qd1, in.qdd1, dyn_method(method), nullptr, eo);
  const Eigen::MatrixXd Y = regressor(model, s, in.qd1, in.qdd1);
  if (!Y.allFinite()) throw NumericalError("error: the regressor is not finite here (singular pose)");
  const std::vector<std::string> warnings = limit_warnings(model, in.q1);
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  if (as_json) {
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
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: regressor tau1 = Y X by {}: {} x {} ({} standard parameters of {} bodies{}; columns that "
                           "are zero here are omitted)\n\n",
                           model.name, method_name(method), Y.rows(), Y.cols(), 10 * model.bodies.size(),
                           model.bodies.size(),
                           model.drives.empty() ? "" : fmt::format(", {} drive parameters", 3 * model.drives.size()));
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

int run_base_params(const std::string& file, const std::string& gravity_s, const std::string& method_s, bool as_json,
                    const ExplicitOptions& eo) {
  const Model model = load_model(file);
  GravityCase gravity = GravityCase::File;
  if (gravity_s == "general") gravity = GravityCase::General;
  else if (gravity_s != "file")
    throw InputError(fmt::format("error: --gravity: '{}' is not a gravity case; use file or general", gravity_s));
  if (method_s != "numeric" && method_s != "symbolic" && method_s != "both")
    throw InputError(fmt::format("error: --method: '{}' is not a method; use numeric, symbolic or both", method_s));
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
    for (const BaseParameter& b : sym.parameters) rows.push_back({b.name, expression_text(sym, b), b.value, b.position, b.numeric});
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
  if (as_json) {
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
      ps.push_back({{"name", r.name}, {"expression", r.expression}, {"value", r.value},
                    {"standard_column", P.names[static_cast<size_t>(r.position)]}, {"numeric_coefficients", r.numeric}});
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
    std::cout << fmt::format("  {:<7} = {}{}\n           = {}\n", r.name, r.expression, r.numeric && symbolic ? "   [numeric loop coefficients]" : "",
                             fmt_num(r.value));
  if (!notes.empty()) {
    std::cout << "\nnotes:\n";
    for (const auto& n : notes) std::cout << "  " << n << "\n";
  }
  for (const auto& w : warnings) std::cerr << "warning: " << w << "\n";
  return agree ? 0 : 1;
}

}  // namespace
}  // namespace loopdyn::cli

int main(int argc, char** argv) {
  using namespace loopdyn::cli;
  CLI::App app{"loopdyn: exact kinematics and dynamics of serial-hybrid robots with closed loops (four-bars, parallelograms)\n"
               "from modified Denavit-Hartenberg description files. Exit codes: 0 ok, 2 input error,\n"
               "1 numerical failure. Vectors are comma-separated; --flag=-0.5,... for a leading minus."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "loopdyn 0.1.0");

  std::string file, q, qd, qdd, method, from, to;
  bool as_json = false, circles = false, terms = false, torques = false;
  int steps = 10;
  double duration = 2.0;

  const char* circles_help = "solve parallelograms by circle intersection like general four-bars instead of by their "
                             "identities (a cross-check of both explicit forms)";
  const char* method_help = "te (trigonometric elimination), de (direct elimination, atan2) or ic (implicit, Newton); "
                            "default te when every loop has an explicit form, else ic";
  // options every command shares: the file, --json, --circles
  auto command = [&](const char* name, const char* help) {
    CLI::App* c = app.add_subcommand(name, help);
    c->add_option("ROBOT", file, "description file (YAML, see docs/format.md)")->required();
    c->add_flag("--json", as_json, "machine-readable output");
    c->add_flag("--circles", circles, circles_help);
    return c;
  };
  // a configuration of the active coordinates with rates
  auto state_options = [&](CLI::App* c, const char* rates_help) {
    c->add_option("--q", q, "active coordinates, comma-separated (rad, m)")->required();
    c->add_option("--qd", qd, std::string("active velocities ") + rates_help);
    c->add_option("--qdd", qdd, std::string("active accelerations ") + rates_help);
    c->add_option("--method", method, method_help);
  };

  CLI::App* check = command("check", "Describe a robot file: frames, bodies, loops (planar/spatial, "
                                     "four-bar/parallelogram, Grashof), mobility, warnings");
  CLI::App* kin = command("kinematics", "Passive coordinates (and rates), loop residual and all frame poses at one "
                                        "configuration");
  state_options(kin, "(optional; --qdd needs --qd)");

  CLI::App* traj = command("trajectory", "Passive coordinates along a quintic point-to-point move of the active "
                                         "coordinates");
  traj->add_option("--from", from, "start, comma-separated (default: the reference)");
  traj->add_option("--to", to, "end, comma-separated")->required();
  traj->add_option("--steps", steps, "number of intervals (default 10)");
  traj->add_option("--duration", duration, "duration in s (default 2)");
  traj->add_option("--method", method, method_help);
  traj->add_flag("--torques", torques, "also the closed-chain inverse-dynamics torques of the active coordinates");

  CLI::App* inv = command("invdyn", "Closed-chain inverse dynamics: generalized forces tau of the active coordinates "
                                    "(bodies, payload, drives)");
  state_options(inv, "(default 0)");
  inv->add_flag("--terms", terms, "also the mass matrix M, Coriolis/centrifugal c and gravity g (tau = M qdd + c + g)");

  CLI::App* reg = command("regressor", "Regressor Y in the standard inertial parameters: tau = Y X");
  state_options(reg, "(default 0)");

  std::string gravity_case = "file", base_method = "both";
  CLI::App* bp = command("base-params", "Base (minimal) inertial parameters: numeric rank (SVD of a stacked regressor, QR for the regrouping) "
                                        "and symbolic regrouping (Khalil & Bennis, GiNaC), checked against each other");
  bp->add_option("--gravity", gravity_case, "file (the description's gravity) or general (any direction)");
  bp->add_option("--method", base_method, "numeric, symbolic or both (default both)");

  CodegenArgs cg;
  CLI::App* gen = app.add_subcommand(
      "codegen", "Generate code for the minimal-parameter model: feedforward tau = Y_b xb, regressor Y_b, M, c, g, "
                 "passive kinematics and the standard-to-base map, as C99, IEC 61131-3 Structured Text or Octave");
  gen->add_option("ROBOT", cg.file, "description file (YAML, see docs/format.md)")->required();
  gen->add_option("--lang", cg.lang, "c (header + source per function), st (FUNCTION_BLOCK per function), octave "
                                     "(function file per function) or all (default c)");
  gen->add_option("--out", cg.out, "directory for the files (created when missing)")->required();
  gen->add_option("--name", cg.name, "prefix of the generated names (default: the file's base name)");
  gen->add_flag("--real32", cg.real32, "single precision (float / REAL) instead of double / LREAL");
  gen->add_option("--loops", cg.loops, "formulation per loop: identities, circles or implicit, comma-separated (one "
                                       "value for all loops); default: for each function the cheapest");
  gen->add_flag("--force", cg.force, "overwrite files that loopdyn did not generate (its own are always regenerated)");
  gen->add_flag("--json", cg.as_json, "machine-readable output (op counts under 'ops')");

  CompareArgs cmp;
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare simplifying assumptions (assume: in the description): base parameters, cost of the generated "
                 "feedforward, model error and sensitivity to parameter uncertainty (Monte Carlo)");
  compare->add_option("ROBOT", cmp.file, "description file (YAML, see docs/format.md)")->required();
  compare->add_option("--variants", cmp.variants, "comma-separated: full, thin-plates, slender-rods, point-masses, "
                                                   "massless-rods, symmetric, com-on-axis, or kinds joined by '+' "
                                                   "(default: full and every kind the file declares)");
  compare->add_option("--assume", cmp.assume, "more declarations FRAME:KIND (KIND symmetric, massless_rod, point_mass, "
                                             "com_on_axis=x|y|z), comma-separated or repeated");
  compare->add_option("--samples", cmp.samples, "Monte Carlo samples (default 1000)");
  compare->add_option("--seed", cmp.seed, "seed of the Fourier trajectory, perturbations and noise (default 1)");
  compare->add_option("--payload-mass", cmp.payload_mass, "payload carried at the flange during the study, kg (default 0)");
  compare->add_option("--payload-offset", cmp.payload_offset, "its centre of mass below the flange origin, m (default 0.3)");
  compare->add_option("--noise", cmp.noise, "torque noise, std. deviation as a fraction of each joint's RMS torque "
                                           "(default 0.01)");
  compare->add_option("--report", cmp.report, "write an HTML report with SVG plots into this directory");
  compare->add_flag("--force", cmp.force, "let --report overwrite files loopdyn did not write");
  compare->add_flag("--no-timing", cmp.no_timing, "do not compile and time the generated feedforwards");
  compare->add_flag("--json", cmp.as_json, "machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\nRun 'loopdyn --help' or 'loopdyn COMMAND --help'.\n";
    return 2;
  }
  const loopdyn::ExplicitOptions eo{!circles};
  try {
    if (check->parsed()) return run_check(file, as_json, eo);
    if (kin->parsed()) return run_kinematics(file, q, qd, qdd, method, as_json, eo);
    if (traj->parsed()) return run_trajectory(file, from, to, steps, duration, method, torques, as_json, eo);
    if (inv->parsed()) return run_invdyn(file, q, qd, qdd, method, terms, as_json, eo);
    if (reg->parsed()) return run_regressor(file, q, qd, qdd, method, as_json, eo);
    if (bp->parsed()) return run_base_params(file, gravity_case, base_method, as_json, eo);
    if (gen->parsed()) return run_codegen(cg);
    if (compare->parsed()) return run_compare(cmp);
  } catch (const loopdyn::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const loopdyn::NumericalError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
