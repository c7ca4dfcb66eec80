// Signal preprocessing for identification (include/loopdyn/identification/filter.hpp).
//
// Oracles: the closed form |H|^2 = 1 / (1 + (tan(w/2) / K)^(2N)) of the digital Butterworth and
// the poles of the analog prototype mapped by the bilinear transform (hand-derived); a second
// implementation designed the other way (poles -> z^-1 biquads, direct form II transposed) and run
// in extended precision (long double, 64-bit mantissa); the steady-state response to sines fitted
// by least squares against H and |H|^2; the exact error terms of the difference formulas on
// polynomials; analytic derivatives of sines; a plain O(n^2) DFT and Parseval for the FFT;
// linearity (parallel filtering). Tolerances: 1e-12 relative where the computation is a few
// rounded operations per sample (a double identity, conventions: 1e-10; here tighter because
// the delta form keeps every term small and exact), noise bounds from the noise's predicted
// standard deviation (stated at each test).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/identification/filter.hpp"
#include "loopdyn/model/errors.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::identification;

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// The std::invalid_argument message of `call` (a test failure when it throws nothing or something else).
std::string invalid_argument_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected std::invalid_argument, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected std::invalid_argument, nothing thrown";
  return "";
}

#define EXPECT_MESSAGE(call, text)                                                               \
  do {                                                                                           \
    const std::string msg_ = invalid_argument_of([&] { (void)(call); });                         \
    EXPECT_NE(msg_.find(text), std::string::npos) << "expected '" << (text) << "' in: " << msg_; \
  } while (0)

/// Portable draws: uniform in [0, 1) from the top 53 bits, normal by Box-Muller.
struct Draws {
  std::mt19937_64 gen;
  explicit Draws(std::uint64_t seed) : gen(seed) {}
  double uniform() { return static_cast<double>(gen() >> 11) * 0x1.0p-53; }
  double normal() {
    const double u1 = 1 - uniform(), u2 = uniform();
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * kPi * u2);
  }
};

/// |H(f)|^2 of the digital Butterworth from its closed form, or -1 when (tan / K)^(2N) overflows.
double closed_form_power(int order, double cutoff_hz, double sample_hz, double f_hz) {
  const double K = std::tan(kPi * cutoff_hz / sample_hz);
  const double x = std::pow(std::tan(kPi * f_hz / sample_hz) / K, 2 * order);
  return std::isfinite(x) && x < 1e250 ? 1 / (1 + x) : -1;
}

/// Amplitude and phase of y against sin(w k + phi) on samples [from, to): y ~ A sin + B cos, by
/// least squares; returns A + i B (the complex gain).
std::complex<double> fitted_gain(const Eigen::VectorXd& y, double w, double phi, Eigen::Index from, Eigen::Index to) {
  double ss = 0, sc = 0, cc = 0, ys = 0, yc = 0;
  for (Eigen::Index k = from; k < to; ++k) {
    const double s = std::sin(w * static_cast<double>(k) + phi), c = std::cos(w * static_cast<double>(k) + phi);
    ss += s * s;
    sc += s * c;
    cc += c * c;
    ys += y[k] * s;
    yc += y[k] * c;
  }
  const double det = ss * cc - sc * sc;
  return {(ys * cc - yc * sc) / det, (yc * ss - ys * sc) / det};
}

// ---------------------------------------------------------------------------------------------
// The second implementation: the poles of the analog prototype p_k = e^{i pi (2k + N + 1) / (2N)}
// mapped by z = (1 + K p) / (1 - K p), each pair as 1 + a1 z^-1 + a2 z^-2 with a1 = -2 Re z,
// a2 = |z|^2 and numerator g (1 + z^-1)^2, g = (1 + a1 + a2) / 4 (DC gain 1); run in direct form II
// transposed from rest at the first value.

template <class T>
struct DirectSection {
  T b0, b1, b2, a1, a2;
};

template <class T>
std::vector<DirectSection<T>> direct_design(int order, T ratio) {
  const T pi = std::acos(T(-1)), K = std::tan(pi * ratio);
  std::vector<DirectSection<T>> sections;
  for (int k = 0; 2 * k + order + 1 <= 2 * order; ++k) {
    const T theta = pi * T(2 * k + order + 1) / T(2 * order);
    const std::complex<T> p(std::cos(theta), std::sin(theta));
    const std::complex<T> z = (T(1) + K * p) / (T(1) - K * p);
    if (2 * k + order + 1 == 2 * order) {  // the real pole
      const T a1 = -z.real(), g = (1 + a1) / 2;
      sections.push_back({g, g, 0, a1, 0});
    } else {
      const T a1 = -2 * z.real(), a2 = std::norm(z), g = (1 + a1 + a2) / 4;
      sections.push_back({g, 2 * g, g, a1, a2});
    }
  }
  return sections;
}

template <class T>
std::vector<T> direct_filter(const std::vector<DirectSection<T>>& sections, std::vector<T> y) {
  for (const auto& s : sections) {
    T s2 = (s.b2 - s.a2) * y[0], s1 = (s.b1 - s.a1) * y[0] + s2;
    for (T& v : y) {
      const T u = v, out = s.b0 * u + s1;
      s1 = s.b1 * u - s.a1 * out + s2;
      s2 = s.b2 * u - s.a2 * out;
      v = out;
    }
  }
  return y;
}

// ---------------------------------------------------------------------------------------------
// Design

const std::vector<double> kRatios = {1e-4, 2e-4, 1e-3, 0.01, 0.1, 0.3, 0.45};  // cutoff / sample rate

// |H| against the closed form on a linear and a logarithmic grid up to the Nyquist frequency (relative
// 1e-12 wherever the closed form is representable), 1 at DC, 1/sqrt(2) at the cutoff, monotonic up to
// the rounding of |H| (a product of up to 4 complex quotients of a few roundings each: 32 eps; in the
// flat pass band successive values differ by rounding only, measured up to 13.5 eps).
TEST(Butterworth, ResponseIsTheClosedForm) {
  double worst = 0, worst_dc = 0, worst_cut = 0;
  for (int order = 1; order <= 8; ++order)
    for (const double ratio : kRatios) {
      const double fs = 1000, fc = ratio * fs;
      const Butterworth f = butterworth_lowpass(order, fc, fs);
      ASSERT_EQ(static_cast<int>(f.sections.size()), (order + 1) / 2);
      worst_dc = std::max(worst_dc, std::abs(frequency_response(f, 0) - 1.0));
      worst_cut = std::max(worst_cut, std::abs(std::abs(frequency_response(f, fc)) - std::sqrt(0.5)));
      for (const bool logarithmic : {false, true}) {
        double previous = 1;
        for (int i = 0; i <= 4000; ++i) {
          const double fr = logarithmic ? fc * 1e-3 * std::pow(fs / 2 / (fc * 1e-3), i / 4000.0) : fs / 2 * i / 4000.0;
          const double mag = std::abs(frequency_response(f, fr));
          ASSERT_LE(mag, previous * (1 + 32 * kEps))
              << "order " << order << " ratio " << ratio << " at " << fr << " Hz";
          previous = mag;
          const double expected = closed_form_power(order, fc, fs, fr);
          if (expected > 0) {
            const double err = std::abs(mag * mag - expected) / expected;
            worst = std::max(worst, err);
            ASSERT_LT(err, 1e-12) << "order " << order << " ratio " << ratio << " at " << fr << " Hz";
          }
        }
        EXPECT_LT(previous, 1e-15);  // the zeros at z = -1
      }
    }
  EXPECT_LT(worst_dc, 1e-15);
  EXPECT_LT(worst_cut, 1e-12);
  std::printf("[ measured ] |H|^2 against the closed form: max relative %.2g; |H(0) - 1| %.2g; "
              "||H(fc)| - 1/sqrt 2| %.2g (orders 1..8, fc/fs 1e-4 .. 0.45)\n",
              worst, worst_dc, worst_cut);
}

// The poles are those of the prototype mapped by the bilinear transform, inside the unit circle;
// the z^-1 coefficients are the delta form's; the slowest pole is the one reported.
TEST(Butterworth, PolesAndCoefficients) {
  for (int order = 1; order <= 8; ++order)
    for (const double ratio : kRatios) {
      const Butterworth f = butterworth_lowpass(order, ratio * 1000, 1000);
      const double K = std::tan(kPi * ratio);
      std::vector<bool> matched(f.sections.size(), false);
      double slowest = -1e300;
      for (int k = 0; k < order; ++k) {
        const double theta = kPi * (2 * k + order + 1) / (2.0 * order);
        const std::complex<double> p(std::cos(theta), std::sin(theta));
        const std::complex<double> q = 2 * K * p / (1.0 - K * p);  // z - 1 for z = (1 + K p) / (1 - K p)
        const double radius = std::abs(1.0 + q), log_radius = 0.5 * std::log1p(2 * q.real() + std::norm(q));
        EXPECT_LT(radius, 1.0) << "order " << order << " ratio " << ratio;
        slowest = std::max(slowest, log_radius);
        // some section's denominator vanishes at this pole (relative to the size of its terms)
        bool found = false;
        for (size_t i = 0; i < f.sections.size() && !found; ++i) {
          const FilterSection& s = f.sections[i];
          const std::complex<double> D = s.degree == 2 ? q * q + s.c1 * q + s.c0 : q + s.c0;
          const double scale = s.degree == 2 ? std::norm(q) + s.c1 * std::abs(q) + s.c0 : std::abs(q) + s.c0;
          found = std::abs(D) < 1e-13 * scale;
          if (found) matched[i] = true;
        }
        EXPECT_TRUE(found) << "order " << order << " ratio " << ratio << " pole " << k;
      }
      for (size_t i = 0; i < matched.size(); ++i) EXPECT_TRUE(matched[i]) << "section " << i;
      EXPECT_NEAR(slowest_pole_log_radius(f), slowest, 1e-10 * std::abs(slowest));
      for (const FilterSection& s : f.sections) {
        // z^-1 form = delta form: a1 = c1 - 2, a2 = 1 - c1 + c0 (degree 1: a1 = c0 - 1), zeros at -1;
        // a few roundings of numbers up to 4
        EXPECT_EQ(s.a[0], 1.0);
        if (s.degree == 2) {
          EXPECT_NEAR(s.a[1], s.c1 - 2, 1e-14);
          EXPECT_NEAR(s.a[2], 1 - s.c1 + s.c0, 1e-14);
          EXPECT_GT(1 - s.a[2], 0);
          EXPECT_DOUBLE_EQ(s.b[1], 2 * s.b[0]);
          EXPECT_DOUBLE_EQ(s.b[2], s.b[0]);
        } else {
          EXPECT_NEAR(s.a[1], s.c0 - 1, 1e-14);
          EXPECT_EQ(s.a[2], 0.0);
          EXPECT_DOUBLE_EQ(s.b[1], s.b[0]);
        }
        EXPECT_EQ(s.b[0], s.g);
      }
    }
}

// Why sections: multiplied out into one polynomial of order 8 at fc = 1e-3 fs, sum(b) / sum(a) (the
// DC gain) has no correct digit left, while the sections in their delta form give 1 to rounding.
TEST(Butterworth, OnePolynomialWouldLoseTheDcGain) {
  const Butterworth f = butterworth_lowpass(8, 1, 1000);
  std::vector<double> b = {1}, a = {1};
  auto multiply = [](const std::vector<double>& p, const std::array<double, 3>& s) {
    std::vector<double> r(p.size() + 2, 0.0);
    for (size_t i = 0; i < p.size(); ++i)
      for (size_t j = 0; j < 3; ++j) r[i + j] += p[i] * s[j];
    return r;
  };
  for (const FilterSection& s : f.sections) {
    b = multiply(b, s.b);
    a = multiply(a, s.a);
  }
  double sb = 0, sa = 0;
  for (const double v : b) sb += v;
  for (const double v : a) sa += v;
  const double polynomial_error = std::abs(sb / sa - 1), sections_error = std::abs(frequency_response(f, 0) - 1.0);
  EXPECT_GT(polynomial_error, 1e-2);
  EXPECT_LT(sections_error, 1e-15);
  std::printf("[ measured ] order 8, fc/fs = 1e-3: DC gain error of one polynomial %.2g, of the sections %.2g\n",
              polynomial_error, sections_error);
}

TEST(Butterworth, RejectsBadArguments) {
  EXPECT_MESSAGE(butterworth_lowpass(0, 10, 1000), "butterworth_lowpass: order is 0, expected 1..8");
  EXPECT_MESSAGE(butterworth_lowpass(9, 10, 1000), "butterworth_lowpass: order is 9");
  EXPECT_MESSAGE(butterworth_lowpass(4, 0, 1000), "butterworth_lowpass: cutoff_hz is 0 Hz");
  EXPECT_MESSAGE(butterworth_lowpass(4, -1, 1000), "butterworth_lowpass: cutoff_hz is -1 Hz");
  EXPECT_MESSAGE(butterworth_lowpass(4, 500, 1000), "cutoff_hz is 500 Hz, expected a frequency in (0, 500) Hz");
  EXPECT_MESSAGE(butterworth_lowpass(4, 700, 1000), "below the Nyquist frequency");
  EXPECT_MESSAGE(butterworth_lowpass(4, std::nan(""), 1000), "butterworth_lowpass: cutoff_hz is nan");
  EXPECT_MESSAGE(butterworth_lowpass(4, 10, 0), "butterworth_lowpass: sample_hz is 0");
  EXPECT_MESSAGE(butterworth_lowpass(4, 10, std::numeric_limits<double>::infinity()), "sample_hz is inf");
  EXPECT_NO_THROW(butterworth_lowpass(8, 1e-3, 1e4));
  EXPECT_NO_THROW(butterworth_lowpass(1, 499.9, 1000));
}

// ---------------------------------------------------------------------------------------------
// One pass and filtfilt

// The delta form in double against the direct form designed independently and run in long double,
// at fc = 2e-4 fs (2 Hz at 10 kHz) and 1e-2 fs: agreement to about 1e-14. The same direct form in
// double is measured too: at 2e-4 fs it is off by about 1e-10, why the library runs the delta form.
TEST(Filter, DeltaFormAgainstExtendedPrecision) {
  if (std::numeric_limits<long double>::digits < 64) GTEST_SKIP() << "long double has no extended precision here";
  Draws draws(11);
  for (const double ratio : {2e-4, 1e-2})
    for (const int order : {2, 5, 8}) {
      const Eigen::Index n = 200000;
      Eigen::VectorXd x(n);
      std::vector<long double> xl(static_cast<size_t>(n));
      std::vector<double> xd(static_cast<size_t>(n));
      for (Eigen::Index k = 0; k < n; ++k) {
        x[k] = 1 + std::sin(2 * kPi * 0.3 * ratio * static_cast<double>(k)) + 0.1 * draws.normal();
        xl[static_cast<size_t>(k)] = x[k];
        xd[static_cast<size_t>(k)] = x[k];
      }
      const Eigen::VectorXd y = filter(butterworth_lowpass(order, ratio * 1e4, 1e4), x);
      const std::vector<long double> oracle = direct_filter(direct_design<long double>(order, ratio), xl);
      const std::vector<double> direct = direct_filter(direct_design<double>(order, ratio), xd);
      double err = 0, err_direct = 0;
      for (Eigen::Index k = 0; k < n; ++k) {
        err = std::max(err, static_cast<double>(std::abs(y[k] - oracle[static_cast<size_t>(k)])));
        err_direct = std::max(
            err_direct, static_cast<double>(std::abs(direct[static_cast<size_t>(k)] - oracle[static_cast<size_t>(k)])));
      }
      EXPECT_LT(err, 1e-12) << "order " << order << " ratio " << ratio;
      if (ratio < 1e-3) EXPECT_GT(err_direct, 100 * err) << "order " << order;
      std::printf("[ measured ] fc/fs %g order %d: max error against long double: delta form %.2g, direct form %.2g\n",
                  ratio, order, err, err_direct);
    }
}

// One pass in its steady state: the complex gain of a sine is H(f) (magnitude and phase lag).
TEST(Filter, SinesGetTheFrequencyResponse) {
  double worst = 0;
  for (const int order : {1, 4, 7})
    for (const double rel : {0.05, 0.5, 1.0, 2.0}) {
      const Butterworth f = butterworth_lowpass(order, 10, 1000);
      const double w = 2 * kPi * rel * 10 / 1000, phi = 0.4;
      const Eigen::Index settle = settling_samples(f, 1e-14), n = settle + 20000;
      Eigen::VectorXd x(n);
      for (Eigen::Index k = 0; k < n; ++k) x[k] = std::sin(w * static_cast<double>(k) + phi);
      const std::complex<double> gain = fitted_gain(filter(f, x), w, phi, settle, n);
      const std::complex<double> H = frequency_response(f, rel * 10);
      const double err = std::abs(gain - H) / std::abs(H);
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-10) << "order " << order << " at " << rel << " fc: " << gain << " vs " << H;
    }
  std::printf("[ measured ] one pass, sines: complex gain against H, max relative %.2g\n", worst);
}

// filtfilt: a constant and a ramp come through unchanged, ends included, for every order and
// fc/fs from 0.3 down to 1e-4, at the shortest length the padding allows and at 3 paddings.
TEST(Filtfilt, ConstantAndRampPassUnchanged) {
  double worst = 0;
  for (int order = 1; order <= 8; ++order)
    for (const double ratio : {0.3, 0.1, 0.01, 1e-3, 1e-4}) {
      if (ratio == 1e-4 && order != 1 && order != 4 && order != 8) continue;  // long signals: three orders
      const Butterworth f = butterworth_lowpass(order, ratio * 1000, 1000);
      const Eigen::Index P = padding_length(f);
      for (const Eigen::Index n : {P + 1, 3 * P}) {
        Eigen::VectorXd ramp(n);
        for (Eigen::Index k = 0; k < n; ++k) ramp[k] = 0.3 - 2.0 * static_cast<double>(k) / static_cast<double>(n);
        const Eigen::VectorXd c = Eigen::VectorXd::Constant(n, -0.7);
        const double er = (filtfilt(f, ramp) - ramp).cwiseAbs().maxCoeff() / ramp.cwiseAbs().maxCoeff();
        const double ec = (filtfilt(f, c) - c).cwiseAbs().maxCoeff() / 0.7;
        worst = std::max({worst, er, ec});
        EXPECT_LT(er, 1e-12) << "ramp, order " << order << " ratio " << ratio << " n " << n;
        EXPECT_LT(ec, 1e-12) << "constant, order " << order << " ratio " << ratio << " n " << n;
      }
    }
  // the customary padding of 3 (order + 1) leaves the initial transients in the ends
  const Butterworth f = butterworth_lowpass(4, 10, 1000);
  Eigen::VectorXd ramp(5000);
  for (Eigen::Index k = 0; k < ramp.size(); ++k) ramp[k] = 1e-3 * static_cast<double>(k);
  const double short_padding = (filtfilt(f, ramp, 15) - ramp).cwiseAbs().maxCoeff() / ramp.cwiseAbs().maxCoeff();
  EXPECT_GT(short_padding, 1e-4);
  EXPECT_EQ(padding_length(f), 1342);
  std::printf("[ measured ] filtfilt of constants and ramps: max relative error %.2g; with the padding "
              "3 (order + 1) = 15 instead of %ld (order 4, fc/fs = 0.01): %.2g\n",
              worst, static_cast<long>(padding_length(f)), short_padding);
}

// filtfilt of a sine: the gain is |H|^2 and there is no phase shift (least-squares fit away from the
// ends, where the reflection's effect is below 1e-14): to 1e-10 relative, and 1e-14 absolute in the
// stop band (|H|^2 down to 2e-8 at 3 fc, order 8, where the rounding of the samples dominates).
TEST(Filtfilt, ZeroPhaseSquaredAmplitude) {
  double worst_gain = 0, worst_phase = 0;
  for (const int order : {3, 4, 8})
    for (const double rel : {0.05, 0.3, 1.0, 1.7, 3.0}) {
      const Butterworth f = butterworth_lowpass(order, 10, 1000);
      const double w = 2 * kPi * rel * 10 / 1000, phi = -1.1;
      const Eigen::Index settle = settling_samples(f, 1e-14), n = 2 * settle + 20000;
      Eigen::VectorXd x(n);
      for (Eigen::Index k = 0; k < n; ++k) x[k] = std::sin(w * static_cast<double>(k) + phi);
      const std::complex<double> gain = fitted_gain(filtfilt(f, x), w, phi, settle, n - settle);
      const double H2 = std::norm(frequency_response(f, rel * 10));
      EXPECT_LT(std::abs(gain - H2), 1e-10 * H2 + 1e-14) << "order " << order << " at " << rel << " fc: " << gain;
      if (rel <= 1) {
        worst_gain = std::max(worst_gain, std::abs(gain.real() - H2) / H2);
        worst_phase = std::max(worst_phase, std::abs(std::arg(gain)));
        EXPECT_LT(std::abs(std::arg(gain)), 1e-10) << "order " << order << " at " << rel << " fc";
      }
    }
  std::printf("[ measured ] filtfilt, sines up to fc: gain against |H|^2 max relative %.2g, phase max %.2g rad\n",
              worst_gain, worst_phase);
}

TEST(Filtfilt, ShortSignalsAndBadPaddingAreErrors) {
  const Butterworth f = butterworth_lowpass(4, 10, 1000);
  const Eigen::Index P = padding_length(f);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(P, 0, 1);
  EXPECT_MESSAGE(filtfilt(f, x), "filtfilt: x has 1342 samples, the order-4 Butterworth at 10 Hz of 1000 Hz pads "
                                 "each end with 1342 (its transient) and needs at least 1343");
  EXPECT_MESSAGE(filtfilt(f, x, -2), "filtfilt: padding is -2");
  EXPECT_MESSAGE(filtfilt_columns(f, Eigen::MatrixXd::Zero(10, 2), 10), "x has 10 samples");
  EXPECT_NO_THROW(filtfilt(f, x, P - 1));
  EXPECT_EQ(filtfilt(f, x, 0).size(), P);
}

// Columns are filtered independently, and filtering is linear: the filtered regressor times X is
// the filtered Y X (parallel filtering keeps tau = Y X).
TEST(Filtfilt, ColumnsAndParallelFiltering) {
  Draws draws(5);
  const Butterworth f = butterworth_lowpass(4, 10, 1000);
  const Eigen::Index n = 4000;
  Eigen::MatrixXd Y(n, 3);
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index j = 0; j < 3; ++j)
      Y(k, j) = std::sin(0.002 * static_cast<double>((j + 1) * k)) + 0.01 * draws.normal();
  const Eigen::Vector3d X(2.5, -0.4, 1.3);
  const Eigen::MatrixXd Yf = filtfilt_columns(f, Y);
  for (Eigen::Index j = 0; j < 3; ++j) EXPECT_EQ(Yf.col(j), filtfilt(f, Y.col(j)));
  const Eigen::VectorXd tau = Y * X;
  EXPECT_LT((filtfilt(f, tau) - Yf * X).cwiseAbs().maxCoeff(), 1e-12 * tau.cwiseAbs().maxCoeff());
}

// settling_samples: the l1 tail of the impulse response, computed here from a long impulse response;
// ||h||_1 lies in [1, 1.75] up to fc = 0.1 fs and below 3.3 up to 0.45 fs, as the header says.
TEST(Filter, SettlingIsTheImpulseResponseTail) {
  for (const int order : {1, 2, 4, 8})
    for (const double ratio : {0.45, 0.1, 0.01}) {
      const Butterworth f = butterworth_lowpass(order, ratio * 1000, 1000);
      Eigen::VectorXd impulse = Eigen::VectorXd::Zero(4 * padding_length(f));
      impulse[1] = 1;  // rest at 0, then the impulse
      const Eigen::VectorXd h = filter(f, impulse).tail(impulse.size() - 1);
      std::vector<double> tail(static_cast<size_t>(h.size()) + 1, 0.0);
      for (Eigen::Index k = h.size() - 1; k >= 0; --k)
        tail[static_cast<size_t>(k)] = tail[static_cast<size_t>(k) + 1] + std::abs(h[k]);
      EXPECT_GE(tail[0], 1 - 1e-12);
      EXPECT_LE(tail[0], ratio <= 0.1 ? 1.75 : 3.3) << "order " << order << " ratio " << ratio;
      for (const double tol : {1e-2, 1e-3, 1e-6}) {
        const auto m = static_cast<size_t>(settling_samples(f, tol));
        EXPECT_LE(tail[m], tol * (1 + 1e-9)) << "order " << order << " ratio " << ratio << " tol " << tol;
        if (m > 0) EXPECT_GT(tail[m - 1], tol * (1 - 1e-9)) << "order " << order << " ratio " << ratio;
      }
    }
  EXPECT_MESSAGE(settling_samples(butterworth_lowpass(2, 10, 1000), 0), "settling_samples: tolerance is 0");
}

// ---------------------------------------------------------------------------------------------
// Derivatives

// The samples below lie on a dyadic grid (dt = 1/128) and the polynomials have dyadic coefficients,
// so every sample, difference and quotient is exact in double: the formulas are checked without
// rounding, with equality.

// Exact for a quadratic (first derivative) and a cubic (second derivative), ends included.
TEST(Derivative, ExactOnLowDegreePolynomials) {
  const double dt = 1.0 / 128;
  const Eigen::Index n = 257;
  Eigen::VectorXd quad(n), dquad(n), cubic(n), ddcubic(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = dt * static_cast<double>(k - 128);
    quad[k] = 0.75 - 1.25 * t + 2.5 * t * t;
    dquad[k] = -1.25 + 5 * t;
    cubic[k] = 0.375 + t * (0.875 + t * (-1.5 + 0.625 * t));
    ddcubic[k] = -3.0 + 3.75 * t;
  }
  EXPECT_EQ(derivative(quad, dt), dquad);
  EXPECT_EQ(second_derivative(cubic, dt), ddcubic);
}

// The leading error terms, exactly: x = t^3 (x''' = 6) gives +dt^2 inside and -2 dt^2 at both ends;
// x = t^4 (x'''' = 24) gives +2 dt^2 inside and -22 dt^2 at both ends for the second derivative.
TEST(Derivative, LeadingErrorTermsOnCubicAndQuartic) {
  const double dt = 1.0 / 128;
  const Eigen::Index n = 257;
  Eigen::VectorXd x3(n), x4(n), d3(n), dd4(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = dt * static_cast<double>(k - 128);
    x3[k] = t * t * t;
    x4[k] = t * t * t * t;
    d3[k] = 3 * t * t;
    dd4[k] = 12 * t * t;
  }
  const Eigen::VectorXd e1 = derivative(x3, dt) - d3, e2 = second_derivative(x4, dt) - dd4;
  const double h2 = dt * dt;
  EXPECT_EQ(e1[0], -2 * h2);
  EXPECT_EQ(e1[n - 1], -2 * h2);
  EXPECT_EQ(e2[0], -22 * h2);
  EXPECT_EQ(e2[n - 1], -22 * h2);
  for (Eigen::Index k = 1; k + 1 < n; ++k) {
    ASSERT_EQ(e1[k], h2) << k;
    ASSERT_EQ(e2[k], 2 * h2) << k;
  }
}

// O(dt^2) on a sum of sines: halving dt divides the largest error (ends included) by 4.
TEST(Derivative, SecondOrderConvergence) {
  auto x = [](double t) { return std::sin(2 * t) + 0.5 * std::cos(5.3 * t + 1) + 0.2 * std::sin(11 * t); };
  auto v = [](double t) { return 2 * std::cos(2 * t) - 2.65 * std::sin(5.3 * t + 1) + 2.2 * std::cos(11 * t); };
  auto a = [](double t) { return -4 * std::sin(2 * t) - 14.045 * std::cos(5.3 * t + 1) - 24.2 * std::sin(11 * t); };
  auto errors = [&](double dt) {
    const auto n = static_cast<Eigen::Index>(std::lround(2 / dt)) + 1;
    Eigen::VectorXd s(n), sv(n), sa(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double t = dt * static_cast<double>(k);
      s[k] = x(t);
      sv[k] = v(t);
      sa[k] = a(t);
    }
    return std::pair{(derivative(s, dt) - sv).cwiseAbs().maxCoeff(),
                     (second_derivative(s, dt) - sa).cwiseAbs().maxCoeff()};
  };
  const auto [v1, a1] = errors(2e-3);
  const auto [v2, a2] = errors(1e-3);
  const double order_v = std::log2(v1 / v2), order_a = std::log2(a1 / a2);
  EXPECT_NEAR(order_v, 2, 0.02);
  EXPECT_NEAR(order_a, 2, 0.02);
  std::printf("[ measured ] derivative errors at dt = 2e-3 / 1e-3: velocity %.3g / %.3g (order %.4f), "
              "acceleration %.3g / %.3g (order %.4f)\n",
              v1, v2, order_v, a1, a2, order_a);
}

// The identification chain on a measured sine: 1 Hz, 1 rad, sampled at 1 kHz and quantised to
// 1e-4 rad, filtfilt at 10 Hz (order 4), central differences, the trimmed ends dropped.
// Predicted noise (quantisation: white, sigma = 1e-4 / sqrt 12 = 2.9e-5 rad over 0..500 Hz):
// velocity sigma_v ~ sigma sqrt(2 / fs int_0^fc (2 pi f)^2 df) = 1.5e-4 rad/s, acceleration
// sigma_a ~ sigma sqrt(2 / fs int_0^fc (2 pi f)^4 df) = 7e-3 rad/s^2; the bounds are about 4 sigma.
// Without noise what is left is the difference truncation, w^3 dt^2 / 6 = 4.1e-5 rad/s and
// w^4 dt^2 / 12 = 1.3e-4 rad/s^2, and the end effects of the reflection beyond the trim.
TEST(Derivative, NoisySineThroughTheChain) {
  const double fs = 1000, dt = 1 / fs, w = 2 * kPi, phi = 0.3;
  const Eigen::Index n = 10001;
  Eigen::VectorXd q(n), qd(n), qdd(n), measured(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = dt * static_cast<double>(k);
    q[k] = std::sin(w * t + phi);
    qd[k] = w * std::cos(w * t + phi);
    qdd[k] = -w * w * std::sin(w * t + phi);
    measured[k] = 1e-4 * std::round(q[k] / 1e-4);
  }
  const Butterworth f = butterworth_lowpass(4, 10, fs);
  const Decimation d = choose_decimation(f);
  auto kept_error = [&](const Eigen::VectorXd& e) { return e.segment(d.trim, n - 2 * d.trim).cwiseAbs().maxCoeff(); };

  const Eigen::VectorXd qf = filtfilt(f, measured);
  const double eq = kept_error(qf - q), ev = kept_error(derivative(qf, dt) - qd),
               ea = kept_error(second_derivative(qf, dt) - qdd);
  EXPECT_LT(eq, 2e-5);  // below the quantisation step
  EXPECT_LT(ev, 6e-4);
  EXPECT_LT(ea, 3e-2);
  // the same without filtering: the second difference of the quantisation noise, 1e-4 / dt^2 = 100 rad/s^2
  const double ea_raw = kept_error(second_derivative(measured, dt) - qdd);
  EXPECT_GT(ea_raw, 10);

  const Eigen::VectorXd qf0 = filtfilt(f, q);  // no quantisation
  const double ev0 = kept_error(derivative(qf0, dt) - qd), ea0 = kept_error(second_derivative(qf0, dt) - qdd);
  EXPECT_LT(ev0, 6e-5);
  EXPECT_LT(ea0, 4e-3);
  std::printf("[ measured ] 1 Hz sine, 1e-4 rad quantisation, 1 kHz, fc 10 Hz order 4, trim %ld: max error "
              "q %.2g rad, qd %.2g rad/s (%.2g of the peak), qdd %.2g rad/s^2 (%.2g of the peak); unfiltered qdd %.3g; "
              "without quantisation qd %.2g, qdd %.2g\n",
              static_cast<long>(d.trim), eq, ev, ev / w, ea, ea / (w * w), ea_raw, ev0, ea0);
}

// The sixth-order stencils at one sample: exact (to rounding) on polynomials of degree 6 (first
// derivative) and 7 (second), at spacings 1 and 5; on a sine the error falls as h^6 (halving h
// divides it by 64, within 10 %); outside the stencil's reach an invalid argument.
TEST(Derivative, SixthOrderStencilsAtOneSample) {
  const double dt = 1.0 / 64;
  const Eigen::Index n = 129;
  Eigen::VectorXd p6(n), p7(n);
  const auto t_of = [&](Eigen::Index k) { return dt * static_cast<double>(k - 64); };
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = t_of(k);
    p6[k] = 0.5 + t * (-1.0 + t * (0.75 + t * (0.5 + t * (-0.25 + t * (0.125 + t * 0.0625)))));
    p7[k] = p6[k] * t;  // degree 7
  }
  for (Eigen::Index s : {1, 5})
    for (Eigen::Index k : {Eigen::Index(64), Eigen::Index(3 * s), n - 1 - 3 * s}) {
      const double t = t_of(k);
      const double d6 = -1.0 + t * (1.5 + t * (1.5 + t * (-1.0 + t * (0.625 + t * 0.375))));
      // p7 = t p6: p7'' = 2 p6' + t p6''
      const double dd6 = 1.5 + t * (3.0 + t * (-3.0 + t * (2.5 + t * 1.875)));
      EXPECT_NEAR(derivative_at(p6, k, s, dt), d6, 1e-11) << s << " " << k;
      EXPECT_NEAR(second_derivative_at(p7, k, s, dt), 2 * d6 + t * dd6, 1e-9) << s << " " << k;
    }
  const auto sine_error = [](double h) {
    Eigen::VectorXd x(7);
    for (Eigen::Index k = 0; k < 7; ++k) x[k] = std::sin(1 + h * static_cast<double>(k - 3));
    return std::abs(derivative_at(x, 3, 1, h) - std::cos(1.0));
  };
  EXPECT_NEAR(sine_error(0.2) / sine_error(0.1), 64, 6.4);
  EXPECT_THROW(derivative_at(p6, 2, 1, dt), std::invalid_argument);
  EXPECT_THROW(second_derivative_at(p6, n - 3, 1, dt), std::invalid_argument);
  EXPECT_THROW(derivative_at(p6, 64, 0, dt), std::invalid_argument);
  EXPECT_THROW(derivative_at(p6, 64, 1, 0), std::invalid_argument);
}

TEST(Derivative, RejectsShortSignalsAndBadSteps) {
  EXPECT_MESSAGE(derivative(Eigen::VectorXd::Zero(2), 0.1), "derivative: x.size() is 2, expected at least 3 samples");
  EXPECT_MESSAGE(second_derivative(Eigen::VectorXd::Zero(3), 0.1), "second_derivative: x.size() is 3");
  EXPECT_MESSAGE(derivative(Eigen::VectorXd::Zero(5), 0), "derivative: dt is 0");
  EXPECT_MESSAGE(second_derivative_columns(Eigen::MatrixXd::Zero(5, 2), -1), "second_derivative: dt is -1");
  const Eigen::MatrixXd X = Eigen::MatrixXd::Random(50, 3);
  const Eigen::MatrixXd V = derivative_columns(X, 0.1), A = second_derivative_columns(X, 0.1);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_EQ(V.col(j), derivative(X.col(j), 0.1));
    EXPECT_EQ(A.col(j), second_derivative(X.col(j), 0.1));
  }
}

// ---------------------------------------------------------------------------------------------
// Decimation

TEST(Decimation, FactorAndTrimFromTheFilter) {
  const Butterworth f = butterworth_lowpass(4, 10, 1000);
  const Decimation d = choose_decimation(f);
  EXPECT_EQ(d.factor, 10);  // 100 Hz after decimation: 10 samples per cutoff period
  EXPECT_EQ(d.trim, settling_samples(f, 1e-3));
  EXPECT_EQ(d.trim, 314);
  EXPECT_EQ(choose_decimation(f, 5).factor, 20);
  EXPECT_EQ(choose_decimation(butterworth_lowpass(4, 30, 1000)).factor, 3);
  EXPECT_EQ(choose_decimation(butterworth_lowpass(4, 200, 1000)).factor, 1);
  EXPECT_GT(choose_decimation(f, 10, 1e-6).trim, d.trim);
  EXPECT_MESSAGE(choose_decimation(f, 1.5), "choose_decimation: samples_per_cutoff_period is 1.5");
  EXPECT_MESSAGE(choose_decimation(f, 10, 1), "choose_decimation: trim_tolerance is 1");
}

TEST(Decimation, KeptSamples) {
  EXPECT_EQ(kept_samples(20, {3, 2}), (std::vector<Eigen::Index>{2, 5, 8, 11, 14, 17}));
  EXPECT_EQ(kept_samples(5, {1, 0}), (std::vector<Eigen::Index>{0, 1, 2, 3, 4}));
  EXPECT_EQ(kept_samples(5, {10, 2}), (std::vector<Eigen::Index>{2}));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(20, 0, 19);
  EXPECT_EQ(decimate(x, 3, 2), (Eigen::VectorXd(6) << 2, 5, 8, 11, 14, 17).finished());
  Eigen::MatrixXd X(20, 2);
  X << x, -x;
  const Eigen::MatrixXd Xd = decimate_rows(X, 3, 2);
  EXPECT_EQ(Xd.col(0), decimate(x, 3, 2));
  EXPECT_EQ(Xd.col(1), -decimate(x, 3, 2));
  EXPECT_MESSAGE(kept_samples(10, {1, 5}), "kept_samples: 10 samples, trimming 5 at each end leaves none");
  EXPECT_MESSAGE(decimate(x, 0, 1), "kept_samples: factor is 0");
  EXPECT_MESSAGE(decimate(x, 1, -1), "kept_samples: trim is -1");
}

// Filtered, then decimated to 100 Hz: a 190 Hz component (it would fold onto 10 Hz) is gone; what
// remains is the decimated filtered slow signal, to |H(190 Hz)|^2 = 2.6e-11 of the 190 Hz amplitude.
// (Near the ends the odd reflection turns the fast component's end value into a step of twice that
// value, which the filter passes: the comparison trims to a tail of 1e-13 instead of the default
// 1e-3, whose end effects of about 1e-3 x the end value are far below measurement noise.)
TEST(Decimation, NothingAliasesAfterTheFilter) {
  const double fs = 1000;
  const Butterworth f = butterworth_lowpass(4, 10, fs);
  const Decimation d = choose_decimation(f, 10, 1e-13);
  const Eigen::Index n = 20000;
  Eigen::VectorXd slow(n), both(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / fs;
    slow[k] = std::sin(2 * kPi * 1.3 * t);
    both[k] = slow[k] + std::sin(2 * kPi * 190 * t + 0.2);
  }
  const double alias = (decimate(filtfilt(f, both), d.factor, d.trim) - decimate(filtfilt(f, slow), d.factor, d.trim))
                           .cwiseAbs()
                           .maxCoeff();
  const double H2 = std::norm(frequency_response(f, 190));
  EXPECT_LT(H2, 3e-11);
  EXPECT_LT(alias, 1.5 * H2);
}

// ---------------------------------------------------------------------------------------------
// FFT and the default cutoff

TEST(Fft, MatchesThePlainDftAndParseval) {
  Draws draws(3);
  for (const Eigen::Index n : {1, 2, 4, 8, 64, 512}) {
    Eigen::VectorXcd x(n);
    for (Eigen::Index j = 0; j < n; ++j) x[j] = {draws.normal(), draws.normal()};
    const Eigen::VectorXcd X = fft(x);
    Eigen::VectorXcd dft(n);
    for (Eigen::Index k = 0; k < n; ++k) {
      std::complex<long double> s = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const long double angle = -2 * std::acos(-1.0L) * static_cast<long double>((j * k) % n) / n;
        s += std::complex<long double>(x[j].real(), x[j].imag()) *
             std::complex<long double>(std::cos(angle), std::sin(angle));
      }
      dft[k] = {static_cast<double>(s.real()), static_cast<double>(s.imag())};
    }
    EXPECT_LT((X - dft).norm(), 1e-14 * dft.norm()) << "n = " << n;
    EXPECT_NEAR(X.squaredNorm(), static_cast<double>(n) * x.squaredNorm(), 1e-13 * X.squaredNorm()) << "n = " << n;
  }
  EXPECT_MESSAGE(fft(Eigen::VectorXcd::Zero(12)), "fft: x.size() is 12, expected a power of two");
  EXPECT_MESSAGE(fft(Eigen::VectorXcd::Zero(0)), "fft: x.size() is 0");
}

// A sinusoid of frequency f0 over T seconds: f0 <= content <= f0 + 2 / T (the Hann main lobe) plus
// one bin; nothing (0) for a constant, a ramp and white noise.
TEST(ContentFrequency, SinesConstantsAndNoise) {
  const double fs = 1000;
  const Eigen::Index n = 20000;  // T = 20 s, M = 32768
  for (const double f0 : {0.37, 1.0, 5.3, 50.0, 123.4}) {
    Eigen::VectorXd x(n);
    for (Eigen::Index k = 0; k < n; ++k) x[k] = 0.8 * std::sin(2 * kPi * f0 * static_cast<double>(k) / fs + 1) + 3;
    const double c = content_frequency(x, fs);
    EXPECT_GE(c, f0) << f0;
    EXPECT_LE(c, f0 + 2.0 / 20 + fs / 32768) << f0;
  }
  EXPECT_EQ(content_frequency(Eigen::VectorXd::Constant(1000, 0.3), fs), 0.0);
  EXPECT_EQ(content_frequency(Eigen::VectorXd::Zero(1000), fs), 0.0);
  EXPECT_EQ(content_frequency(Eigen::VectorXd::LinSpaced(1000, 0.1, 2.7), fs), 0.0);
  Draws draws(17);
  int detected = 0;
  for (int r = 0; r < 50; ++r) {
    Eigen::VectorXd noise(8192);
    for (auto& v : noise) v = 1e-3 * draws.normal();
    if (content_frequency(noise, fs) > 0) ++detected;
  }
  EXPECT_EQ(detected, 0);
  EXPECT_MESSAGE(content_frequency(Eigen::VectorXd::Zero(15), fs), "content_frequency: x.size() is 15");
  EXPECT_MESSAGE(content_frequency(Eigen::VectorXd::Zero(100), fs, 1), "content_frequency: power_fraction is 1");
}

/// Joint positions of a Fourier excitation (Swevers 1997; as study::fourier_excitation): base
/// frequency 0.1 Hz, 5 harmonics, q_j = q0_j + sum_l a_l / (w l) sin(w l t) - b_l / (w l) cos(w l t),
/// a, b uniform in [-1, 1], times `scale`, plus white noise sigma, quantised to 1e-4 rad.
Eigen::MatrixXd fourier_positions(double seconds, double fs, double sigma, std::uint64_t seed, double scale = 1) {
  Draws draws(seed);
  const auto n = static_cast<Eigen::Index>(seconds * fs) + 1;
  const int joints = 4;
  const double w = 2 * kPi * 0.1;
  Eigen::MatrixXd Q(n, joints);
  for (int j = 0; j < joints; ++j) {
    double a[5], b[5];
    for (int l = 0; l < 5; ++l) {
      a[l] = 2 * draws.uniform() - 1;
      b[l] = 2 * draws.uniform() - 1;
    }
    for (Eigen::Index k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) / fs;
      double s = 0;
      for (int l = 1; l <= 5; ++l) s += (a[l - 1] * std::sin(w * l * t) - b[l - 1] * std::cos(w * l * t)) / (w * l);
      Q(k, j) = 1e-4 * std::round((0.3 * j + scale * s + sigma * draws.normal()) / 1e-4);
    }
  }
  return Q;
}

/// The rule without the noise floor, for comparison: 99.9 % of the periodogram's power of the
/// detrended, windowed signal.
double naive_content(const Eigen::VectorXd& x, double fs) {
  const Eigen::Index n = x.size();
  Eigen::Index M = 1;
  while (M < n) M *= 2;
  const Eigen::VectorXd line = Eigen::VectorXd::LinSpaced(n, 0, 1);
  Eigen::MatrixXd A(n, 2);
  A << Eigen::VectorXd::Ones(n), line;
  const Eigen::VectorXd r = x - A * A.colPivHouseholderQr().solve(x);
  Eigen::VectorXcd z = Eigen::VectorXcd::Zero(M);
  for (Eigen::Index j = 0; j < n; ++j) z[j] = r[j] * std::pow(std::sin(kPi * static_cast<double>(j) / (n - 1)), 2);
  const Eigen::VectorXcd Z = fft(z);
  double total = 0, cumulative = 0;
  for (Eigen::Index k = 1; k <= M / 2; ++k) total += std::norm(Z[k]);
  for (Eigen::Index k = 1; k <= M / 2; ++k)
    if ((cumulative += std::norm(Z[k])) >= 0.999 * total) return static_cast<double>(k) * fs / static_cast<double>(M);
  return fs / 2;
}

// Fourier trajectories of 0.1 Hz and 5 harmonics (content 0.5 Hz): the cutoff is 5 x (0.5 .. 0.6 Hz
// + one bin), the same with quantisation only and with white noise of 1e-3 and 5e-2 rad; the rule
// without the noise floor would put it near the Nyquist frequency at 5e-2 rad. A joint moving 100
// times less (amplitude ~5e-2 rad) in 1e-3 rad of noise is found as well.
TEST(DefaultCutoff, FourierTrajectoriesWithNoise) {
  const double fs = 1000, T = 20, bin = fs / 32768;
  const double clean = default_cutoff(fourier_positions(T, fs, 0, 21), fs);
  EXPECT_GE(clean, 5 * 0.5);
  EXPECT_LE(clean, 5 * (0.5 + 2 / T + bin));
  for (const double sigma : {1e-3, 5e-2}) {
    const Eigen::MatrixXd Q = fourier_positions(T, fs, sigma, 21);
    EXPECT_NEAR(default_cutoff(Q, fs), clean, 5 * bin) << "sigma " << sigma;
    if (sigma == 5e-2) {
      const double naive = naive_content(Q.col(0), fs);
      EXPECT_GT(naive, 100);
      std::printf("[ measured ] Fourier 0.1 Hz x 5 harmonics, 20 s at 1 kHz: cutoff %.3g Hz clean, %.3g Hz with "
                  "5e-2 rad noise; without the noise floor the content would be %.4g Hz\n",
                  clean, default_cutoff(Q, fs), naive);
    }
  }
  const Eigen::MatrixXd weak = fourier_positions(T, fs, 1e-3, 21, 0.01);
  EXPECT_NEAR(default_cutoff(weak, fs), clean, 5 * (2 / T + bin));
  // a joint that does not move (noise only) changes nothing
  Eigen::MatrixXd Q = fourier_positions(T, fs, 1e-3, 21);
  Draws draws(4);
  for (Eigen::Index k = 0; k < Q.rows(); ++k) Q(k, 2) = 0.5 + 1e-3 * draws.normal();
  Q.col(3).setConstant(1.2);
  EXPECT_NEAR(default_cutoff(Q, fs), default_cutoff(Q.leftCols(2), fs), 1e-12);
}

TEST(DefaultCutoff, ClampAndErrors) {
  const double fs = 1000;
  Eigen::MatrixXd fast(4000, 1);
  for (Eigen::Index k = 0; k < fast.rows(); ++k) fast(k, 0) = std::sin(2 * kPi * 100 * static_cast<double>(k) / fs);
  EXPECT_DOUBLE_EQ(default_cutoff(fast, fs), 0.4 * fs / 2);
  CutoffRule rule;
  rule.factor = 10;
  const Eigen::MatrixXd Q = fourier_positions(20, fs, 1e-4, 21);
  EXPECT_NEAR(default_cutoff(Q, fs, rule), 2 * default_cutoff(Q, fs), 1e-12);

  Draws draws(8);
  Eigen::MatrixXd noise(4000, 2);
  for (Eigen::Index k = 0; k < noise.size(); ++k) noise(k) = draws.normal();
  EXPECT_THROW(default_cutoff(noise, fs), NumericalError);
  try {
    default_cutoff(Eigen::MatrixXd::Constant(100, 3, 0.5), fs);
    ADD_FAILURE() << "no exception";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("no column of the positions (100 samples x 3 columns at 1000 Hz) moves"),
              std::string::npos)
        << e.what();
  }
  EXPECT_MESSAGE(default_cutoff(Eigen::MatrixXd::Zero(10, 2), fs), "default_cutoff: positions.rows() is 10");
  EXPECT_MESSAGE(default_cutoff(Q, 0), "default_cutoff: sample_hz is 0");
  rule.factor = 0.5;
  EXPECT_MESSAGE(default_cutoff(Q, fs, rule), "default_cutoff: rule.factor is 0.5");
  rule = {};
  rule.max_fraction_of_nyquist = 1;
  EXPECT_MESSAGE(default_cutoff(Q, fs, rule), "rule.max_fraction_of_nyquist is 1");
}

}  // namespace
