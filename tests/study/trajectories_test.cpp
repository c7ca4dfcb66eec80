// Trajectories of the comparison study: the jerk-limited palletizing cycle and the Fourier
// excitation (include/loopdyn/study/trajectories.hpp).
//
// Oracles: the normalized septic's peak derivatives computed here by dense sampling (independent
// of the constants in the implementation), central differences of the samples against the
// analytic rates (the error of a central difference with step h is h^2/6 times the next
// derivative, bounded by j_max for qd and estimated from the data for qdd), forward differences
// of qdd against j_max (mean value theorem: exact up to rounding), the limits and bounds of the
// options, forward kinematics for low/high, and the explicit loop closure at every sample.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/study/trajectories.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;
using loopdyn::study::FourierOptions;
using loopdyn::study::PalletizingOptions;
using loopdyn::study::Trajectory;

constexpr double kDeg = M_PI / 180;

const Model& robot(const std::string& name) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, load_model(source_path("robots/" + name + ".yaml"))).first;
  return it->second;
}

std::array<double, 2> limits_of(const Model& m, int i) {
  if (m.limits[i]) return *m.limits[i];
  return {m.q_ref[i] - 1, m.q_ref[i] + 1};
}

/// Height of the frame of the last active coordinate along -gravity, loops closed explicitly.
double flange_height(const Model& m, const std::vector<double>& q1) {
  const std::vector<double> q = explicit_solution(m, q1, ExplicitMode::TE).q;
  const auto T = forward_kinematics(m, q);
  const Vec3<double> p = T[m.coord_frame[m.n_active - 1]].p;
  const Vec3<double>& g = m.gravity;
  const double gn = std::sqrt(dot(g, g));
  return -dot(g, p) / gn;
}

/// Samples consistent: equal sizes, n_active entries, t_k = t_0 + k dt.
void expect_consistent(const Model& m, const Trajectory& tr, double dt) {
  ASSERT_GE(tr.t.size(), 3u);
  ASSERT_EQ(tr.q.size(), tr.t.size());
  ASSERT_EQ(tr.qd.size(), tr.t.size());
  ASSERT_EQ(tr.qdd.size(), tr.t.size());
  EXPECT_EQ(tr.t[0], 0.0);
  for (size_t k = 0; k < tr.t.size(); ++k) {
    ASSERT_EQ(tr.q[k].size(), static_cast<size_t>(m.n_active));
    ASSERT_EQ(tr.qd[k].size(), static_cast<size_t>(m.n_active));
    ASSERT_EQ(tr.qdd[k].size(), static_cast<size_t>(m.n_active));
    if (k) ASSERT_NEAR(tr.t[k] - tr.t[k - 1], dt, 1e-12) << "k = " << k;
  }
  EXPECT_FALSE(tr.description.empty());
  EXPECT_EQ(tr.description.find('\n'), std::string::npos) << tr.description;
}

/// Every sample within [lo + margin, hi - margin] with margin = frac * range.
void expect_within(const Model& m, const Trajectory& tr, double frac) {
  for (int i = 0; i < m.n_active; ++i) {
    const auto [lo, hi] = limits_of(m, i);
    const double margin = frac * (hi - lo);
    for (size_t k = 0; k < tr.q.size(); ++k) {
      ASSERT_GE(tr.q[k][i], lo + margin - 1e-12) << m.coord_name[i] << " at t = " << tr.t[k];
      ASSERT_LE(tr.q[k][i], hi - margin + 1e-12) << m.coord_name[i] << " at t = " << tr.t[k];
    }
  }
}

/// max |x[k+1] - 2 x[k] + x[k-1]| / dt^2 over the samples of one coordinate series.
double second_difference(const std::vector<std::vector<double>>& x, int i, double dt) {
  double e = 0;
  for (size_t k = 1; k + 1 < x.size(); ++k) e = std::max(e, std::abs(x[k + 1][i] - 2 * x[k][i] + x[k - 1][i]));
  return e / (dt * dt);
}

/// qd and qdd are the time derivatives of q and qd: the central difference (x[k+1] - x[k-1]) / 2dt
/// differs from x'(t_k) by dt^2/6 x'''(xi). For x = q, x''' is the jerk (<= `jerk` when given, else
/// estimated by the second difference of qd); for x = qd, x''' = q'''' is estimated by the second
/// difference of qdd. A factor 2 of safety on the estimates, plus rounding (1e-12 / dt).
void expect_derivatives(const Model& m, const Trajectory& tr, double dt, double jerk = 0) {
  for (int i = 0; i < m.n_active; ++i) {
    const double j3 = jerk > 0 ? jerk : 2 * second_difference(tr.qd, i, dt);
    // q'''' ~ (qdd[k+1] - 2 qdd[k] + qdd[k-1]) / dt^2
    const double j4 = 2 * second_difference(tr.qdd, i, dt) + 1e-6;
    const double tol_v = dt * dt / 6 * j3 + 1e-12 / dt;
    const double tol_a = dt * dt / 6 * j4 + 1e-12 / dt;
    double ev = 0, ea = 0;
    for (size_t k = 1; k + 1 < tr.q.size(); ++k) {
      ev = std::max(ev, std::abs((tr.q[k + 1][i] - tr.q[k - 1][i]) / (2 * dt) - tr.qd[k][i]));
      ea = std::max(ea, std::abs((tr.qd[k + 1][i] - tr.qd[k - 1][i]) / (2 * dt) - tr.qdd[k][i]));
    }
    EXPECT_LE(ev, tol_v) << m.coord_name[i];
    EXPECT_LE(ea, tol_a) << m.coord_name[i];
  }
}

double peak(const std::vector<std::vector<double>>& x, int i) {
  double e = 0;
  for (const auto& v : x) e = std::max(e, std::abs(v[i]));
  return e;
}

// ---------------------------------------------------------------------------------------------
// The normalized septic s = 35 t^4 - 84 t^5 + 70 t^6 - 20 t^7

TEST(Septic, PeakConstantsOfTheNormalizedProfile) {
  // derivatives of the polynomial by its coefficients (no factored forms)
  auto d1 = [](double t) {
    return 140 * std::pow(t, 3) - 420 * std::pow(t, 4) + 420 * std::pow(t, 5) - 140 * std::pow(t, 6);
  };
  auto d2 = [](double t) { return 420 * t * t - 1680 * std::pow(t, 3) + 2100 * std::pow(t, 4) - 840 * std::pow(t, 5); };
  auto d3 = [](double t) { return 840 * t - 5040 * t * t + 8400 * std::pow(t, 3) - 4200 * std::pow(t, 4); };
  auto s = [](double t) {
    return 35 * std::pow(t, 4) - 84 * std::pow(t, 5) + 70 * std::pow(t, 6) - 20 * std::pow(t, 7);
  };
  EXPECT_NEAR(s(0), 0, 1e-15);
  EXPECT_NEAR(s(1), 1, 1e-15);
  for (double t : {0.0, 1.0}) {
    EXPECT_NEAR(d1(t), 0, 1e-12);
    EXPECT_NEAR(d2(t), 0, 1e-12);
    EXPECT_NEAR(d3(t), 0, 1e-12);
  }
  double p1 = 0, p2 = 0, p3 = 0;
  const int N = 200000;
  for (int k = 0; k <= N; ++k) {
    const double t = static_cast<double>(k) / N;
    p1 = std::max(p1, std::abs(d1(t)));
    p2 = std::max(p2, std::abs(d2(t)));
    p3 = std::max(p3, std::abs(d3(t)));
  }
  EXPECT_NEAR(p1, 2.1875, 1e-9);  // at t = 1/2: 140/64
  EXPECT_NEAR(p2, 7.5132, 1e-4);  // 84/(5 sqrt 5) = 7.51319 at t = 1/2 -+ sqrt(5)/10
  EXPECT_NEAR(p2, 84 / (5 * std::sqrt(5.0)), 1e-8);
  EXPECT_NEAR(p3, 52.5, 1e-9);  // at t = 1/2
  // the displacement is monotone: s' >= 0 (no overshoot of the waypoints)
  for (int k = 0; k <= 1000; ++k) EXPECT_GE(d1(k / 1000.0), 0);
}

// ---------------------------------------------------------------------------------------------
// Palletizing cycle

class Cycle : public testing::TestWithParam<std::string> {};

TEST_P(Cycle, ConsistentWithinLimitsDerivativesBoundsPeriodic) {
  const Model& m = robot(GetParam());
  const PalletizingOptions o;
  const Trajectory tr = study::palletizing_cycle(m, o);
  SCOPED_TRACE(tr.description);
  expect_consistent(m, tr, o.dt);
  expect_within(m, tr, 0.02);
  expect_derivatives(m, tr, o.dt, o.j_max);
  double ratio = 0;  // how close the segments come to the bounds
  for (int i = 0; i < m.n_active; ++i) {
    EXPECT_LE(peak(tr.qd, i), o.v_max * (1 + 1e-12)) << m.coord_name[i];
    EXPECT_LE(peak(tr.qdd, i), o.a_max * (1 + 1e-12)) << m.coord_name[i];
    double jerk = 0;  // forward differences of qdd = q''' somewhere in between
    for (size_t k = 0; k + 1 < tr.qdd.size(); ++k)
      jerk = std::max(jerk, std::abs(tr.qdd[k + 1][i] - tr.qdd[k][i]) / o.dt);
    EXPECT_LE(jerk, o.j_max * (1 + 1e-9)) << m.coord_name[i];
    ratio = std::max({ratio, peak(tr.qd, i) / o.v_max, peak(tr.qdd, i) / o.a_max, jerk / o.j_max});
  }
  EXPECT_GT(ratio, 0.9) << "segments much slower than the bounds allow";
  // periodic, at rest at both ends
  const auto& q0 = tr.q.front();
  const auto& qe = tr.q.back();
  for (int i = 0; i < m.n_active; ++i) {
    EXPECT_EQ(q0[i], qe[i]) << m.coord_name[i];
    EXPECT_EQ(tr.qd.front()[i], 0.0);
    EXPECT_EQ(tr.qdd.front()[i], 0.0);
    EXPECT_EQ(tr.qd.back()[i], 0.0);
    EXPECT_EQ(tr.qdd.back()[i], 0.0);
  }
  // the dwell: the first 0.3 s at rest
  const size_t dwell = static_cast<size_t>(std::lround(o.dwell / o.dt));
  for (size_t k = 0; k <= dwell; ++k)
    for (int i = 0; i < m.n_active; ++i) EXPECT_EQ(tr.q[k][i], q0[i]);
  // the first coordinate moves
  double lo = q0[0], hi = q0[0];
  for (const auto& q : tr.q) lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
  EXPECT_GT(hi - lo, 0.3);
}

TEST_P(Cycle, LoopsCloseAtEverySample) {
  const Model& m = robot(GetParam());
  const Trajectory tr = study::palletizing_cycle(m);
  for (size_t k = 0; k < tr.q.size(); ++k) {
    ASSERT_NO_THROW(explicit_solution(m, tr.q[k], ExplicitMode::TE)) << "t = " << tr.t[k];
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Cycle, testing::Values("kr700pa", "mpl800", "fourbar"));

class PalletizerCycle : public testing::TestWithParam<std::string> {};

TEST_P(PalletizerCycle, ColumnAndFlangeTurnFlangeLowAtPickAndPlace) {
  const Model& m = robot(GetParam());
  ASSERT_EQ(m.n_active, 4);
  const PalletizingOptions o;
  const Trajectory tr = study::palletizing_cycle(m, o);
  SCOPED_TRACE(tr.description);
  // column: from pick to place by the requested 150 deg (range 2 pi allows it); flange by 90 deg
  double lo = 1e9, hi = -1e9, flo = 1e9, fhi = -1e9;
  for (const auto& q : tr.q) {
    lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
    flo = std::min(flo, q[3]), fhi = std::max(fhi, q[3]);
  }
  EXPECT_NEAR(hi - lo, o.turn * kDeg, 1e-12);
  EXPECT_NEAR(fhi - flo, 90 * kDeg, 1e-12);
  EXPECT_NEAR(tr.q.front()[0], lo, 1e-12);  // pick at one end of the turn
  // the middle coordinates move (lift) while the column stands, and stand while it turns
  const double h_pick = flange_height(m, tr.q.front());
  size_t place = 0, transfer = 0, turning = 0;
  for (size_t k = 0; k < tr.q.size(); ++k) {
    if (std::abs(tr.q[k][0] - hi) < 1e-12 && place == 0) place = k;
    if (std::abs(tr.qd[k][0]) > 0) {
      ++turning;
      EXPECT_EQ(tr.qd[k][1], 0.0);
      EXPECT_EQ(tr.qd[k][2], 0.0);
      if (transfer == 0) transfer = k;
    }
  }
  ASSERT_GT(turning, 0u);
  ASSERT_GT(place, 0u);
  // place pose: the end of the lowering that follows the first turn (the middle coordinates move
  // again after the column stopped at `place`, then rest)
  size_t k_place = place;
  while (k_place + 1 < tr.q.size() && tr.qd[k_place][1] == 0 && tr.qd[k_place][2] == 0) ++k_place;
  while (k_place + 1 < tr.q.size() && (tr.qd[k_place][1] != 0 || tr.qd[k_place][2] != 0)) ++k_place;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(tr.qd[k_place][i], 0.0);
  const double h_place = flange_height(m, tr.q[k_place]);
  // during the whole turn the flange is high
  double h_transfer_min = 1e9;
  for (size_t k = 0; k < tr.q.size(); ++k)
    if (std::abs(tr.qd[k][0]) > 0) h_transfer_min = std::min(h_transfer_min, flange_height(m, tr.q[k]));
  EXPECT_GT(h_transfer_min - h_pick, 0.2) << "pick " << h_pick << ", transfer " << h_transfer_min;
  EXPECT_GT(h_transfer_min - h_place, 0.2) << "place " << h_place << ", transfer " << h_transfer_min;
  EXPECT_NEAR(h_pick, h_place, 1e-9);  // the column axis is vertical: same height at pick and place
  // the place pose differs from pick only in the column and flange
  EXPECT_NEAR(tr.q[k_place][1], tr.q.front()[1], 1e-12);
  EXPECT_NEAR(tr.q[k_place][2], tr.q.front()[2], 1e-12);
  EXPECT_NEAR(tr.q[k_place][0], hi, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Robots, PalletizerCycle, testing::Values("kr700pa", "mpl800"));

TEST(PalletizingCycle, TurnClampedToTheLimits) {
  Model m = robot("kr700pa");
  PalletizingOptions o;
  auto column_turn = [&](const Trajectory& tr) {
    double lo = 1e9, hi = -1e9;
    for (const auto& q : tr.q) lo = std::min(lo, q[0]), hi = std::max(hi, q[0]);
    return hi - lo;
  };
  o.turn = 400;  // more than the range of 2 pi: 95 % of it
  Trajectory tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 0.95 * 2 * 3.1416, 1e-12);
  expect_within(m, tr, 0.02);
  o.turn = -120;  // the other direction
  tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 120 * kDeg, 1e-12);
  EXPECT_GT(tr.q.front()[0], 0);
  o.turn = 150;
  m.limits[0] = std::array<double, 2>{-0.5, 0.5};  // 57 deg < 90 deg: 90 % of it
  tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 0.9, 1e-12);
  expect_within(m, tr, 0.02);
  m.limits[0] = std::array<double, 2>{-0.8, 0.8};  // 91.7 deg: 90 deg would leave < 2 %: 96 % of it
  tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 0.96 * 1.6, 1e-12);
  expect_within(m, tr, 0.02 - 1e-12);
  m.limits[0] = std::array<double, 2>{-0.82, 0.82};  // 94 deg: 90 deg fits with 2 % margins
  tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 90 * kDeg, 1e-12);
  expect_within(m, tr, 0.02);
  m.limits[0].reset();  // no limits: q_ref -+ 1 rad (114.6 deg), 95 % of it
  tr = study::palletizing_cycle(m, o);
  EXPECT_NEAR(column_turn(tr), 0.95 * 2, 1e-12);
  expect_within(m, tr, 0.02);
}

TEST(PalletizingCycle, FourBarBackAndForth) {
  const Model& m = robot("fourbar");
  const PalletizingOptions o;
  const Trajectory tr = study::palletizing_cycle(m, o);
  const auto [lo, hi] = *m.limits[0];
  double qmin = 1e9, qmax = -1e9;
  for (const auto& q : tr.q) qmin = std::min(qmin, q[0]), qmax = std::max(qmax, q[0]);
  EXPECT_NEAR(qmin, lo + 0.25 * (hi - lo), 1e-12);
  EXPECT_NEAR(qmax, lo + 0.75 * (hi - lo), 1e-12);
  EXPECT_NEAR(tr.q.front()[0], qmin, 1e-12);
  // two dwells (start and at 75 %) and two moves: the samples at rest at 75 % last 0.3 s
  int at_place = 0;
  for (size_t k = 0; k < tr.q.size(); ++k)
    if (tr.q[k][0] == qmax) ++at_place;
  EXPECT_EQ(at_place, static_cast<int>(std::lround(o.dwell / o.dt)) + 1);
  // the move of pi rad is speed-limited: T = 2.1875 pi / 1.5 rounded up to dt
  const double T = std::ceil(2.1875 * (qmax - qmin) / o.v_max / o.dt) * o.dt;
  EXPECT_NEAR(tr.t.back(), 2 * T + 2 * o.dwell, 1e-9);
}

TEST(PalletizingCycle, RejectsNoActiveCoordinatesAndBadOptions) {
  Model empty;
  EXPECT_THROW(study::palletizing_cycle(empty), InputError);
  PalletizingOptions o;
  o.dt = 0;
  EXPECT_THROW(study::palletizing_cycle(robot("fourbar"), o), InputError);
  o = {};
  o.j_max = -1;
  EXPECT_THROW(study::palletizing_cycle(robot("fourbar"), o), InputError);
}

// ---------------------------------------------------------------------------------------------
// Fourier excitation

class Fourier : public testing::TestWithParam<std::string> {};

TEST_P(Fourier, ConsistentWithinRangeDerivativesBoundsPeriodic) {
  const Model& m = robot(GetParam());
  const FourierOptions o;
  const Trajectory tr = study::fourier_excitation(m, 7, o);
  SCOPED_TRACE(tr.description);
  expect_consistent(m, tr, o.dt);
  EXPECT_NEAR(tr.t.back(), o.period, 1e-9);
  expect_within(m, tr, (1 - o.range) / 2);  // centre -+ range/2 of the limit range
  expect_derivatives(m, tr, o.dt);
  for (int i = 0; i < m.n_active; ++i) {
    EXPECT_LE(peak(tr.qd, i), o.v_max * (1 + 1e-12)) << m.coord_name[i];
    EXPECT_LE(peak(tr.qdd, i), o.a_max * (1 + 1e-12)) << m.coord_name[i];
    // each coordinate is scaled until one of its three bounds is reached
    const auto [lo, hi] = limits_of(m, i);
    double qmin = 1e9, qmax = -1e9;
    for (const auto& q : tr.q) qmin = std::min(qmin, q[i]), qmax = std::max(qmax, q[i]);
    const double used =
        std::max({(qmax - qmin) / (o.range * (hi - lo)), peak(tr.qd, i) / o.v_max, peak(tr.qdd, i) / o.a_max});
    EXPECT_GT(used, 0.99) << m.coord_name[i];
    EXPECT_NEAR(0.5 * (qmin + qmax), 0.5 * (lo + hi), 0.01 * (hi - lo)) << "centred";
    // periodic: the last sample (t = period) repeats the first
    EXPECT_NEAR(tr.q.back()[i], tr.q.front()[i], 1e-9);
    EXPECT_NEAR(tr.qd.back()[i], tr.qd.front()[i], 1e-9);
    EXPECT_NEAR(tr.qdd.back()[i], tr.qdd.front()[i], 1e-9);
  }
}

TEST_P(Fourier, ReproducibleForASeedDifferentForAnother) {
  const Model& m = robot(GetParam());
  const Trajectory a = study::fourier_excitation(m, 42);
  const Trajectory b = study::fourier_excitation(m, 42);
  const Trajectory c = study::fourier_excitation(m, 43);
  ASSERT_EQ(a.q.size(), b.q.size());
  ASSERT_EQ(a.q.size(), c.q.size());
  double diff_same = 0, diff_other = 0;
  for (size_t k = 0; k < a.q.size(); ++k)
    for (int i = 0; i < m.n_active; ++i) {
      diff_same = std::max({diff_same, std::abs(a.q[k][i] - b.q[k][i]), std::abs(a.qd[k][i] - b.qd[k][i]),
                            std::abs(a.qdd[k][i] - b.qdd[k][i])});
      diff_other = std::max(diff_other, std::abs(a.q[k][i] - c.q[k][i]));
    }
  EXPECT_EQ(diff_same, 0.0);
  EXPECT_GT(diff_other, 0.05);
  EXPECT_EQ(a.description, b.description);
}

TEST_P(Fourier, LoopsCloseAtEverySample) {
  const Model& m = robot(GetParam());
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Trajectory tr = study::fourier_excitation(m, seed);
    for (size_t k = 0; k < tr.q.size(); ++k)
      ASSERT_NO_THROW(explicit_solution(m, tr.q[k], ExplicitMode::TE)) << "seed " << seed << ", t = " << tr.t[k];
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Fourier, testing::Values("kr700pa", "mpl800", "fourbar"));

TEST(FourierExcitation, OptionsChangeHarmonicsPeriodAndBounds) {
  const Model& m = robot("kr700pa");
  FourierOptions o;
  o.period = 4;
  o.harmonics = 3;
  o.range = 0.5;
  o.v_max = 0.5;
  o.a_max = 2;
  o.dt = 0.005;
  const Trajectory tr = study::fourier_excitation(m, 5, o);
  expect_consistent(m, tr, o.dt);
  EXPECT_EQ(tr.t.size(), 801u);
  expect_within(m, tr, (1 - o.range) / 2);
  expect_derivatives(m, tr, o.dt);
  for (int i = 0; i < m.n_active; ++i) {
    EXPECT_LE(peak(tr.qd, i), o.v_max * (1 + 1e-12));
    EXPECT_LE(peak(tr.qdd, i), o.a_max * (1 + 1e-12));
  }
  // only the harmonics 1..3 of 1/4 Hz: q is a trigonometric polynomial of degree 3, so its
  // projection on cos/sin of the 4th..6th harmonic vanishes
  for (int l = 4; l <= 6; ++l) {
    double c = 0, s = 0;
    for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
      c += tr.q[k][1] * std::cos(2 * M_PI * l * tr.t[k] / o.period);
      s += tr.q[k][1] * std::sin(2 * M_PI * l * tr.t[k] / o.period);
    }
    EXPECT_NEAR(c / 800, 0, 1e-10) << l;
    EXPECT_NEAR(s / 800, 0, 1e-10) << l;
  }
}

TEST(FourierExcitation, RejectsBadOptions) {
  const Model& m = robot("fourbar");
  FourierOptions o;
  o.harmonics = 0;
  EXPECT_THROW(study::fourier_excitation(m, 1, o), InputError);
  o = {};
  o.range = 1.5;
  EXPECT_THROW(study::fourier_excitation(m, 1, o), InputError);
  o = {};
  o.period = 1.005;  // not a multiple of dt = 0.01
  EXPECT_THROW(study::fourier_excitation(m, 1, o), InputError);
  Model empty;
  EXPECT_THROW(study::fourier_excitation(empty, 1), InputError);
}

}  // namespace
