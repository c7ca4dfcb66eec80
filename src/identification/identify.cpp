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
Eigen::MatrixXd standard_rows(const Model& m, const IdentifiedParameters& p, const Eigen::MatrixXd& Y,
                              std::span<const double> qd1) {
  const StandardForm f = standard_form(m, p);
  Eigen::MatrixXd A(m.n_active, f.size());
  A.leftCols(10 * f.bodies) = Y.leftCols(10 * f.bodies);
  for (int d = 0; d < f.drives; ++d) A.col(10 * f.bodies + d) = Y.col(10 * f.bodies + 3 * d);
  A.middleCols(f.spring_begin(), f.springs) = Y.rightCols(f.springs);  // the springs' columns end Y
  A.rightCols(f.friction) = friction_regressor(m, p.friction, qd1);
  return A;
}

/// Per joint the RMS of a sample-major stacked vector, computed on the values divided by their
/// largest magnitude (no overflow for torques of 1e300, no underflow for 1e-300).
std::vector<double> joint_rms(const Eigen::VectorXd& stacked, int n1) {
  const auto n = static_cast<size_t>(n1);
  std::vector<double> big(n, 0.0), rms(n, 0.0);
  const Eigen::Index samples = stacked.size() / n1;
  for (Eigen::Index i = 0; i < stacked.size(); ++i)
    big[static_cast<size_t>(i % n1)] = std::max(big[static_cast<size_t>(i % n1)], std::abs(stacked[i]));
  for (Eigen::Index i = 0; i < stacked.size(); ++i) {
    const auto j = static_cast<size_t>(i % n1);
    if (big[j] > 0) rms[j] += std::pow(stacked[i] / big[j], 2);
  }
  for (size_t j = 0; j < n; ++j)
    rms[j] = big[j] * std::sqrt(rms[j] / static_cast<double>(std::max<Eigen::Index>(samples, 1)));
  return rms;
}

/// The power of two nearest to the largest |entry| (1 for a zero vector): dividing by it is exact
/// and brings the entries to about 1.
double power_of_two_scale(const Eigen::VectorXd& v) {
  const double big = v.size() ? v.cwiseAbs().maxCoeff() : 0.0;
  return big > 0 && std::isfinite(big) ? std::exp2(std::round(std::log2(big))) : 1.0;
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
/// velocity that still counts as rest): 1.5 quanta when the positions are quantised (the smallest
/// nonzero step between samples), or 4 standard deviations of their noise, whichever is larger; 0
/// for noise-free, unquantised positions. The noise is what the low-pass `smooth` (the same signal
/// filtered at a cutoff well above the motion's content) removed, q - smooth: from its median
/// absolute value (white noise of deviation s leaves s sqrt(1 - `passed`), `passed` the fraction of
/// the noise band below the cutoff); a smooth motion leaves the filter's pass-band error, about
/// 1e-10 of its size (a difference of neighbouring samples would count a fast motion's curvature as
/// noise and blank the Coulomb force around every reversal).
double rest_band(const Eigen::VectorXd& q, const Eigen::VectorXd& smooth, double passed) {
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
  std::vector<double> removed(static_cast<size_t>(q.size()));
  for (Eigen::Index k = 0; k < q.size(); ++k) removed[static_cast<size_t>(k)] = std::abs(q[k] - smooth[k]);
  double noise = 0;
  if (!removed.empty()) {
    std::nth_element(removed.begin(), removed.begin() + static_cast<long>(removed.size() / 2), removed.end());
    noise = 1.4826 * removed[removed.size() / 2] / std::sqrt(std::max(0.1, 1 - passed));
  }
  const double band = std::max(1.5 * quantum, 4 * noise);
  // below 1e-9 of the signal's size: the rounding of exact (simulated) positions, not a sensor's
  return band > 1e-9 * std::max(1.0, q.cwiseAbs().maxCoeff()) ? band : 0.0;
}

/// The rates and filters of `preprocess` (identify.hpp, "Preprocessing").
struct FilterPlan {
  /// decimated rate >= this many times the cutoff (measured on noise-free recordings of the KR 700
  /// PA: 10 leave the anti-aliasing filter's pass band too close to the torques' harmonics, which
  /// biases badly excited parameters by up to 1e-3 relative; 20 by 5e-7)
  static constexpr double kSamplesPerCutoffPeriod = 20;
  /// the positions are filtered at this multiple of the cutoff: their distortion is not undone by
  /// the parallel filter (the regressor is nonlinear in them), so their filter must be transparent
  /// where the torques have content (order 4: |H|^2 = 1 - 1.5e-5 at the cutoff, 1 - 4e-11 at a
  /// fifth of it, where the default cutoff puts the motion's content); the noise it lets through
  /// into the accelerations lies above the cutoff, where the parallel filter removes it
  static constexpr double kPositionFactor = 4;
  /// the torques' anti-aliasing filter before the decimation, at this fraction of the decimated rate
  /// (at least 9 cutoffs: |H|^2 = 1 - 2e-8 at the cutoff; what folds back into the pass band comes
  /// from within a cutoff of the decimated rate, at least 19 cutoffs, attenuated by 2.6e-3 or more;
  /// what folds into the rest of the band the parallel filter removes)
  static constexpr double kAntialiasFraction = 0.45;
  /// derivative stencils span at most 1 / (this many) periods of the position filter's cutoff
  /// (sixth order: relative error (2 pi / 40)^6 / 140 = 1e-7 at that cutoff)
  static constexpr double kStencilsPerPeriod = 40;
  Butterworth positions, antialias, parallel;
  bool antialiased = false;  ///< decimation > 1: the torques are anti-aliased at the full rate
  int decimation = 1;        ///< keep every decimation-th sample
  Eigen::Index spacing = 1;  ///< of the derivative stencils, in samples
  Eigen::Index trim = 0;     ///< samples dropped at each end (the full-rate filters' end effects)
  Eigen::Index padding = 0;  ///< of the full-rate filtfilt
};

/// The samples needed before `lp`'s slowest mode has decayed to 1e-3: ln(1e3) / -ln r.
double memory_samples(const Butterworth& lp) { return std::log(1e3) / -identification::slowest_pole_log_radius(lp); }

/// `x` filtered forward and backward by `lp` with padding min(padding_length, x.size() - 1).
Eigen::VectorXd filtfilt_capped(const Butterworth& lp, const Eigen::VectorXd& x) {
  return filtfilt(lp, x, std::min<Eigen::Index>(identification::padding_length(lp), x.size() - 1));
}

/// The plan for a recording of N samples at fs with cutoff fc (decimation 0: the default).
FilterPlan plan_filters(const Recording& r, Eigen::Index N, double fs, double fc, int order, int decimation) {
  FilterPlan f;
  const double f_pos = std::min(FilterPlan::kPositionFactor * fc, 0.45 * fs);
  f.positions = butterworth_lowpass(order, f_pos, fs);
  // the recording must outlast the filters' memory (checked before anything of the size of that
  // memory is allocated: at a cutoff far below the sample rate it would be huge)
  if (2 * memory_samples(f.positions) >= static_cast<double>(N))
    throw InputError(located_message(
        r.file, {},
        fmt::format(
            "{} samples ({:.4g} s) are too short for the low-pass filter at {:.4g} Hz, which needs about {:.3g} s "
            "at each end to settle: record longer (several periods of the motion) or choose a higher cutoff",
            N, static_cast<double>(N) / fs, fc, memory_samples(f.positions) / fs)));
  f.decimation = decimation > 0
                     ? decimation
                     : std::max(1, static_cast<int>(std::floor(fs / (FilterPlan::kSamplesPerCutoffPeriod * fc))));
  const double fs_dec = fs / f.decimation;
  if (!(fc < 0.4 * fs_dec))
    throw InputError(located_message(r.file, {},
                                     fmt::format("decimating by {} leaves {:.4g} Hz, too low for the cutoff {:.4g} Hz; "
                                                 "decimate less",
                                                 f.decimation, fs_dec, fc)));
  f.antialiased = f.decimation > 1;
  if (f.antialiased) f.antialias = butterworth_lowpass(order, FilterPlan::kAntialiasFraction * fs_dec, fs);
  f.parallel = butterworth_lowpass(order, fc, fs_dec);
  f.spacing =
      std::max<Eigen::Index>(1, static_cast<Eigen::Index>(std::floor(fs / (FilterPlan::kStencilsPerPeriod * f_pos))));
  f.padding = std::min<Eigen::Index>(identification::padding_length(f.positions), N - 1);
  // the ends: where the full-rate filters' start-up (the odd reflection at the ends) still shows in
  // the positions and the anti-aliased torques, to 1e-6 of the reflection's mismatch when that
  // costs at most a tenth of the recording at each end, else to 1e-3 or that tenth, whichever is
  // longer; and the derivative stencils' reach
  const Eigen::Index settle_6 = identification::settling_samples(f.positions, 1e-9);
  const Eigen::Index settle_3 = identification::settling_samples(f.positions, 1e-3);
  f.trim = std::min(settle_6, std::max(settle_3, N / 10)) + 3 * f.spacing;
  return f;
}

/// The noise bandwidth of the chain the torques pass (anti-aliasing at the full rate, decimation,
/// the parallel filter forward and backward): int_0^{fs_dec/2} |H_aa|^4 |H|^4 df, on a grid of the
/// decimated band (which is at most 20 cutoffs wide, so the grid resolves the pass band).
double noise_bandwidth(const FilterPlan& f) {
  const double half = f.parallel.sample_hz / 2;
  const int steps = 8192;
  double b = 0;
  for (int i = 0; i < steps; ++i) {
    const double fr = (i + 0.5) * half / steps;
    double g = std::pow(std::norm(identification::frequency_response(f.parallel, fr)), 2);
    if (f.antialiased) g *= std::pow(std::norm(identification::frequency_response(f.antialias, fr)), 2);
    b += g * half / steps;
  }
  return b;
}

/// Compares a recorded rate with the derivative of what it should be the rate of (both filtered,
/// at the kept samples): a warning when they differ by a factor (units: deg/s for rad/s gives 57.3)
/// or do not match at all.
void check_rate_consistency(const std::string& file, const std::string& recorded, const std::string& of,
                            const Eigen::VectorXd& given, const Eigen::VectorXd& derived,
                            std::vector<std::string>& warnings) {
  const double dd = derived.squaredNorm(), gg = given.squaredNorm();
  if (!(dd > 0) || !(gg > 0)) return;
  const double factor = given.dot(derived) / dd;
  const double mismatch = (given - factor * derived).norm() / std::sqrt(gg);
  if (mismatch > 0.2)
    warnings.push_back(fmt::format("{}: the recorded {} does not match the rate of {} (their difference is {:.3g} % of "
                                   "its RMS): check the column",
                                   file, recorded, of, 100 * (given - derived).norm() / std::sqrt(gg)));
  else if (std::abs(factor - 1) > 0.05)
    warnings.push_back(fmt::format(
        "{}: the recorded {} is {:.4g} times the rate of {}{}: check its unit (loopdyn expects rad/s, m/s and rad/s^2, "
        "m/s^2); the identification uses the recorded values",
        file, recorded, factor, of,
        std::abs(factor - 180 / M_PI) < 0.05 * 180 / M_PI ? " (degrees instead of radians?)" : ""));
}

/// What a recording's positions say about their unit: for each active coordinate with limits
/// whose recorded values leave them by more than 5 % of their range, a sentence naming it, how far,
/// and, when the values in degrees would lie within the limits, that they look like degrees (empty
/// when every coordinate stays within its limits). `degrees` is set when every coordinate that
/// leaves its limits looks like degrees.
std::string limit_clue(const Model& model, const Recording& r, bool& all_degrees) {
  std::string clue;
  all_degrees = true;
  for (int j = 0; j < model.n_active; ++j) {
    const auto& lim = model.limits[static_cast<size_t>(j)];
    if (!lim || r.q.rows() == 0) continue;
    const double lo = (*lim)[0], hi = (*lim)[1], range = hi - lo, margin = 0.05 * range;
    const double qmin = r.q.col(j).minCoeff(), qmax = r.q.col(j).maxCoeff();
    if (qmin >= lo - margin && qmax <= hi + margin) continue;
    const std::string& var = model.coord_name[static_cast<size_t>(j)];
    const double in_rad = M_PI / 180;
    const bool degrees = model.is_revolute(j) && qmin * in_rad >= lo - margin && qmax * in_rad <= hi + margin;
    all_degrees = all_degrees && degrees;
    clue += fmt::format("{}{} ranges over [{:.6g}, {:.6g}], far outside its limits [{:.6g}, {:.6g}]{}",
                        clue.empty() ? "" : "; ", var, qmin, qmax, lo, hi,
                        degrees ? " (times pi/180 they lie within the limits)" : "");
  }
  return clue;
}

}  // namespace

Preprocessed preprocess(const Model& model, const IdentifiedParameters& p, const Recording& r,
                        const PreprocessOptions& o, const Payload* load) {
  // the known load as a standard-parameter vector: its 10 values on the body of its frame
  Eigen::VectorXd load_x;
  if (load) {
    load_x = Eigen::VectorXd::Zero(standard_parameter_count(model));
    size_t b = 0;
    while (b < model.bodies.size() && model.bodies[b].frame != load->frame) ++b;
    if (b == model.bodies.size())
      throw InputError(
          located_message(r.file, {},
                          fmt::format("the load '{}' sits on frame {}, which carries no body in the description; "
                                      "give that frame a body (zero parameters will do) or the load another frame",
                                      load->name, load->frame)));
    for (int k = 0; k < 10; ++k) load_x[static_cast<Eigen::Index>(10 * b + k)] = load->standard[static_cast<size_t>(k)];
  }
  const int n1 = model.n_active;
  check_size("preprocess", "the recording's columns", static_cast<size_t>(r.q.cols()), static_cast<size_t>(n1),
             "active coordinates");
  const Eigen::Index N = r.t.size();
  const double dt = r.sample_period(), fs = 1 / dt;
  Preprocessed d;
  d.sample_hz = fs;
  const Eigen::Index minimum = std::max<Eigen::Index>(16, 3 * (o.order + 1) + 1);
  if (N < minimum)
    throw InputError(
        located_message(r.file, {},
                        fmt::format("{} samples are too few to filter and differentiate (at least {}, and in "
                                    "practice several periods of the motion); record longer",
                                    N, minimum)));
  if (o.cutoff_hz > 0) {
    d.cutoff_hz = o.cutoff_hz;
  } else {
    try {
      d.cutoff_hz = identification::default_cutoff(r.q, fs);
    } catch (const NumericalError&) {
      throw InputError(
          located_message(r.file, {},
                          fmt::format("no position moves above its noise floor ({} samples, {:.4g} s): the "
                                      "robot stood still, there is nothing to identify; record a motion (e.g. an "
                                      "excitation) or give the cutoff explicitly",
                                      N, static_cast<double>(N) * dt)));
    }
  }
  if (!(d.cutoff_hz < 0.4 * fs))
    throw InputError(
        located_message(r.file, {},
                        fmt::format("the cutoff {:.4g} Hz is not below 0.4 times the sample rate {:.4g} Hz; "
                                    "choose a lower cutoff",
                                    d.cutoff_hz, fs)));
  const FilterPlan plan = plan_filters(r, N, fs, d.cutoff_hz, o.order, o.decimation);
  bool degrees = false;
  const std::string clue = limit_clue(model, r, degrees);
  if (!clue.empty() && degrees)
    throw InputError(
        located_message(r.file, {}, fmt::format("the positions look like degrees: {}; convert them to radians", clue)));
  if (!clue.empty()) d.warnings.push_back(fmt::format("{}: {}", r.file, clue));
  d.decimation = plan.decimation;
  d.decimated_hz = fs / plan.decimation;
  d.position_cutoff_hz = plan.positions.cutoff_hz;
  d.antialias_hz = plan.antialiased ? plan.antialias.cutoff_hz : 0;
  d.derivative_spacing = static_cast<int>(plan.spacing);
  d.noise_bandwidth_hz = noise_bandwidth(plan);
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k = plan.trim; k < N - plan.trim; k += plan.decimation) kept.push_back(k);
  if (static_cast<Eigen::Index>(kept.size()) * n1 < p.size())
    throw InputError(
        located_message(r.file, {},
                        fmt::format("{} samples ({:.4g} s) leave {} after the filter's transients ({:.3g} s at "
                                    "each end) and the decimation by {}: fewer equations than the {} parameters; "
                                    "record longer",
                                    N, static_cast<double>(N) * dt, kept.size(), static_cast<double>(plan.trim) * dt,
                                    plan.decimation, p.size())));
  const auto M = static_cast<Eigen::Index>(kept.size());

  // 1. positions filtered at the full rate, their rates by the stencils at the kept samples (given
  // rates filtered the same way instead, and checked against the positions)
  Eigen::MatrixXd q(M, n1), qd(M, n1), qdd(M, n1);
  // the filtered positions and recorded velocities at the full rate, for the Coulomb columns
  Eigen::MatrixXd smooth_q(N, n1), smooth_qd = Eigen::MatrixXd::Zero(N, n1);
  for (int j = 0; j < n1; ++j) {
    const auto jj = static_cast<size_t>(j);
    const Eigen::VectorXd qf = filtfilt(plan.positions, Eigen::VectorXd(r.q.col(j)), plan.padding);
    Eigen::VectorXd qdf, qddf;
    if (r.has_qd[jj]) qdf = filtfilt(plan.positions, Eigen::VectorXd(r.qd.col(j)), plan.padding);
    smooth_q.col(j) = qf;
    if (r.has_qd[jj]) smooth_qd.col(j) = qdf;
    if (r.has_qdd[jj]) qddf = filtfilt(plan.positions, Eigen::VectorXd(r.qdd.col(j)), plan.padding);
    Eigen::VectorXd qd_of_q(M), qdd_of_qd(M);
    for (Eigen::Index i = 0; i < M; ++i) {
      const Eigen::Index k = kept[static_cast<size_t>(i)];
      q(i, j) = qf[k];
      qd_of_q[i] = identification::derivative_at(qf, k, plan.spacing, dt);
      qd(i, j) = r.has_qd[jj] ? qdf[k] : qd_of_q[i];
      qdd_of_qd[i] = r.has_qd[jj] ? identification::derivative_at(qdf, k, plan.spacing, dt)
                                  : identification::second_derivative_at(qf, k, plan.spacing, dt);
      qdd(i, j) = r.has_qdd[jj] ? qddf[k] : qdd_of_qd[i];
    }
    const std::string& var = model.coord_name[jj];
    if (r.has_qd[jj]) check_rate_consistency(r.file, "qd_" + var, var, qd.col(j), qd_of_q, d.warnings);
    if (r.has_qdd[jj])
      check_rate_consistency(r.file, "qdd_" + var, (r.has_qd[jj] ? "qd_" : "") + var, qdd.col(j), qdd_of_qd,
                             d.warnings);
  }
  // 2. what the torques explain that is not smooth, the Coulomb columns sign(qd_k): at the full
  // rate, through the torques' own chain. sign(qd) from the raw positions, 0 where the joint is at
  // rest: the Coulomb force of a standing joint is not +-FC, and the filtered velocity rings
  // (overshoots of either sign) around every start and stop, where its sign would switch the whole
  // Coulomb force. The direction is the sign of q(k+1) - q(k-1), else of q(k+2) - q(k-2), where that
  // change exceeds the raw signal's noise or quantum (rest_band); else the joint is at rest. With
  // recorded velocities: their sign where |qd| exceeds their noise.
  const auto torque_chain = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd y = plan.antialiased ? Eigen::VectorXd(filtfilt(plan.antialias, x, plan.padding)) : x;
    Eigen::VectorXd out(M);
    for (Eigen::Index i = 0; i < M; ++i) out[i] = y[kept[static_cast<size_t>(i)]];
    return out;
  };
  Eigen::MatrixXd tau(M, n1), coulomb(M, n1);
  for (int j = 0; j < n1; ++j) tau.col(j) = torque_chain(Eigen::VectorXd(r.tau.col(j)));
  d.motion.resize(M, n1);
  {
    // the half-windows: 1, 2, 4, ... up to half a cutoff period (the time resolution the filter
    // leaves to the torques), so that a slow start still shows beyond a quantum; only 1 for exact
    // positions (band 0), which show every start at once
    Eigen::Index half_period = 1;
    while (2 * half_period <= static_cast<Eigen::Index>(fs / (2 * d.cutoff_hz))) half_period *= 2;
    Eigen::VectorXd sign(N);
    for (int j = 0; j < n1; ++j) {
      // along the friction's direction: a coupled drive's Coulomb force switches with the sign of
      // the sum of the joint speeds it turns with (friction_direction)
      const Eigen::VectorXd dir = friction_direction(model, j);
      bool given = true;
      for (int a = 0; a < n1; ++a) given = given && (dir[a] == 0 || r.has_qd[static_cast<size_t>(a)]);
      const Eigen::VectorXd raw = given ? Eigen::VectorXd(r.qd * dir) : Eigen::VectorXd(r.q * dir);
      const double band = rest_band(raw, given ? smooth_qd * dir : smooth_q * dir, 2 * plan.positions.cutoff_hz / fs);
      d.rest_band.push_back(band);
      const auto sgn = [&](double change) { return change > band ? 1.0 : (change < -band ? -1.0 : 0.0); };
      const Eigen::Index window = band > 0 ? half_period : 1;
      // the slowest motion that still shows: the band over the widest window (2 window samples)
      d.rest_speed.push_back(given ? band : band / (2 * static_cast<double>(window) * dt));
      for (Eigen::Index k = 0; k < N; ++k) {
        if (given) {
          sign[k] = sgn(raw[k]);
          continue;
        }
        if (band == 0 && k >= 3 && k + 3 < N) {
          // exact positions: the direction of the sixth-order derivative, which agrees with the true
          // velocity's sign except within (w dt)^6 / 140 of a reversal (the central difference
          // disagrees within (w dt)^2 / 6: one sample of +-2 FC in the torques per reversal)
          sign[k] = sgn(identification::derivative_at(raw, k, 1, dt));
          continue;
        }
        double v = 0;
        for (Eigen::Index w = 1; w <= window && v == 0; w *= 2)
          v = sgn(raw[std::min(N - 1, k + w)] - raw[std::max<Eigen::Index>(0, k - w)]);
        sign[k] = v;
      }
      // the statistics' mask: at rest, or within a cutoff period of rest (the filtered torque there
      // still carries the static friction of the rest next to it: with half a period, a stiction
      // step of 0.7 FC still doubled the moving RMS error of a wrist axis, with one 1.15 times)
      std::vector<Eigen::Index> rests(static_cast<size_t>(N) + 1, 0);  // prefix counts of rest samples
      for (Eigen::Index k = 0; k < N; ++k)
        rests[static_cast<size_t>(k) + 1] = rests[static_cast<size_t>(k)] + (sign[k] == 0);
      const auto guard = static_cast<Eigen::Index>(std::ceil(fs / d.cutoff_hz));
      for (Eigen::Index i = 0; i < M; ++i) {
        const Eigen::Index k = kept[static_cast<size_t>(i)];
        const auto lo = static_cast<size_t>(std::max<Eigen::Index>(0, k - guard));
        const auto hi = static_cast<size_t>(std::min(N, k + guard + 1));
        d.motion(i, j) = rests[hi] > rests[lo] ? 0.0 : sign[k];
      }
      if (p.friction.coulomb) coulomb.col(j) = torque_chain(sign);
    }
  }
  const int per = p.friction.count(), coulomb_at = p.friction.viscous ? 1 : 0;
  // 3. the loops at every kept sample, the regressor
  const KinematicsMethod method = default_method(model, o.explicit_options);
  std::vector<double> previous = model.q_ref;  // continuation of the implicit form
  const Eigen::Index rows = M * n1;
  Eigen::MatrixXd Phi(rows, p.size());
  Eigen::MatrixXd Phis(o.standard_form ? rows : 0, o.standard_form ? standard_form(model, p).size() : 0);
  // the load's torques, computed like a regressor column (and filtered with them below)
  Eigen::MatrixXd known(load ? rows : 0, load ? 1 : 0);
  std::vector<double> q1(static_cast<size_t>(n1)), qd1(q1), qdd1(q1);
  for (Eigen::Index i = 0; i < M; ++i) {
    for (int j = 0; j < n1; ++j) {
      q1[static_cast<size_t>(j)] = q(i, j);
      qd1[static_cast<size_t>(j)] = qd(i, j);
      qdd1[static_cast<size_t>(j)] = qdd(i, j);
    }
    const Eigen::Index k = kept[static_cast<size_t>(i)];
    try {
      const ClosedState s = closed_state(model, q1, qd1, qdd1, method, previous, o.explicit_options);
      previous = s.q;
      const Eigen::Index row = i * n1;
      const Eigen::MatrixXd Y = regressor(model, s, qd1, qdd1);
      Phi.middleRows(row, n1) = identification_columns(model, p, Y, qd1);
      if (o.standard_form) Phis.middleRows(row, n1) = standard_rows(model, p, Y, qd1);
      if (load) known.middleRows(row, n1) = Y * load_x;
      if (p.friction.coulomb)
        for (int j = 0; j < n1; ++j) {
          const Eigen::VectorXd dir = friction_direction(model, j);
          for (int a = 0; a < n1; ++a) {
            Phi(row + a, p.friction_begin + per * j + coulomb_at) = dir[a] * coulomb(i, j);
            if (o.standard_form)
              Phis(row + a, Phis.cols() - (p.size() - p.friction_begin) + per * j + coulomb_at) =
                  dir[a] * coulomb(i, j);
          }
        }
    } catch (const NumericalError& e) {
      throw NumericalError(fmt::format("{}: sample {} (t = {:.6g} s): {}{}", r.file, k + 1, r.t[k], e.what(),
                                       clue.empty() ? "" : "; note: " + clue));
    }
  }
  // 4. parallel filtering (Gautier): the same low-pass, forward and backward at the decimated rate,
  // on the torques and on every column of the regressor, joint by joint. The torques passed the
  // anti-aliasing filter (transparent below the cutoff), the regressor was computed from the motion:
  // after this filter both carry the same band, whatever harmonics the nonlinear dynamics make of the
  // motion; and since the filter is one linear operator on both, tau = Phi theta holds for the
  // filtered data to the end samples.
  const auto parallel = [&](Eigen::MatrixXd& A) {
    Eigen::VectorXd v(M);
    for (Eigen::Index c = 0; c < A.cols(); ++c)
      for (int j = 0; j < n1; ++j) {
        bool zero = true;
        for (Eigen::Index i = 0; i < M; ++i) {
          v[i] = A(i * n1 + j, c);
          zero = zero && v[i] == 0;
        }
        if (zero) continue;  // stays exactly 0 (a parameter that does not act on this joint)
        v = filtfilt_capped(plan.parallel, v);
        for (Eigen::Index i = 0; i < M; ++i) A(i * n1 + j, c) = v[i];
      }
  };
  parallel(Phi);
  if (o.standard_form) parallel(Phis);
  d.load_tau = Eigen::MatrixXd::Zero(M, n1);
  if (load) {
    parallel(known);
    for (Eigen::Index i = 0; i < M; ++i) d.load_tau.row(i) = known.col(0).segment(i * n1, n1).transpose();
  }
  for (int j = 0; j < n1; ++j) tau.col(j) = filtfilt_capped(plan.parallel, Eigen::VectorXd(tau.col(j)));
  d.Phi = std::move(Phi);
  if (o.standard_form) d.Phi_standard = std::move(Phis);
  d.tau = std::move(tau);
  d.t.resize(M);
  for (Eigen::Index i = 0; i < M; ++i) d.t[i] = r.t[kept[static_cast<size_t>(i)]];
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

/// The smallest eigenvalue of a body's pseudo-inertia.
double pseudo_inertia_min_eigenvalue(const std::array<double, 10>& x) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(pseudo_inertia_matrix(x)).eigenvalues()[0];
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

/// A body that satisfies its constraints exactly, near x: first the nearest one with a positive
/// semidefinite pseudo-inertia (nearest_physical, when x has none), then, keeping what each step
/// fixed: the mass m clipped into its bounds (and at 0); the first moments h = (MX, MY, MZ) per axis
/// into [lo m, hi m] of the centre-of-mass box (0 when m = 0: a massless body has no first moment);
/// the second moments about the centre of mass, Sigma_c = Sigma - h h^T / m (Sigma = tr(I)/2 E - I),
/// made positive semidefinite by clipping its eigenvalues at 0. Then J = [[Sigma_c + h h^T / m, h],
/// [h^T, m]] is positive semidefinite (its Schur complement is Sigma_c), and every bound holds to
/// the rounding of the arithmetic, where the solver meets them only to its tolerance (a mass of
/// 6.99998 for [7, 9]).
std::array<double, 10> project_physical(const std::array<double, 10>& x,
                                        const std::optional<std::array<double, 2>>& mass_bounds,
                                        const std::array<std::optional<std::array<double, 2>>, 3>& com_bounds) {
  std::array<double, 10> v = pseudo_inertia_min_eigenvalue(x) >= 0 ? x : nearest_physical(x);
  double m = std::max(0.0, v[9]);
  if (mass_bounds) m = std::clamp(m, std::max(0.0, (*mass_bounds)[0]), std::max(0.0, (*mass_bounds)[1]));
  Eigen::Vector3d h(v[6], v[7], v[8]);
  for (int a = 0; a < 3; ++a) {
    if (!(m > 0)) h[a] = 0;
    else if (const auto& box = com_bounds[static_cast<size_t>(a)])
      h[a] = std::clamp(h[a], (*box)[0] * m, (*box)[1] * m);
  }
  const Eigen::Matrix3d S = pseudo_inertia_matrix(v).topLeftCorner<3, 3>();
  const Eigen::Matrix3d hh = m > 0 ? Eigen::Matrix3d(h * h.transpose() / m) : Eigen::Matrix3d::Zero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(S - hh);
  const Eigen::Matrix3d Sc =
      es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
  const Eigen::Matrix3d Sigma = Sc + hh;
  const Eigen::Matrix3d I = Sigma.trace() * Eigen::Matrix3d::Identity() - Sigma;
  return {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2), h[0], h[1], h[2], m};
}

/// The physically consistent estimate (identify.hpp) of min ||A x - y|| where the torques of y are
/// in units of `torque_scale` (a power of two): x comes out in the same units, and is returned in N m
/// (or N) again, as the identified parameters theta.
Eigen::VectorXd consistent_estimate(const Model& model, const BaseParameterSet& base, const IdentifiedParameters& p,
                                    IdentificationResult& res, const Eigen::MatrixXd& A, const Eigen::VectorXd& y,
                                    const IdentificationOptions& o, double torque_scale) {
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
  // in the units of the data
  prior /= torque_scale;
  typ /= torque_scale;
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
      problem.blocks.push_back(
          at_least(10 * b + 9, (*body.mass_bounds)[0] / torque_scale, fmt::format("M{} >= min", body.frame)));
      problem.blocks.push_back(
          at_most(10 * b + 9, (*body.mass_bounds)[1] / torque_scale, fmt::format("M{} <= max", body.frame)));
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
    res.dsdp_difference =
        (other.x - sol.x).cwiseQuotient(prior.cwiseAbs().cwiseMax(1e-6 / torque_scale)).cwiseAbs().maxCoeff();
  }
  res.solver_status = sol.status;
  if (!sol.converged)
    res.warnings.push_back(fmt::format("the consistent estimate is not certified optimal: {}", sol.status));
  // the solver's point is feasible to its tolerance only (eigenvalues down to about -1e-5 of a
  // body's mass, bounds missed by as much, on an active constraint): every body is projected onto
  // its constraints exactly (project_physical), the nonnegative terms clipped at 0, and what moved
  // is reported
  Eigen::VectorXd x = sol.x * torque_scale;
  std::string moved;  // what the projection changed beyond its own rounding
  for (int b = 0; b < f.bodies; ++b) {
    const Body& body = model.bodies[static_cast<size_t>(b)];
    std::array<double, 10> v{};
    for (size_t k = 0; k < 10; ++k) v[k] = x[10 * b + static_cast<Eigen::Index>(k)];
    const std::array<double, 10> c = project_physical(v, body.mass_bounds, body.com_bounds);
    // the body's sizes: its mass, first moment and inertia scales (typ), the larger of before and after
    double change = 0;
    for (size_t k = 0; k < 10; ++k) {
      const double size =
          std::max({typ[10 * b + static_cast<Eigen::Index>(k)] * torque_scale, std::abs(v[k]), std::abs(c[k])});
      change = std::max(change, std::abs(c[k] - v[k]) / size);
      x[10 * b + static_cast<Eigen::Index>(k)] = c[k];
    }
    if (change > 1e-10)
      moved += fmt::format("{}'{}' (frame {}): mass {:.9g} -> {:.9g} kg, its parameters by up to {:.2g} of their size",
                           moved.empty() ? "" : "; ", body.name, body.frame, v[9], c[9], change);
  }
  std::vector<int> nonnegative;  // rotor inertias, springs, viscous and Coulomb coefficients (not offsets)
  for (int i = 10 * f.bodies; i < f.friction_begin(); ++i) nonnegative.push_back(i);
  for (int k = 0; k < model.n_active; ++k) {
    int c = f.friction_begin() + per * k;
    if (p.friction.viscous) nonnegative.push_back(c++);
    if (p.friction.coulomb) nonnegative.push_back(c);
  }
  for (int i : nonnegative) x[i] = std::max(x[i], 0.0);  // to the solver's tolerance already
  for (int d = 0; d < f.drives; ++d)                     // a drive without a rotor inertia parameter: its column is 0
    if (!model.drives[static_cast<size_t>(d)].has_rotor_inertia) x[10 * f.bodies + d] = 0;
  if (!moved.empty())
    res.notes.push_back(fmt::format("the solver meets the constraints (pseudo-inertias, bounds) only to its tolerance; "
                                    "its point was projected onto them: {}",
                                    moved));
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

namespace {

/// Recorded torques that cannot be a measurement: all zero (an InputError: nothing to identify), or
/// zero on some joints (a warning naming them: the parameters that act only there come out 0).
void check_torques(const Model& model, const Recording& r, std::vector<std::string>& warnings) {
  std::string zero;
  int zeros = 0;
  for (int j = 0; j < model.n_active; ++j)
    if (r.tau.col(j).cwiseAbs().maxCoeff() == 0) {
      zero += (zero.empty() ? "tau_" : ", tau_") + model.coord_name[static_cast<size_t>(j)];
      ++zeros;
    }
  if (zeros == model.n_active)
    throw InputError(
        located_message(r.file, {},
                        fmt::format("every torque column is zero ({}): there is nothing to identify; check that "
                                    "the drives' torques were recorded",
                                    zero)));
  if (zeros > 0)
    warnings.push_back(fmt::format("{}: {} {} zero in every sample: the parameters that act only there are "
                                   "identified as 0; check the recording",
                                   r.file, zero, zeros == 1 ? "is" : "are"));
}

}  // namespace

namespace {

/// A weighted least-squares problem min ||Pw theta - yw|| compressed by QR (Pw = Q R): ||Pw theta -
/// yw||^2 = ||R theta - z||^2 + rest, with the number of rows it came from (the statistics need it).
/// The fits and statistics below run on the b x b R instead of the r x b Pw.
struct Compressed {
  Eigen::MatrixXd R;
  Eigen::VectorXd z;
  double rest = 0;
  Eigen::Index rows = 0;
  double residual(const Eigen::VectorXd& theta) const { return (R * theta - z).squaredNorm() + rest; }
};

Compressed compress(const Eigen::MatrixXd& Pw, const Eigen::VectorXd& yw) {
  Compressed c;
  c.rows = Pw.rows();
  const Eigen::Index b = std::min(Pw.rows(), Pw.cols());
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Pw);
  c.R = qr.matrixQR().topRows(b).triangularView<Eigen::Upper>();
  const Eigen::VectorXd qty = qr.householderQ().transpose() * yw;
  c.z = qty.head(b);
  c.rest = qty.tail(qty.size() - b).squaredNorm();
  return c;
}

/// The least-squares fit of the compressed problem with the parameters `fixed` held at `at`: the
/// others estimated on unit-scaled columns.
Eigen::VectorXd fit_with_fixed(const Compressed& cp, const std::vector<bool>& fixed, const Eigen::VectorXd& at) {
  const Eigen::Index b = cp.R.cols();
  std::vector<Eigen::Index> free;
  Eigen::VectorXd y = cp.z;
  for (Eigen::Index c = 0; c < b; ++c)
    if (fixed[static_cast<size_t>(c)]) y -= cp.R.col(c) * at[c];
    else free.push_back(c);
  Eigen::VectorXd theta = at;
  if (free.empty()) return theta;
  Eigen::MatrixXd A(cp.R.rows(), static_cast<Eigen::Index>(free.size()));
  for (size_t i = 0; i < free.size(); ++i) A.col(static_cast<Eigen::Index>(i)) = cp.R.col(free[i]);
  const Eigen::VectorXd x = least_squares(A, y);
  for (size_t i = 0; i < free.size(); ++i) theta[free[i]] = x[static_cast<Eigen::Index>(i)];
  return theta;
}

/// The statistics of a weighted least-squares estimate: condition number, relative standard
/// deviations (`fixed` parameters: NaN) and the correlation matrix of the free ones (identity rows
/// for the fixed and unidentifiable ones).
struct FitStatistics {
  double condition = 0;
  Eigen::VectorXd std_rel;
  Eigen::MatrixXd correlation;
};

FitStatistics fit_statistics(const Compressed& cp, const Eigen::VectorXd& theta, const std::vector<bool>& fixed,
                             double kappa) {
  const Eigen::Index b = cp.R.cols();
  std::vector<Eigen::Index> free;
  for (Eigen::Index c = 0; c < b; ++c)
    if (!fixed[static_cast<size_t>(c)]) free.push_back(c);
  const auto nf = static_cast<Eigen::Index>(free.size());
  FitStatistics st;
  st.std_rel = Eigen::VectorXd::Constant(b, std::numeric_limits<double>::quiet_NaN());
  st.correlation = Eigen::MatrixXd::Identity(b, b);
  if (nf == 0) return st;
  Eigen::MatrixXd A(cp.R.rows(), nf);
  for (Eigen::Index i = 0; i < nf; ++i) A.col(i) = cp.R.col(free[static_cast<size_t>(i)]);
  const Eigen::VectorXd scale = column_scales(A);
  const Eigen::MatrixXd Ps = A * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Ps, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  st.condition = sv[sv.size() - 1] > 0 ? sv[0] / sv[sv.size() - 1] : std::numeric_limits<double>::infinity();
  // the residual variance per row, times the correlation of the filtered residuals (kappa)
  const double sigma2 = kappa * cp.residual(theta) / std::max(1.0, static_cast<double>(cp.rows) - kappa * nf);
  // C = sigma^2 (Ps^T Ps)^-1 on the identified directions; a parameter on a null direction: inf
  Eigen::MatrixXd Cs = Eigen::MatrixXd::Zero(nf, nf);
  std::vector<bool> null(static_cast<size_t>(nf), false);
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    if (sv[k] > 1e-12 * sv[0]) {
      Cs += svd.matrixV().col(k) * svd.matrixV().col(k).transpose() / (sv[k] * sv[k]);
    } else {
      for (Eigen::Index c = 0; c < nf; ++c)
        if (std::abs(svd.matrixV()(c, k)) > 1e-8) null[static_cast<size_t>(c)] = true;
    }
  }
  for (Eigen::Index i = 0; i < nf; ++i) {
    const Eigen::Index c = free[static_cast<size_t>(i)];
    const double sd = std::sqrt(sigma2 * Cs(i, i)) / scale[i];
    st.std_rel[c] = null[static_cast<size_t>(i)] || theta[c] == 0 ? std::numeric_limits<double>::infinity()
                                                                  : 100 * sd / std::abs(theta[c]);
    for (Eigen::Index jj = 0; jj < nf; ++jj)
      if (!null[static_cast<size_t>(i)] && !null[static_cast<size_t>(jj)] && Cs(i, i) > 0 && Cs(jj, jj) > 0)
        st.correlation(c, free[static_cast<size_t>(jj)]) = Cs(i, jj) / std::sqrt(Cs(i, i) * Cs(jj, jj));
  }
  return st;
}

/// Groups (connected components) of the parameters whose correlation exceeds `limit` in magnitude.
std::vector<std::vector<int>> correlated_groups(const Eigen::MatrixXd& correlation, double limit) {
  const auto b = static_cast<int>(correlation.rows());
  std::vector<int> group(static_cast<size_t>(b), -1);
  std::vector<std::vector<int>> groups;
  for (int i = 0; i < b; ++i) {
    if (group[static_cast<size_t>(i)] >= 0) continue;
    std::vector<int> members{i}, todo{i};
    group[static_cast<size_t>(i)] = static_cast<int>(groups.size());
    while (!todo.empty()) {
      const int a = todo.back();
      todo.pop_back();
      for (int c = 0; c < b; ++c)
        if (group[static_cast<size_t>(c)] < 0 && c != a && std::abs(correlation(a, c)) > limit) {
          group[static_cast<size_t>(c)] = group[static_cast<size_t>(i)];
          members.push_back(c);
          todo.push_back(c);
        }
    }
    std::sort(members.begin(), members.end());
    if (members.size() > 1) groups.push_back(members);
    else group[static_cast<size_t>(i)] = -2;  // alone
  }
  return groups;
}

/// The stacked rows of several recordings' matrices (samples x n1 each), sample-major.
Eigen::VectorXd stacked(const std::vector<Preprocessed>& data, Eigen::MatrixXd Preprocessed::*m) {
  Eigen::Index n = 0;
  for (const Preprocessed& d : data) n += (d.*m).size();
  Eigen::VectorXd v(n);
  Eigen::Index at = 0;
  for (const Preprocessed& d : data) {
    v.segment(at, (d.*m).size()) = stacked_torques(d.*m);
    at += (d.*m).size();
  }
  return v;
}

/// "a.csv" or "a.csv, b.csv": the recordings, for messages.
std::string recording_names(const std::vector<LoadedRecording>& recs) {
  std::string s;
  for (const LoadedRecording& r : recs) s += (s.empty() ? "" : ", ") + r.recording.file;
  return s;
}

}  // namespace

ErrorSplit split_errors(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& measured,
                        const Eigen::MatrixXd& motion) {
  const auto n1 = static_cast<size_t>(measured.cols());
  ErrorSplit out;
  for (ErrorStats* st : {&out.all, &out.moving, &out.rest}) {
    st->rms.assign(n1, 0.0);
    st->rms_relative.assign(n1, std::numeric_limits<double>::quiet_NaN());
    st->max.assign(n1, 0.0);
    st->samples.assign(n1, 0);
  }
  out.rest_fraction.assign(n1, 0.0);
  for (size_t j = 0; j < n1; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    for (int part = 0; part < 3; ++part) {
      ErrorStats& st = part == 0 ? out.all : part == 1 ? out.moving : out.rest;
      std::vector<double> e, m;
      for (Eigen::Index k = 0; k < measured.rows(); ++k) {
        const bool rest = motion.size() && motion(k, jj) == 0;
        if ((part == 1 && rest) || (part == 2 && !rest)) continue;
        e.push_back(predicted(k, jj) - measured(k, jj));
        m.push_back(measured(k, jj));
      }
      st.samples[j] = static_cast<int>(e.size());
      if (e.empty()) continue;
      const Eigen::Map<const Eigen::VectorXd> ev(e.data(), static_cast<Eigen::Index>(e.size()));
      const Eigen::Map<const Eigen::VectorXd> mv(m.data(), static_cast<Eigen::Index>(m.size()));
      st.rms[j] = joint_rms(ev, 1)[0];
      st.max[j] = ev.cwiseAbs().maxCoeff();
      const double mr = joint_rms(mv, 1)[0];
      if (mr > 0) st.rms_relative[j] = st.rms[j] / mr;
    }
    out.rest_fraction[j] =
        measured.rows() ? static_cast<double>(out.rest.samples[j]) / static_cast<double>(measured.rows()) : 0;
  }
  return out;
}

IdentificationResult identify(const Model& model, const BaseParameterSet& base, const Recording& r,
                              const IdentificationOptions& o) {
  return identify(model, base, std::vector<LoadedRecording>{{r, model.payload}}, o);
}

IdentificationResult identify(const Model& model, const BaseParameterSet& base,
                              const std::vector<LoadedRecording>& recordings, const IdentificationOptions& o) {
  if (recordings.empty()) throw std::invalid_argument("identify: no recording given");
  // the robot alone: the description's payload is one of the known loads, not part of what is identified
  Model robot = model;
  robot.payload.reset();
  IdentificationResult res;
  res.method = o.method;
  res.parameters = identified_parameters(robot, base, o.friction);
  IdentifiedParameters& p = res.parameters;
  {
    const Eigen::VectorXd xb = base_values(robot, base, standard_parameters(robot).values);
    for (size_t i = 0; i < p.base.size(); ++i) p.file_values[i] = xb[p.base[i]];
  }
  const int n1 = model.n_active, b = p.size();
  const std::string files = recording_names(recordings);
  PreprocessOptions po = o.preprocess;
  po.standard_form = o.method == EstimationMethod::Consistent;
  res.preprocess = po;
  double kappa_rows = 0;
  for (const LoadedRecording& lr : recordings) {
    check_torques(model, lr.recording, res.warnings);
    res.warnings.insert(res.warnings.end(), lr.recording.warnings.begin(), lr.recording.warnings.end());
    res.data.push_back(preprocess(robot, p, lr.recording, po, lr.load ? &*lr.load : nullptr));
    const Preprocessed& d = res.data.back();
    res.warnings.insert(res.warnings.end(), d.warnings.begin(), d.warnings.end());
    kappa_rows += std::max(1.0, d.decimated_hz / (2 * d.noise_bandwidth_hz)) * static_cast<double>(d.tau.rows());
  }
  // the stacked rows of all recordings
  Eigen::Index samples = 0;
  for (const Preprocessed& d : res.data) samples += d.tau.rows();
  Eigen::MatrixXd Phi(samples * n1, b), Phis;
  if (po.standard_form) Phis.resize(samples * n1, res.data.front().Phi_standard.cols());
  {
    Eigen::Index at = 0;
    for (const Preprocessed& d : res.data) {
      Phi.middleRows(at, d.Phi.rows()) = d.Phi;
      if (po.standard_form) Phis.middleRows(at, d.Phi.rows()) = d.Phi_standard;
      at += d.Phi.rows();
    }
  }
  const Eigen::VectorXd y_measured = stacked(res.data, &Preprocessed::tau);
  const Eigen::VectorXd y_load = stacked(res.data, &Preprocessed::load_tau);
  // the torques in units of their size (a power of two: exact), so that neither the squares of the
  // residuals nor the weights over- or underflow (torques of 1e300 or 1e-300); theta, the weights
  // and the residuals are given back in N m (N). The known loads' torques are moved to the torque
  // side: what is left is the robot's.
  const double torque_scale = power_of_two_scale(y_measured);
  const Eigen::VectorXd y = (y_measured - y_load) / torque_scale;
  res.samples_used = static_cast<int>(samples);
  // the filtered residuals of neighbouring decimated rows are correlated: one independent noise
  // sample spans kappa rows (the decimated rate over twice the noise bandwidth; the mean over the
  // recordings, by rows); the b directions the estimate fits take kappa b rows' worth of the
  // residual's noise (they lie in the pass band, where the noise's spectrum is kappa times its
  // average), so the residual has r - kappa b degrees of freedom
  res.correlation_factor = kappa_rows / static_cast<double>(samples);
  const double kappa = res.correlation_factor;
  // at least 5 independent equations per parameter beyond those the fit takes: fewer leave the
  // residual variance, and with it every %sigma and the WLS weights, to chance
  const auto needed = static_cast<Eigen::Index>(std::ceil((kappa + 5) * b / n1));
  if (samples < needed)
    throw InputError(
        located_message(files, {},
                        fmt::format("{} samples after preprocessing ({} equations, {:.3g} independent) for {} "
                                    "parameters; at least {} samples ({:.3g} s) are needed: record longer, or identify "
                                    "fewer friction terms",
                                    samples, samples * n1, static_cast<double>(samples * n1) / kappa, b, needed,
                                    static_cast<double>(needed) / res.data.front().decimated_hz)));
  // OLS, then the weights per recording and joint (WLS): recordings differ in their noise (another
  // drive, another load, another rate), and one weight per joint over all of them gives the noisier
  // one the say of the quieter. The fit's degrees of freedom are shared out by rows. One recording:
  // the weights from the OLS residual (Gautier's two-step WLS). Several: the OLS fit leans to the
  // noisiest, and its residual on the quieter ones is its bias more than their noise; the weights are
  // re-estimated from the weighted fit's residual until they settle (measured: 3 to 4 rounds to 1e-3)
  int rank = 0;
  Eigen::VectorXd theta = least_squares(Phi, y, &rank);
  res.weights.assign(res.data.size(), std::vector<double>(static_cast<size_t>(n1), 1.0));
  std::vector<int> acting(static_cast<size_t>(n1), 0);
  for (int j = 0; j < n1; ++j)
    for (int c = 0; c < b; ++c) {
      double col = 0;
      for (Eigen::Index k = 0; k < samples; ++k) col = std::max(col, std::abs(Phi(k * n1 + j, c)));
      acting[static_cast<size_t>(j)] += col > 0 ? 1 : 0;
    }
  Eigen::VectorXd w = Eigen::VectorXd::Ones(samples * n1);
  const auto reweight = [&](const Eigen::VectorXd& fit) {  // the weights from fit's residual; their largest change
    const Eigen::VectorXd rho = y - Phi * fit;
    double change = 0;
    Eigen::Index at = 0;
    for (size_t r = 0; r < res.data.size(); ++r) {
      const Eigen::Index m = res.data[r].tau.rows();
      const double share = static_cast<double>(m) / static_cast<double>(samples);
      for (int j = 0; j < n1; ++j) {
        double ss = 0;
        for (Eigen::Index k = at; k < at + m; ++k) ss += rho[k * n1 + j] * rho[k * n1 + j];
        const double dof = std::max(1.0, static_cast<double>(m) - kappa * acting[static_cast<size_t>(j)] * share);
        const double sigma = std::sqrt(ss / dof), weight = sigma > 0 ? 1 / sigma : 1.0;
        double& old = res.weights[r][static_cast<size_t>(j)];
        change = std::max(change, std::abs(weight - old) / std::max(weight, old));
        old = weight;
        for (Eigen::Index k = at; k < at + m; ++k) w[k * n1 + j] = weight;
      }
      at += m;
    }
    return change;
  };
  if (o.method != EstimationMethod::OLS) {
    reweight(theta);
    theta = least_squares(w.asDiagonal() * Phi, w.cwiseProduct(y), &rank);
    for (int round = 0; round < 10; ++round) {
      if (reweight(theta) < 1e-3) break;
      theta = least_squares(w.asDiagonal() * Phi, w.cwiseProduct(y), &rank);
    }
  }
  const Eigen::MatrixXd Pw = w.asDiagonal() * Phi;
  const Eigen::VectorXd yw = w.cwiseProduct(y);
  // statistics of the least-squares estimate
  const std::vector<bool> none(static_cast<size_t>(b), false);
  const Compressed cp = compress(Pw, yw);
  FitStatistics st = fit_statistics(cp, theta, none, kappa);
  res.condition = st.condition;
  res.std_rel = st.std_rel;
  res.correlated = correlated_groups(st.correlation, 0.99);
  if (rank < b) {
    std::string names;
    for (int c = 0; c < b; ++c)
      if (!std::isfinite(res.std_rel[c])) names += (names.empty() ? "" : ", ") + p.names[static_cast<size_t>(c)];
    res.warnings.push_back(fmt::format("the motion leaves {} of {} parameters unidentifiable (regressor rank {}){}: "
                                       "excite more (loopdyn excite) or identify fewer friction terms",
                                       b - rank, b, rank, names.empty() ? "" : "; concerned: " + names));
  }
  Eigen::VectorXd file(b);  // the description's values (0 where it has none), in units of torque_scale
  for (int c = 0; c < b; ++c) {
    const double v = p.file_values[static_cast<size_t>(c)];
    file[c] = std::isfinite(v) ? v / torque_scale : 0.0;
  }
  // the size of the torques against what the description predicts along the same motion: a factor
  // far from 1 is a unit (a current, a percentage of the rated torque, a motor-side torque) or a
  // description of another size; the consistent estimate starts from and is pulled towards the
  // description's values, which must then be of the right size
  {
    const double predicted = (Phi * (file * torque_scale)).norm(), measured = y.norm();  // N m; units of torque_scale
    if (predicted > 0 && measured > 0) {
      const double ratio = measured / predicted * torque_scale;
      const std::string what = fmt::format(
          "the recorded torques are {:.3g} times those the description predicts along the same motion", ratio);
      if (o.method == EstimationMethod::Consistent && (ratio > 1e4 || ratio < 1e-4))
        throw InputError(located_message(
            files, {},
            what + "; the physically consistent estimate starts from the description's values and needs them of the "
                   "right size: check the torques' unit (N m, N) and the description's masses"));
      if (ratio > 10 || ratio < 0.1)
        res.warnings.push_back(fmt::format("{}: {}: check the torques' unit (N m or N at the joint, not a current, a "
                                           "percentage or a motor-side torque) and the description's masses",
                                           files, what));
    }
  }
  // the essential parameters (Pham & Gautier 1991): remove (fix at the description's value) the one
  // with the largest relative standard deviation, refit, while the weighted residual grows by less
  // than the noise of the parameters removed (2 kappa sigma^2 each: one degree of freedom costs kappa
  // sigma^2 in expectation); what is left is essential. Terms the description has no value for (the
  // friction of a coordinate without a drive) are not removed: there is nothing to fix them at
  {
    const double base_ss = cp.residual(theta);
    const double sigma2 = kappa * base_ss / std::max(1.0, static_cast<double>(cp.rows) - kappa * b);
    std::vector<bool> fixed(static_cast<size_t>(b), false);
    Eigen::VectorXd current = theta, current_sd = res.std_rel;
    int removed = 0;
    while (removed < b - 1) {
      int worst = -1;
      for (int c = 0; c < b; ++c)  // the largest %sigma (inf first) of those the description has a value for
        if (!fixed[static_cast<size_t>(c)] && std::isfinite(p.file_values[static_cast<size_t>(c)]) &&
            (worst < 0 || !(current_sd[c] <= current_sd[worst])))
          worst = c;
      if (worst < 0) break;
      std::vector<bool> trial = fixed;
      trial[static_cast<size_t>(worst)] = true;
      const Eigen::VectorXd t = fit_with_fixed(cp, trial, file);
      if (cp.residual(t) - base_ss > 2 * kappa * sigma2 * (removed + 1)) break;
      fixed = trial;
      current = t;
      current_sd = fit_statistics(cp, t, trial, kappa).std_rel;
      ++removed;
    }
    res.essential.resize(static_cast<size_t>(b));
    for (int c = 0; c < b; ++c) res.essential[static_cast<size_t>(c)] = !fixed[static_cast<size_t>(c)];
    if (o.essential && o.method != EstimationMethod::Consistent) {
      theta = current;
      st = fit_statistics(cp, theta, fixed, kappa);
      res.std_rel = st.std_rel;
      res.essential_only = true;
      res.notes.push_back(fmt::format("{} of {} parameters are essential and were re-estimated; the other {} are fixed "
                                      "at the description's values",
                                      b - removed, b, removed));
    }
  }
  // physically consistent standard parameters: the same weighted objective under LMIs
  if (o.method == EstimationMethod::Consistent) {
    const double wls_cost = (yw - Pw * theta).norm();
    theta = consistent_estimate(robot, base, p, res, w.asDiagonal() * Phis, yw, o, torque_scale) / torque_scale;
    res.cost_increase = wls_cost > 0 ? (yw - Pw * theta).norm() / wls_cost - 1 : 0;
  }
  res.theta = theta * torque_scale;
  for (std::vector<double>& per : res.weights)
    for (double& weight : per) weight /= torque_scale;
  res.residual_rms = joint_rms(y_measured - y_load - Phi * res.theta, n1);
  res.torque_rms = joint_rms(y_measured, n1);
  // the training residual, moving and resting samples apart
  {
    Eigen::MatrixXd predicted(samples, n1), measured(samples, n1), motion(samples, n1);
    Eigen::Index at = 0;
    for (const Preprocessed& d : res.data) {
      const Eigen::Index m = d.tau.rows();
      const Eigen::VectorXd pr = d.Phi * res.theta;
      for (Eigen::Index i = 0; i < m; ++i) predicted.row(at + i) = pr.segment(i * n1, n1).transpose();
      predicted.middleRows(at, m) += d.load_tau;
      measured.middleRows(at, m) = d.tau;
      motion.middleRows(at, m) = d.motion;
      at += m;
    }
    res.training = split_errors(predicted, measured, motion);
  }
  for (int c = 0; c < b; ++c)
    if (std::isfinite(res.std_rel[c]) && res.std_rel[c] > 20)
      res.warnings.push_back(fmt::format("{} is badly identified (relative standard deviation {:.3g} %){}",
                                         p.names[static_cast<size_t>(c)], res.std_rel[c],
                                         res.essential[static_cast<size_t>(c)] ? "" : "; it is not essential"));
  for (const std::vector<int>& g : res.correlated) {
    std::string names;
    for (int c : g) names += (names.empty() ? "" : ", ") + p.names[static_cast<size_t>(c)];
    res.warnings.push_back(fmt::format("{} are correlated above 0.99: the motion tells only their combination "
                                       "(excite them apart, or fix all but one: --essential)",
                                       names));
  }
  return res;
}

std::vector<std::string> quality_problems(const Model& model, const IdentificationResult& id,
                                          const Validation* validation, const QualityGate& gate) {
  std::vector<std::string> why;
  const IdentifiedParameters& p = id.parameters;
  int unidentifiable = 0;
  for (int c = 0; c < p.size(); ++c) unidentifiable += std::isinf(id.std_rel[c]) ? 1 : 0;
  if (unidentifiable > 0)
    why.push_back(fmt::format("the regressor is rank deficient: the motion leaves {} of {} parameters "
                              "unidentifiable; excite more (a longer or richer excitation) or identify fewer terms",
                              unidentifiable, p.size()));
  if (!(id.condition <= gate.max_condition))
    why.push_back(fmt::format("the condition number {:.3g} exceeds {:.3g}: the motion does not separate the "
                              "parameters; excite longer and wider (loopdyn excite), or fix the non-essential ones",
                              id.condition, gate.max_condition));
  for (const IdentifiedBody& b : id.bodies) {
    const Body* body = nullptr;
    for (const Body& x : model.bodies)
      if (x.frame == b.frame) body = &x;
    if (!body || !body->mass_bounds) continue;
    const double m = b.standard[9], lo = (*body->mass_bounds)[0], hi = (*body->mass_bounds)[1];
    const double tol = 1e-6 * std::max(1.0, hi);
    if (lo < hi && (std::abs(m - lo) <= tol || std::abs(m - hi) <= tol))
      why.push_back(fmt::format("the mass of body '{}' (frame {}) is at its bound {:.6g} kg: the data want it outside "
                                "[{:.6g}, {:.6g}]; check the bounds, the payload and the drive train",
                                b.name, b.frame, m, lo, hi));
  }
  if (validation)
    for (size_t j = 0; j < validation->errors.moving.rms_relative.size(); ++j) {
      const double e = validation->errors.moving.rms_relative[j];
      if (std::isfinite(e) && e > gate.max_validation_error)
        why.push_back(fmt::format("the validation error of {} on its moving samples is {:.3g} % (more than {:.3g} %): "
                                  "the model does not predict the other motion; check the drive train (coupling, "
                                  "gear ratios) and excite more",
                                  model.coord_name[j], 100 * e, 100 * gate.max_validation_error));
    }
  return why;
}

Validation validate(const Model& model, const IdentificationResult& id, const Recording& r, double cutoff_hz) {
  return validate(model, id, LoadedRecording{r, model.payload}, cutoff_hz);
}

Validation validate(const Model& model, const IdentificationResult& id, const LoadedRecording& r, double cutoff_hz) {
  Model robot = model;
  robot.payload.reset();
  PreprocessOptions o = id.preprocess;
  o.standard_form = false;
  o.cutoff_hz = cutoff_hz;
  Validation v;
  v.data = preprocess(robot, id.parameters, r.recording, o, r.load ? &*r.load : nullptr);
  const int n1 = model.n_active;
  const Eigen::VectorXd pred = v.data.Phi * id.theta;
  v.predicted.resize(v.data.tau.rows(), n1);
  for (Eigen::Index k = 0; k < v.predicted.rows(); ++k) v.predicted.row(k) = pred.segment(k * n1, n1).transpose();
  v.predicted += v.data.load_tau;
  // relative errors undefined (NaN) where the measured torque is zero: no ratio says how good a
  // prediction of 0 is
  v.errors = split_errors(v.predicted, v.data.tau, v.data.motion);
  v.warnings = r.recording.warnings;
  v.warnings.insert(v.warnings.end(), v.data.warnings.begin(), v.data.warnings.end());
  return v;
}

}  // namespace loopdyn
