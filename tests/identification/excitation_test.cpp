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

}  // namespace
}  // namespace loopdyn::test
