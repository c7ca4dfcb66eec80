#include "loopdyn/study/trajectories.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/errors.hpp"

namespace loopdyn::study {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

// ---------------------------------------------------------------------------------------------
// The normalized septic s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7 on [0, 1]. With
// g = tau (1 - tau): s' = 140 g^3, s'' = 420 g^2 (1 - 2 tau), s''' = 840 g (1 - 5 g); zero s', s'',
// s''' at both ends. Peaks of the derivatives:
//   |s'|   = 140 / 64 = 2.1875                at tau = 1/2,
//   |s''|  = 420 / 25 / sqrt(5) = 7.513188... at tau = 1/2 -+ sqrt(5)/10 (where g = 1/5),
//   |s'''| = 840 / 4 / 4 = 52.5               at tau = 1/2 (the other extrema, 42, at g = 1/10).
// A displacement d in time T then peaks at |d| 2.1875 / T, |d| 7.5132 / T^2, |d| 52.5 / T^3.

double septic_s(double t) { return t * t * t * t * (35 + t * (-84 + t * (70 - 20 * t))); }
double septic_v(double t) {
  const double g = t * (1 - t);
  return 140 * g * g * g;
}
double septic_a(double t) {
  const double g = t * (1 - t);
  return 420 * g * g * (1 - 2 * t);
}
constexpr double kPeakV = 35.0 / 16.0;
const double kPeakA = 84.0 / (5.0 * std::sqrt(5.0));
constexpr double kPeakJ = 52.5;

/// Bounds of active coordinate i: its limits, else q_ref -+ 1.
std::array<double, 2> coord_bounds(const Model& m, int i) {
  if (static_cast<size_t>(i) < m.limits.size() && m.limits[i]) return *m.limits[i];
  const double r = static_cast<size_t>(i) < m.q_ref.size() ? m.q_ref[i] : 0.0;
  return {r - 1, r + 1};
}

/// All coordinates at the active values q1 (explicit form if there is one, else Newton continuation
/// from the reference), or nothing when a loop cannot close there.
std::optional<std::vector<double>> closed_pose(const Model& m, const std::vector<double>& q1) {
  try {
    if (m.has_explicit) return explicit_solution(m, q1, ExplicitMode::TE).q;
    return assemble(m, q1);
  } catch (const NumericalError&) {
    return std::nullopt;
  }
}

/// The loops close at `n` + 1 evenly spaced points of the straight line from a to b.
bool line_closes(const Model& m, const std::vector<double>& a, const std::vector<double>& b, int n = 16) {
  std::vector<double> q(a.size());
  for (int k = 0; k <= n; ++k) {
    for (size_t i = 0; i < a.size(); ++i) q[i] = k == n ? b[i] : a[i] + (b[i] - a[i]) * k / n;
    if (!closed_pose(m, q)) return false;
  }
  return true;
}

/// A piece of the cycle: from waypoint a to waypoint b (a dwell when a == b) in `steps` samples.
struct Piece {
  std::vector<double> a, b;
  long steps = 0;
};

/// Duration of the septic from a to b in samples: the smallest multiple of dt at which no
/// coordinate exceeds v_max, a_max, j_max.
long septic_steps(const std::vector<double>& a, const std::vector<double>& b, const PalletizingOptions& o) {
  double T = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double d = std::abs(b[i] - a[i]);
    if (d == 0) continue;
    T = std::max({T, kPeakV * d / o.v_max, std::sqrt(kPeakA * d / o.a_max), std::cbrt(kPeakJ * d / o.j_max)});
  }
  if (T == 0) return 0;
  return std::max(1L, static_cast<long>(std::ceil(T / o.dt - 1e-9)));
}

std::string format_pose(const Model& m, const std::vector<double>& q) {
  std::string s;
  for (size_t i = 0; i < q.size(); ++i) {
    const bool rev = m.is_revolute(static_cast<int>(i));
    s += fmt::format("{}{:.4g}{}", i ? ", " : "", rev ? q[i] / kDeg : q[i], rev ? "" : " m");
  }
  return "(" + s + ")";
}

/// Height of the frame of the last active coordinate (along -gravity, +z without gravity).
double flange_height(const Model& m, const std::vector<double>& q) {
  const int f = m.coord_frame[static_cast<size_t>(m.n_active - 1)];
  const Vec3<double>& g = m.gravity;
  const double gn = std::sqrt(g.x * g.x + g.y * g.y + g.z * g.z);
  const Vec3<double> up = gn > 0 ? Vec3<double>{-g.x / gn, -g.y / gn, -g.z / gn} : Vec3<double>{0, 0, 1};
  const auto T = forward_kinematics(m, q);
  return dot(up, T[static_cast<size_t>(f)].p);
}

void check_palletizing_options(const PalletizingOptions& o) {
  auto bad = [](const std::string& what) { throw InputError("error: palletizing cycle: " + what); };
  if (!(o.dt > 0) || !std::isfinite(o.dt)) bad(fmt::format("dt must be positive, got {}", o.dt));
  if (!(o.v_max > 0) || !std::isfinite(o.v_max)) bad(fmt::format("v_max must be positive, got {}", o.v_max));
  if (!(o.a_max > 0) || !std::isfinite(o.a_max)) bad(fmt::format("a_max must be positive, got {}", o.a_max));
  if (!(o.j_max > 0) || !std::isfinite(o.j_max)) bad(fmt::format("j_max must be positive, got {}", o.j_max));
  if (!(o.dwell >= 0) || !std::isfinite(o.dwell)) bad(fmt::format("dwell must be >= 0, got {}", o.dwell));
  if (!std::isfinite(o.turn)) bad("turn must be finite");
}

/// The simple cycle (1 or 2 active coordinates, or no palletizer pose found): every coordinate from
/// 25 % to 75 % of its range; if the loops do not close along that line, the same shrunk towards
/// the reference.
std::array<std::vector<double>, 2> simple_waypoints(const Model& m) {
  const int n = m.n_active;
  std::vector<double> a(n), b(n), c(n);
  for (int i = 0; i < n; ++i) {
    const auto [lo, hi] = coord_bounds(m, i);
    a[i] = lo + 0.25 * (hi - lo);
    b[i] = lo + 0.75 * (hi - lo);
    c[i] = std::clamp(static_cast<size_t>(i) < m.q_ref.size() ? m.q_ref[i] : 0.5 * (lo + hi), lo + 0.05 * (hi - lo),
                      hi - 0.05 * (hi - lo));
  }
  if (line_closes(m, a, b, 32)) return {a, b};
  for (double f : {0.5, 0.25, 0.1}) {
    std::vector<double> fa(n), fb(n);
    for (int i = 0; i < n; ++i) {
      fa[i] = c[i] + f * (a[i] - c[i]);
      fb[i] = c[i] + f * (b[i] - c[i]);
    }
    if (line_closes(m, fa, fb, 32)) return {fa, fb};
  }
  return {a, b};  // nothing closes: the caller's kinematics will report where
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Trajectory palletizing_cycle(const Model& m, const PalletizingOptions& o) {
  check_palletizing_options(o);
  const int n = m.n_active;
  if (n < 1) throw InputError("error: palletizing cycle: the model has no active coordinates");

  std::vector<Piece> pieces;
  const long dwell_steps = static_cast<long>(std::ceil(o.dwell / o.dt - 1e-9));
  std::string what;
  bool palletizer = false;

  if (n >= 3) {
    // column 0 turns, flange n-1 turns, coordinates 1..n-2 lift
    const double sign = o.turn < 0 ? -1.0 : 1.0;
    const auto [lo0, hi0] = coord_bounds(m, 0);
    const double R0 = hi0 - lo0, mid0 = 0.5 * (lo0 + hi0);
    double turn;
    if (m.is_revolute(0)) {
      const double cap = R0 < 90 * kDeg ? 0.9 * R0 : std::max(0.95 * R0, std::min(90 * kDeg, 0.96 * R0));
      turn = R0 < 90 * kDeg ? cap : std::min(std::abs(o.turn) * kDeg, cap);
    } else {
      turn = 0.5 * R0;  // a prismatic first coordinate: half its range
    }
    const auto [lof, hif] = coord_bounds(m, n - 1);
    const double Rf = hif - lof, midf = 0.5 * (lof + hif);
    const double tf = m.is_revolute(n - 1) ? std::min(90 * kDeg, 0.9 * Rf) : 0.5 * Rf;
    const double col_pick = mid0 - sign * turn / 2, col_place = mid0 + sign * turn / 2;
    const double fl_pick = midf - sign * tf / 2, fl_place = midf + sign * tf / 2;

    // candidates of the lifting coordinates: a grid of fractions of their ranges
    const int nm = n - 2;
    int k = 8;
    while (k > 2 && std::pow(static_cast<double>(k), nm) > 256) --k;   // at most 256 points, 65536 pairs
    const bool diagonal = std::pow(static_cast<double>(k), nm) > 256;  // many lifting coordinates:
    if (diagonal) k = 8;                                               // the same fraction for all
    std::vector<double> fr(static_cast<size_t>(k));
    for (int j = 0; j < k; ++j) fr[j] = 0.15 + 0.7 * j / (k - 1);
    const long count = diagonal ? k : static_cast<long>(std::lround(std::pow(static_cast<double>(k), nm)));
    struct Candidate {
      std::vector<double> mid;
      double h_pick = 0, h_place = 0;
    };
    std::vector<Candidate> cands;
    auto full = [&](double col, const std::vector<double>& mid, double fl) {
      std::vector<double> q1(static_cast<size_t>(n));
      q1[0] = col;
      for (int i = 0; i < nm; ++i) q1[i + 1] = mid[i];
      q1[n - 1] = fl;
      return q1;
    };
    for (long c = 0; c < count; ++c) {
      Candidate cd;
      cd.mid.resize(static_cast<size_t>(nm));
      long rest = c;
      for (int i = 0; i < nm; ++i) {
        const auto [lo, hi] = coord_bounds(m, i + 1);
        const int j = diagonal ? static_cast<int>(c) : static_cast<int>(rest % k);
        rest /= k;
        cd.mid[i] = lo + fr[j] * (hi - lo);
      }
      const auto qp = closed_pose(m, full(col_pick, cd.mid, fl_pick));
      const auto qq = closed_pose(m, full(col_place, cd.mid, fl_place));
      if (!qp || !qq) continue;  // a loop cannot close there
      cd.h_pick = flange_height(m, *qp);
      cd.h_place = flange_height(m, *qq);
      cands.push_back(std::move(cd));
    }
    // pairs (low, high), the largest rise of the flange at pick and at place first
    struct Pair {
      double score;
      size_t low, high;
    };
    std::vector<Pair> pairs;
    for (size_t a = 0; a < cands.size(); ++a)
      for (size_t b = 0; b < cands.size(); ++b) {
        const double rise = std::min(cands[b].h_pick - cands[a].h_pick, cands[b].h_place - cands[a].h_place);
        if (rise > 1e-6) pairs.push_back({rise, a, b});
      }
    std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) { return x.score > y.score; });
    for (const Pair& p : pairs) {
      const std::vector<double> P = full(col_pick, cands[p.low].mid, fl_pick);
      const std::vector<double> L = full(col_pick, cands[p.high].mid, fl_pick);
      const std::vector<double> H = full(col_place, cands[p.high].mid, fl_place);
      const std::vector<double> D = full(col_place, cands[p.low].mid, fl_place);
      if (!line_closes(m, P, L) || !line_closes(m, L, H) || !line_closes(m, H, D)) continue;
      pieces = {{P, P, dwell_steps},           {P, L, septic_steps(P, L, o)}, {L, H, septic_steps(L, H, o)},
                {H, D, septic_steps(H, D, o)}, {D, D, dwell_steps},           {D, H, septic_steps(D, H, o)},
                {H, L, septic_steps(H, L, o)}, {L, P, septic_steps(L, P, o)}};
      what = fmt::format("pick {} -> lift {} -> turn -> {} -> lower -> place {} -> back; flange {:.3g} m higher "
                         "in transfer",
                         format_pose(m, P), format_pose(m, L), format_pose(m, H), format_pose(m, D), p.score);
      palletizer = true;
      break;
    }
  }
  if (!palletizer) {
    const auto [A, B] = simple_waypoints(m);
    pieces = {{A, A, dwell_steps}, {A, B, septic_steps(A, B, o)}, {B, B, dwell_steps}, {B, A, septic_steps(B, A, o)}};
    what = fmt::format("{} -> {} -> back", format_pose(m, A), format_pose(m, B));
  }

  // samples: t_k = k dt, the pieces one after another; a piece's end sample is its b exactly
  long total = 0;
  for (const Piece& p : pieces) total += p.steps;
  Trajectory tr;
  tr.name = "palletizing";
  tr.t.reserve(static_cast<size_t>(total + 1));
  size_t pi = 0;
  long k0 = 0;
  for (long k = 0; k <= total; ++k) {
    while (pi + 1 < pieces.size() && k >= k0 + pieces[pi].steps) {
      k0 += pieces[pi].steps;
      ++pi;
    }
    const Piece& p = pieces[pi];
    std::vector<double> q(static_cast<size_t>(n)), qd(static_cast<size_t>(n), 0.0), qdd(static_cast<size_t>(n), 0.0);
    const long j = k - k0;
    if (p.steps == 0 || j >= p.steps) {
      q = p.b;
    } else {
      const double T = static_cast<double>(p.steps) * o.dt;
      const double tau = static_cast<double>(j) / static_cast<double>(p.steps);
      const double s = septic_s(tau), sv = septic_v(tau) / T, sa = septic_a(tau) / (T * T);
      for (int i = 0; i < n; ++i) {
        const double d = p.b[i] - p.a[i];
        q[i] = p.a[i] + d * s;
        qd[i] = d * sv;
        qdd[i] = d * sa;
      }
    }
    tr.t.push_back(static_cast<double>(k) * o.dt);
    tr.q.push_back(std::move(q));
    tr.qd.push_back(std::move(qd));
    tr.qdd.push_back(std::move(qdd));
  }

  // the waypoints keep at least 2 % of each range from the limits; the septic does not overshoot
  for (const auto& q : tr.q)
    for (int i = 0; i < n; ++i) {
      const auto [lo, hi] = coord_bounds(m, i);
      const double margin = 0.02 * (hi - lo) * (1 - 1e-9);
      if (q[i] < lo + margin || q[i] > hi - margin)
        throw NumericalError(fmt::format("error: palletizing cycle: coordinate {} = {} leaves its limits [{}, {}] "
                                         "(internal error)",
                                         m.coord_name.size() > static_cast<size_t>(i) ? m.coord_name[i] : "?", q[i], lo,
                                         hi));
    }

  const bool any_prismatic = [&] {
    for (int i = 0; i < n; ++i)
      if (!m.is_revolute(i)) return true;
    return false;
  }();
  tr.description = fmt::format("palletizing cycle ({}{}): {}; dwell {:.3g} s; septic segments at v_max {:.3g}, "
                               "a_max {:.3g}, j_max {:.3g}; duration {:.3f} s",
                               any_prismatic ? "deg, m" : "deg", palletizer ? "" : ", simple back and forth", what,
                               static_cast<double>(dwell_steps) * o.dt, o.v_max, o.a_max, o.j_max,
                               static_cast<double>(total) * o.dt);
  return tr;
}

// ---------------------------------------------------------------------------------------------

Trajectory sample_series(const FourierSeries& f, double dt, long steps, const std::string& name) {
  const auto n = static_cast<size_t>(f.coordinates());
  Trajectory tr;
  tr.name = name;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    std::vector<double> q(n), qd(n), qdd(n);
    fourier_series_at(f, t, q.data(), qd.data(), qdd.data());
    tr.t.push_back(t);
    tr.q.push_back(std::move(q));
    tr.qd.push_back(std::move(qd));
    tr.qdd.push_back(std::move(qdd));
  }
  return tr;
}

SeriesExtremes series_extremes(const FourierSeries& f, double dt, long steps, long sub) {
  const auto n = static_cast<size_t>(f.coordinates());
  const double inf = std::numeric_limits<double>::infinity();
  SeriesExtremes e{std::vector<double>(n, inf), std::vector<double>(n, -inf), std::vector<double>(n, 0.0),
                   std::vector<double>(n, 0.0)};
  std::vector<double> q(n), qd(n), qdd(n);
  for (long j = 0; j <= steps * sub; ++j) {
    const double t = (static_cast<double>(j) / static_cast<double>(sub)) * dt;
    fourier_series_at(f, t, q.data(), qd.data(), qdd.data());
    for (size_t i = 0; i < n; ++i) {
      e.q_min[i] = std::min(e.q_min[i], q[i]);
      e.q_max[i] = std::max(e.q_max[i], q[i]);
      e.qd_peak[i] = std::max(e.qd_peak[i], std::abs(qd[i]));
      e.qdd_peak[i] = std::max(e.qdd_peak[i], std::abs(qdd[i]));
    }
  }
  return e;
}

FourierSeries random_fourier_series(int coordinates, int harmonics, double period, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng] { return 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0; };
  FourierSeries f;
  f.period = period;
  f.q0.assign(static_cast<size_t>(coordinates), 0.0);
  f.a.assign(static_cast<size_t>(coordinates), std::vector<double>(static_cast<size_t>(harmonics)));
  f.b = f.a;
  for (size_t i = 0; i < f.a.size(); ++i)
    for (size_t l = 0; l < static_cast<size_t>(harmonics); ++l) {
      f.a[i][l] = uniform();
      f.b[i][l] = uniform();
    }
  return f;
}

Trajectory fourier_excitation(const Model& m, std::uint64_t seed, const FourierOptions& o) {
  auto bad = [](const std::string& what) { throw InputError("error: Fourier excitation: " + what); };
  if (!(o.dt > 0) || !std::isfinite(o.dt)) bad(fmt::format("dt must be positive, got {}", o.dt));
  if (!(o.period > 0) || !std::isfinite(o.period)) bad(fmt::format("period must be positive, got {}", o.period));
  if (o.harmonics < 1) bad(fmt::format("harmonics must be >= 1, got {}", o.harmonics));
  if (!(o.range > 0 && o.range <= 1)) bad(fmt::format("range must be in (0, 1], got {}", o.range));
  if (!(o.v_max > 0) || !std::isfinite(o.v_max)) bad(fmt::format("v_max must be positive, got {}", o.v_max));
  if (!(o.a_max > 0) || !std::isfinite(o.a_max)) bad(fmt::format("a_max must be positive, got {}", o.a_max));
  const double steps_real = o.period / o.dt;
  const long N = std::lround(steps_real);
  if (N < 1 || std::abs(steps_real - static_cast<double>(N)) > 1e-6)
    bad(fmt::format("the period {} s must be a multiple of dt = {} s", o.period, o.dt));
  const int n = m.n_active;
  if (n < 1) bad("the model has no active coordinates");

  const FourierSeries unit = random_fourier_series(n, o.harmonics, o.period, seed);

  // scale: the extremes of the unscaled series on a grid that refines the output samples (so the
  // bounds hold exactly at every output sample and to O((dt / sub)^2) between them)
  const long sub = std::max(8L, static_cast<long>(std::ceil(4000.0 / static_cast<double>(N))));
  const SeriesExtremes e = series_extremes(unit, o.dt, N, sub);
  FourierSeries f = unit;
  for (int i = 0; i < n; ++i) {
    const double pmin = e.q_min[i], pmax = e.q_max[i], vmax = e.qd_peak[i], amax = e.qdd_peak[i];
    const auto [lo, hi] = coord_bounds(m, i);
    double k = std::numeric_limits<double>::infinity();
    if (pmax > pmin) k = std::min(k, o.range * (hi - lo) / (pmax - pmin));
    if (vmax > 0) k = std::min(k, o.v_max / vmax);
    if (amax > 0) k = std::min(k, o.a_max / amax);
    if (!std::isfinite(k)) k = 0;
    k *= 1 - 1e-12;  // rounding of the products below
    for (double& a : f.a[i]) a *= k;
    for (double& b : f.b[i]) b *= k;
    f.q0[i] = 0.5 * (lo + hi) - k * 0.5 * (pmin + pmax);  // the motion centred in the limits
  }

  Trajectory tr = sample_series(f, o.dt, N, "exciting");
  double peak_v = 0, peak_a = 0;
  for (size_t k = 0; k < tr.t.size(); ++k)
    for (int i = 0; i < n; ++i) {
      peak_v = std::max(peak_v, std::abs(tr.qd[k][i]));
      peak_a = std::max(peak_a, std::abs(tr.qdd[k][i]));
    }
  tr.description = fmt::format("Fourier excitation (Swevers): {} harmonics, period {:.4g} s, seed {}, within {:.3g} % "
                               "of each limit range, |qd| <= {:.3g} (peak {:.3g}), |qdd| <= {:.3g} (peak {:.3g})",
                               o.harmonics, o.period, seed, 100 * o.range, o.v_max, peak_v, o.a_max, peak_a);
  return tr;
}

}  // namespace loopdyn::study
