#include "loopdyn/identification/filter.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/model/errors.hpp"

namespace loopdyn::identification {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// "FUNCTION: ARGUMENT is VALUE, MESSAGE" as std::invalid_argument.
[[noreturn]] void invalid(const char* function, const char* argument, double value, const std::string& message) {
  throw std::invalid_argument(fmt::format("{}: {} is {}, {}", function, argument, value, message));
}

void check_rate(const char* function, double sample_hz) {
  if (!(sample_hz > 0) || !std::isfinite(sample_hz))
    invalid(function, "sample_hz", sample_hz, "expected a positive, finite sample rate (Hz)");
}

/// The section of the pole pair s^2 + alpha s + 1 of the prototype, at the prewarped cutoff K.
FilterSection pair_section(double alpha, double K) {
  const double a0 = 1 + alpha * K + K * K;
  FilterSection s;
  s.degree = 2;
  s.g = K * K / a0;
  s.b = {s.g, 2 * s.g, s.g};
  s.a = {1, 2 * (K * K - 1) / a0, (1 - alpha * K + K * K) / a0};
  s.c1 = 2 * K * (alpha + 2 * K) / a0;
  s.c0 = 4 * K * K / a0;
  s.r1 = s.g * (4 + 2 * alpha * K) / a0;
  s.r0 = 4 * s.g * (1 + alpha * K) / a0;
  s.s1 = 1 - s.g;
  s.s2 = 2 * alpha * K / a0;
  return s;
}

/// The section of the real pole s + 1 of an odd-order prototype.
FilterSection real_section(double K) {
  FilterSection s;
  s.degree = 1;
  s.g = K / (1 + K);
  s.b = {s.g, s.g, 0};
  s.a = {1, (K - 1) / (K + 1), 0};
  s.c0 = 2 * K / (1 + K);
  s.r0 = 2 * s.g / (1 + K);
  s.s1 = 1 / (1 + K);
  return s;
}

/// Runs one section over y in place, starting from its states at rest under the input `level`.
void run_section(const FilterSection& s, Eigen::Ref<Eigen::VectorXd> y, double level) {
  double x1 = s.s1 * level, x2 = s.s2 * level;
  const Eigen::Index n = y.size();
  if (s.degree == 2) {
    for (Eigen::Index k = 0; k < n; ++k) {
      const double u = y[k];
      y[k] = x1 + s.g * u;
      const double d1 = (x2 - s.c1 * x1) + s.r1 * u;  // q x1 = -c1 x1 + x2 + r1 u
      const double d2 = s.r0 * u - s.c0 * x1;         // q x2 = -c0 x1 + r0 u
      x1 += d1;
      x2 += d2;
    }
  } else {
    for (Eigen::Index k = 0; k < n; ++k) {
      const double u = y[k];
      y[k] = x1 + s.g * u;
      x1 += s.r0 * u - s.c0 * x1;  // q x1 = -c0 x1 + r0 u
    }
  }
}

/// The cascade over y in place, from rest at `level` (every section has DC gain 1, so each one's
/// input rests at the same level).
void run_cascade(const Butterworth& f, Eigen::Ref<Eigen::VectorXd> y, double level) {
  for (const FilterSection& s : f.sections) run_section(s, y, level);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Butterworth low-pass

Butterworth butterworth_lowpass(int order, double cutoff_hz, double sample_hz) {
  constexpr const char* fn = "butterworth_lowpass";
  if (order < 1 || order > 8) invalid(fn, "order", order, "expected 1..8");
  check_rate(fn, sample_hz);
  if (!(cutoff_hz > 0) || !(cutoff_hz < sample_hz / 2))
    throw std::invalid_argument(
        fmt::format("{}: cutoff_hz is {} Hz, expected a frequency in (0, {}) Hz, below the Nyquist frequency "
                    "sample_hz / 2 (sample_hz = {} Hz)",
                    fn, cutoff_hz, sample_hz / 2, sample_hz));

  Butterworth f;
  f.order = order;
  f.cutoff_hz = cutoff_hz;
  f.sample_hz = sample_hz;
  const double K = std::tan(kPi * cutoff_hz / sample_hz);  // prewarped cutoff of the prototype
  if (order % 2) f.sections.push_back(real_section(K));
  // pole pairs by increasing quality factor 1 / alpha_k
  for (int k = order / 2 - 1; k >= 0; --k)
    f.sections.push_back(pair_section(2 * std::sin(kPi * (2 * k + 1) / (2.0 * order)), K));
  return f;
}

std::complex<double> frequency_response(const Butterworth& f, double frequency_hz) {
  const double w = 2 * kPi * frequency_hz / f.sample_hz;
  const double sh = std::sin(w / 2), ch = std::cos(w / 2), sw = std::sin(w);
  const std::complex<double> q(-2 * sh * sh, sw);  // z - 1
  const std::complex<double> p(2 * ch * ch, sw);   // z + 1
  std::complex<double> H = 1;
  for (const FilterSection& s : f.sections) {
    // N(q) = g (q + 2)^degree, D(q) = q^2 + c1 q + c0 (degree 2) or q + c0 (degree 1)
    if (s.degree == 2) H *= s.g * p * p / (q * q + s.c1 * q + s.c0);
    else H *= s.g * p / (q + s.c0);
  }
  return H;
}

double slowest_pole_log_radius(const Butterworth& f) {
  LOOPDYN_ASSERT(!f.sections.empty(), "a Butterworth filter without sections");
  double slowest = -std::numeric_limits<double>::infinity();
  for (const FilterSection& s : f.sections) {
    double log_r;
    if (s.degree == 2) {
      // r^2 = a2, and 1 - a2 = 2 alpha K / a0 = s2 without cancellation
      log_r = 0.5 * std::log1p(-s.s2);
    } else {
      // the pole z = 1 - c0 = (1 - K) / (1 + K); at K = 1 it is 0 (a pure delay, no transient)
      log_r = s.c0 < 1 ? std::log1p(-s.c0) : std::log(s.c0 - 1);
    }
    slowest = std::max(slowest, log_r);
  }
  LOOPDYN_ASSERT(slowest < 0, "a Butterworth pole on or outside the unit circle");
  return slowest;
}

Eigen::VectorXd filter(const Butterworth& f, const Eigen::Ref<const Eigen::VectorXd>& x) {
  Eigen::VectorXd y = x;
  if (y.size() > 0) run_cascade(f, y, y[0]);
  return y;
}

Eigen::Index padding_length(const Butterworth& f) {
  const double decay = std::log(1e-14) / slowest_pole_log_radius(f);
  return std::max<Eigen::Index>(3 * (f.order + 1), static_cast<Eigen::Index>(std::ceil(decay)));
}

Eigen::VectorXd filtfilt(const Butterworth& f, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index padding) {
  constexpr const char* fn = "filtfilt";
  if (padding < -1)
    invalid(fn, "padding", static_cast<double>(padding), "expected -1 (the default, padding_length) or >= 0");
  const Eigen::Index P = padding == -1 ? padding_length(f) : padding;
  const Eigen::Index n = x.size();
  if (n < P + 1)
    throw std::invalid_argument(fmt::format(
        "{}: x has {} samples, the order-{} Butterworth at {} Hz of {} Hz pads each end with {} (its transient) and "
        "needs at least {}: give a longer signal, a shorter padding or a higher cutoff",
        fn, n, f.order, f.cutoff_hz, f.sample_hz, P, P + 1));

  // odd reflection: x[-k] = 2 x[0] - x[k], x[n-1+k] = 2 x[n-1] - x[n-1-k]
  Eigen::VectorXd y(n + 2 * P);
  for (Eigen::Index k = 1; k <= P; ++k) {
    y[P - k] = 2 * x[0] - x[k];
    y[P + n - 1 + k] = 2 * x[n - 1] - x[n - 1 - k];
  }
  y.segment(P, n) = x;

  // forward from rest at the first value, backward from rest at the last forward output
  run_cascade(f, y, y[0]);
  y.reverseInPlace();
  run_cascade(f, y, y[0]);
  y.reverseInPlace();
  return y.segment(P, n);
}

Eigen::MatrixXd filtfilt_columns(const Butterworth& f, const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 Eigen::Index padding) {
  Eigen::MatrixXd Y(X.rows(), X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) Y.col(j) = filtfilt(f, X.col(j), padding);
  return Y;
}

Eigen::Index settling_samples(const Butterworth& f, double tolerance) {
  if (!(tolerance > 0 && tolerance < 1)) invalid("settling_samples", "tolerance", tolerance, "expected (0, 1)");
  // Length of h to compute: beyond L the modes have decayed to 1e-6 tolerance (1 - r), so the
  // neglected tail (a geometric series) is far below tolerance.
  const double log_r = slowest_pole_log_radius(f);
  const double one_minus_r = -std::expm1(log_r);
  const auto L = static_cast<Eigen::Index>(std::ceil(std::log(1e-6 * tolerance * one_minus_r) / log_r)) + 1;
  Eigen::VectorXd h = Eigen::VectorXd::Zero(L);
  h[0] = 1;
  run_cascade(f, h, 0.0);
  double tail = 0;
  for (Eigen::Index m = L - 1; m >= 0; --m) {
    tail += std::abs(h[m]);
    if (tail > tolerance) return m + 1;
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Derivatives

Eigen::VectorXd derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double dt) {
  const Eigen::Index n = x.size();
  if (n < 3) invalid("derivative", "x.size()", static_cast<double>(n), "expected at least 3 samples");
  if (!(dt > 0) || !std::isfinite(dt)) invalid("derivative", "dt", dt, "expected a positive step (s)");
  Eigen::VectorXd v(n);
  const double h2 = 2 * dt;
  v[0] = (-3 * x[0] + 4 * x[1] - x[2]) / h2;
  for (Eigen::Index k = 1; k + 1 < n; ++k) v[k] = (x[k + 1] - x[k - 1]) / h2;
  v[n - 1] = (3 * x[n - 1] - 4 * x[n - 2] + x[n - 3]) / h2;
  return v;
}

Eigen::VectorXd second_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double dt) {
  const Eigen::Index n = x.size();
  if (n < 4) invalid("second_derivative", "x.size()", static_cast<double>(n), "expected at least 4 samples");
  if (!(dt > 0) || !std::isfinite(dt)) invalid("second_derivative", "dt", dt, "expected a positive step (s)");
  Eigen::VectorXd a(n);
  const double dt2 = dt * dt;
  a[0] = (2 * x[0] - 5 * x[1] + 4 * x[2] - x[3]) / dt2;
  for (Eigen::Index k = 1; k + 1 < n; ++k) a[k] = (x[k + 1] - 2 * x[k] + x[k - 1]) / dt2;
  a[n - 1] = (2 * x[n - 1] - 5 * x[n - 2] + 4 * x[n - 3] - x[n - 4]) / dt2;
  return a;
}

Eigen::MatrixXd derivative_columns(const Eigen::Ref<const Eigen::MatrixXd>& X, double dt) {
  Eigen::MatrixXd V(X.rows(), X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) V.col(j) = derivative(X.col(j), dt);
  return V;
}

Eigen::MatrixXd second_derivative_columns(const Eigen::Ref<const Eigen::MatrixXd>& X, double dt) {
  Eigen::MatrixXd A(X.rows(), X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j) A.col(j) = second_derivative(X.col(j), dt);
  return A;
}

namespace {

/// The checks of derivative_at and second_derivative_at.
void check_stencil(const char* fn, Eigen::Index n, Eigen::Index k, Eigen::Index spacing, double dt) {
  if (spacing < 1) invalid(fn, "spacing", static_cast<double>(spacing), "expected at least 1 sample");
  if (!(dt > 0) || !std::isfinite(dt)) invalid(fn, "dt", dt, "expected a positive step (s)");
  if (k < 3 * spacing || k >= n - 3 * spacing)
    throw std::invalid_argument(fmt::format("{}: sample {} of {} with spacing {}: the stencil needs samples {} to {}",
                                            fn, k, n, spacing, k - 3 * spacing, k + 3 * spacing));
}

}  // namespace

double derivative_at(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k, Eigen::Index spacing, double dt) {
  check_stencil("derivative_at", x.size(), k, spacing, dt);
  const Eigen::Index s = spacing;
  const double h = static_cast<double>(s) * dt;
  // as differences, so that a constant gives exactly 0 (a joint at rest)
  return (45 * (x[k + s] - x[k - s]) - 9 * (x[k + 2 * s] - x[k - 2 * s]) + (x[k + 3 * s] - x[k - 3 * s])) / (60 * h);
}

double second_derivative_at(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k, Eigen::Index spacing,
                            double dt) {
  check_stencil("second_derivative_at", x.size(), k, spacing, dt);
  const Eigen::Index s = spacing;
  const double h = static_cast<double>(s) * dt;
  const double c = x[k];  // as differences from x[k], so that a constant gives exactly 0
  return (270 * ((x[k - s] - c) + (x[k + s] - c)) - 27 * ((x[k - 2 * s] - c) + (x[k + 2 * s] - c)) +
          2 * ((x[k - 3 * s] - c) + (x[k + 3 * s] - c))) /
         (180 * h * h);
}

// ---------------------------------------------------------------------------------------------
// Decimation

Decimation choose_decimation(const Butterworth& f, double samples_per_cutoff_period, double trim_tolerance) {
  constexpr const char* fn = "choose_decimation";
  if (!(samples_per_cutoff_period >= 2))
    invalid(fn, "samples_per_cutoff_period", samples_per_cutoff_period,
            "expected at least 2 (the Nyquist rate of the cutoff; 5 to 10 keep the filtered band)");
  if (!(trim_tolerance > 0 && trim_tolerance < 1)) invalid(fn, "trim_tolerance", trim_tolerance, "expected (0, 1)");
  Decimation d;
  d.factor = std::max(1, static_cast<int>(std::floor(f.sample_hz / (samples_per_cutoff_period * f.cutoff_hz))));
  d.trim = settling_samples(f, trim_tolerance);
  return d;
}

std::vector<Eigen::Index> kept_samples(Eigen::Index n, const Decimation& d) {
  constexpr const char* fn = "kept_samples";
  if (d.factor < 1) invalid(fn, "factor", d.factor, "expected >= 1");
  if (d.trim < 0) invalid(fn, "trim", static_cast<double>(d.trim), "expected >= 0");
  if (n <= 2 * d.trim)
    throw std::invalid_argument(
        fmt::format("{}: {} samples, trimming {} at each end leaves none: give a longer signal (more than {} samples)",
                    fn, n, d.trim, 2 * d.trim));
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<size_t>((n - 2 * d.trim - 1) / d.factor + 1));
  for (Eigen::Index k = d.trim; k <= n - 1 - d.trim; k += d.factor) kept.push_back(k);
  return kept;
}

Eigen::VectorXd decimate(const Eigen::Ref<const Eigen::VectorXd>& x, int factor, Eigen::Index trim) {
  const std::vector<Eigen::Index> kept = kept_samples(x.size(), {factor, trim});
  Eigen::VectorXd y(static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) y[static_cast<Eigen::Index>(i)] = x[kept[i]];
  return y;
}

Eigen::MatrixXd decimate_rows(const Eigen::Ref<const Eigen::MatrixXd>& X, int factor, Eigen::Index trim) {
  const std::vector<Eigen::Index> kept = kept_samples(X.rows(), {factor, trim});
  Eigen::MatrixXd Y(static_cast<Eigen::Index>(kept.size()), X.cols());
  for (size_t i = 0; i < kept.size(); ++i) Y.row(static_cast<Eigen::Index>(i)) = X.row(kept[i]);
  return Y;
}

// ---------------------------------------------------------------------------------------------
// Default cutoff from the data

Eigen::VectorXcd fft(const Eigen::Ref<const Eigen::VectorXcd>& x) {
  const Eigen::Index n = x.size();
  if (n < 1 || (n & (n - 1)) != 0)
    invalid("fft", "x.size()", static_cast<double>(n), "expected a power of two (zero-pad the signal)");
  // bit-reversed copy
  Eigen::VectorXcd X(n);
  int bits = 0;
  while ((Eigen::Index{1} << bits) < n) ++bits;
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index r = 0;
    for (int b = 0; b < bits; ++b) r |= ((j >> b) & 1) << (bits - 1 - b);
    X[r] = x[j];
  }
  // twiddles w^k = e^{-2 pi i k / n}, k < n / 2
  std::vector<std::complex<double>> w(static_cast<size_t>(std::max<Eigen::Index>(n / 2, 1)));
  for (Eigen::Index k = 0; k < n / 2; ++k) {
    const double angle = -2 * kPi * static_cast<double>(k) / static_cast<double>(n);
    w[static_cast<size_t>(k)] = {std::cos(angle), std::sin(angle)};
  }
  // butterflies: blocks of length 2 h combine two transforms of length h
  for (Eigen::Index h = 1; h < n; h *= 2) {
    const Eigen::Index stride = n / (2 * h);
    for (Eigen::Index start = 0; start < n; start += 2 * h)
      for (Eigen::Index k = 0; k < h; ++k) {
        const std::complex<double> t = w[static_cast<size_t>(k * stride)] * X[start + k + h];
        X[start + k + h] = X[start + k] - t;
        X[start + k] += t;
      }
  }
  return X;
}

double content_frequency(const Eigen::Ref<const Eigen::VectorXd>& x, double sample_hz, double power_fraction) {
  constexpr const char* fn = "content_frequency";
  const Eigen::Index n = x.size();
  if (n < 16) invalid(fn, "x.size()", static_cast<double>(n), "expected at least 16 samples");
  check_rate(fn, sample_hz);
  if (!(power_fraction > 0 && power_fraction < 1)) invalid(fn, "power_fraction", power_fraction, "expected (0, 1)");

  // least-squares line through (j, x[j]) removed, with j centred: slope = sum t x / sum t^2
  const double centre = 0.5 * static_cast<double>(n - 1);
  double mean = x.mean(), stt = 0, stx = 0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) - centre;
    stt += t * t;
    stx += t * (x[j] - mean);
  }
  const double slope = stx / stt;

  Eigen::VectorXd r(n);
  for (Eigen::Index j = 0; j < n; ++j) r[j] = x[j] - mean - slope * (static_cast<double>(j) - centre);
  // a constant or a line: what is left is the rounding of the fit, structured, not white noise
  if (r.cwiseAbs().maxCoeff() <= 1e-9 * x.cwiseAbs().maxCoeff()) return 0;

  // Hann window, zero padding to a power of two
  Eigen::Index M = 1;
  while (M < n) M *= 2;
  Eigen::VectorXcd z = Eigen::VectorXcd::Zero(M);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double s = std::sin(kPi * static_cast<double>(j) / static_cast<double>(n - 1));
    z[j] = r[j] * s * s;
  }
  const Eigen::VectorXcd Z = fft(z);
  const Eigen::Index bins = M / 2;  // k = 1 .. M/2
  std::vector<double> P(static_cast<size_t>(bins));
  for (Eigen::Index k = 1; k <= bins; ++k) P[static_cast<size_t>(k - 1)] = std::norm(Z[k]);

  // noise floor: the mean of the exponential distribution from the median of the upper band
  std::vector<double> upper(P.begin() + (bins / 2 - 1), P.end());  // k = M/4 .. M/2
  auto mid = upper.begin() + static_cast<std::ptrdiff_t>(upper.size() / 2);
  std::nth_element(upper.begin(), mid, upper.end());
  const double floor = *mid / std::log(2.0);
  const double threshold = floor * std::log(1e4 * static_cast<double>(bins));

  double total = 0;
  for (const double p : P)
    if (p > threshold) total += p - floor;
  if (!(total > 0)) return 0;
  double cumulative = 0;
  for (Eigen::Index k = 1; k <= bins; ++k) {
    const double p = P[static_cast<size_t>(k - 1)];
    if (p > threshold) cumulative += p - floor;
    if (cumulative >= power_fraction * total) return static_cast<double>(k) * sample_hz / static_cast<double>(M);
  }
  return sample_hz / 2;  // rounding: the last signal bin
}

double default_cutoff(const Eigen::MatrixXd& positions, double sample_hz, const CutoffRule& rule) {
  constexpr const char* fn = "default_cutoff";
  check_rate(fn, sample_hz);
  if (!(rule.factor >= 1)) invalid(fn, "rule.factor", rule.factor, "expected >= 1");
  if (!(rule.power_fraction > 0 && rule.power_fraction < 1))
    invalid(fn, "rule.power_fraction", rule.power_fraction, "expected (0, 1)");
  if (!(rule.max_fraction_of_nyquist > 0 && rule.max_fraction_of_nyquist < 1))
    invalid(fn, "rule.max_fraction_of_nyquist", rule.max_fraction_of_nyquist, "expected (0, 1)");
  if (positions.rows() < 16)
    invalid(fn, "positions.rows()", static_cast<double>(positions.rows()), "expected at least 16 samples");
  double content = 0;
  for (Eigen::Index j = 0; j < positions.cols(); ++j)
    content = std::max(content, content_frequency(positions.col(j), sample_hz, rule.power_fraction));
  if (!(content > 0))
    throw NumericalError(
        fmt::format("{}: no column of the positions ({} samples x {} columns at {} Hz) moves above its noise floor; "
                    "give the cutoff explicitly",
                    fn, positions.rows(), positions.cols(), sample_hz));
  return std::min(rule.factor * content, rule.max_fraction_of_nyquist * sample_hz / 2);
}

}  // namespace loopdyn::identification
