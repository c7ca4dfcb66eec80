// Excitation design (excitation.hpp): the optimised trajectory keeps its constraints by
// construction, improves the criterion, and its reported figures are recomputed here from the
// identification regressor itself; the PLC trajectory function equals the series.

#include "loopdyn/identification/excitation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "loopdyn/kinematics/solve_point.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// The series evaluated by the angle-free textbook formula (sin and cos of every harmonic).
void textbook(const study::FourierSeries& f, double t, std::vector<double>& q, std::vector<double>& qd,
              std::vector<double>& qdd) {
  const int n = f.coordinates();
  q.assign(static_cast<size_t>(n), 0);
  qd = qdd = q;
  const double w = 2 * M_PI / f.period;
  for (int i = 0; i < n; ++i) {
    const auto ii = static_cast<size_t>(i);
    q[ii] = f.q0[ii];
    for (int l = 1; l <= f.harmonics(); ++l) {
      const double a = f.a[ii][static_cast<size_t>(l - 1)], b = f.b[ii][static_cast<size_t>(l - 1)];
      q[ii] += a / (w * l) * std::sin(w * l * t) - b / (w * l) * std::cos(w * l * t);
      qd[ii] += a * std::cos(w * l * t) + b * std::sin(w * l * t);
      qdd[ii] += -a * w * l * std::sin(w * l * t) + b * w * l * std::cos(w * l * t);
    }
  }
}

class ExcitationDesign : public ::testing::TestWithParam<const char*> {};

TEST_P(ExcitationDesign, ConstraintsHoldAndTheCriterionImproves) {
  const Model m = load_model(source_path(GetParam()));
  ExcitationOptions o;
  o.duration = 8;
  o.harmonics = 4;
  o.sample_rate = 50;
  o.starts = 1;
  o.max_evaluations = 300;
  o.criterion_samples = 80;
  o.velocity_limit = {1.0};
  o.acceleration_limit = {4.0};
  const Excitation ex = design_excitation(m, o);
  // at rest at both ends, by the textbook formula
  std::vector<double> q, qd, qdd;
  for (double t : {0.0, ex.series.period}) {
    textbook(ex.series, t, q, qd, qdd);
    for (int i = 0; i < m.n_active; ++i) {
      EXPECT_NEAR(qd[static_cast<size_t>(i)], 0, 1e-12) << GetParam() << " t = " << t;
      EXPECT_NEAR(qdd[static_cast<size_t>(i)], 0, 1e-11) << GetParam() << " t = " << t;
    }
  }
  // every output sample inside the limits less the margin and within the rate bounds; the trajectory
  // is the series
  for (size_t k = 0; k < ex.trajectory.t.size(); ++k) {
    textbook(ex.series, ex.trajectory.t[k], q, qd, qdd);
    for (int i = 0; i < m.n_active; ++i) {
      const auto ii = static_cast<size_t>(i);
      const auto& lim = *m.limits[ii];
      const double margin = o.margin * (lim[1] - lim[0]);
      EXPECT_GE(q[ii], lim[0] + margin - 1e-12);
      EXPECT_LE(q[ii], lim[1] - margin + 1e-12);
      EXPECT_LE(std::abs(qd[ii]), 1.0 + 1e-12);
      EXPECT_LE(std::abs(qdd[ii]), 4.0 + 1e-12);
      EXPECT_NEAR(ex.trajectory.q[k][ii], q[ii], 1e-12);
      EXPECT_NEAR(ex.trajectory.qd[k][ii], qd[ii], 1e-12);
    }
  }
  // the criterion improved, and its figures are those of the stacked identification regressor
  EXPECT_GE(ex.optimised.log_det, ex.initial.log_det - 1e-9) << GetParam();
  const int M = ex.criterion_samples;
  Eigen::MatrixXd Phi(M * m.n_active, ex.parameters.size());
  std::vector<double> previous = m.q_ref;
  for (int j = 0; j < M; ++j) {
    textbook(ex.series, j * ex.series.period / M, q, qd, qdd);
    const ClosedState s = closed_state(m, q, qd, qdd, default_method(m), previous);
    previous = s.q;
    Phi.middleRows(j * m.n_active, m.n_active) = identification_regressor(m, ex.parameters, s, qd, qdd);
  }
  const double log_det = std::log((Phi.transpose() * Phi / static_cast<double>(Phi.rows())).determinant());
  EXPECT_NEAR(ex.optimised.log_det, log_det, 1e-8 * std::max(1.0, std::abs(log_det))) << GetParam();
  Eigen::MatrixXd scaled = Phi;
  for (Eigen::Index c = 0; c < scaled.cols(); ++c) scaled.col(c) /= scaled.col(c).norm();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(scaled).singularValues();
  EXPECT_NEAR(ex.optimised.condition, sv[0] / sv[sv.size() - 1], 1e-8 * sv[0] / sv[sv.size() - 1]) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Robots, ExcitationDesign,
                         ::testing::Values("robots/lifting_fourbar.yaml", "robots/kr700pa.yaml"),
                         [](const auto& info) { return std::string(info.index == 0 ? "lifting_fourbar" : "kr700pa"); });

// The PLC function of the trajectory (a straight-line program) equals the series at any t.
TEST(ExcitationProgram, EqualsTheSeries) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const study::FourierSeries f = study::random_fourier_series(m.n_active, 5, 10, 3);
  const codegen::Program p = excitation_program(m, f);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 10);
  for (int trial = 0; trial < 20; ++trial) {
    const double t = u(rng);
    const std::vector<std::vector<double>> out = codegen::evaluate(p, {{t}});
    std::vector<double> q, qd, qdd;
    textbook(f, t, q, qd, qdd);
    ASSERT_EQ(out.size(), 3u);
    for (int i = 0; i < m.n_active; ++i) {
      const auto ii = static_cast<size_t>(i);
      EXPECT_NEAR(out[0][ii], q[ii], 1e-12 * std::max(1.0, std::abs(q[ii])));
      EXPECT_NEAR(out[1][ii], qd[ii], 1e-12 * std::max(1.0, std::abs(qd[ii])));
      EXPECT_NEAR(out[2][ii], qdd[ii], 1e-11 * std::max(1.0, std::abs(qdd[ii])));
    }
  }
}

// Options out of range name the field.
TEST(ExcitationErrors, OptionsOutOfRange) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  ExcitationOptions o;
  o.harmonics = 1;
  EXPECT_THROW(design_excitation(m, o), InputError);
  o = {};
  o.margin = 0.6;
  EXPECT_THROW(design_excitation(m, o), InputError);
  o = {};
  o.velocity_limit = {1, 2, 3, 4, 5, 6, 7};
  EXPECT_THROW(design_excitation(m, o), InputError);
}

// The optimiser works on an internal grid fixed by the period and the harmonics, not on the
// output samples: the designed series is the same at every sample rate (bit for bit), and its
// bounds hold at every time t, not only at the output samples (checked on a grid 16 times finer
// than the internal one, by the textbook formula).
TEST(ExcitationGrid, TheDesignDoesNotDependOnTheSampleRateAndHoldsForEveryT) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  ExcitationOptions o;
  o.duration = 4;
  o.harmonics = 4;
  o.starts = 1;
  o.max_evaluations = 120;
  o.criterion_samples = 60;
  o.velocity_limit = {1.2};
  o.acceleration_limit = {5.0};
  std::vector<Excitation> designs;
  for (double rate : {25.0, 50.0, 1000.0}) {
    o.sample_rate = rate;
    designs.push_back(design_excitation(m, o));
    EXPECT_EQ(designs.back().trajectory.t.size(), static_cast<size_t>(4 * rate + 1));
  }
  for (size_t k = 1; k < designs.size(); ++k) {
    EXPECT_EQ(designs[k].series.q0, designs[0].series.q0) << k;
    EXPECT_EQ(designs[k].series.a, designs[0].series.a) << k;
    EXPECT_EQ(designs[k].series.b, designs[0].series.b) << k;
    EXPECT_EQ(designs[k].optimised.log_det, designs[0].optimised.log_det) << k;
  }
  const study::FourierSeries& f = designs[0].series;
  const auto& lim = *m.limits[0];
  const double margin = o.margin * (lim[1] - lim[0]);
  const long N = 16 * excitation_grid(o.harmonics);
  double q_lo = 1e300, q_hi = -1e300, v = 0, a = 0;
  std::vector<double> q, qd, qdd;
  for (long j = 0; j <= N; ++j) {
    textbook(f, f.period * static_cast<double>(j) / static_cast<double>(N), q, qd, qdd);
    q_lo = std::min(q_lo, q[0]);
    q_hi = std::max(q_hi, q[0]);
    v = std::max(v, std::abs(qd[0]));
    a = std::max(a, std::abs(qdd[0]));
  }
  EXPECT_GE(q_lo, lim[0] + margin - 1e-12);
  EXPECT_LE(q_hi, lim[1] - margin + 1e-12);
  EXPECT_LE(v, 1.2 + 1e-12);
  EXPECT_LE(a, 5.0 + 1e-12);
  // the bound that binds is nearly reached (the Taylor allowance between grid points costs little)
  EXPECT_GT(std::max({(q_hi - q_lo) / (lim[1] - lim[0] - 2 * margin), v / 1.2, a / 5.0}), 0.99);
}

// A period, sample rate, sample count or number of harmonics beyond what loopdyn designs is an
// input error that states the limit (instead of hours of optimisation or an overflowing grid).
TEST(ExcitationErrors, AbsurdRatesPeriodsAndHarmonicsStateTheLimit) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  auto message = [&](const ExcitationOptions& o) {
    try {
      (void)design_excitation(m, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  ExcitationOptions o;
  o.sample_rate = 1e9;
  EXPECT_NE(message(o).find("above 1e+06 Hz (1 MHz)"), std::string::npos) << message(o);
  o = {};
  o.sample_rate = 1e6;  // 10 s at 1 MHz
  EXPECT_NE(message(o).find("more than 2000000"), std::string::npos) << message(o);
  o = {};
  o.duration = 1e300;
  EXPECT_NE(message(o).find("longer than 3600 s"), std::string::npos) << message(o);
  o = {};
  o.base_frequency = 1e-9;
  EXPECT_NE(message(o).find("longer than 3600 s"), std::string::npos) << message(o);
  o = {};
  o.harmonics = 1000;
  EXPECT_NE(message(o).find("more than 100"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace loopdyn::test
