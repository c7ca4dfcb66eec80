#include "loopdyn/study/compare.hpp"

#include "loopdyn/study/variant_base.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "loopdyn/assumptions/assumptions.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/inertia.hpp"
#include "loopdyn/regressor/base_parameters.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::study {

namespace {

/// The regressor stacked along a trajectory: rows n1 per sample, sample-major.
Eigen::MatrixXd stack(const Model& m, const Trajectory& t) {
  const int n1 = m.n_active;
  const auto p = static_cast<Eigen::Index>(standard_parameter_count(m));
  Eigen::MatrixXd Y(static_cast<Eigen::Index>(t.t.size()) * n1, p);
  for (size_t k = 0; k < t.t.size(); ++k) {
    const ClosedState s = closed_state(m, t.q[k], t.qd[k], t.qdd[k], KinematicsMethod::TE);
    // (no columns: a robot without inertial parameters; an empty matrix has no rows to address)
    if (p > 0) Y.middleRows(static_cast<Eigen::Index>(k) * n1, n1) = regressor(m, s, t.qd[k], t.qdd[k]);
  }
  return Y;
}

/// [sample][joint] from a stacked vector.
std::vector<std::vector<double>> per_sample(const Eigen::VectorXd& v, int n1) {
  std::vector<std::vector<double>> r(static_cast<size_t>(v.size() / n1), std::vector<double>(static_cast<size_t>(n1)));
  for (Eigen::Index i = 0; i < v.size(); ++i) r[static_cast<size_t>(i / n1)][static_cast<size_t>(i % n1)] = v[i];
  return r;
}

void joint_errors(const Eigen::VectorXd& e, int n1, std::vector<double>& rms, std::vector<double>& mx) {
  rms.assign(static_cast<size_t>(n1), 0.0);
  mx.assign(static_cast<size_t>(n1), 0.0);
  const Eigen::Index n = e.size() / n1;
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const auto j = static_cast<size_t>(i % n1);
    rms[j] += e[i] * e[i];
    mx[j] = std::max(mx[j], std::abs(e[i]));
  }
  for (double& r : rms) r = std::sqrt(r / static_cast<double>(std::max<Eigen::Index>(n, 1)));
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

/// Perturbed standard parameters: per body mass * (1 + U(+-mass_spread)), centre of mass +
/// U(+-com_spread) per axis, inertia about the centre of mass * (1 + U(+-inertia_spread)) (one
/// factor per body, so it stays positive definite); drive parameters * (1 + U(+-drive_spread)).
Eigen::VectorXd perturb(const Model& m, const Eigen::VectorXd& X, const CompareOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd Y = X;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const auto k = static_cast<Eigen::Index>(10 * b);
    const double mass = X[k + 9];
    if (!(mass > 0)) continue;
    const MassProperties p = com_from_standard(X.data() + k);
    const double m2 = mass * (1 + o.mass_spread * u(rng));
    Eigen::Vector3d c2 = p.c;
    for (int i = 0; i < 3; ++i) c2[i] += o.com_spread * u(rng);
    Y.segment(k, 10) = standard_from_com(m2, c2, p.Jc * (1 + o.inertia_spread * u(rng)));
  }
  for (Eigen::Index i = static_cast<Eigen::Index>(10 * m.bodies.size()); i < X.size(); ++i)
    Y[i] *= 1 + o.drive_spread * u(rng);
  return Y;
}

/// The study's payload: a uniform box on the flange, its centre `payload_offset` below the
/// flange origin along gravity (at the reference).
void add_payload(Model& m, const CompareOptions& o) {
  if (!(o.payload_mass > 0)) return;
  if (m.payload)
    throw InputError("error: CompareOptions::payload_mass: the model already has a payload; remove one of them");
  const int frame = o.payload_frame > 0 ? o.payload_frame : m.coord_frame[static_cast<size_t>(m.n_active - 1)];
  if (frame <= 0 || frame >= static_cast<int>(m.frames.size()))
    throw InputError(fmt::format("error: CompareOptions::payload_frame {} does not exist (moving frames are 1..{})",
                                 frame, m.frames.size() - 1));
  if (std::none_of(m.bodies.begin(), m.bodies.end(), [&](const Body& b) { return b.frame == frame; }))
    throw InputError(fmt::format("error: the payload frame {} has no body; give it one in the description", frame));
  const auto T0 = forward_kinematics(m, m.q_ref);
  const Vec3<double>& g = m.gravity;
  const double gn = std::sqrt(dot(g, g));
  Vec3<double> down{0, 0, -1};
  if (gn > 0) down = (1.0 / gn) * g;
  const Vec3<double> c = T0[static_cast<size_t>(frame)].R.transpose() * (o.payload_offset * down);
  const double M = o.payload_mass, a = o.payload_box.x, b = o.payload_box.y, h = o.payload_box.z;
  const Eigen::Matrix3d Jc = Eigen::Vector3d(b * b + h * h, a * a + h * h, a * a + b * b).asDiagonal() * (M / 12);
  Payload p;
  p.frame = frame;
  p.name = fmt::format("study payload {} kg", M);
  const StandardParameters x = standard_from_com(M, Eigen::Vector3d(c.x, c.y, c.z), Jc);
  std::copy(x.data(), x.data() + 10, p.standard.begin());
  m.payload = p;
}

}  // namespace

double best_time_per_call(size_t samples, const std::function<void(size_t)>& call) {
  double best = 1e300;
  for (int rep = 0; rep < 3; ++rep) {
    size_t calls = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double el = 0;
    do {
      for (size_t k = 0; k < samples; ++k) call(k);
      calls += samples;
      el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (el < 0.02 && samples > 0);
    if (calls) best = std::min(best, el / static_cast<double>(calls) * 1e9);
  }
  return samples ? best : 0.0;
}

double time_interpreted(const codegen::Program& p, const Trajectory& cyc, const std::vector<double>& theta,
                        std::string& how) {
  how = "the straight-line program interpreted by codegen::evaluate along the palletizing cycle; best of 3";
  return best_time_per_call(cyc.t.size(), [&](size_t k) {
    (void)codegen::evaluate(p, {cyc.q[k], cyc.qd[k], cyc.qdd[k], theta});
  });
}

CompareResult compare_variants(const Model& model_in, const CompareOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (o.samples < 1) throw InputError(fmt::format("error: CompareOptions::samples {}: need at least 1", o.samples));
  if (!model_in.has_explicit)
    throw InputError("error: compare_variants needs an explicit solution of every loop (it generates each "
                     "variant's feedforward): " +
                     explicit_form_problem(model_in));
  Model m = model_in;
  add_payload(m, o);
  const int n1 = m.n_active;
  CompareResult r;
  r.robot = m.name;
  r.options = o;
  for (int i = 0; i < n1; ++i) r.joints.push_back(m.coord_name[static_cast<size_t>(i)]);

  std::vector<std::string> names = o.variants.empty() ? declared_variants(m) : o.variants;
  names.erase(std::remove(names.begin(), names.end(), "full"), names.end());
  names.insert(names.begin(), "full");
  for (const std::string& n : names) parameter_map(m, parse_variant(m, n));  // input errors before the study

  r.cycle = palletizing_cycle(m);
  r.exciting = fourier_excitation(m, o.seed);
  const Eigen::MatrixXd Yc = stack(m, r.cycle), Ye = stack(m, r.exciting);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const Eigen::VectorXd tau_c = Yc * X, tau_e = Ye * X;
  r.tau_full = per_sample(tau_c, n1);
  joint_errors(tau_c, n1, r.rms_torque, r.max_torque);

  // the base of every variant: numeric (random states, as loopdyn base-params) and from the
  // symbolic regrouping composed with the parametrization, rank(B A)
  const Eigen::MatrixXd Wr = stacked_regressor(m, GravityCase::File, default_samples(m), 1);
  const BaseParameterSet sym = symbolic_base_parameters(m, GravityCase::File);
  const std::string file = m.file.empty() ? m.name : m.file;
  if (sym.parameters.empty())
    throw InputError(fmt::format(
        "{}: error: compare: {}: the torques of the active joints are identically zero, so there is no model to "
        "simplify; {}",
        file,
        sym.standard == 0 ? "the robot has no inertial parameters (no bodies, payload, drives or springs)"
                          : fmt::format("none of the robot's {} inertial parameters acts on the torques (0 base "
                                        "parameters)",
                                        sym.standard),
        sym.standard == 0 ? "add 'bodies:' (mass, com, inertia_com per moving frame, docs/format.md) to the description"
                          : "put the bodies on frames that move with the active coordinates"));
  const Eigen::MatrixXd B = base_coefficients(m, sym);

  struct Prepared {
    Eigen::MatrixXd P;  // pseudo-inverse of the identification regressor
    Eigen::MatrixXd Z;  // prediction regressor on the cycle
  };
  std::vector<Prepared> prep;
  for (const std::string& n : names) {
    const VariantBase vb = variant_base(m, n, Wr, B);
    if (vb.numeric.rank == 0)
      throw InputError(fmt::format("{}: error: compare: variant '{}' leaves no base parameters: its model predicts "
                                   "zero torques everywhere; compare the other variants without it",
                                   file, vb.variant.name));
    VariantResult vr;
    vr.name = vb.variant.name;
    vr.description = vb.variant.description;
    vr.parameters = static_cast<int>(vb.map.A.cols());
    vr.base = vb.numeric.rank;
    vr.base_names = vb.names;
    vr.base_symbolic = vb.rank_symbolic;
    const Eigen::MatrixXd& Ab = vb.A_base;
    const Eigen::MatrixXd Phi = Ye * Ab, Z = Yc * Ab;
    // condition of the column-scaled identification regressor
    Eigen::MatrixXd Phin = Phi;
    for (Eigen::Index c = 0; c < Phin.cols(); ++c) {
      const double nrm = Phin.col(c).norm();
      if (nrm > 0) Phin.col(c) /= nrm;
    }
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Phin).singularValues();
    vr.condition = sv.size() ? sv[0] / std::max(sv[sv.size() - 1], 1e-300) : 0;
    const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Phi);
    const Eigen::VectorXd theta_b = Phi.cols() ? Eigen::VectorXd(cod.solve(tau_e)) : Eigen::VectorXd();
    const Eigen::VectorXd fit_c = Phi.cols() ? Eigen::VectorXd(Z * theta_b) : Eigen::VectorXd::Zero(tau_c.size());
    const Eigen::VectorXd fit_e = Phi.cols() ? Eigen::VectorXd(Phi * theta_b) : Eigen::VectorXd::Zero(tau_e.size());
    joint_errors(fit_c - tau_c, n1, vr.rms_error, vr.max_error);
    joint_errors(fit_e - tau_e, n1, vr.rms_error_exciting, vr.max_error_exciting);
    vr.rms_relative = (fit_c - tau_c).norm() / std::max(tau_c.norm(), 1e-300);
    vr.tau = per_sample(fit_c, n1);
    // generated feedforward: cost and time
    const Eigen::MatrixXd Ab_only = Ab;
    std::vector<double> theta(theta_b.data(), theta_b.data() + theta_b.size());
    const codegen::Program ff = codegen::generate_linear_feedforward(m, Ab_only, theta);
    const codegen::OpCount ops = codegen::count_ops(ff);
    vr.ops_add = ops.add;
    vr.ops_mul = ops.mul;
    vr.ops_div = ops.div;
    vr.ops_fcn = ops.fcn;
    if (o.time_calls)
      vr.time_ns = o.time_feedforward ? o.time_feedforward(ff, r.cycle, theta, r.timing_note)
                                      : time_interpreted(ff, r.cycle, theta, r.timing_note);
    prep.push_back({Phi.cols() ? Eigen::MatrixXd(cod.pseudoInverse()) : Eigen::MatrixXd(0, Phi.rows()), Z});
    r.variants.push_back(std::move(vr));
  }
  const VariantResult& full = r.variants[0];
  for (VariantResult& vr : r.variants) {
    vr.ops_ratio = static_cast<double>(vr.ops_add + vr.ops_mul) / std::max(1, full.ops_add + full.ops_mul);
    vr.time_ratio = full.time_ns > 0 ? vr.time_ns / full.time_ns : 0;
  }
  if (!o.time_calls) r.timing_note = "not measured (CompareOptions::time_calls is false)";

  // Monte Carlo: perturbed robots, identified from noisy torques on the exciting trajectory,
  // predicting the palletizing cycle
  std::vector<double> sigma(static_cast<size_t>(n1), 0.0);
  {
    std::vector<double> rms, mx;
    joint_errors(tau_e, n1, rms, mx);
    for (int j = 0; j < n1; ++j) sigma[static_cast<size_t>(j)] = o.noise * rms[static_cast<size_t>(j)];
  }
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (VariantResult& vr : r.variants) vr.sensitivity.reserve(static_cast<size_t>(o.samples));
  for (int s = 0; s < o.samples; ++s) {
    const Eigen::VectorXd Xp = perturb(m, X, o, rng);
    Eigen::VectorXd meas = Ye * Xp;
    for (Eigen::Index i = 0; i < meas.size(); ++i) meas[i] += sigma[static_cast<size_t>(i % n1)] * gauss(rng);
    const Eigen::VectorXd truth = Yc * Xp;
    const double tn = std::max(truth.norm(), 1e-300);
    for (size_t v = 0; v < r.variants.size(); ++v) {
      const Eigen::VectorXd pred =
          prep[v].P.rows() ? Eigen::VectorXd(prep[v].Z * (prep[v].P * meas)) : Eigen::VectorXd::Zero(truth.size());
      r.variants[v].sensitivity.push_back((pred - truth).norm() / tn);
    }
    if (o.progress) o.progress(s + 1, o.samples);
  }
  for (VariantResult& vr : r.variants) {
    vr.sensitivity_median = quantile(vr.sensitivity, 0.5);
    vr.sensitivity_p95 = quantile(vr.sensitivity, 0.95);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace loopdyn::study
