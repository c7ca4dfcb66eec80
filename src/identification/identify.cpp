#include "loopdyn/identification/identify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "loopdyn/dynamics/springs.hpp"
#include "loopdyn/identification/filter.hpp"
#include "loopdyn/identification/sdp.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn {

using identification::Butterworth;
using identification::butterworth_lowpass;
using identification::filtfilt;
using identification::filtfilt_columns;

const char* estimation_method_name(EstimationMethod m) {
  switch (m) {
    case EstimationMethod::OLS: return "ols";
    case EstimationMethod::Consistent: return "consistent";
    default: return "wls";
  }
}

namespace {

/// The standard-parameter form of the consistent estimate: 10 per body, the rotor inertia of each
/// declared drive, the springs' parameters (K, KL per linear, F per gas spring), then the friction
/// terms (as in IdentifiedParameters).
struct StandardForm {
  int bodies = 0, drives = 0, springs = 0, friction = 0;
  int size() const { return 10 * bodies + drives + springs + friction; }
  int spring_begin() const { return 10 * bodies + drives; }  ///< index of the first spring parameter
  int friction_begin() const { return 10 * bodies + drives + springs; }
};

StandardForm standard_form(const Model& m, const IdentifiedParameters& p) {
  return {static_cast<int>(m.bodies.size()), static_cast<int>(m.drives.size()), spring_parameter_total(m),
          p.size() - p.friction_begin};
}

/// The standard-form regressor at one state: the bodies' columns and the drives' IA columns of the
/// library's regressor, then the friction columns.
Eigen::MatrixXd standard_rows(const Model& m, const IdentifiedParameters& p, const ClosedState& s,
                              std::span<const double> qd1, std::span<const double> qdd1) {
  const StandardForm f = standard_form(m, p);
  const Eigen::MatrixXd Y = regressor(m, s, qd1, qdd1);
  Eigen::MatrixXd A(m.n_active, f.size());
  A.leftCols(10 * f.bodies) = Y.leftCols(10 * f.bodies);
  for (int d = 0; d < f.drives; ++d) A.col(10 * f.bodies + d) = Y.col(10 * f.bodies + 3 * d);
  A.middleCols(f.spring_begin(), f.springs) = Y.rightCols(f.springs);  // the springs' columns end Y
  A.rightCols(f.friction) = friction_regressor(m, p.friction, qd1);
  return A;
}

std::vector<double> joint_rms(const Eigen::VectorXd& stacked, int n1) {
  std::vector<double> rms(static_cast<size_t>(n1), 0.0);
  const Eigen::Index samples = stacked.size() / n1;
  for (Eigen::Index i = 0; i < stacked.size(); ++i) rms[static_cast<size_t>(i % n1)] += stacked[i] * stacked[i];
  for (double& v : rms) v = std::sqrt(v / static_cast<double>(std::max<Eigen::Index>(samples, 1)));
  return rms;
}

Eigen::VectorXd stacked_torques(const Eigen::MatrixXd& tau) {
  Eigen::VectorXd v(tau.size());
  for (Eigen::Index k = 0; k < tau.rows(); ++k) v.segment(k * tau.cols(), tau.cols()) = tau.row(k).transpose();
  return v;
}

/// Unit-norm column scaling (zero columns stay zero).
Eigen::VectorXd column_scales(const Eigen::MatrixXd& A) {
  Eigen::VectorXd s = A.colwise().norm().transpose();
  for (Eigen::Index i = 0; i < s.size(); ++i) s[i] = s[i] > 0 ? s[i] : 1.0;
  return s;
}

/// Least squares min ||A x - b|| on unit-scaled columns (complete orthogonal decomposition: the
/// minimum-norm solution when A is rank deficient); `rank` receives the numeric rank.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int* rank = nullptr) {
  const Eigen::VectorXd s = column_scales(A);
  const Eigen::MatrixXd As = A * s.cwiseInverse().asDiagonal();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(As);
  cod.setThreshold(1e-12);
  if (rank) *rank = static_cast<int>(cod.rank());
  return cod.solve(b).cwiseQuotient(s);
}

/// The change of a raw position signal that still counts as rest (or the size of a recorded
/// velocity that still counts as rest): 1.5 quanta when the positions
/// are quantised (the smallest nonzero step between samples), or 4 standard deviations of their
/// noise, whichever is larger; 0 for noise-free, unquantised positions. The noise from the median
/// absolute fourth difference (q(k+2) - 4 q(k+1) + 6 q(k) - 4 q(k-1) + q(k-2): white noise of
/// deviation s gives sqrt(70) s; a smooth motion sampled fast gives its fourth derivative times
/// dt^4, nothing).
double rest_band(const Eigen::VectorXd& q) {
  // quantised: the nonzero steps are multiples of the smallest one (90 % of them within 1e-3)
  double quantum = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 1; k < q.size(); ++k)
    if (const double step = std::abs(q[k] - q[k - 1]); step > 0) quantum = std::min(quantum, step);
  if (std::isfinite(quantum)) {
    long steps = 0, multiples = 0;
    for (Eigen::Index k = 1; k < q.size(); ++k)
      if (const double step = std::abs(q[k] - q[k - 1]); step > 0) {
        ++steps;
        multiples += std::abs(step / quantum - std::round(step / quantum)) < 1e-3 ? 1 : 0;
      }
    if (multiples < 0.9 * static_cast<double>(steps)) quantum = 0;
  } else {
    quantum = 0;
  }
  std::vector<double> fourth;
  for (Eigen::Index k = 2; k + 2 < q.size(); ++k)
    fourth.push_back(std::abs(q[k + 2] - 4 * q[k + 1] + 6 * q[k] - 4 * q[k - 1] + q[k - 2]));
  double noise = 0;
  if (!fourth.empty()) {
    std::nth_element(fourth.begin(), fourth.begin() + static_cast<long>(fourth.size() / 2), fourth.end());
    noise = 1.4826 * fourth[fourth.size() / 2] / std::sqrt(70.0);
  }
  const double band = std::max(1.5 * quantum, 4 * noise);
  // below 1e-9 of the signal's size: the rounding of exact (simulated) positions, not a sensor's
  return band > 1e-9 * std::max(1.0, q.cwiseAbs().maxCoeff()) ? band : 0.0;
}

}  // namespace

Preprocessed preprocess(const Model& model, const IdentifiedParameters& p, const Recording& r,
                        const PreprocessOptions& o) {
  const int n1 = model.n_active;
  check_size("preprocess", "the recording's columns", static_cast<size_t>(r.q.cols()), static_cast<size_t>(n1),
             "active coordinates");
  const Eigen::Index N = r.t.size();
  const double dt = r.sample_period(), fs = 1 / dt;
  Preprocessed d;
  d.sample_hz = fs;
  d.cutoff_hz = o.cutoff_hz > 0 ? o.cutoff_hz : identification::default_cutoff(r.q, fs);
  if (!(d.cutoff_hz < 0.4 * fs))
    throw InputError(fmt::format("error: {}: the cutoff {:.4g} Hz is not below 0.4 times the sample rate {:.4g} Hz; "
                                 "choose a lower cutoff",
                                 r.file, d.cutoff_hz, fs));
  const Butterworth lp = butterworth_lowpass(o.order, d.cutoff_hz, fs);
  // the padding of filtfilt: until its start-up has decayed to 1e-14 (padding_length), but at most
  // the recording less one sample (a short recording of a slow motion at a low cutoff); the ends it
  // leaves less settled are trimmed below
  const Eigen::Index minimum = 3 * (o.order + 1) + 1;
  if (N < minimum)
    throw InputError(
        fmt::format("error: {}: {} samples are too few to filter (at least {}); record longer", r.file, N, minimum));
  const Eigen::Index pad = std::min<Eigen::Index>(identification::padding_length(lp), N - 1);
  // the noise-equivalent bandwidth of the forward-backward filter, int |H|^4 df (white noise in,
  // the variance out): the filtered residuals are correlated over about sample_hz / (2 B) samples
  {
    const int steps = 4096;
    double b = 0;
    for (int i = 0; i < steps; ++i) {
      const double f = (i + 0.5) * (fs / 2) / steps;
      b += std::pow(std::norm(identification::frequency_response(lp, f)), 2) * (fs / 2) / steps;
    }
    d.noise_bandwidth_hz = b;
  }
  // 1. positions, velocities, accelerations
  const Eigen::MatrixXd q = filtfilt_columns(lp, r.q, pad);
  Eigen::MatrixXd qd(N, n1), qdd(N, n1);
  for (int k = 0; k < n1; ++k) {
    const auto kk = static_cast<size_t>(k);
    qd.col(k) = r.has_qd[kk] ? Eigen::VectorXd(filtfilt(lp, Eigen::VectorXd(r.qd.col(k)), pad))
                             : identification::derivative(q.col(k), dt);
    qdd.col(k) = r.has_qdd[kk] ? Eigen::VectorXd(filtfilt(lp, Eigen::VectorXd(r.qdd.col(k)), pad))
                               : (r.has_qd[kk] ? identification::derivative(qd.col(k), dt)
                                               : identification::second_derivative(q.col(k), dt));
  }
  // 2. the torques, filtered the same way; and the Coulomb columns sign(qd_k), which are not smooth:
  // filtered at the full rate like the torques they explain (the smooth columns, computed from the
  // filtered motion, equal their filtered values to the filter's pass-band ripple)
  const Eigen::MatrixXd tau = filtfilt_columns(lp, r.tau, pad);
  Eigen::MatrixXd coulomb;
  if (p.friction.coulomb) {
    // sign(qd) from the raw positions, 0 where the joint is at rest: the Coulomb force of a
    // standing joint is not +-FC, and the filtered velocity rings (overshoots of either sign)
    // around every start and stop, where its sign would switch the whole Coulomb force. The
    // direction is the sign of q(k+1) - q(k-1), else of q(k+2) - q(k-2), where that change exceeds
    // the raw signal's noise or quantum (rest_band); else the joint is at rest. With recorded
    // velocities: their sign where |qd| exceeds their noise.
    coulomb.resize(N, n1);
    // the half-windows: 1, 2, 4, ... up to half a cutoff period (the time resolution the filter
    // leaves to the torques), so that a slow start still shows beyond a quantum; only 1 for exact
    // positions (band 0), which show every start at once
    Eigen::Index half_period = 1;
    while (2 * half_period <= static_cast<Eigen::Index>(fs / (2 * d.cutoff_hz))) half_period *= 2;
    for (int j = 0; j < n1; ++j) {
      const bool given = r.has_qd[static_cast<size_t>(j)];
      const Eigen::VectorXd raw = given ? Eigen::VectorXd(r.qd.col(j)) : Eigen::VectorXd(r.q.col(j));
      const double band = rest_band(raw);
      d.rest_band.push_back(band);
      const auto sgn = [&](double change) { return change > band ? 1.0 : (change < -band ? -1.0 : 0.0); };
      const Eigen::Index window = band > 0 ? half_period : 1;
      for (Eigen::Index k = 0; k < N; ++k) {
        if (given) {
          coulomb(k, j) = sgn(raw[k]);
          continue;
        }
        double v = 0;
        for (Eigen::Index w = 1; w <= window && v == 0; w *= 2)
          v = sgn(raw[std::min(N - 1, k + w)] - raw[std::max<Eigen::Index>(0, k - w)]);
        coulomb(k, j) = v;
      }
    }
    coulomb = filtfilt_columns(lp, coulomb, pad);
  }
  const int per = p.friction.count(), coulomb_at = p.friction.viscous ? 1 : 0;
  // 3. decimation to about ten samples per cutoff period; the ends trimmed
  const identification::Decimation dec = identification::choose_decimation(lp);
  d.decimation = o.decimation > 0 ? o.decimation : dec.factor;
  d.decimated_hz = fs / d.decimation;
  // the ends: where the filter's start-up (the odd reflection at the ends) still shows, to 1e-6 of
  // the reflection's mismatch when that costs at most a tenth of the recording at each end, else
  // to 1e-3 (choose_decimation's default) or that tenth, whichever is longer
  const Eigen::Index trim = std::min(identification::settling_samples(lp, 1e-6), std::max(dec.trim, N / 10));
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k = trim; k < N - trim; k += d.decimation) kept.push_back(k);
  if (static_cast<Eigen::Index>(kept.size()) * n1 < p.size())
    throw InputError(fmt::format("error: {}: {} samples ({:.4g} s) leave {} after the filter's transients ({:.3g} s at "
                                 "each end) and the decimation by {}: fewer equations than the {} parameters; "
                                 "record longer",
                                 r.file, N, N * dt, kept.size(), trim * dt, d.decimation, p.size()));
  // 4. the loops at every kept sample, the regressor
  const KinematicsMethod method = default_method(model, o.explicit_options);
  std::vector<double> previous = model.q_ref;  // continuation of the implicit form
  const auto rows = static_cast<Eigen::Index>(kept.size()) * n1;
  Eigen::MatrixXd Phi(rows, p.size()), T(static_cast<Eigen::Index>(kept.size()), n1);
  Eigen::MatrixXd Phis(o.standard_form ? rows : 0, o.standard_form ? standard_form(model, p).size() : 0);
  std::vector<double> q1(static_cast<size_t>(n1)), qd1(q1), qdd1(q1);
  for (size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Index k = kept[i];
    for (int j = 0; j < n1; ++j) {
      q1[static_cast<size_t>(j)] = q(k, j);
      qd1[static_cast<size_t>(j)] = qd(k, j);
      qdd1[static_cast<size_t>(j)] = qdd(k, j);
    }
    try {
      const ClosedState s = closed_state(model, q1, qd1, qdd1, method, previous, o.explicit_options);
      previous = s.q;
      const auto row = static_cast<Eigen::Index>(i) * n1;
      Phi.middleRows(row, n1) = identification_regressor(model, p, s, qd1, qdd1);
      if (o.standard_form) Phis.middleRows(row, n1) = standard_rows(model, p, s, qd1, qdd1);
      if (p.friction.coulomb)
        for (int j = 0; j < n1; ++j) {
          Phi(row + j, p.friction_begin + per * j + coulomb_at) = coulomb(k, j);
          if (o.standard_form)
            Phis(row + j, Phis.cols() - (p.size() - p.friction_begin) + per * j + coulomb_at) = coulomb(k, j);
        }
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: sample {} (t = {:.6g} s): {}", r.file, k + 1, r.t[k], e.what()));
    }
    T.row(static_cast<Eigen::Index>(i)) = tau.row(k);
  }
  d.Phi = std::move(Phi);
  if (o.standard_form) d.Phi_standard = std::move(Phis);
  d.tau = std::move(T);
  d.t.resize(static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) d.t[static_cast<Eigen::Index>(i)] = r.t[kept[i]];
  d.notes = r.notes;
  return d;
}

namespace {

/// The pseudo-inertia J = [[tr(I)/2 E - I, h], [h^T, m]] of the body whose 10 standard parameters
/// (XX XY XZ YY YZ ZZ MX MY MZ M; tensor entries, XY = -int x y dm) start at variable `first`, as
/// an LMI block J >= 0 (Wensing, Kim & Slotine 2017).
LmiBlock pseudo_inertia(int first, const std::string& name) {
  LmiBlock b;
  b.size = 4;
  b.name = name;
  b.constant = Eigen::MatrixXd::Zero(4, 4);
  auto term = [&](int k, std::initializer_list<std::tuple<int, int, double>> entries) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
    for (const auto& [i, j, v] : entries) {
      A(i, j) = v;
      A(j, i) = v;
    }
    b.terms.emplace_back(first + k, A);
  };
  term(0, {{0, 0, -0.5}, {1, 1, 0.5}, {2, 2, 0.5}});  // XX
  term(1, {{0, 1, -1}});                              // XY: Sigma_xy = int x y dm = -XY
  term(2, {{0, 2, -1}});                              // XZ
  term(3, {{0, 0, 0.5}, {1, 1, -0.5}, {2, 2, 0.5}});  // YY
  term(4, {{1, 2, -1}});                              // YZ
  term(5, {{0, 0, 0.5}, {1, 1, 0.5}, {2, 2, -0.5}});  // ZZ
  term(6, {{0, 3, 1}});                               // MX
  term(7, {{1, 3, 1}});                               // MY
  term(8, {{2, 3, 1}});                               // MZ
  term(9, {{3, 3, 1}});                               // M
  return b;
}

/// x_k >= lo as a 1 x 1 block.
LmiBlock at_least(int k, double lo, const std::string& name) {
  LmiBlock b;
  b.size = 1;
  b.name = name;
  b.constant = Eigen::MatrixXd::Constant(1, 1, -lo);
  b.terms.emplace_back(k, Eigen::MatrixXd::Constant(1, 1, 1.0));
  return b;
}

/// x_k <= hi (and sum c_i x_i forms): a 1 x 1 block  hi - x_k >= 0.
LmiBlock at_most(int k, double hi, const std::string& name) {
  LmiBlock b;
  b.size = 1;
  b.name = name;
  b.constant = Eigen::MatrixXd::Constant(1, 1, hi);
  b.terms.emplace_back(k, Eigen::MatrixXd::Constant(1, 1, -1.0));
  return b;
}

/// The pseudo-inertia of 10 standard parameters (XX XY XZ YY YZ ZZ MX MY MZ M).
Eigen::Matrix4d pseudo_inertia_matrix(const std::array<double, 10>& x) {
  Eigen::Matrix4d J;
  const double tr = x[0] + x[3] + x[5];
  J << tr / 2 - x[0], -x[1], -x[2], x[6], -x[1], tr / 2 - x[3], -x[4], x[7], -x[2], -x[4], tr / 2 - x[5], x[8], x[6],
      x[7], x[8], x[9];
  return J;
}

/// The standard parameters of the nearest body whose pseudo-inertia is positive semidefinite
/// (Frobenius norm on J: its negative eigenvalues set to 0). Sigma = J(0:3, 0:3), I = tr(Sigma) E -
/// Sigma, h = J(0:3, 3), m = J(3, 3).
std::array<double, 10> nearest_physical(const std::array<double, 10>& x) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(pseudo_inertia_matrix(x));
  const Eigen::Matrix4d J =
      es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
  const Eigen::Matrix3d S = J.topLeftCorner<3, 3>();
  const Eigen::Matrix3d I = S.trace() * Eigen::Matrix3d::Identity() - S;
  return {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2), J(0, 3), J(1, 3), J(2, 3), J(3, 3)};
}

/// The smallest eigenvalue of a body's pseudo-inertia.
double pseudo_inertia_min_eigenvalue(const std::array<double, 10>& x) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(pseudo_inertia_matrix(x)).eigenvalues()[0];
}

Eigen::VectorXd consistent_estimate(const Model& model, const BaseParameterSet& base, const IdentifiedParameters& p,
                                    IdentificationResult& res, const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                    const IdentificationOptions& o) {
  const StandardForm f = standard_form(model, p);
  const int nx = f.size();
  // the prior: the description's standard parameters (payload merged), rotor inertias, friction
  Eigen::VectorXd prior = Eigen::VectorXd::Zero(nx);
  const Eigen::VectorXd X = standard_parameters(model).values;
  prior.head(10 * f.bodies) = X.head(10 * f.bodies);
  for (int d = 0; d < f.drives; ++d) prior[10 * f.bodies + d] = X[10 * f.bodies + 3 * d];
  prior.segment(f.spring_begin(), f.springs) = X.tail(f.springs);
  for (int c = 0; c < f.friction; ++c) {
    const double v = p.file_values[static_cast<size_t>(p.friction_begin + c)];
    prior[f.friction_begin() + c] = std::isfinite(v) ? v : 0.0;
  }
  // QR compression: min ||A x - y||^2 = ||R x - Q1^T y||^2 + const
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(A);
  const Eigen::Index m = std::min<Eigen::Index>(A.rows(), nx);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  const Eigen::VectorXd qty = qr.householderQ().transpose() * y;
  // the regularisation: a pull towards the prior that bounds what the torques do not see (the
  // standard parameters that only enter regrouped, whose minimisers form an unbounded set in the
  // cone of pseudo-inertias): row i is sqrt(regularization / nx) ||y|| (x_i - prior_i) / typ_i,
  // typ_i the size of such a parameter on that body (mass m, first moment m L, inertia m L^2 with
  // L its centre-of-mass distance or radius of gyration, at least 5 cm), so that a deviation of
  // 100 % of every parameter costs `regularization` times ||y||^2: negligible beside the residual of
  // any real recording, but enough to make the solution unique and the SDP well posed
  Eigen::VectorXd typ = Eigen::VectorXd::Ones(nx);
  double mean_mass = 0;
  for (int b = 0; b < f.bodies; ++b) mean_mass += std::abs(prior[10 * b + 9]) / f.bodies;
  for (int b = 0; b < f.bodies; ++b) {
    const double mass = std::abs(prior[10 * b + 9]) > 1e-3 * mean_mass ? std::abs(prior[10 * b + 9]) : mean_mass;
    const Eigen::Vector3d h = prior.segment<3>(10 * b + 6);
    const double tr = std::abs(prior[10 * b] + prior[10 * b + 3] + prior[10 * b + 5]);
    const double L = std::max({0.05, h.norm() / mass, std::sqrt(tr / (2 * mass))});
    for (int k = 0; k < 6; ++k) typ[10 * b + k] = mass * L * L;
    for (int k = 6; k < 9; ++k) typ[10 * b + k] = mass * L;
    typ[10 * b + 9] = mass;
  }
  for (int i = 10 * f.bodies; i < nx; ++i) {
    const double col = A.col(i).norm();
    // rotor inertias, springs and friction: the prior's size, else what explains 1 % of the torques
    typ[i] = std::abs(prior[i]) > 0 ? std::abs(prior[i]) : (col > 0 ? 0.01 * y.norm() / col : 1.0);
  }
  const double lambda = std::sqrt(o.regularization / nx) * y.norm();
  LmiLeastSquares problem;
  problem.R.resize(m + (o.regularization > 0 ? nx : 0), nx);
  problem.r.resize(problem.R.rows());
  problem.R.topRows(m) = R;
  problem.r.head(m) = qty.head(m);
  if (o.regularization > 0) {
    problem.R.bottomRows(nx) = (lambda * typ.cwiseInverse()).asDiagonal();
    problem.r.tail(nx) = lambda * prior.cwiseQuotient(typ);
  }
  for (int b = 0; b < f.bodies; ++b)
    problem.blocks.push_back(pseudo_inertia(
        10 * b, fmt::format("pseudo-inertia of body '{}' (frame {})", model.bodies[static_cast<size_t>(b)].name,
                            model.bodies[static_cast<size_t>(b)].frame)));
  for (int d = 0; d < f.drives; ++d)
    problem.blocks.push_back(
        at_least(10 * f.bodies + d, 0.0, fmt::format("IA{} >= 0", model.drives[static_cast<size_t>(d)].coord + 1)));
  // springs: a stiffness, its K l0 (l0 >= 0) and a gas spring's force scale cannot be negative
  {
    const std::vector<std::string> names = standard_parameters(model).names;
    for (int k = 0; k < f.springs; ++k)
      problem.blocks.push_back(
          at_least(f.spring_begin() + k, 0.0, names[names.size() - static_cast<size_t>(f.springs - k)] + " >= 0"));
  }
  const int per = p.friction.count();
  for (int k = 0; k < model.n_active; ++k) {
    int c = f.friction_begin() + per * k;
    if (p.friction.viscous) problem.blocks.push_back(at_least(c++, 0.0, fmt::format("FV{} >= 0", k + 1)));
    if (p.friction.coulomb) problem.blocks.push_back(at_least(c++, 0.0, fmt::format("FC{} >= 0", k + 1)));
  }
  for (int b = 0; b < f.bodies; ++b) {
    const Body& body = model.bodies[static_cast<size_t>(b)];
    if (body.mass_bounds) {
      problem.blocks.push_back(at_least(10 * b + 9, (*body.mass_bounds)[0], fmt::format("M{} >= min", body.frame)));
      problem.blocks.push_back(at_most(10 * b + 9, (*body.mass_bounds)[1], fmt::format("M{} <= max", body.frame)));
    }
    for (int axis = 0; axis < 3; ++axis) {
      const auto& box = body.com_bounds[static_cast<size_t>(axis)];
      if (!box) continue;
      // lo M <= MS_axis <= hi M (M > 0 by the pseudo-inertia): linear in the parameters
      for (int side = 0; side < 2; ++side) {
        LmiBlock bl;
        bl.size = 1;
        bl.name = fmt::format("centre of mass of body '{}' within its box", body.name);
        bl.constant = Eigen::MatrixXd::Zero(1, 1);
        const double sgn = side == 0 ? 1.0 : -1.0, bound = (*box)[static_cast<size_t>(side)];
        bl.terms.emplace_back(10 * b + 6 + axis, Eigen::MatrixXd::Constant(1, 1, sgn));
        bl.terms.emplace_back(10 * b + 9, Eigen::MatrixXd::Constant(1, 1, -sgn * bound));
        problem.blocks.push_back(bl);
      }
    }
  }
  problem.start = prior;
  SdpOptions so;
  const SdpResult sol = solve_lmi_least_squares(problem, so);
  if (o.cross_check_dsdp) {
    SdpOptions sd;
    sd.solver = SdpSolver::DSDP;
    const SdpResult other = solve_lmi_least_squares(problem, sd);
    res.dsdp_difference = (other.x - sol.x).cwiseQuotient(prior.cwiseAbs().cwiseMax(1e-6)).cwiseAbs().maxCoeff();
  }
  res.solver_status = sol.status;
  if (!sol.converged)
    res.warnings.push_back(fmt::format("the consistent estimate is not certified optimal: {}", sol.status));
  // the solver's point is feasible to its tolerance (eigenvalues down to about -1e-5 of a body's
  // mass on an active constraint): each pseudo-inertia is moved to the nearest positive
  // semidefinite matrix (negative eigenvalues clipped to 0), so that every body is physical
  Eigen::VectorXd x = sol.x;
  for (int b = 0; b < f.bodies; ++b) {
    std::array<double, 10> v{};
    for (size_t k = 0; k < 10; ++k) v[k] = x[10 * b + static_cast<Eigen::Index>(k)];
    if (pseudo_inertia_min_eigenvalue(v) >= 0) continue;
    const std::array<double, 10> c = nearest_physical(v);
    for (size_t k = 0; k < 10; ++k) x[10 * b + static_cast<Eigen::Index>(k)] = c[k];
  }
  res.bodies.clear();
  for (int b = 0; b < f.bodies; ++b) {
    IdentifiedBody ib;
    ib.frame = model.bodies[static_cast<size_t>(b)].frame;
    ib.name = model.bodies[static_cast<size_t>(b)].name;
    for (size_t k = 0; k < 10; ++k) ib.standard[k] = x[10 * b + static_cast<Eigen::Index>(k)];
    ib.min_eigenvalue = pseudo_inertia_min_eigenvalue(ib.standard);
    res.bodies.push_back(ib);
  }
  res.rotor_inertias.clear();
  for (int d = 0; d < f.drives; ++d) res.rotor_inertias.push_back(x[10 * f.bodies + d]);
  // the base parameters these standard parameters imply (the regrouping), then the friction
  Eigen::VectorXd Xfull = Eigen::VectorXd::Zero(standard_parameter_count(model));
  Xfull.head(10 * f.bodies) = x.head(10 * f.bodies);
  for (int d = 0; d < f.drives; ++d) {
    const int k = model.drives[static_cast<size_t>(d)].coord;
    Xfull[10 * f.bodies + 3 * d] = x[10 * f.bodies + d];
    int c = f.friction_begin() + per * k;
    if (p.friction.viscous) Xfull[10 * f.bodies + 3 * d + 1] = x[c++];
    if (p.friction.coulomb) Xfull[10 * f.bodies + 3 * d + 2] = x[c];
  }
  Xfull.tail(f.springs) = x.segment(f.spring_begin(), f.springs);
  res.springs.assign(x.data() + f.spring_begin(), x.data() + f.friction_begin());
  const Eigen::VectorXd xb = base_coefficients(model, base) * Xfull;
  Eigen::VectorXd theta(p.size());
  for (size_t i = 0; i < p.base.size(); ++i) theta[static_cast<Eigen::Index>(i)] = xb[p.base[i]];
  theta.tail(p.size() - p.friction_begin) = x.tail(f.friction);
  return theta;
}

}  // namespace

IdentificationResult identify(const Model& model, const BaseParameterSet& base, const Recording& r,
                              const IdentificationOptions& o) {
  IdentificationResult res;
  res.method = o.method;
  res.parameters = identified_parameters(model, base, o.friction);
  const IdentifiedParameters& p = res.parameters;
  const int n1 = model.n_active, b = p.size();
  PreprocessOptions po = o.preprocess;
  po.standard_form = o.method == EstimationMethod::Consistent;
  res.preprocess = po;
  res.data = preprocess(model, p, r, po);
  const Eigen::MatrixXd& Phi = res.data.Phi;
  const Eigen::VectorXd y = stacked_torques(res.data.tau);
  const Eigen::Index samples = res.data.tau.rows();
  res.samples_used = static_cast<int>(samples);
  // at least 5 equations per parameter: fewer leave the residual variance, and with it every
  // %sigma and the WLS weights, to chance
  if (samples * n1 < 5 * b)
    throw InputError(fmt::format("error: {}: {} samples after preprocessing ({} equations) for {} parameters; at least "
                                 "{} samples (5 equations per parameter) are needed: record longer or at a higher "
                                 "rate, or identify fewer friction terms",
                                 r.file, samples, samples * n1, b, (5 * b + n1 - 1) / n1));
  // OLS, then the per-joint weights (WLS)
  int rank = 0;
  Eigen::VectorXd theta = least_squares(Phi, y, &rank);
  res.weights.assign(static_cast<size_t>(n1), 1.0);
  if (o.method != EstimationMethod::OLS) {
    const Eigen::VectorXd rho = y - Phi * theta;
    for (int j = 0; j < n1; ++j) {
      int acting = 0;
      for (int c = 0; c < b; ++c) {
        double col = 0;
        for (Eigen::Index k = 0; k < samples; ++k) col = std::max(col, std::abs(Phi(k * n1 + j, c)));
        acting += col > 0 ? 1 : 0;
      }
      double ss = 0;
      for (Eigen::Index k = 0; k < samples; ++k) ss += rho[k * n1 + j] * rho[k * n1 + j];
      const double dof = std::max<double>(1.0, static_cast<double>(samples - acting));
      const double sigma = std::sqrt(ss / dof);
      res.weights[static_cast<size_t>(j)] = sigma > 0 ? 1 / sigma : 1.0;
    }
  }
  Eigen::VectorXd w(samples * n1);
  for (Eigen::Index i = 0; i < w.size(); ++i) w[i] = res.weights[static_cast<size_t>(i % n1)];
  const Eigen::MatrixXd Pw = w.asDiagonal() * Phi;
  const Eigen::VectorXd yw = w.cwiseProduct(y);
  if (o.method != EstimationMethod::OLS) theta = least_squares(Pw, yw, &rank);
  // statistics of the least-squares estimate
  const Eigen::VectorXd scale = column_scales(Pw);
  const Eigen::MatrixXd Ps = Pw * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ps, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  res.condition = sv[sv.size() - 1] > 0 ? sv[0] / sv[sv.size() - 1] : std::numeric_limits<double>::infinity();
  const Eigen::VectorXd rho_w = yw - Pw * theta;
  // the residual variance per row, times the correlation of the filtered residuals: the decimated
  // rows are not independent when the decimated rate exceeds twice the noise bandwidth
  res.correlation_factor = std::max(1.0, res.data.decimated_hz / (2 * res.data.noise_bandwidth_hz));
  const double sigma2 =
      res.correlation_factor * rho_w.squaredNorm() / std::max<double>(1.0, static_cast<double>(Pw.rows() - b));
  res.std_rel.resize(b);
  for (int c = 0; c < b; ++c) {
    double var = 0;  // C = sigma^2 (Ps^T Ps)^-1, unscaled: C_cc / scale_c^2
    for (Eigen::Index k = 0; k < sv.size(); ++k) {
      if (sv[k] > 1e-12 * sv[0]) var += std::pow(svd.matrixV()(c, k) / sv[k], 2);
      else if (std::abs(svd.matrixV()(c, k)) > 1e-8)  // the parameter moves along a null direction
        var = std::numeric_limits<double>::infinity();
    }
    const double sd = std::sqrt(sigma2 * var) / scale[c];
    res.std_rel[c] = theta[c] != 0 ? 100 * sd / std::abs(theta[c]) : std::numeric_limits<double>::infinity();
  }
  if (rank < b) {
    std::string names;
    for (int c = 0; c < b; ++c)
      if (!std::isfinite(res.std_rel[c])) names += (names.empty() ? "" : ", ") + p.names[static_cast<size_t>(c)];
    res.warnings.push_back(fmt::format("the motion leaves {} of {} parameters unidentifiable (regressor rank {}){}: "
                                       "excite more (loopdyn excite) or identify fewer friction terms",
                                       b - rank, b, rank, names.empty() ? "" : "; concerned: " + names));
  }
  // physically consistent standard parameters: the same weighted objective under LMIs
  if (o.method == EstimationMethod::Consistent) {
    const double wls_cost = (yw - Pw * theta).norm();
    theta = consistent_estimate(model, base, p, res, w.asDiagonal() * res.data.Phi_standard, yw, o);
    res.cost_increase = wls_cost > 0 ? (yw - Pw * theta).norm() / wls_cost - 1 : 0;
  }
  res.theta = theta;
  res.residual_rms = joint_rms(y - Phi * res.theta, n1);
  res.torque_rms = joint_rms(y, n1);
  for (int c = 0; c < b; ++c)
    if (std::isfinite(res.std_rel[c]) && res.std_rel[c] > 20)
      res.warnings.push_back(fmt::format("{} is badly identified (relative standard deviation {:.3g} %)",
                                         p.names[static_cast<size_t>(c)], res.std_rel[c]));
  return res;
}

Validation validate(const Model& model, const IdentificationResult& id, const Recording& r, double cutoff_hz) {
  PreprocessOptions o = id.preprocess;
  o.standard_form = false;
  o.cutoff_hz = cutoff_hz;
  Validation v;
  v.data = preprocess(model, id.parameters, r, o);
  const int n1 = model.n_active;
  const Eigen::VectorXd pred = v.data.Phi * id.theta;
  const Eigen::VectorXd meas = stacked_torques(v.data.tau);
  const Eigen::VectorXd e = pred - meas;
  v.rms = joint_rms(e, n1);
  const std::vector<double> m = joint_rms(meas, n1);
  v.max.assign(static_cast<size_t>(n1), 0.0);
  for (Eigen::Index i = 0; i < e.size(); ++i)
    v.max[static_cast<size_t>(i % n1)] = std::max(v.max[static_cast<size_t>(i % n1)], std::abs(e[i]));
  v.rms_relative.resize(static_cast<size_t>(n1));
  for (size_t j = 0; j < v.rms.size(); ++j) v.rms_relative[j] = m[j] > 0 ? v.rms[j] / m[j] : 0;
  v.predicted.resize(v.data.tau.rows(), n1);
  for (Eigen::Index k = 0; k < v.predicted.rows(); ++k) v.predicted.row(k) = pred.segment(k * n1, n1).transpose();
  return v;
}

}  // namespace loopdyn
