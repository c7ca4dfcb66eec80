#include "loopdyn/dynamics/closed_chain.hpp"

#include "loopdyn/dynamics/drive_train.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "loopdyn/dynamics/rnea.hpp"
#include "loopdyn/dynamics/springs.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn {

ClosedState closed_state(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                         std::span<const double> qdd1, KinematicsMethod method, std::span<const double> previous,
                         const ExplicitOptions& options) {
  const int n1 = model.n_active, n = model.n();
  check_size("closed_state", "q1", q1.size(), static_cast<size_t>(n1), "active coordinates");
  check_size("closed_state", "qd1", qd1.size(), static_cast<size_t>(n1), "active coordinates");
  check_size("closed_state", "qdd1", qdd1.size(), static_cast<size_t>(n1), "active coordinates");
  check_size("closed_state", "previous", previous.size(), static_cast<size_t>(n), "coordinates", true);
  ClosedState s;
  s.W = Eigen::MatrixXd::Zero(n, n1);
  if (method == KinematicsMethod::IC) {
    s.q = assemble(model, q1, previous);
    const ImplicitRates r = implicit_rates(model, s.q, qd1, qdd1);
    s.W.topRows(n1).setIdentity();
    s.W.bottomRows(model.n_passive) = r.B;
    s.Wd_qd1 = Eigen::VectorXd::Zero(n);
    s.Wd_qd1.tail(model.n_passive) = r.bias;
  } else {
    const ExplicitMode mode = method == KinematicsMethod::TE ? ExplicitMode::TE : ExplicitMode::DE;
    const ExplicitSolution e = explicit_solution(model, q1, qd1, qdd1, mode, options, previous);
    s.q = e.q;
    // W column k: the rate of all coordinates for qd1 = e_k (first-order jets)
    std::vector<double> ek(static_cast<size_t>(n1), 0.0), zero(static_cast<size_t>(n1), 0.0);
    for (int k = 0; k < n1; ++k) {
      ek.assign(static_cast<size_t>(n1), 0.0);
      ek[k] = 1;
      const ExplicitSolution ck = explicit_solution(model, q1, ek, zero, mode, options, e.q);
      for (int i = 0; i < n; ++i) s.W(i, k) = ck.qd[i];
    }
    // Wdot qd1 = qdd - W qdd1 (the jets of the first solve already carry qdd)
    s.Wd_qd1 =
        Eigen::Map<const Eigen::VectorXd>(e.qdd.data(), n) - s.W * Eigen::Map<const Eigen::VectorXd>(qdd1.data(), n1);
  }
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(qd1.data(), n1);
  const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(qdd1.data(), n1);
  const Eigen::VectorXd qd = s.W * v, qdd = s.W * a + s.Wd_qd1;
  s.qd.assign(qd.data(), qd.data() + n);
  s.qdd.assign(qdd.data(), qdd.data() + n);
  const bool rates = std::all_of(s.qd.begin(), s.qd.end(), [](double x) { return std::isfinite(x); });
  const bool accelerations = std::all_of(s.qdd.begin(), s.qdd.end(), [](double x) { return std::isfinite(x); });
  if (!rates || !accelerations) throw_not_finite(model, s.q, qd1, qdd1, rates ? "accelerations" : "rates");
  return s;
}

void throw_not_finite(const Model& model, std::span<const double> q, std::span<const double> qd1,
                      std::span<const double> qdd1, const std::string& what) {
  // a singular pose amplifies finite rates without bound; away from one, only inputs of absurd
  // size overflow (qd1^2 and qdd1 enter products with the geometry and the parameters)
  const double s = singularity_measure(model, q);
  if (!(s >= kSingularError))
    throw NumericalError(fmt::format("error: the passive {} are not finite here (singular pose)", what));
  double v = 0, a = 0;  // (a NaN counts as infinite)
  for (double x : qd1) v = std::isnan(x) ? HUGE_VAL : std::max(v, std::abs(x));
  for (double x : qdd1) a = std::isnan(x) ? HUGE_VAL : std::max(a, std::abs(x));
  throw OverflowError(
      fmt::format("error: the {} overflow: they are not finite in double precision at active rates up to "
                  "{:.3g} and accelerations up to {:.3g}, while the pose is not singular (sigma_min / "
                  "sigma_max of J2 = {:.3g}); give rates and accelerations of a physical size",
                  what, v, a, s));
}

namespace {

Eigen::VectorXd tree_tau(const Model& model, const std::vector<double>& Xb, const std::vector<double>& q,
                         const std::vector<double>& qd, const std::vector<double>& qdd, const Vec3<double>& g) {
  const auto tau = tree_rnea(model, Xb, state_from_coordinates<double>(model, q), qd, qdd, g);
  return Eigen::Map<const Eigen::VectorXd>(tau.data(), static_cast<Eigen::Index>(tau.size()));
}

std::vector<double> body_part(const char* function, const Model& model, const Eigen::VectorXd& X) {
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  check_size(function, "X", static_cast<size_t>(X.size()), static_cast<size_t>(standard_parameter_count(model)),
             "standard parameters");
  return std::vector<double>(X.data(), X.data() + nb);
}

double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

/// The closed state fits the model (a ClosedState from closed_state of the same model).
void check_state(const char* function, const Model& model, const ClosedState& s) {
  const auto n = static_cast<size_t>(model.n());
  check_size(function, "s.q", s.q.size(), n, "coordinates");
  check_size(function, "s.qd", s.qd.size(), n, "coordinates");
  check_size(function, "s.qdd", s.qdd.size(), n, "coordinates");
  if (s.W.rows() != model.n() || s.W.cols() != model.n_active)
    throw std::invalid_argument(fmt::format("{}: s.W is {} x {}, the model needs {} x {} (coordinates x active "
                                            "coordinates)",
                                            function, s.W.rows(), s.W.cols(), model.n(), model.n_active));
}

}  // namespace

Eigen::VectorXd inverse_dynamics(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                                 std::span<const double> qd1, std::span<const double> qdd1) {
  check_state("inverse_dynamics", model, s);
  check_size("inverse_dynamics", "qd1", qd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  check_size("inverse_dynamics", "qdd1", qdd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  const std::vector<double> Xb = body_part("inverse_dynamics", model, X);
  Eigen::VectorXd tau = s.W.transpose() * tree_tau(model, Xb, s.q, s.qd, s.qdd, model.gravity);
  if (!model.springs.empty())
    tau += s.W.transpose() * (spring_tree_regressor(model, s.q) * spring_part("inverse_dynamics", model, X));
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  for (size_t d = 0; d < model.drives.size(); ++d) {
    const Drive& dr = model.drives[d];
    const auto i = nb + 3 * static_cast<Eigen::Index>(d);
    const double s = drive_speed<double>(dr, qd1), sdd = drive_speed<double>(dr, qdd1);
    add_drive_force(dr, (dr.has_rotor_inertia ? X[i] * sdd : 0.0) + X[i + 1] * s + X[i + 2] * sign(s), tau);
  }
  return tau;
}

TreeTerms tree_terms(const Model& model, const Eigen::VectorXd& X, std::span<const double> q_in,
                     std::span<const double> qd_in) {
  check_size("tree_terms", "q", q_in.size(), static_cast<size_t>(model.n()), "coordinates");
  check_size("tree_terms", "qd", qd_in.size(), static_cast<size_t>(model.n()), "coordinates");
  const std::vector<double> Xb = body_part("tree_terms", model, X);
  const std::vector<double> q(q_in.begin(), q_in.end()), qd(qd_in.begin(), qd_in.end());
  const int n = model.n();
  const std::vector<double> zero(static_cast<size_t>(n), 0.0);
  const Vec3<double> nog{0, 0, 0};
  TreeTerms t;
  // mass matrix column by column (unit accelerations, no velocity, no gravity)
  t.M.resize(n, n);
  std::vector<double> e(static_cast<size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    std::fill(e.begin(), e.end(), 0.0);
    e[k] = 1;
    t.M.col(k) = tree_tau(model, Xb, q, zero, e, nog);
  }
  t.c = tree_tau(model, Xb, q, qd, zero, nog);
  t.g = tree_tau(model, Xb, q, zero, zero, model.gravity);
  return t;
}

DynamicsTerms dynamics_terms(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                             std::span<const double> qd1) {
  check_state("dynamics_terms", model, s);
  check_size("dynamics_terms", "qd1", qd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  check_size("dynamics_terms", "X", static_cast<size_t>(X.size()), static_cast<size_t>(standard_parameter_count(model)),
             "standard parameters");
  const int n = model.n();
  const TreeTerms o = tree_terms(model, X, s.q, s.qd);
  DynamicsTerms t;
  // M = W' Mo W, c = W' (co + Mo Wdot qd1), g = W' go
  t.M = s.W.transpose() * o.M * s.W;
  t.c = s.W.transpose() * (o.c + o.M * s.Wd_qd1);
  t.g = s.W.transpose() * o.g;
  (void)n;
  // springs: W' dV/dq, part of g (they act where gravity does)
  t.springs = Eigen::VectorXd::Zero(model.n_active);
  if (!model.springs.empty())
    t.springs = s.W.transpose() * (spring_tree_regressor(model, s.q) * spring_part("dynamics_terms", model, X));
  t.g += t.springs;
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  for (size_t d = 0; d < model.drives.size(); ++d) {
    const Drive& dr = model.drives[d];
    const auto i = nb + 3 * static_cast<Eigen::Index>(d);
    const Eigen::Map<const Eigen::VectorXd> speed(dr.speed.data(), model.n_active);
    if (dr.has_rotor_inertia) t.M += X[i] * speed * speed.transpose();  // the rotor couples its coordinates
    const double s = drive_speed<double>(dr, qd1);
    add_drive_force(dr, X[i + 1] * s + X[i + 2] * sign(s), t.c);
  }
  return t;
}

Eigen::MatrixXd regressor(const Model& model, const ClosedState& s, std::span<const double> qd1,
                          std::span<const double> qdd1) {
  check_state("regressor", model, s);
  check_size("regressor", "qd1", qd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  check_size("regressor", "qdd1", qdd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  const auto Yo = tree_regressor(model, state_from_coordinates<double>(model, s.q), s.qd, s.qdd, model.gravity);
  const int n = model.n(), n1 = model.n_active;
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  Eigen::MatrixXd Yt(n, nb);
  for (int i = 0; i < n; ++i)
    for (Eigen::Index k = 0; k < nb; ++k) Yt(i, k) = Yo[i][static_cast<size_t>(k)];
  const int ns = spring_parameter_total(model);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n1, standard_parameter_count(model));
  Y.leftCols(nb) = s.W.transpose() * Yt;
  if (ns > 0) Y.rightCols(ns) = s.W.transpose() * spring_tree_regressor(model, s.q);
  for (size_t d = 0; d < model.drives.size(); ++d) {
    const Drive& dr = model.drives[d];
    const auto i = nb + 3 * static_cast<Eigen::Index>(d);
    const Eigen::Map<const Eigen::VectorXd> speed(dr.speed.data(), n1);
    const double s = drive_speed<double>(dr, qd1);
    if (dr.has_rotor_inertia) Y.col(i) = speed * drive_speed<double>(dr, qdd1);  // else no rotor inertia parameter
    Y.col(i + 1) = speed * s;
    Y.col(i + 2) = speed * sign(s);
  }
  return Y;
}

EnergyRegressor energy_regressor(const Model& model, std::span<const double> q_in, std::span<const double> qd_in) {
  check_size("energy_regressor", "q", q_in.size(), static_cast<size_t>(model.n()), "coordinates");
  check_size("energy_regressor", "qd", qd_in.size(), static_cast<size_t>(model.n()), "coordinates");
  const std::vector<double> q(q_in.begin(), q_in.end()), qd(qd_in.begin(), qd_in.end());
  const std::vector<double> zero(q.size(), 0.0);
  const Vec3<double> nog{0, 0, 0};
  const auto mo = tree_motion(model, state_from_coordinates<double>(model, q), qd, zero, nog);
  const auto T0 = forward_kinematics(model, q);
  const auto p = static_cast<Eigen::Index>(standard_parameter_count(model));
  EnergyRegressor h{Eigen::RowVectorXd::Zero(p), Eigen::RowVectorXd::Zero(p)};
  const int ns = spring_parameter_total(model);
  if (ns > 0) h.potential.tail(ns) = spring_potential_regressor(model, q);
  const Vec3<double>& g = model.gravity;
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const int j = model.bodies[b].frame;
    const Vec3<double>& w = mo[j].w;
    const Vec3<double>& v = mo[j].v;
    const Vec3<double> vxw = cross(v, w);
    const auto o = static_cast<Eigen::Index>(10 * b);
    h.kinetic.segment(o, 10) << 0.5 * w.x * w.x, w.x * w.y, w.x * w.z, 0.5 * w.y * w.y, w.y * w.z, 0.5 * w.z * w.z,
        vxw.x, vxw.y, vxw.z, 0.5 * dot(v, v);
    // U = -g . (M p + R MS)
    const Vec3<double> gR = T0[j].R.transpose() * g;
    h.potential.segment(o + 6, 4) << -gR.x, -gR.y, -gR.z, -dot(g, T0[j].p);
  }
  return h;
}

Energy energy(const Model& model, const Eigen::VectorXd& X, std::span<const double> q, std::span<const double> qd) {
  check_size("energy", "X", static_cast<size_t>(X.size()), static_cast<size_t>(standard_parameter_count(model)),
             "standard parameters");
  const EnergyRegressor h = energy_regressor(model, q, qd);
  Energy e{h.kinetic.dot(X), h.potential.dot(X)};
  if (!model.springs.empty()) {
    // the springs' potential with its constant (1/2 K l0^2 of linear springs)
    const int ns = spring_parameter_total(model);
    e.potential += spring_potential(model, X, q) - h.potential.tail(ns).dot(X.tail(ns));
  }
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  for (size_t d = 0; d < model.drives.size(); ++d) {
    const Drive& dr = model.drives[d];
    if (!dr.has_rotor_inertia) continue;
    const double s = drive_speed<double>(dr, qd);  // qd holds the active coordinates first
    e.kinetic += 0.5 * X[nb + 3 * static_cast<Eigen::Index>(d)] * s * s;
  }
  return e;
}

Eigen::VectorXd forward_dynamics(const Model& model, const Eigen::VectorXd& X, const ClosedState& s,
                                 std::span<const double> qd1, const Eigen::VectorXd& tau1) {
  check_size("forward_dynamics", "tau1", static_cast<size_t>(tau1.size()), static_cast<size_t>(model.n_active),
             "active coordinates");
  const DynamicsTerms t = dynamics_terms(model, X, s, qd1);
  const Eigen::LLT<Eigen::MatrixXd> llt(t.M);
  if (llt.info() != Eigen::Success)
    throw NumericalError("error: the closed-chain mass matrix is not positive definite here (singular pose or "
                         "non-physical inertial parameters)");
  return llt.solve(tau1 - t.c - t.g);
}

}  // namespace loopdyn
