#pragma once
/// \file filter.hpp
/// Preprocessing of measured joint signals for identification: a zero-phase Butterworth
/// low-pass, derivatives by finite differences, decimation, and a data-derived default cutoff.
///
/// The usual chain of robot identification (Gautier 1997; Swevers et al. 1997; Khalil & Dombre
/// 2002, ch. 12): the measured positions q are low-pass filtered forward and backward
/// (`filtfilt`, no phase lag), qd and qdd are central differences of the filtered q
/// (`derivative`, `second_derivative`), the *same* filter is applied to the measured torques and
/// to every column of the stacked regressor ("parallel filtering": tau = Y X is linear, so
/// filtering both sides keeps the identity and removes the same band from both), and then the
/// signals are decimated and the ends, where the filter's transients live, are dropped
/// (`choose_decimation`, `kept_samples`, `decimate`).
///
/// Conventions: a signal is an Eigen vector of n samples at the sample rate `sample_hz` (Hz);
/// a matrix holds one signal per column (rows = samples, n x channels). Frequencies are in Hz.
/// A stacked regressor ordered joint by joint (all samples of joint 1, then joint 2, ...) is
/// filtered block by block: `filtfilt_columns(f, Y.middleRows(j * n, n))`.
///
/// References: S. Butterworth, "On the theory of filter amplifiers", Wireless Engineer 7, 1930;
/// A. V. Oppenheim, R. W. Schafer, Discrete-Time Signal Processing, 3rd ed., 2010, sec. 7.2
/// (bilinear transform, prewarping); R. H. Middleton, G. C. Goodwin, Digital Control and
/// Estimation: A Unified Approach, 1990 (the delta operator); F. Gustafsson, "Determining the
/// initial states in forward-backward filtering", IEEE Trans. Signal Processing 44(4), 1996;
/// M. Gautier, "Dynamic identification of robots with power model", ICRA 1997; J. Swevers et al.,
/// "Optimal robot excitation and identification", IEEE Trans. Robotics and Automation 13(5),
/// 1997; W. Khalil, E. Dombre, Modeling, Identification and Control of Robots, 2002.

#include <array>
#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace loopdyn::identification {

// ---------------------------------------------------------------------------------------------
// Butterworth low-pass

/// One section of a Butterworth cascade: a complex-conjugate pole pair (degree 2) or, for an odd
/// order, the real pole (degree 1). Both zeros lie at z = -1 and the gain at DC is exactly 1.
///
/// The section is stored twice. `b`, `a` are the usual coefficients in z^-1,
///   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)   (b2 = a2 = 0 for degree 1),
/// for export and comparison. The filter runs in the shift q = z - 1 (delta operator):
///   degree 2: H = g + (r1 q + r0) / (q^2 + c1 q + c0),   degree 1: H = g + r0 / (q + c0),
/// as the state-space recursion (observable form; u input, y output)
///   y = x1 + g u,  x1 += -c1 x1 + x2 + r1 u,  x2 += -c0 x1 + r0 u      (degree 1: x1 += -c0 x1 + r0 u).
/// At a low cutoff the poles crowd z = 1: a1 ~ -2, a2 ~ 1 and 1 + a1 + a2 = 4 K^2 / a0 (K below)
/// cancels, so the z^-1 form loses about log10(1 / K^2) digits in its DC gain and in the
/// recursion; c0, c1, g, r0, r1 are all O(K) or O(K^2) and computed without cancellation, and the
/// states change by small increments, so the delta form keeps full precision (at a cutoff of
/// 2e-4 of the sample rate, order 8: 3e-14 against 3e-11 for the z^-1 form in direct form II
/// transposed, both measured against extended precision in tests/identification).
struct FilterSection {
  int degree = 2;                                ///< 2 (pole pair) or 1 (real pole)
  std::array<double, 3> b{};                     ///< numerator in z^-1
  std::array<double, 3> a{};                     ///< denominator in z^-1, a[0] = 1
  double g = 0, r1 = 0, r0 = 0, c1 = 0, c0 = 0;  ///< the delta form (r1 = c1 = 0 for degree 1)
  double s1 = 0, s2 = 0;  ///< the states (x1, x2) at rest under a unit input: the steady-state initial condition
};

/// A digital Butterworth low-pass as a cascade of sections (order / 2 pole pairs, and one real
/// pole first when the order is odd), never as one polynomial: the N poles cluster within about K
/// of z = 1, so rounding the polynomial's coefficients moves them by about eps / K^(N-1), eps / K^N
/// relative to their distance from 1; at order 8 and a cutoff of 1e-3 of the sample rate no digit
/// of the DC gain sum(b) / sum(a) is left (tests/identification).
struct Butterworth {
  int order = 0;
  double cutoff_hz = 0;  ///< -3 dB frequency (Hz)
  double sample_hz = 0;  ///< sample rate (Hz)
  std::vector<FilterSection> sections;
};

/// The digital Butterworth low-pass of `order` (1..8) with its -3 dB point at `cutoff_hz`, for
/// samples at `sample_hz`: the analog prototype by the bilinear transform with prewarping
/// (Oppenheim & Schafer 7.2). With K = tan(pi cutoff_hz / sample_hz) (the prewarped cutoff) and
/// s = (z - 1) / (K (z + 1)) in the normalized prototype 1 / prod_k (s^2 + alpha_k s + 1) (times
/// 1 / (s + 1) for an odd order), alpha_k = 2 sin(pi (2k + 1) / (2 order)), k = 0 .. order/2 - 1:
///   a0 = 1 + alpha K + K^2,  b = K^2 / a0 (1, 2, 1),  a = (1, 2 (K^2 - 1) / a0, (1 - alpha K + K^2) / a0),
///   g = K^2 / a0,  c1 = 2 K (alpha + 2 K) / a0,  c0 = 4 K^2 / a0,  r1 = g (4 + 2 alpha K) / a0,
///   r0 = 4 g (1 + alpha K) / a0,  s1 = 1 - g,  s2 = 2 alpha K / a0;
/// the real pole: b = K / (1 + K) (1, 1), a = (1, (K - 1) / (K + 1)), g = K / (1 + K),
///   c0 = 2 K / (1 + K), r0 = 2 g / (1 + K), s1 = 1 / (1 + K).
/// Then |H(e^jw)|^2 = 1 / (1 + (tan(w / 2) / K)^(2 order)): 1 at DC, 1/2 at the cutoff, monotonic,
/// 0 at the Nyquist frequency; every pole inside the unit circle.
/// Throws std::invalid_argument naming the argument when the order is not 1..8, sample_hz is not
/// positive and finite, or cutoff_hz is not in (0, sample_hz / 2).
Butterworth butterworth_lowpass(int order, double cutoff_hz, double sample_hz);

/// H(e^{j 2 pi frequency_hz / sample_hz}) of the cascade, evaluated in the delta form with
/// q = z - 1 = -2 sin^2(w/2) + j sin w and z + 1 = 2 cos^2(w/2) + j sin w (full relative precision
/// near DC and near the Nyquist frequency).
std::complex<double> frequency_response(const Butterworth& f, double frequency_hz);

/// The pole of the cascade closest to the unit circle: its radius r < 1 as ln r (< 0); a mode
/// decays by e^(ln r) per sample. ln r = log1p(-2 alpha K / a0) / 2 for a pole pair (r^2 = a2),
/// log|(1 - K) / (1 + K)| for the real pole.
double slowest_pole_log_radius(const Butterworth& f);

/// One causal pass of the filter over x (lag and phase of H), started at rest at the level x[0]
/// (every section in its steady state for the constant input x[0]).
Eigen::VectorXd filter(const Butterworth& f, const Eigen::Ref<const Eigen::VectorXd>& x);

/// The default padding of filtfilt at each end: max(3 (order + 1), ceil(ln(1e-14) / ln r)), r the
/// slowest pole's radius (`slowest_pole_log_radius`): the initial-condition transients of both
/// passes have decayed to 1e-14 of their size within the padding, so a constant and a ramp come
/// through unchanged to rounding (the customary 3 (order + 1) alone is far too short at low
/// cutoffs: 5e-3 of a ramp's size at its ends for fc = 0.01 fs, order 4, tests/identification).
/// Roughly 3.3 order / (fc / fs) samples for order >= 2 (fc / fs = 0.01, order 4: 1342).
Eigen::Index padding_length(const Butterworth& f);

/// Zero-phase forward-backward filtering (filtfilt): x is extended at both ends by odd reflection,
///   x[-k] = 2 x[0] - x[k],  x[n-1+k] = 2 x[n-1] - x[n-1-k],  k = 1 .. padding,
/// filtered forward from rest at the first padded value (`filter`), the result filtered backward
/// from rest at its last value, and the padding cut off. The response is |H(e^jw)|^2, real: no
/// phase shift, the amplitude squared of one pass, -6 dB at the cutoff. The odd reflection
/// continues value and slope (a ramp exactly), so the ends are not pulled towards a constant.
/// padding = -1: `padding_length(f)`. Throws std::invalid_argument when x has fewer than
/// padding + 1 samples (the message gives both and the remedies) or padding < -1.
Eigen::VectorXd filtfilt(const Butterworth& f, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index padding = -1);

/// `filtfilt` of each column (rows = samples).
Eigen::MatrixXd filtfilt_columns(const Butterworth& f, const Eigen::Ref<const Eigen::MatrixXd>& X,
                                 Eigen::Index padding = -1);

/// The number m of samples after which the single pass's impulse response h has an l1 tail
/// sum_{k >= m} |h[k]| <= tolerance (0 < tolerance < 1; the gain at DC is 1, so this is relative
/// to a unit step). h is computed by running the cascade on a unit impulse.
/// What it bounds: a disturbance e at an end of the signal reaches the filtfilt output m or more
/// samples from that end with at most |e| ||h||_1 tolerance, since the forward-backward kernel
/// h * h(-.) has the tail sum_{|k| >= m} <= ||h||_1 sum_{k >= m} |h[k]| (||h||_1 is 1 to 1.75 for
/// orders 1..8 up to fc = 0.1 fs, up to 3.3 near the Nyquist frequency). The odd reflection is such
/// a disturbance: it is not the true continuation, it flips the sign of the second derivative and
/// turns a fast component's value at the end (e.g. the noise of the last sample) into a step of
/// twice that value.
Eigen::Index settling_samples(const Butterworth& f, double tolerance);

// ---------------------------------------------------------------------------------------------
// Derivatives

/// dx/dt of samples x at spacing dt (s), second order everywhere:
///   inside  (x[k+1] - x[k-1]) / (2 dt)                    error  dt^2 / 6 x''' ,
///   ends    (-3 x[0] + 4 x[1] - x[2]) / (2 dt)            error -dt^2 / 3 x''' ,
///           (3 x[n-1] - 4 x[n-2] + x[n-3]) / (2 dt)       error -dt^2 / 3 x''' .
/// Exact for polynomials of degree 2. Throws std::invalid_argument for n < 3 or dt not positive.
Eigen::VectorXd derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double dt);

/// d^2x/dt^2 of samples x at spacing dt (s), second order everywhere:
///   inside  (x[k+1] - 2 x[k] + x[k-1]) / dt^2                   error  dt^2 / 12 x'''' ,
///   ends    (2 x[0] - 5 x[1] + 4 x[2] - x[3]) / dt^2             error -11 dt^2 / 12 x'''' ,
///           (2 x[n-1] - 5 x[n-2] + 4 x[n-3] - x[n-4]) / dt^2 (mirrored).
/// Exact for polynomials of degree 3. Throws std::invalid_argument for n < 4 or dt not positive.
Eigen::VectorXd second_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double dt);

/// `derivative` of each column (rows = samples).
Eigen::MatrixXd derivative_columns(const Eigen::Ref<const Eigen::MatrixXd>& X, double dt);

/// `second_derivative` of each column (rows = samples).
Eigen::MatrixXd second_derivative_columns(const Eigen::Ref<const Eigen::MatrixXd>& X, double dt);

/// dx/dt at sample k of samples x at spacing dt (s), from the seven samples k - 3s ... k + 3s
/// (spacing s samples, h = s dt), sixth order:
///   (-x[k-3s] + 9 x[k-2s] - 45 x[k-s] + 45 x[k+s] - 9 x[k+2s] + x[k+3s]) / (60 h),
/// error -h^6 / 140 x^(7); for a sinusoid of angular frequency w the relative error is about
/// (w h)^6 / 140. A spacing of several samples keeps the rounding of x (eps |x| / h for the
/// first, eps |x| / h^2 for the second derivative) small at high sample rates, where the
/// neighbouring samples of a smooth signal differ in their last digits only. Throws
/// std::invalid_argument unless 3 s <= k < n - 3 s, s >= 1 and dt is positive.
double derivative_at(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k, Eigen::Index spacing, double dt);

/// d^2x/dt^2 at sample k in the same way, sixth order:
///   (2 x[k-3s] - 27 x[k-2s] + 270 x[k-s] - 490 x[k] + 270 x[k+s] - 27 x[k+2s] + 2 x[k+3s]) / (180 h^2),
/// error -h^6 / 560 x^(8). Same arguments and errors as derivative_at.
double second_derivative_at(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index k, Eigen::Index spacing,
                            double dt);

// ---------------------------------------------------------------------------------------------
// Decimation

/// Which samples identification keeps: drop `trim` samples at each end, then every `factor`-th.
struct Decimation {
  int factor = 1;         ///< keep samples trim, trim + factor, trim + 2 factor, ...
  Eigen::Index trim = 0;  ///< samples dropped at each end (the filter's end effects)
};

/// The decimation for signals filtered by f:
///   factor = max(1, floor(sample_hz / (samples_per_cutoff_period cutoff_hz))): the decimated rate
///   is at least s = samples_per_cutoff_period times the cutoff, its Nyquist frequency at least
///   s / 2 times the cutoff, where filtfilt has attenuated by 1 / (1 + (s / 2)^(2 order)) or more
///   (order 4 and the default s = 10: 2.6e-6), so what folds back is negligible;
///   trim = settling_samples(f, trim_tolerance): beyond it the end effects of filtfilt are below
///   trim_tolerance ||h||_1 of the reflection's mismatch (see settling_samples).
/// Throws std::invalid_argument when samples_per_cutoff_period < 2 (below the Nyquist rate of the
/// cutoff) or trim_tolerance is not in (0, 1).
Decimation choose_decimation(const Butterworth& f, double samples_per_cutoff_period = 10, double trim_tolerance = 1e-3);

/// The indices kept of n samples: trim, trim + factor, ..., up to n - 1 - trim. Throws
/// std::invalid_argument when factor < 1, trim < 0 or n <= 2 trim (nothing would be left).
std::vector<Eigen::Index> kept_samples(Eigen::Index n, const Decimation& d);

/// x at `kept_samples(x.size(), {factor, trim})` (x is expected to be low-pass filtered already).
Eigen::VectorXd decimate(const Eigen::Ref<const Eigen::VectorXd>& x, int factor, Eigen::Index trim);

/// The rows of X at `kept_samples(X.rows(), {factor, trim})`.
Eigen::MatrixXd decimate_rows(const Eigen::Ref<const Eigen::MatrixXd>& X, int factor, Eigen::Index trim);

// ---------------------------------------------------------------------------------------------
// Default cutoff from the data

/// The discrete Fourier transform X[k] = sum_j x[j] e^{-2 pi i j k / n} by the iterative radix-2
/// Cooley-Tukey algorithm (twiddle factors by cos/sin of each angle, not by recurrence). Throws
/// std::invalid_argument unless n is a power of two (n >= 1).
Eigen::VectorXcd fft(const Eigen::Ref<const Eigen::VectorXcd>& x);

/// The frequency (Hz) below which `power_fraction` of the power of the signal x lies, its noise
/// excluded; 0 when nothing of x stands out of its noise floor (e.g. a constant or a ramp).
/// Steps: remove the least-squares line (0 when nothing is left but its rounding, max |residual|
/// <= 1e-9 max |x|: a constant or a ramp); Hann window w[j] = sin^2(pi j / (n - 1)) (side lobes fall
/// as f^-3, so no leakage reaches the upper band); zero padding to M = the power of two >= n; the
/// periodogram P[k] = |X[k]|^2, k = 1 .. M/2. White noise gives bins exponentially distributed
/// about their mean; the floor is estimated as median(P[M/4 .. M/2]) / ln 2 (the band above
/// sample_hz / 4 holds only noise for the signals this is meant for; content reaching into it would
/// raise the floor, but then the cutoff of `default_cutoff` is clamped anyway); bins above
/// floor * ln(1e4 M / 2) count as signal (a bin of pure noise exceeds that with probability
/// 1e-4 / (M / 2): about one false bin in 10^4 signals), with power P[k] - floor. The result is the
/// frequency k sample_hz / M of the first bin where the cumulative signal power reaches
/// power_fraction of the total. Resolution: a sinusoid of frequency f0 in T = n / sample_hz seconds
/// gives f0 to f0 + 2 / T (the Hann main lobe). Throws std::invalid_argument for n < 16,
/// sample_hz not positive or power_fraction not in (0, 1).
double content_frequency(const Eigen::Ref<const Eigen::VectorXd>& x, double sample_hz, double power_fraction = 0.999);

/// The rule of `default_cutoff`.
struct CutoffRule {
  double power_fraction = 0.999;         ///< of the signal power below the content frequency
  double factor = 5;                     ///< cutoff = factor x content frequency ...
  double max_fraction_of_nyquist = 0.4;  ///< ... at most this fraction of sample_hz / 2
};

/// A default cutoff for filtering measured positions (rows = samples, one column per joint):
///   cutoff = min(rule.factor max_j content_frequency(positions.col(j)), rule.max_fraction_of_nyquist sample_hz / 2).
/// The largest content over the joints, since one filter must serve every signal (parallel
/// filtering); columns without content above their noise (not moving) are skipped. The factor 5
/// keeps the highest harmonic that matters well inside the pass band (order 4 at fc / 5: |H|^2 =
/// 1 - 2.6e-6), so the velocities and accelerations, which weigh the harmonics by their frequency
/// (squared), are not distorted; white noise does not move the result (its floor is subtracted).
/// A Fourier excitation of base frequency 0.1 Hz and 5 harmonics: content 0.5 Hz plus the
/// resolution, cutoff 2.5 to 3 Hz (2.75 Hz for 20 s at 1 kHz, with or without 5e-2 rad of noise). Throws NumericalError
/// when no column moves above its noise floor (then give a cutoff yourself), std::invalid_argument for fewer than 16
/// samples, sample_hz not positive or a rule outside factor >= 1, 0 < power_fraction < 1, 0 < max_fraction_of_nyquist
/// < 1.
double default_cutoff(const Eigen::MatrixXd& positions, double sample_hz, const CutoffRule& rule = {});

}  // namespace loopdyn::identification
