#include "loopdyn/identification/simulate.hpp"

#include "loopdyn/identification/parametrization.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include <Eigen/LU>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/drive_train.hpp"
#include "loopdyn/identification/filter.hpp"

namespace loopdyn {

Recording motion_recording(const study::Trajectory& tr, size_t samples) {
  const size_t N = std::min(samples, tr.t.size());
  const size_t n1 = tr.q.empty() ? 0 : tr.q.front().size();
  Recording r;
  r.file = tr.name;
  r.t.resize(static_cast<Eigen::Index>(N));
  r.q.resize(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(n1));
  r.qd.resizeLike(r.q);
  r.qdd.resizeLike(r.q);
  r.tau = Eigen::MatrixXd::Zero(r.q.rows(), r.q.cols());
  for (size_t k = 0; k < N; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    r.t[kk] = tr.t[k];
    for (size_t j = 0; j < n1; ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      r.q(kk, jj) = tr.q[k][j];
      r.qd(kk, jj) = tr.qd[k][j];
      r.qdd(kk, jj) = tr.qdd[k][j];
    }
  }
  r.has_qd.assign(n1, true);
  r.has_qdd.assign(n1, true);
  return r;
}

namespace {

/// The derivative (second: `second`) of x at spacing dt: sixth-order central differences where the
/// seven-point stencil fits (identification::derivative_at), second order at the three samples of
/// each end (identification::derivative, second_derivative).
Eigen::VectorXd sixth_order(const Eigen::VectorXd& x, double dt, bool second) {
  Eigen::VectorXd v = second ? identification::second_derivative(x, dt) : identification::derivative(x, dt);
  for (Eigen::Index k = 3; k + 3 < x.size(); ++k)
    v[k] = second ? identification::second_derivative_at(x, k, 1, dt) : identification::derivative_at(x, k, 1, dt);
  return v;
}

}  // namespace

Recording with_rates(const Recording& r) {
  Recording out = r;
  // the differences at the ends take 3 samples for a first derivative, 4 for a second one
  int need = 0;
  for (size_t k = 0; k < r.has_qd.size(); ++k)
    need = std::max(need, !r.has_qd[k] && !r.has_qdd[k] ? 4 : (!r.has_qd[k] || !r.has_qdd[k] ? 3 : 0));
  if (r.samples() < need)
    throw InputError(fmt::format(
        "{}: error: {} sample{}: the velocities and accelerations the file does not give are differentiated from "
        "its positions, which takes at least {} samples; give a longer motion, or the "
        "qd_<var> and qdd_<var> columns",
        r.file, r.samples(), r.samples() == 1 ? "" : "s", need));
  const double dt = r.sample_period();
  for (Eigen::Index k = 0; k < r.q.cols(); ++k) {
    const auto kk = static_cast<size_t>(k);
    const Eigen::VectorXd q = r.q.col(k);
    if (!r.has_qd[kk]) out.qd.col(k) = sixth_order(q, dt, false);
    if (!r.has_qdd[kk])
      out.qdd.col(k) = r.has_qd[kk] ? sixth_order(Eigen::VectorXd(r.qd.col(k)), dt, false) : sixth_order(q, dt, true);
    out.has_qd[kk] = out.has_qdd[kk] = true;
  }
  return out;
}

std::string quantization_problem(const Recording& motion, double quantization) {
  if (!(quantization > 0)) return "";
  for (Eigen::Index k = 0; k < motion.q.cols(); ++k) {
    const double range = motion.q.rows() ? motion.q.col(k).maxCoeff() - motion.q.col(k).minCoeff() : 0.0;
    if (range > 0 && quantization >= range)
      return fmt::format("the position resolution {:.6g} is not below the range {:.6g} of coordinate {} in the "
                         "motion: every recorded position would round to one or two multiples of it (the motion "
                         "lost); give a resolution well below the motion, e.g. {:.1g}",
                         quantization, range, k + 1, range * 1e-4);
  }
  return "";
}

std::string quantization_problem(const Model& model, const Recording& motion, double quantization, bool motor_side) {
  if (motor_side && motion.q.rows() > 0 && has_motor_side(model) && motion.q.cols() == model.n_active) {
    // the encoders measure theta = G (q1 - zero): the range of each motor's angle
    const Eigen::MatrixXd theta =
        (motion.q.rowwise() - drive_zeros(model).transpose()) * motor_matrix(model).transpose();
    for (Eigen::Index k = 0; k < theta.cols(); ++k) {
      const double range = theta.col(k).maxCoeff() - theta.col(k).minCoeff();
      if (range > 0 && quantization >= range)
        return fmt::format("the motor encoder resolution {:.6g} is not below the range {:.6g} of the motor angle of "
                           "'{}' in the motion: every recorded motor angle would round to one or two multiples of it "
                           "(the motion lost); give a resolution well below the motion, e.g. {:.1g}",
                           quantization, range, model.coord_name[static_cast<size_t>(k)], range * 1e-4);
    }
    return "";
  }
  return quantization_problem(motion, quantization);
}

Recording simulate_recording(const Model& model, const Eigen::VectorXd& X, const Recording& motion,
                             const SimulationNoise& noise) {
  const int n1 = model.n_active;
  const auto n = static_cast<size_t>(n1);
  for (const auto* v : {&noise.viscous, &noise.coulomb, &noise.offset})
    check_size("simulate_recording", "friction", v->size(), n, "active coordinates", true);
  check_size("simulate_recording", "motion (columns)", static_cast<size_t>(motion.q.cols()), n, "active coordinates");
  if (noise.motor_side && !has_motor_side(model))
    throw std::invalid_argument(fmt::format("simulate_recording: motor_side needs a drive on every active "
                                            "coordinate; '{}' has {} drives for {} active coordinates",
                                            model.name, model.drives.size(), n1));
  // the description's rule for drives: friction coefficients are not negative (offsets may be)
  for (const auto& [v, what] : {std::pair{&noise.viscous, "viscous"}, std::pair{&noise.coulomb, "coulomb"}})
    for (size_t k = 0; k < v->size(); ++k)
      if (!((*v)[k] >= 0) || !std::isfinite((*v)[k]))
        throw InputError(fmt::format("error: simulate: the added {} friction of coordinate {} is {}; friction "
                                     "coefficients must be finite and not negative (as a drive's in the description)",
                                     what, k + 1, (*v)[k]));
  for (size_t k = 0; k < noise.offset.size(); ++k)
    if (!std::isfinite(noise.offset[k]))
      throw InputError(fmt::format("error: simulate: the torque offset of coordinate {} is {}; give a finite number",
                                   k + 1, noise.offset[k]));
  if (!(noise.torque_noise >= 0) || !std::isfinite(noise.torque_noise))
    throw InputError(
        fmt::format("error: simulate: the torque noise {} must be a finite fraction >= 0", noise.torque_noise));
  if (!(noise.quantization >= 0) || !std::isfinite(noise.quantization))
    throw InputError(
        fmt::format("error: simulate: the position resolution {} must be finite and >= 0", noise.quantization));
  if (const std::string why = quantization_problem(model, motion, noise.quantization, noise.motor_side); !why.empty())
    throw InputError(fmt::format("{}: error: {}", motion.file, why));
  const Eigen::Index N = motion.t.size();
  Recording r;
  r.file = motion.file;
  r.t = motion.t;
  r.q = motion.q;
  r.qd = motion.qd;
  r.qdd = motion.qdd;
  r.has_qd.assign(n, noise.with_rates);
  r.has_qdd.assign(n, noise.with_rates);
  r.tau.resize(N, n1);
  const KinematicsMethod method = default_method(model);
  std::vector<double> previous = model.q_ref, q1(n), qd1(n), qdd1(n);
  for (Eigen::Index k = 0; k < N; ++k) {
    for (int j = 0; j < n1; ++j) {
      q1[static_cast<size_t>(j)] = motion.q(k, j);
      qd1[static_cast<size_t>(j)] = motion.qd(k, j);
      qdd1[static_cast<size_t>(j)] = motion.qdd(k, j);
    }
    try {
      const ClosedState s = closed_state(model, q1, qd1, qdd1, method, previous);
      previous = s.q;
      r.tau.row(k) = inverse_dynamics(model, X, s, qd1, qdd1).transpose();
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: sample {} (t = {:.6g} s): {}", motion.file, k + 1, motion.t[k], e.what()));
    } catch (const OverflowError& e) {  // rates of absurd size in the motion
      throw OverflowError(fmt::format("{}: sample {} (t = {:.6g} s): {}", motion.file, k + 1, motion.t[k], e.what()));
    }
    // the added friction of coordinate j acts like its drive's: along the drive's speed
    const Eigen::Map<const Eigen::VectorXd> v1(qd1.data(), n1);
    for (int j = 0; j < n1; ++j) {
      const auto jj = static_cast<size_t>(j);
      const Eigen::VectorXd dir = friction_direction(model, j);
      const double v = dir.dot(v1);
      double f = 0;
      if (!noise.viscous.empty()) f += noise.viscous[jj] * v;
      if (!noise.coulomb.empty()) f += noise.coulomb[jj] * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
      r.tau.row(k) += f * dir.transpose();
      if (!noise.offset.empty()) r.tau(k, j) += noise.offset[jj];
    }
  }
  std::mt19937_64 rng(noise.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto add_noise = [&](Eigen::MatrixXd& f) {  // per column: noise of its RMS
    for (Eigen::Index j = 0; j < f.cols(); ++j) {
      const double rms = std::sqrt(f.col(j).squaredNorm() / static_cast<double>(std::max<Eigen::Index>(N, 1)));
      for (Eigen::Index k = 0; k < N; ++k) f(k, j) += noise.torque_noise * rms * gauss(rng);
    }
  };
  const auto quantised = [&](const Eigen::MatrixXd& x) {
    // rounded to multiples of the resolution; + 0.0 turns the -0 of small negative values into 0
    return Eigen::MatrixXd(((x / noise.quantization).array().round() * noise.quantization + 0.0).matrix());
  };
  if (noise.motor_side) {
    // what the drives measure: theta = G (q1 - zero) and tau_m = G^-T tau1 (rows: samples), back to
    // the joint side q1 = G^-1 theta + zero, tau1 = G^T tau_m
    const Eigen::MatrixXd G = motor_matrix(model);
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(G);
    const Eigen::RowVectorXd zero = drive_zeros(model).transpose();
    if (noise.torque_noise > 0) {
      Eigen::MatrixXd tau_m = G.transpose().partialPivLu().solve(r.tau.transpose()).transpose();
      add_noise(tau_m);
      r.tau = tau_m * G;
    }
    if (noise.quantization > 0) {
      const Eigen::MatrixXd theta = quantised((r.q.rowwise() - zero) * G.transpose());
      r.q = lu.solve(theta.transpose()).transpose();
      r.q.rowwise() += zero;
    }
  } else {
    if (noise.torque_noise > 0) add_noise(r.tau);
    if (noise.quantization > 0) r.q = quantised(r.q);
  }
  if (!noise.with_rates) {
    r.qd.setZero();
    r.qdd.setZero();
  }
  r.notes.push_back(fmt::format("simulated by loopdyn on {} (torque noise {:.3g} of the RMS{}, quantisation {:.3g}{})",
                                model.name, noise.torque_noise, noise.motor_side ? " motor torque" : "",
                                noise.quantization, noise.motor_side ? " of the motor encoders" : ""));
  return r;
}

}  // namespace loopdyn
