#pragma once
/// \file trajectories.hpp
/// Trajectories of the active coordinates for the comparison study (loopdyn compare): a
/// jerk-limited palletizing cycle and an exciting trajectory (finite Fourier series).

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn::study {

/// Samples of the active coordinates: q[k], qd[k], qdd[k] have n_active entries at time t[k].
struct Trajectory {
  std::string name;
  std::vector<double> t;
  std::vector<std::vector<double>> q, qd, qdd;
  std::string description;  ///< one line: what the trajectory is (waypoints, period, ...)
};

struct PalletizingOptions {
  double dt = 0.01;     ///< sample period (s)
  double turn = 150.0;  ///< rotation of the first (column) axis between pick and place (degrees)
  double v_max = 1.5;   ///< joint speed limit (rad/s or m/s) used to time the segments
  double a_max = 4.0;   ///< joint acceleration limit (rad/s^2 or m/s^2)
  double j_max = 30.0;  ///< joint jerk limit (rad/s^3 or m/s^3)
  double dwell = 0.3;   ///< rest at pick and at place (s)
};

/// A palletizing cycle within the active limits: pick (low) -> lift -> turn the column by
/// `turn` degrees (and the flange) -> lower -> place -> the same back to the pick pose. "Low" and
/// "high" are chosen with the forward kinematics (the flange frame, the frame of the last active
/// coordinate, is lower at pick and place than during the transfer). Every segment is a
/// seventh-order polynomial with zero velocity, acceleration and jerk at its ends, timed so that
/// no coordinate exceeds v_max, a_max or j_max.
///
/// Details (4-axis palletizers; generally n_active >= 3: coordinate 0 is the column, n_active - 1
/// the flange, the ones between lift):
/// - Column: `turn` (its sign gives the direction) clamped to 95 % of the range (at least 90 deg
///   when that keeps 2 % margins; a range below 90 deg: 90 % of it), centred in the limits.
///   Flange: min(90 deg, 90 % of its range), centred, in the same direction.
/// - Lifting coordinates: low and high are points of a grid of fractions 0.15 ... 0.85 of their
///   ranges (8 per coordinate for up to 2 of them, at most 256 points): the pair with the largest
///   rise of the flange frame along -gravity, at both the pick and the place column angle, whose
///   loops close (explicit form, else Newton continuation) along every segment of the cycle.
/// - Pieces: dwell at pick, lift, turn (column and flange together), lower, dwell at place, lift,
///   turn back, lower: periodic, at rest at both ends. Segment duration T = max over coordinates of
///   max(2.1875 |d| / v_max, sqrt(7.5132 |d| / a_max), cbrt(52.5 |d| / j_max)) (the peaks of
///   s', s'', s''' of s = 35 t^4 - 84 t^5 + 70 t^6 - 20 t^7), rounded up to a multiple of dt, as
///   are the dwells. t_k = k dt; qd, qdd analytic.
/// - 1 or 2 active coordinates (or no closing low/high pair found): every coordinate from 25 % to
///   75 % of its range and back, with a dwell at both ends (shrunk towards the reference if the
///   loops do not close along that line).
/// Coordinates without limits use [q_ref - 1, q_ref + 1]. Every sample keeps at least 2 % of each
/// range from the limits. Throws InputError for a model without active coordinates or options
/// that are not positive (dt, v_max, a_max, j_max; dwell >= 0).
Trajectory palletizing_cycle(const Model& m, const PalletizingOptions& o = {});

/// A finite Fourier series per active coordinate (Swevers et al. 1997), fundamental period T,
/// w = 2 pi / T, H harmonics:
///   q_i(t)   = q0_i + sum_{l=1..H} a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t),
///   qd_i(t)  =        sum_{l=1..H} a_il cos(w l t) + b_il sin(w l t),
///   qdd_i(t) =        sum_{l=1..H} -a_il w l sin(w l t) + b_il w l cos(w l t).
/// Periodic with period T for every t. Units: q0 rad or m, a and b rad/s or m/s.
struct FourierSeries {
  double period = 0;                      ///< T (s)
  std::vector<double> q0;                 ///< per coordinate
  std::vector<std::vector<double>> a, b;  ///< [coordinate][harmonic l - 1]
  int coordinates() const { return static_cast<int>(q0.size()); }
  int harmonics() const { return a.empty() ? 0 : static_cast<int>(a.front().size()); }
  double omega() const { return 2 * 3.14159265358979323846 / period; }
};

/// q, qd, qdd of every coordinate of `f` at time t (n entries each), for any scalar S with sin and
/// cos (double, or the traced codegen::Sym of the generated trajectory function): sin and cos of
/// x = w t once, the harmonics by angle addition, sin((l+1)x) = sin(lx) cos x + cos(lx) sin x and
/// cos((l+1)x) = cos(lx) cos x - sin(lx) sin x (4 multiplications and 2 additions per harmonic
/// instead of two function calls; the rounding error grows about linearly with l, a few ulp for
/// tens of harmonics). The coefficients a/(w l), w l a, ... are formed in double.
template <class S>
void fourier_series_at(const FourierSeries& f, const S& t, S* q, S* qd, S* qdd) {
  using std::cos;
  using std::sin;
  const int n = f.coordinates(), H = f.harmonics();
  const double w = f.omega();
  const S x = S(w) * t;
  const S s1 = sin(x), c1 = cos(x);
  S sl = s1, cl = c1;
  for (int i = 0; i < n; ++i) {
    q[i] = S(f.q0[static_cast<size_t>(i)]);
    qd[i] = S(0);
    qdd[i] = S(0);
  }
  for (int l = 1; l <= H; ++l) {
    if (l > 1) {
      const S next = sl * c1 + cl * s1;
      cl = cl * c1 - sl * s1;
      sl = next;
    }
    const double wl = w * l;
    for (int i = 0; i < n; ++i) {
      const double a = f.a[static_cast<size_t>(i)][static_cast<size_t>(l - 1)];
      const double b = f.b[static_cast<size_t>(i)][static_cast<size_t>(l - 1)];
      q[i] = q[i] + (S(a / wl) * sl - S(b / wl) * cl);
      qd[i] = qd[i] + (S(a) * cl + S(b) * sl);
      qdd[i] = qdd[i] + (S(b * wl) * cl - S(a * wl) * sl);
    }
  }
}

/// The series sampled at t_k = k dt, k = 0 ... steps (qd, qdd analytic), named `name`.
Trajectory sample_series(const FourierSeries& f, double dt, long steps, const std::string& name);

/// Per coordinate the extremes of q and the peaks of |qd| and |qdd| of `f` on the grid
/// t_j = (j / sub) dt, j = 0 ... steps * sub: `sub` points per sample interval, so the grid
/// contains every sample t_k = k dt of sample_series exactly.
struct SeriesExtremes {
  std::vector<double> q_min, q_max, qd_peak, qdd_peak;
};
SeriesExtremes series_extremes(const FourierSeries& f, double dt, long steps, long sub);

/// The coefficients a_il, b_il uniform in [-1, 1] from std::mt19937_64(seed): coordinate by
/// coordinate, harmonic by harmonic, a then b, each the top 53 bits of one draw (the same numbers
/// on every platform); q0 = 0. What fourier_excitation scales into the limits.
FourierSeries random_fourier_series(int coordinates, int harmonics, double period, std::uint64_t seed);

struct FourierOptions {
  double dt = 0.01;      ///< sample period (s)
  double period = 10.0;  ///< fundamental period = duration (s)
  int harmonics = 5;     ///< number of harmonics per coordinate
  double range = 0.8;    ///< fraction of each coordinate's limit range the motion may use
  double v_max = 1.5;    ///< scaled down so that no speed exceeds this (rad/s or m/s)
  double a_max = 6.0;    ///< ... and no acceleration this
};

/// An exciting trajectory: per active coordinate a finite Fourier series (Swevers et al. 1997)
///   q_i(t) = q0_i + sum_l a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t),  w = 2 pi / period,
/// with coefficients drawn from `seed` and scaled into the limits and the speed and acceleration
/// bounds; periodic, so one period is the whole trajectory. Coordinates without limits use
/// [q_ref - 1, q_ref + 1].
///
/// Details: a_il, b_il from random_fourier_series(seed), then all of coordinate i's coefficients
/// scaled by one factor, the largest for which
/// q_i stays within centre -+ range/2 * (limit range) and |qd_i| <= v_max, |qdd_i| <= a_max on a
/// grid 8 (or more) times finer than dt that contains every sample; q0_i centres the motion in the
/// limits (series_extremes with sub >= 8). Samples t_k = k dt, k = 0 ... period / dt (the last
/// repeats the first; sample_series). Throws InputError when period is not a multiple of dt, harmonics < 1, range is
/// not in (0, 1], an option is not positive, or the model has no active coordinates.
Trajectory fourier_excitation(const Model& m, std::uint64_t seed, const FourierOptions& o = {});

}  // namespace loopdyn::study
