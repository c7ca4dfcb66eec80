#include "loopdyn/identification/excitation.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <type_traits>

#include <fmt/format.h>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn {

const char* criterion_name(ExcitationCriterion c) { return c == ExcitationCriterion::DOptimal ? "d" : "condition"; }

long excitation_grid(int harmonics) { return std::max(1024L, 64L * static_cast<long>(std::max(harmonics, 1))); }

namespace {

using study::FourierSeries;

/// The options resolved: period, output grid, the internal grid of the bounds, per-coordinate bounds.
struct Resolved {
  double period = 0, dt = 0;
  long steps = 0;  ///< output samples 0 ... steps
  long grid = 0;   ///< intervals of the internal grid on which the bounds are checked (excitation_grid)
  int n = 0, H = 0;
  std::vector<double> lo, hi, margin, vmax, amax;
};

[[noreturn]] void bad(const std::string& what) { throw InputError("error: excitation: " + what); }

std::vector<double> per_coordinate(const std::vector<double>& v, double fallback, int n, const char* what) {
  if (v.empty()) return std::vector<double>(static_cast<size_t>(n), fallback);
  if (v.size() != 1 && v.size() != static_cast<size_t>(n))
    bad(fmt::format("{} has {} values; give one for all or one per active coordinate ({})", what, v.size(), n));
  for (double x : v)
    if (!(x > 0) || !std::isfinite(x)) bad(fmt::format("{} must be positive, got {}", what, x));
  return v.size() == 1 ? std::vector<double>(static_cast<size_t>(n), v[0]) : v;
}

Resolved resolve(const Model& model, const ExcitationOptions& o) {
  Resolved r;
  r.n = model.n_active;
  if (r.n < 1) bad("the model has no active coordinates");
  if (o.base_frequency != 0) {
    if (!(o.base_frequency > 0) || !std::isfinite(o.base_frequency))
      bad(fmt::format("base_frequency must be positive, got {}", o.base_frequency));
    r.period = 1 / o.base_frequency;
  } else {
    if (!(o.duration > 0) || !std::isfinite(o.duration))
      bad(fmt::format("duration must be positive, got {}", o.duration));
    r.period = o.duration;
  }
  if (o.harmonics < 2)
    bad(fmt::format("harmonics must be at least 2 (rest at start and end fixes the first), got {}", o.harmonics));
  r.H = o.harmonics;
  if (r.period > kMaxExcitationPeriod)
    bad(fmt::format("the period {:.6g} s is longer than {:.0f} s (one hour), the longest loopdyn designs; an "
                    "excitation period is typically 10 to 60 s",
                    r.period, kMaxExcitationPeriod));
  if (r.H > kMaxExcitationHarmonics)
    bad(fmt::format("{} harmonics are more than {}, the most loopdyn designs (every harmonic adds 2 free "
                    "coefficients per coordinate to the optimisation); a few harmonics suffice",
                    r.H, kMaxExcitationHarmonics));
  if (!(o.sample_rate > 0) || !std::isfinite(o.sample_rate))
    bad(fmt::format("sample_rate must be positive, got {}", o.sample_rate));
  if (o.sample_rate > kMaxExcitationSampleRate)
    bad(fmt::format("the sample rate {:.6g} Hz is above {:.0e} Hz (1 MHz), the highest loopdyn writes (drive "
                    "controllers sample at 1 to 16 kHz)",
                    o.sample_rate, kMaxExcitationSampleRate));
  const double steps = r.period * o.sample_rate;
  if (steps > static_cast<double>(kMaxExcitationSamples))
    bad(fmt::format("the period {:.6g} s at {:.6g} Hz gives {:.6g} samples, more than {} (e.g. 2 s at 1 MHz, 2000 "
                    "s at 1 kHz; every sample is checked and written); shorten the period or lower the sample rate",
                    r.period, o.sample_rate, steps, kMaxExcitationSamples));
  r.steps = std::lround(steps);
  if (r.steps < 2 || std::abs(steps - static_cast<double>(r.steps)) > 1e-9 * std::max(1.0, steps))
    bad(fmt::format("the period {} s times the sample rate {} Hz must be a whole number of samples (at least 2), "
                    "got {}",
                    r.period, o.sample_rate, steps));
  if (static_cast<double>(r.steps) < 4.0 * r.H)
    bad(fmt::format("the sample rate {} Hz gives {} samples per period, fewer than 4 per period of the highest "
                    "harmonic ({} Hz); raise the sample rate or lower the harmonics",
                    o.sample_rate, r.steps, r.H / r.period));
  r.dt = r.period / static_cast<double>(r.steps);
  r.grid = excitation_grid(r.H);
  if (!(o.margin >= 0 && o.margin < 0.5)) bad(fmt::format("margin must be in [0, 0.5), got {}", o.margin));
  if (!(o.singularity_threshold >= 0 && o.singularity_threshold < 1))
    bad(fmt::format("singularity_threshold must be in [0, 1), got {}", o.singularity_threshold));
  if (o.criterion_samples < 2) bad(fmt::format("criterion_samples must be at least 2, got {}", o.criterion_samples));
  if (o.max_evaluations < 1) bad(fmt::format("max_evaluations must be at least 1, got {}", o.max_evaluations));
  if (o.starts < 1) bad(fmt::format("starts must be at least 1, got {}", o.starts));
  if (!(o.max_seconds >= 0) || !std::isfinite(o.max_seconds))
    bad(fmt::format("max_seconds must be >= 0, got {}", o.max_seconds));
  if (!(o.max_condition >= 1)) bad(fmt::format("max_condition must be at least 1, got {}", o.max_condition));
  r.vmax = per_coordinate(o.velocity_limit, 1.5, r.n, "velocity_limit");
  r.amax = per_coordinate(o.acceleration_limit, 6.0, r.n, "acceleration_limit");
  for (int i = 0; i < r.n; ++i) {
    const auto& lim = model.limits[static_cast<size_t>(i)];
    if (!lim)
      throw InputError(fmt::format("{}: error: coordinate '{}' has no limits; the excitation stays within the "
                                   "limits: add 'limits:' to the description",
                                   model.file, model.coord_name[static_cast<size_t>(i)]));
    r.lo.push_back((*lim)[0]);
    r.hi.push_back((*lim)[1]);
    r.margin.push_back(o.margin * ((*lim)[1] - (*lim)[0]));
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// The free coefficients and their map onto a feasible series.
//
// Per coordinate i, x holds [u_i, c_i2 ... c_iH, d_i2 ... d_iH]: a_il = scale_i c_il,
// b_il = scale_i d_il (l >= 2), a_i1 = -sum a_il, b_i1 = -sum l b_il (rest at t = 0 and T), then
// all of coordinate i's coefficients times k_i = min(1, bounds) so that its position range, peak
// speed and peak acceleration on the grid fit, and q0_i = the middle of the interval left for it
// + u_i times its half-width.

int stride(int H) { return 1 + 2 * (H - 1); }

/// Bounds of the extremes of f over the whole period (every t, not only grid points): the extremes
/// on the internal grid t_j = j h, h = T / r.grid, widened by the Taylor bound of what a smooth
/// periodic function can do between grid points. At an extremum t* of g (g'(t*) = 0) the nearest
/// grid point is within h / 2, so g(t*) - g(t_j) <= h^2 / 8 max|g''|; with the harmonics' amplitudes
/// A_l = sqrt(a_l^2 + b_l^2), max|qdd| <= sum (w l) A_l, max|qddd| <= sum (w l)^2 A_l and
/// max|q''''| <= sum (w l)^3 A_l bound g'' for g = q, qd and qdd. The grid depends on the period and
/// the harmonics only: the optimiser's cost does not grow with the output sample rate, and bounds
/// that hold for every t hold at every output sample.
study::SeriesExtremes continuous_extremes(const FourierSeries& f, const Resolved& r) {
  const double h = r.period / static_cast<double>(r.grid), w = f.omega(), slack = h * h / 8;
  study::SeriesExtremes e = study::series_extremes(f, h, r.grid, 1);
  for (size_t i = 0; i < f.a.size(); ++i) {
    double d2 = 0, d3 = 0, d4 = 0;
    for (size_t l = 0; l < f.a[i].size(); ++l) {
      const double wl = w * static_cast<double>(l + 1), A = std::hypot(f.a[i][l], f.b[i][l]);
      d2 += wl * A;
      d3 += wl * wl * A;
      d4 += wl * wl * wl * A;
    }
    e.q_min[i] -= slack * d2;
    e.q_max[i] += slack * d2;
    e.qd_peak[i] += slack * d3;
    e.qdd_peak[i] += slack * d4;
  }
  return e;
}

class SeriesMap {
 public:
  SeriesMap(const Resolved& r, std::vector<double> scale) : r_(r), scale_(std::move(scale)) {}

  /// The feasible series of x (every bound holds on the grid, rest at 0 and T).
  FourierSeries operator()(const std::vector<double>& x) const {
    const int n = r_.n, H = r_.H, st = stride(H);
    FourierSeries f = raw(x);
    const study::SeriesExtremes e = continuous_extremes(f, r_);
    for (int i = 0; i < n; ++i) {
      const auto iz = static_cast<size_t>(i);
      const double room = r_.hi[iz] - r_.lo[iz] - 2 * r_.margin[iz];
      double k = 1;
      if (e.q_max[iz] > e.q_min[iz]) k = std::min(k, room / (e.q_max[iz] - e.q_min[iz]));
      if (e.qd_peak[iz] > 0) k = std::min(k, r_.vmax[iz] / e.qd_peak[iz]);
      if (e.qdd_peak[iz] > 0) k = std::min(k, r_.amax[iz] / e.qdd_peak[iz]);
      k *= 1 - 1e-12;  // rounding of the products
      for (int l = 1; l < H; ++l) {
        f.a[iz][static_cast<size_t>(l)] *= k;
        f.b[iz][static_cast<size_t>(l)] *= k;
      }
      rest_at_ends(f, i);
      // q0 in [lo + m - k p_min, hi - m - k p_max] (p: the series without q0)
      const double lower = r_.lo[iz] + r_.margin[iz] - k * e.q_min[iz];
      const double upper = r_.hi[iz] - r_.margin[iz] - k * e.q_max[iz];
      const double u = std::clamp(x[static_cast<size_t>(st * i)], -1.0, 1.0);
      f.q0[iz] = 0.5 * (lower + upper) + u * 0.5 * std::max(0.0, upper - lower) * (1 - 1e-12);
    }
    return f;
  }

  /// The series of x before the bounds (q0 = 0, rest at the ends).
  FourierSeries raw(const std::vector<double>& x) const {
    const int n = r_.n, H = r_.H, st = stride(H);
    FourierSeries f;
    f.period = r_.period;
    f.q0.assign(static_cast<size_t>(n), 0.0);
    f.a.assign(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(H), 0.0));
    f.b = f.a;
    for (int i = 0; i < n; ++i) {
      const auto iz = static_cast<size_t>(i);
      for (int l = 1; l < H; ++l) {
        f.a[iz][static_cast<size_t>(l)] = scale_[iz] * x[static_cast<size_t>(st * i + l)];
        f.b[iz][static_cast<size_t>(l)] = scale_[iz] * x[static_cast<size_t>(st * i + (H - 1) + l)];
      }
      rest_at_ends(f, i);
    }
    return f;
  }

  /// a_i1 = -sum_{l>=2} a_il (qd_i(0) = 0), b_i1 = -sum_{l>=2} l b_il (qdd_i(0) = 0).
  static void rest_at_ends(FourierSeries& f, int i) {
    const auto iz = static_cast<size_t>(i);
    double sa = 0, sb = 0;
    for (size_t l = 1; l < f.a[iz].size(); ++l) {
      sa += f.a[iz][l];
      sb += static_cast<double>(l + 1) * f.b[iz][l];
    }
    f.a[iz][0] = -sa;
    f.b[iz][0] = -sb;
  }

 private:
  const Resolved& r_;
  std::vector<double> scale_;
};

// ---------------------------------------------------------------------------------------------
// The criterion

/// The information matrix G = Phi^T Phi of Phi stacked at the criterion samples (accumulated
/// sample by sample, so Phi itself is not kept unless asked for), and the smallest singularity
/// measure there; or where the first sample failed.
struct Stacked {
  Eigen::MatrixXd G;    ///< p x p (lower triangle)
  Eigen::MatrixXd Phi;  ///< rows x p, when asked for
  int rows = 0;
  double singularity = 1;
  int failed = -1;  ///< the first sample where a loop did not close or s fell below `stop_below` (-1: none)
};

Stacked stack(const Model& model, const IdentifiedParameters& p, const FourierSeries& f, int M, KinematicsMethod method,
              double stop_below, bool keep_phi) {
  const int n1 = model.n_active;
  Stacked s;
  s.rows = n1 * M;
  s.G = Eigen::MatrixXd::Zero(p.size(), p.size());
  if (keep_phi) s.Phi.resize(s.rows, p.size());
  std::vector<double> q1(static_cast<size_t>(n1)), qd1(q1), qdd1(q1), previous;
  for (int j = 0; j < M; ++j) {
    const double t = f.period * static_cast<double>(j) / static_cast<double>(M);
    study::fourier_series_at(f, t, q1.data(), qd1.data(), qdd1.data());
    try {
      const ClosedState cs = closed_state(model, q1, qd1, qdd1, method, previous);
      s.singularity = std::min(s.singularity, singularity_measure(model, cs.q));
      if (s.singularity < stop_below) {
        s.failed = j;
        return s;
      }
      const Eigen::MatrixXd Phi_j = identification_regressor(model, p, cs, qd1, qdd1);
      s.G.selfadjointView<Eigen::Lower>().rankUpdate(Phi_j.transpose());
      if (keep_phi) s.Phi.middleRows(static_cast<Eigen::Index>(j) * n1, n1) = Phi_j;
      if (method == KinematicsMethod::IC) previous = cs.q;
    } catch (const NumericalError&) {
      s.failed = j;
      return s;
    }
  }
  return s;
}

/// cond and log det from the singular values sigma of the column-scaled Phi and the log column
/// norms: log det(Phi^T Phi / rows) = sum log sigma_k^2 + 2 sum log |col_k| - p log rows.
ExcitationQuality figures(const Eigen::VectorXd& sigma2, double log_norms, int rows, Eigen::Index cols) {
  ExcitationQuality q;
  const double inf = std::numeric_limits<double>::infinity();
  const double smax = sigma2.size() ? sigma2.maxCoeff() : 0.0, smin = sigma2.size() ? sigma2.minCoeff() : 0.0;
  if (cols == 0 || !(smin > 0) || !std::isfinite(log_norms)) {
    q.condition = inf;
    q.log_det = -inf;
    return q;
  }
  q.condition = std::sqrt(smax / smin);
  double ld = 0;
  for (Eigen::Index k = 0; k < sigma2.size(); ++k) ld += std::log(sigma2(k));
  q.log_det = ld + 2 * log_norms - static_cast<double>(cols) * std::log(static_cast<double>(rows));
  return q;
}

/// The optimiser's figures: from the eigenvalues of the scaled information matrix D G D
/// (D = diag(1 / |col_k|)), which carry the squared singular values of the scaled Phi (relative
/// error about 1e-16 cond^2: enough to rank candidates; the reported figures use the SVD).
ExcitationQuality quality_from_information(const Stacked& s) {
  const Eigen::Index p = s.G.rows();
  Eigen::VectorXd d(p);
  double log_norms = 0;
  for (Eigen::Index k = 0; k < p; ++k) {
    const double nrm = std::sqrt(s.G(k, k));
    d(k) = nrm > 0 ? 1 / nrm : 0.0;
    log_norms += std::log(nrm);
  }
  const Eigen::MatrixXd Gs = d.asDiagonal() * Eigen::MatrixXd(s.G.selfadjointView<Eigen::Lower>()) * d.asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Gs, Eigen::EigenvaluesOnly).eigenvalues();
  return figures(ev, log_norms, s.rows, p);
}

/// The reported figures: singular values of the column-scaled Phi (Jacobi SVD).
ExcitationQuality quality_from_regressor(const Eigen::MatrixXd& Phi) {
  Eigen::MatrixXd Ps = Phi;
  double log_norms = 0;
  for (Eigen::Index c = 0; c < Ps.cols(); ++c) {
    const double nrm = Ps.col(c).norm();
    if (nrm > 0) Ps.col(c) /= nrm;
    log_norms += std::log(nrm);
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(Ps).singularValues();
  return figures(sv.cwiseAbs2(), log_norms, static_cast<int>(Phi.rows()), Phi.cols());
}

/// The parameters that dominate the weakest direction of the column-scaled Phi (the right singular
/// vector of its smallest singular value): "FV1 (0.71), FC1 (-0.70)", components of magnitude
/// 0.2 or more, largest first.
std::string weakest_direction(const IdentifiedParameters& p, const Eigen::MatrixXd& Phi) {
  Eigen::MatrixXd Ps = Phi;
  for (Eigen::Index c = 0; c < Ps.cols(); ++c)
    if (const double nrm = Ps.col(c).norm(); nrm > 0) Ps.col(c) /= nrm;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ps, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(svd.matrixV().cols() - 1);
  std::vector<Eigen::Index> order;
  for (Eigen::Index k = 0; k < v.size(); ++k)
    if (std::abs(v[k]) >= 0.2) order.push_back(k);
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return std::abs(v[a]) > std::abs(v[b]); });
  std::string s;
  for (Eigen::Index k : order)
    s += fmt::format("{}{} ({:.2f})", s.empty() ? "" : ", ", p.names[static_cast<size_t>(k)], v[k]);
  return s;
}

KinematicsMethod loop_method(const Model& model) {
  return explicit_form_problem(model).empty() ? KinematicsMethod::TE : KinematicsMethod::IC;
}

/// What the optimiser minimises: -log det or log cond.
double objective(ExcitationCriterion c, const ExcitationQuality& q) {
  return c == ExcitationCriterion::DOptimal ? -q.log_det : std::log(q.condition);
}

struct Problem {
  Problem(const Model& m, const IdentifiedParameters& params, const SeriesMap& f, const ExcitationOptions& opts,
          KinematicsMethod km)
      : model(m), p(params), map(f), o(opts), method(km) {}
  const Model& model;
  const IdentifiedParameters& p;
  const SeriesMap& map;
  const ExcitationOptions& o;
  KinematicsMethod method;
  double worse = 0;  ///< worse than any feasible value: infeasible candidates start here
  int evaluations = 0, infeasible = 0;
  int start = 0;  ///< which start this run is (0-based), for the progress
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
  std::exception_ptr error;  ///< an unexpected exception of value(), rethrown after NLopt returns
  nlopt_opt opt = nullptr;

  double value(const std::vector<double>& x) {
    ++evaluations;
    if (o.progress)
      o.progress((start + std::min(1.0, static_cast<double>(evaluations) / o.max_evaluations)) / (o.starts + 1),
                 fmt::format("optimising, start {} of {}", start + 1, o.starts));
    const FourierSeries f = map(x);
    const int M = o.criterion_samples;
    const Stacked s = stack(model, p, f, M, method, o.singularity_threshold, false);
    double v;
    if (s.failed >= 0) {
      ++infeasible;
      // not closing: the later the first failure the better; too near a singular pose: by how much
      const double thr = std::max(o.singularity_threshold, 1e-300);
      v = s.singularity < o.singularity_threshold
              ? worse + std::min(1.0, (o.singularity_threshold - s.singularity) / thr)
              : worse + 1 + static_cast<double>(M - s.failed) / M;
    } else {
      const ExcitationQuality q = quality_from_information(s);
      v = std::isfinite(q.condition) ? objective(o.criterion, q) : worse - 1;
    }
    if (v < best) {
      best = v;
      best_x = x;
    }
    return v;
  }
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* pr = static_cast<Problem*>(data);
  (void)grad;  // derivative-free
  try {
    return pr->value(std::vector<double>(x, x + n));
  } catch (...) {  // no exception may cross NLopt's C code
    pr->error = std::current_exception();
    nlopt_force_stop(pr->opt);
    return pr->worse;
  }
}

std::string stop_reason(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "converged";
    case NLOPT_STOPVAL_REACHED: return "stop value reached";
    case NLOPT_FTOL_REACHED: return "converged (relative change of the criterion below 1e-10)";
    case NLOPT_XTOL_REACHED: return "converged (relative step below 1e-8)";
    case NLOPT_MAXEVAL_REACHED: return "the evaluation budget was used";
    case NLOPT_MAXTIME_REACHED: return "the time limit was reached";
    case NLOPT_ROUNDOFF_LIMITED: return "stopped by rounding (the best point so far is kept)";
    case NLOPT_FORCED_STOP: return "stopped";
    default: return fmt::format("NLopt failure {}", static_cast<int>(r));
  }
}

/// A start of the optimiser: its map (the coefficients' scales) and its free coefficients.
struct Start {
  SeriesMap map;
  std::vector<double> x;
};

/// The start of a seed: its random coefficients of l >= 2 (random_fourier_series), scaled per
/// coordinate until one of the bounds is reached, q0 in the middle of the room left (u = 0); if a
/// loop does not close or s(q) falls below the threshold at a criterion sample, the same shrunk
/// 2, 4, ... 32 times, then centred at the reference. Nothing when none of them is feasible.
std::optional<Start> feasible_start(const Model& model, const IdentifiedParameters& p, const Resolved& r,
                                    const ExcitationOptions& o, KinematicsMethod method, std::uint64_t seed) {
  const int n = r.n, H = r.H, st = stride(H);
  const FourierSeries drawn = study::random_fourier_series(n, H, r.period, seed);
  std::vector<double> x0(static_cast<size_t>(n * st), 0.0);
  for (int i = 0; i < n; ++i)
    for (int l = 1; l < H; ++l) {
      x0[static_cast<size_t>(st * i + l)] = drawn.a[static_cast<size_t>(i)][static_cast<size_t>(l)];
      x0[static_cast<size_t>(st * i + (H - 1) + l)] = drawn.b[static_cast<size_t>(i)][static_cast<size_t>(l)];
    }
  std::vector<double> scale(static_cast<size_t>(n), 1.0);
  const study::SeriesExtremes e = continuous_extremes(SeriesMap(r, scale).raw(x0), r);
  for (int i = 0; i < n; ++i) {
    const auto iz = static_cast<size_t>(i);
    double k = std::numeric_limits<double>::infinity();
    const double room = r.hi[iz] - r.lo[iz] - 2 * r.margin[iz];
    if (e.q_max[iz] > e.q_min[iz]) k = std::min(k, room / (e.q_max[iz] - e.q_min[iz]));
    if (e.qd_peak[iz] > 0) k = std::min(k, r.vmax[iz] / e.qd_peak[iz]);
    if (e.qdd_peak[iz] > 0) k = std::min(k, r.amax[iz] / e.qdd_peak[iz]);
    scale[iz] = std::isfinite(k) ? k : 1.0;
  }
  for (int centre = 0; centre < 2; ++centre)
    for (int shrink = 0; shrink < 6; ++shrink) {
      std::vector<double> sc = scale;
      for (double& v : sc) v *= std::ldexp(1.0, -shrink);
      Start s{SeriesMap(r, sc), x0};
      if (centre == 1) {  // q0_i (the mean of q_i over the period) at the reference, as far as it fits
        std::vector<double> x1 = x0;
        for (int i = 0; i < n; ++i) x1[static_cast<size_t>(st * i)] = 1;
        const FourierSeries middle = s.map(x0), end = s.map(x1);
        for (int i = 0; i < n; ++i) {
          const auto iz = static_cast<size_t>(i);
          const double half = end.q0[iz] - middle.q0[iz];
          s.x[static_cast<size_t>(st * i)] =
              half > 0 ? std::clamp((model.q_ref[iz] - middle.q0[iz]) / half, -1.0, 1.0) : 0.0;
        }
      }
      if (stack(model, p, s.map(s.x), o.criterion_samples, method, o.singularity_threshold, false).failed < 0) return s;
    }
  return std::nullopt;
}

struct LocalRun {
  std::vector<double> x;  ///< the best point
  double value = 0;       ///< its objective
  int evaluations = 0, infeasible = 0;
  std::string stop;
};

/// One local run of Subplex from a start (objective value `start_value` there).
LocalRun optimise(const Model& model, const IdentifiedParameters& p, const ExcitationOptions& o,
                  KinematicsMethod method, const Start& start, int start_index, double start_value, double seconds) {
  Problem pr(model, p, start.map, o, method);
  pr.start = start_index;
  pr.worse = start_value + 1e3;
  const size_t nx = start.x.size();
  const int st = stride(o.harmonics);
  std::vector<double> lb(nx, -2.0), ub(nx, 2.0), step(nx, 0.25);
  for (size_t i = 0; i < nx; i += static_cast<size_t>(st)) {
    lb[i] = -1;
    ub[i] = 1;
  }
  std::unique_ptr<std::remove_pointer_t<nlopt_opt>, void (*)(nlopt_opt)> opt(
      nlopt_create(NLOPT_LN_SBPLX, static_cast<unsigned>(nx)), nlopt_destroy);
  LOOPDYN_ASSERT(opt != nullptr, "nlopt_create failed");
  pr.opt = opt.get();
  nlopt_set_min_objective(opt.get(), nlopt_objective, &pr);
  nlopt_set_lower_bounds(opt.get(), lb.data());
  nlopt_set_upper_bounds(opt.get(), ub.data());
  nlopt_set_initial_step(opt.get(), step.data());
  nlopt_set_maxeval(opt.get(), o.max_evaluations);
  nlopt_set_xtol_rel(opt.get(), 1e-8);
  if (seconds > 0) nlopt_set_maxtime(opt.get(), seconds);
  std::vector<double> x = start.x;
  double fx = 0;
  const nlopt_result res = nlopt_optimize(opt.get(), x.data(), &fx);
  if (pr.error) std::rethrow_exception(pr.error);
  LocalRun run;
  run.x = pr.best_x.empty() ? start.x : pr.best_x;
  run.value = pr.best;
  run.evaluations = pr.evaluations;
  run.infeasible = pr.infeasible;
  run.stop = stop_reason(res);
  return run;
}

}  // namespace

ExcitationQuality excitation_quality(const Model& model, const IdentifiedParameters& p, const FourierSeries& series,
                                     int criterion_samples) {
  if (criterion_samples < 2)
    throw std::invalid_argument(
        fmt::format("excitation_quality: criterion_samples must be at least 2, got {}", criterion_samples));
  check_size("excitation_quality", "series.q0", series.q0.size(), static_cast<size_t>(model.n_active),
             "active coordinates");
  if (p.size() == 0)
    throw InputError(fmt::format("{}: error: excitation: the parameter set is empty (no base parameters and no "
                                 "friction terms): there is nothing to excite",
                                 model.file.empty() ? model.name : model.file));
  const Stacked s = stack(model, p, series, criterion_samples, loop_method(model), -1, true);
  if (s.failed >= 0)
    throw NumericalError(fmt::format("error: excitation: a loop cannot close at t = {:.6g} s of the trajectory",
                                     series.period * s.failed / criterion_samples));
  ExcitationQuality q = quality_from_regressor(s.Phi);
  q.singularity = s.singularity;
  return q;
}

Excitation design_excitation(const Model& model, const ExcitationOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const Resolved r = resolve(model, o);
  const int n = r.n, H = r.H;
  Excitation ex;
  ex.method = loop_method(model);
  const BaseParameterSet base = symbolic_base_parameters(model, GravityCase::File);
  ex.parameters = identified_parameters(model, base, o.friction);
  ex.criterion_samples = o.criterion_samples;
  ex.rows = n * o.criterion_samples;
  if (ex.rows < ex.parameters.size())
    bad(fmt::format("criterion_samples {} give {} rows of Phi, fewer than the {} parameters", o.criterion_samples,
                    ex.rows, ex.parameters.size()));

  // the starts: start 0 from the seed, the others from seeds drawn from it
  std::mt19937_64 seeds(o.seed);
  const auto deadline = o.max_seconds > 0 ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                     std::chrono::duration<double>(o.max_seconds))
                                          : std::chrono::steady_clock::time_point::max();
  double best = std::numeric_limits<double>::infinity();
  std::vector<std::string> stops;
  for (int k = 0; k < o.starts; ++k) {
    const std::uint64_t seed_k = k == 0 ? o.seed : seeds();
    std::optional<Start> sk = feasible_start(model, ex.parameters, r, o, ex.method, seed_k);
    if (!sk) {
      if (k == 0)
        throw NumericalError(fmt::format(
            "error: excitation: no start trajectory keeps the loops closed and the singularity measure above {} at "
            "every criterion sample, even shrunk 32 times around the middle of the limits or the reference; narrow "
            "the limits or lower the singularity threshold",
            o.singularity_threshold));
      stops.push_back(fmt::format("start {}: no feasible start", k + 1));
      continue;
    }
    const ExcitationQuality q0 = excitation_quality(model, ex.parameters, sk->map(sk->x), o.criterion_samples);
    if (k == 0) {
      ex.start = sk->map(sk->x);
      ex.initial = q0;
    }
    const double remaining = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    if (o.max_seconds > 0 && remaining <= 0) break;
    const LocalRun run = optimise(model, ex.parameters, o, ex.method, *sk, k, objective(o.criterion, q0),
                                  o.max_seconds > 0 ? remaining : 0);
    ex.evaluations += run.evaluations;
    ex.infeasible += run.infeasible;
    stops.push_back(fmt::format("start {}: {} evaluations, {}", k + 1, run.evaluations, run.stop));
    if (run.value < best) {
      best = run.value;
      ex.series = sk->map(run.x);
    }
  }
  ex.optimizer = "NLopt SBPLX";
  ex.stop = stops.empty() ? "" : stops.front();
  for (size_t k = 1; k < stops.size(); ++k) ex.stop += "; " + stops[k];
  ex.optimised = excitation_quality(model, ex.parameters, ex.series, o.criterion_samples);
  if (objective(o.criterion, ex.optimised) > objective(o.criterion, ex.initial)) {
    ex.series = ex.start;
    ex.optimised = ex.initial;
    ex.warnings.push_back("the optimiser found nothing better than the start; the start is returned");
  }
  // a design whose regressor is (nearly) rank deficient identifies nothing in its weakest direction
  {
    const Stacked s = stack(model, ex.parameters, ex.series, o.criterion_samples, ex.method, -1, true);
    ex.weakest = s.failed < 0 ? weakest_direction(ex.parameters, s.Phi) : std::string("(not computed)");
  }
  if (!(ex.optimised.condition <= o.max_condition))
    throw NumericalError(fmt::format(
        "error: excitation: the best trajectory found leaves the parameters practically unidentifiable: the "
        "condition number of the scaled regressor is {:.3g} (start {:.3g}), above max_condition {:.3g}; its weakest "
        "direction combines {}. Widen the position limits or the velocity and acceleration bounds, add harmonics, "
        "or identify fewer friction terms; raise max_condition to keep such a trajectory",
        ex.optimised.condition, ex.initial.condition, o.max_condition, ex.weakest));

  // the output samples, checked: loops closed, clear of singular poses, within the bounds
  ex.trajectory = study::sample_series(ex.series, r.dt, r.steps, "excitation");
  // at rest at t = 0 and t = T (rest_at_ends: qd(0) = sum a_l = 0 and qdd(0) = w sum l b_l = 0
  // exactly, and the series is periodic), but the sums and sin(2 pi) round to ~1e-16: written as
  // such a resting sample would be moving for sign(qd) and the Coulomb friction of `simulate`
  // (a full +-FC at standstill). The exact values: qd = qdd = 0 there, q(T) = q(0).
  if (!ex.trajectory.t.empty()) {
    auto& tr = ex.trajectory;
    for (const size_t k : {size_t{0}, tr.t.size() - 1}) {
      std::fill(tr.qd[k].begin(), tr.qd[k].end(), 0.0);
      std::fill(tr.qdd[k].begin(), tr.qdd[k].end(), 0.0);
    }
    tr.q.back() = tr.q.front();
  }
  ex.singularity_reference = singularity_measure(model, model.q_ref);
  ex.singularity = std::numeric_limits<double>::infinity();
  std::vector<double> previous;
  const std::vector<double> zero(static_cast<size_t>(n), 0.0);
  for (size_t k = 0; k < ex.trajectory.t.size(); ++k) {
    if (o.progress && k % 256 == 0)
      o.progress((o.starts + static_cast<double>(k) / static_cast<double>(ex.trajectory.t.size())) / (o.starts + 1),
                 "checking the samples");
    const auto& q1 = ex.trajectory.q[k];
    ClosedState cs;
    try {
      cs = closed_state(model, q1, ex.trajectory.qd[k], ex.trajectory.qdd[k], ex.method, previous);
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("error: excitation: the designed trajectory leaves the workspace at t = {} s "
                                       "between the criterion samples ({}); raise criterion_samples",
                                       ex.trajectory.t[k], e.what()));
    }
    if (ex.method == KinematicsMethod::IC) previous = cs.q;
    const Eigen::VectorXd h = constraint_residual(model, cs.q);
    if (h.size()) ex.max_residual = std::max(ex.max_residual, h.cwiseAbs().maxCoeff());
    const double s = singularity_measure(model, cs.q);
    if (s < ex.singularity) {
      ex.singularity = s;
      ex.singularity_time = ex.trajectory.t[k];
    }
  }
  if (ex.singularity < o.singularity_threshold)
    ex.warnings.push_back(fmt::format("between the criterion samples the singularity measure falls to {:.4g} at t = "
                                      "{:.6g} s, below the threshold {}; raise criterion_samples",
                                      ex.singularity, ex.singularity_time, o.singularity_threshold));
  for (int i = 0; i < n; ++i) {
    const auto iz = static_cast<size_t>(i);
    LimitApproach a;
    a.lower = r.lo[iz];
    a.upper = r.hi[iz];
    a.margin = r.margin[iz];
    a.velocity_limit = r.vmax[iz];
    a.acceleration_limit = r.amax[iz];
    a.q_min = std::numeric_limits<double>::infinity();
    a.q_max = -a.q_min;
    for (size_t k = 0; k < ex.trajectory.t.size(); ++k) {
      a.q_min = std::min(a.q_min, ex.trajectory.q[k][iz]);
      a.q_max = std::max(a.q_max, ex.trajectory.q[k][iz]);
      a.velocity_peak = std::max(a.velocity_peak, std::abs(ex.trajectory.qd[k][iz]));
      a.acceleration_peak = std::max(a.acceleration_peak, std::abs(ex.trajectory.qdd[k][iz]));
    }
    ex.limits.push_back(a);
  }
  ex.trajectory.description = fmt::format(
      "excitation (Fourier series, Swevers): {} harmonics, period {:.6g} s, seed {}, criterion {}: condition {:.4g} "
      "(start {:.4g}), log det {:.4g} (start {:.4g})",
      H, r.period, o.seed, criterion_name(o.criterion), ex.optimised.condition, ex.initial.condition,
      ex.optimised.log_det, ex.initial.log_det);
  ex.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return ex;
}

// ---------------------------------------------------------------------------------------------

codegen::Program excitation_program(const Model& model, const FourierSeries& series) {
  using codegen::Sym;
  const int n1 = model.n_active;
  check_size("excitation_program", "series.q0", series.q0.size(), static_cast<size_t>(n1), "active coordinates");
  auto g = std::make_shared<codegen::Graph>();
  codegen::GraphScope scope(*g);
  const Sym t = Sym::node(g->add_input_array("t", {0.25 * series.period})[0]);
  std::vector<Sym> q(static_cast<size_t>(n1)), qd(q), qdd(q);
  study::fourier_series_at(series, t, q.data(), qd.data(), qdd.data());
  std::string names;
  for (int i = 0; i < n1; ++i) names += (i ? " " : "") + model.coord_name[static_cast<size_t>(i)];
  codegen::Program p;
  p.function = "excitation";
  p.doc = fmt::format("The exciting trajectory of loopdyn excite: a Fourier series with {} harmonics, period T = {} "
                      "s, at rest at t = 0 and t = T. Periodic: t outside [0, T] wraps (the series continues period "
                      "after period); reset t by T after each period to keep w t accurate.",
                      series.harmonics(), series.period);
  p.inputs = {{"t", 1, 1, "time (s)"}};
  p.outputs = {{"q", n1, 1, "active coordinates " + names + " (rad or m)"},
               {"qd", n1, 1, "their velocities (rad/s or m/s)"},
               {"qdd", n1, 1, "their accelerations (rad/s^2 or m/s^2)"}};
  auto ids = [](const std::vector<Sym>& v) {
    std::vector<int> r;
    for (const Sym& s : v) r.push_back(s.id);
    return r;
  };
  p.output_nodes = {ids(q), ids(qd), ids(qdd)};
  p.graph = g;
  return p;
}

}  // namespace loopdyn
