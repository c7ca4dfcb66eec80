#pragma once
/// \file trajectories.hpp
/// Trajectories of the active coordinates for the comparison study (loopdyn compare): a
/// jerk-limited palletizing cycle and an exciting trajectory (finite Fourier series).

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
/// Details: a_il, b_il uniform in [-1, 1] from std::mt19937_64(seed) (coordinate by coordinate,
/// harmonic by harmonic, a then b; each the top 53 bits of one draw, so the same on every
/// platform), then all of coordinate i's coefficients scaled by one factor, the largest for which
/// q_i stays within centre -+ range/2 * (limit range) and |qd_i| <= v_max, |qdd_i| <= a_max on a
/// grid 8 (or more) times finer than dt that contains every sample; q0_i centres the motion in the
/// limits. Samples t_k = k dt, k = 0 ... period / dt (the last repeats the first); qd, qdd
/// analytic. Throws InputError when period is not a multiple of dt, harmonics < 1, range is not in
/// (0, 1], an option is not positive, or the model has no active coordinates.
Trajectory fourier_excitation(const Model& m, std::uint64_t seed, const FourierOptions& o = {});

}  // namespace loopdyn::study
