#pragma once
// Implementation of loopdyn::simulate (included from closed_chain.hpp).

#include <span>
#include <stdexcept>
#include <vector>

namespace loopdyn {

template <class TorqueLaw>
std::vector<SimulationSample> simulate(const Model& model, const Eigen::VectorXd& X, std::span<const double> q1_start,
                                       std::span<const double> qd1_start, double dt, int steps, KinematicsMethod method,
                                       TorqueLaw&& tau_law) {
  const auto n1 = static_cast<size_t>(model.n_active);
  check_size("simulate", "q1", q1_start.size(), n1, "active coordinates");
  check_size("simulate", "qd1", qd1_start.size(), n1, "active coordinates");
  if (!(dt > 0) || steps < 0) throw std::invalid_argument("simulate: dt must be positive and steps not negative");
  std::vector<double> q1(q1_start.begin(), q1_start.end()), qd1(qd1_start.begin(), qd1_start.end());
  std::vector<double> prev = model.q_ref;
  // state derivative (qd1, qdd1) at (t, q1, qd1); remembers the passive solution for continuation
  auto deriv = [&](double t, const std::vector<double>& q, const std::vector<double>& v, std::vector<double>* qall) {
    const std::vector<double> zero(n1, 0.0);
    const ClosedState s = closed_state(model, q, v, zero, method, prev);
    const Eigen::VectorXd tau = tau_law(t, q, v);
    const Eigen::VectorXd a = forward_dynamics(model, X, s, v, tau);
    if (qall) *qall = s.q;
    prev = s.q;
    return std::vector<double>(a.data(), a.data() + n1);
  };
  auto axpy = [&](const std::vector<double>& x, double h, const std::vector<double>& d) {
    std::vector<double> r(x);
    for (size_t i = 0; i < r.size(); ++i) r[i] += h * d[i];
    return r;
  };
  std::vector<SimulationSample> out;
  double t = 0;
  for (int k = 0; k <= steps; ++k) {
    std::vector<double> qall;
    const std::vector<double> a1 = deriv(t, q1, qd1, &qall);
    out.push_back({t, q1, qd1, a1, qall});
    if (k == steps) break;
    // RK4 on y = (q1, qd1), y' = (qd1, qdd1)
    const auto q2 = axpy(q1, dt / 2, qd1), v2 = axpy(qd1, dt / 2, a1);
    const auto a2 = deriv(t + dt / 2, q2, v2, nullptr);
    const auto q3 = axpy(q1, dt / 2, v2), v3 = axpy(qd1, dt / 2, a2);
    const auto a3 = deriv(t + dt / 2, q3, v3, nullptr);
    const auto q4 = axpy(q1, dt, v3), v4 = axpy(qd1, dt, a3);
    const auto a4 = deriv(t + dt, q4, v4, nullptr);
    for (size_t i = 0; i < n1; ++i) {
      q1[i] += dt / 6 * (qd1[i] + 2 * v2[i] + 2 * v3[i] + v4[i]);
      qd1[i] += dt / 6 * (a1[i] + 2 * a2[i] + 2 * a3[i] + a4[i]);
    }
    t += dt;
  }
  return out;
}

}  // namespace loopdyn
