// Identification on data the library simulates itself (simulate_recording): noise-free recovery of
// the base parameters, errors that agree with the reported relative standard deviations, the
// physically consistent estimate, and palletizer recordings with quantised positions, 1 % torque
// noise and friction whose identified model must predict another motion.

#include "loopdyn/identification/identify.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <fmt/format.h>
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "loopdyn/study/trajectories.hpp"

#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// A Fourier excitation of the model (the comparison study's) sampled at `hz`.
Recording excitation(const Model& m, double hz, double period, std::uint64_t seed = 3) {
  study::FourierOptions o;
  o.dt = 1 / hz;
  o.period = period;
  return motion_recording(study::fourier_excitation(m, seed, o));
}

/// The true identified parameters: the file's base values (kept ones) and the friction simulated.
Eigen::VectorXd truth(const IdentifiedParameters& p, const SimulationNoise& n) {
  Eigen::VectorXd t(p.size());
  for (int c = 0; c < p.friction_begin; ++c) t[c] = p.file_values[static_cast<size_t>(c)];
  const int per = p.friction.count();
  for (int c = p.friction_begin; c < p.size(); ++c) {
    const int k = (c - p.friction_begin) / per, term = (c - p.friction_begin) % per;
    const auto kk = static_cast<size_t>(k);
    const double file =
        std::isfinite(p.file_values[static_cast<size_t>(c)]) ? p.file_values[static_cast<size_t>(c)] : 0;
    int which = 0;  // 0 viscous 1 coulomb 2 offset among the terms asked for
    for (int s = 0, seen = -1; s < 3; ++s) {
      const bool on = s == 0 ? p.friction.viscous : (s == 1 ? p.friction.coulomb : p.friction.offset);
      if (on && ++seen == term) which = s;
    }
    const std::vector<double>& v = which == 0 ? n.viscous : (which == 1 ? n.coulomb : n.offset);
    t[c] = file + (v.empty() ? 0.0 : v[kk]);
  }
  return t;
}

// Noise-free data (exact rates recorded, a cutoff far above the motion's content): the base
// parameters and the friction come back to 1e-8 relative, by OLS and WLS (the balanced KR 700 PA:
// its gas spring's F_balancer among them).
TEST(Identify, NoiseFreeRecoveryOfTheBaseParameters) {
  for (const char* file : {"robots/lifting_fourbar.yaml", "robots/kr700pa.yaml", "robots/kr700pa_balanced.yaml"}) {
    const Model m = load_model(source_path(file));
    const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
    SimulationNoise n;
    n.with_rates = true;
    n.viscous.assign(static_cast<size_t>(m.n_active), 12.0);
    n.coulomb.assign(static_cast<size_t>(m.n_active), 30.0);
    const Recording rec = simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10), n);
    for (EstimationMethod method : {EstimationMethod::OLS, EstimationMethod::WLS}) {
      IdentificationOptions o;
      o.method = method;
      o.preprocess.cutoff_hz = 60;
      const IdentificationResult r = identify(m, base, rec, o);
      const Eigen::VectorXd expected = truth(r.parameters, n);
      const double scale = expected.cwiseAbs().maxCoeff();
      for (int c = 0; c < r.parameters.size(); ++c)
        EXPECT_NEAR(r.theta[c], expected[c], 1e-8 * std::max(std::abs(expected[c]), 1e-3 * scale))
            << file << " " << estimation_method_name(method) << " " << r.parameters.names[static_cast<size_t>(c)];
      for (double rms : r.residual_rms) EXPECT_LT(rms, 1e-6);
    }
  }
}

/// A palletizing cycle of the model sampled at `hz`, with its exact rates (for validation).
Recording cycle(const Model& m, double hz) {
  study::PalletizingOptions o;
  o.dt = 1 / hz;
  return motion_recording(study::palletizing_cycle(m, o));
}

/// What a drive's recording looks like: positions only, quantised to a 20-bit encoder per turn,
/// torques with 1 % noise (of each joint's RMS), viscous and Coulomb friction on every axis.
SimulationNoise realistic_noise(const Model& m, std::uint64_t seed) {
  SimulationNoise n;
  n.torque_noise = 0.01;
  n.quantization = 2 * M_PI / (1 << 20);
  n.seed = seed;
  n.viscous.assign(static_cast<size_t>(m.n_active), 0);
  n.coulomb.assign(static_cast<size_t>(m.n_active), 0);
  for (int k = 0; k < m.n_active; ++k) {
    n.viscous[static_cast<size_t>(k)] = 40.0 + 15 * k;
    n.coulomb[static_cast<size_t>(k)] = 60.0 + 20 * k;
  }
  return n;
}

/// The index of a parameter by name in the identified parameters (size() when absent).
int index_of(const IdentifiedParameters& p, const std::string& name) {
  return static_cast<int>(std::find(p.names.begin(), p.names.end(), name) - p.names.begin());
}

// Springs: the lifting four-bar with a linear spring (KL identifiable, K regrouped into the
// rocker's first moments), a gas spring (F) and a spring whose line passes through the crank's
// axis (zero columns: not identifiable, not in the base set; tests/regressor). Noise-free, the
// springs' parameters come back to 1e-8 relative by OLS and WLS, and by the consistent estimate
// (K, KL, F >= 0 there) to 5e-3; with 1 % torque noise and quantised positions WLS finds them
// within 4 reported standard deviations (and F_hydro, %sigma below 2, within 2 %).
TEST(Identify, RecoversTheSpringParameters) {
  const Model m = load_model(source_path("tests/data/lifting_fourbar_springs.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const std::vector<std::pair<std::string, double>> springs = {{"KL_balancer", 2000 * 0.3}, {"F_hydro", 100}};
  SimulationNoise n;
  n.with_rates = true;
  n.viscous.assign(1, 12.0);
  n.coulomb.assign(1, 3.0);
  const Recording rec = simulate_recording(m, X, excitation(m, 200, 10), n);
  for (EstimationMethod method : {EstimationMethod::OLS, EstimationMethod::WLS, EstimationMethod::Consistent}) {
    IdentificationOptions o;
    o.method = method;
    o.preprocess.cutoff_hz = 60;
    const IdentificationResult r = identify(m, base, rec, o);
    EXPECT_EQ(index_of(r.parameters, "K_axial"), r.parameters.size());
    EXPECT_EQ(index_of(r.parameters, "K_balancer"), r.parameters.size());
    EXPECT_EQ(index_of(r.parameters, "KL_axial"), r.parameters.size());
    // consistent: the SDP's accuracy on the compressed problem and the weak pull towards the file's
    // values (regularization) of what the torques see only regrouped (K_balancer with MX3, MY3)
    const double tol = method == EstimationMethod::Consistent ? 5e-3 : 1e-8;
    for (const auto& [name, value] : springs) {
      const int c = index_of(r.parameters, name);
      ASSERT_LT(c, r.parameters.size()) << name << " is no identified parameter";
      std::printf("[   info   ] %s %s = %.10g (true %.10g, error %.2e)\n", estimation_method_name(method), name.c_str(),
                  r.theta[c], value, std::abs(r.theta[c] / value - 1));
      EXPECT_NEAR(r.theta[c], value, tol * value) << estimation_method_name(method) << " " << name;
    }
    if (method == EstimationMethod::Consistent) {
      ASSERT_EQ(r.springs.size(), 5u);  // K, KL of balancer and axial, F of hydro: the standard form
      for (double v : r.springs) EXPECT_GE(v, -1e-9);
    }
  }
  // measured-like data: quantised positions, 1 % torque noise
  const SimulationNoise noisy = realistic_noise(m, 11);
  const Recording train = simulate_recording(m, X, excitation(m, 1000, 20), noisy);
  const IdentificationResult r = identify(m, base, train, {});
  for (const auto& [name, value] : springs) {
    const int c = index_of(r.parameters, name);
    ASSERT_LT(c, r.parameters.size());
    const double sd = r.std_rel[c] / 100 * std::abs(r.theta[c]);
    std::printf("[   info   ] wls, 1 %% noise: %s = %.6g (true %.6g, error %.2f %%, %%sigma %.2f)\n", name.c_str(),
                r.theta[c], value, 100 * std::abs(r.theta[c] / value - 1), r.std_rel[c]);
    EXPECT_LT(std::abs(r.theta[c] - value), 4 * sd + 1e-6 * value) << name;
    // a well-identified one (F_hydro: %sigma below 2) also within 2 %; KL_balancer's column is small
    // beside the load's weight on this short rocker (%sigma about 30)
    if (r.std_rel[c] < 2) EXPECT_LT(std::abs(r.theta[c] / value - 1), 0.02) << name;
  }
}

// The commissioning check on both palletizer types: identify from a 20 s, 1 kHz Fourier
// excitation (positions only, quantised to 20 bits per turn, 1 % torque noise, viscous and Coulomb
// friction) and predict a palletizing cycle (other noise), by WLS and by the physically consistent
// estimate: the consistent estimate within 1 % RMS per joint, 3 % on a joint whose torque is mostly
// friction, and within 1.2 times the WLS error; WLS within 2.5 times those limits. This random
// Fourier series excites the palletizers' badly identified parameters poorly, and WLS extrapolates
// them to the cycle: over 20 noise seeds its error on the MPL800 type's axis 1 is 0.4 to 2.4 %
// (RMS 1.25 %; 1.37 % before the parallel filtering of issue 20), the consistent estimate's 0.3 %.
// The true parameters predict the cycle to what the preprocessing leaves (reported): the floor
// under both estimates.
TEST(Identify, PalletizersPredictAPalletizingCycle) {
  for (const char* file : {"robots/kr700pa.yaml", "robots/mpl800.yaml"}) {
    const Model m = load_model(source_path(file));
    const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
    const Eigen::VectorXd X = standard_parameters(m).values;
    const SimulationNoise n = realistic_noise(m, 7);
    const Recording train = simulate_recording(m, X, excitation(m, 1000, 20), n);
    SimulationNoise nv = n;
    nv.seed = 8;
    const Recording test = simulate_recording(m, X, cycle(m, 1000), nv);
    SimulationNoise frictionless = nv;
    frictionless.viscous.clear();
    frictionless.coulomb.clear();
    frictionless.torque_noise = 0;
    const Recording dynamics_only = simulate_recording(m, X, cycle(m, 1000), frictionless);
    std::vector<double> wls_rms;
    for (EstimationMethod method : {EstimationMethod::WLS, EstimationMethod::Consistent}) {
      IdentificationOptions o;
      o.method = method;
      const IdentificationResult r = identify(m, base, train, o);
      const Validation v = validate(m, r, test);
      IdentificationResult exact = r;
      exact.theta = truth(r.parameters, n);
      const Validation floor = validate(m, exact, test);
      for (int k = 0; k < m.n_active; ++k) {
        const auto kk = static_cast<size_t>(k);
        // mostly friction: the torque without friction is below half of the measured one
        const double rigid = std::sqrt(dynamics_only.tau.col(k).squaredNorm() / static_cast<double>(test.t.size()));
        const double measured = std::sqrt(test.tau.col(k).squaredNorm() / static_cast<double>(test.t.size()));
        const double limit = (rigid < 0.5 * measured ? 0.03 : 0.01) * (method == EstimationMethod::WLS ? 2.5 : 1.0);
        std::cout << "[   info   ] " << file << " " << estimation_method_name(method) << " joint " << k + 1
                  << ": prediction error " << 100 * v.errors.all.rms_relative[kk] << " % RMS (limit " << 100 * limit
                  << " %, true parameters " << 100 * floor.errors.all.rms_relative[kk] << " %)\n";
        EXPECT_LT(v.errors.all.rms_relative[kk], limit)
            << file << " " << estimation_method_name(method) << " joint " << k + 1;
        if (method == EstimationMethod::WLS) wls_rms.push_back(v.errors.all.rms[kk]);
        else EXPECT_LT(v.errors.all.rms[kk], 1.2 * wls_rms[kk]) << file << " joint " << k + 1;
      }
      if (method == EstimationMethod::Consistent) {
        EXPECT_LT(r.cost_increase, 0.05) << file;
        for (const IdentifiedBody& b : r.bodies)
          EXPECT_GT(b.min_eigenvalue, -1e-7 * std::max(1.0, b.standard[9])) << file << " " << b.name;
      }
    }
  }
}

// The reported relative standard deviations are what the errors are: over 40 recordings with
// independent torque noise (5 %, exact positions), the errors of the well-identified parameters
// divided by their reported standard deviations have a spread near 1 (chi-square: the mean square
// of the 40 x b normalised errors, 1 for a correct covariance; 0.7 .. 1.4 allows for the
// correlation of the filtered noise that the per-joint white-noise model ignores).
TEST(Identify, ErrorsAgreeWithTheReportedStandardDeviations) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const Recording motion = excitation(m, 200, 10);
  double sum = 0;
  int count = 0, inside = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SimulationNoise n;
    n.torque_noise = 0.05;
    n.seed = seed;
    const Recording rec = simulate_recording(m, X, motion, n);
    IdentificationOptions o;
    o.friction = {false, false, false};
    const IdentificationResult r = identify(m, base, rec, o);
    const Eigen::VectorXd expected = truth(r.parameters, n);
    for (int c = 0; c < r.parameters.size(); ++c) {
      if (!(r.std_rel[c] < 10)) continue;  // badly identified: its error is not Gaussian-small
      const double sd = r.std_rel[c] / 100 * std::abs(r.theta[c]);
      const double z = (r.theta[c] - expected[c]) / sd;
      sum += z * z;
      inside += std::abs(z) < 1.96 ? 1 : 0;
      ++count;
    }
  }
  const double chi2 = sum / count;
  std::cout << "[   info   ] mean square of the normalised errors " << chi2 << " over " << count << ", "
            << 100.0 * inside / count << " % within 1.96 sigma\n";
  EXPECT_GT(chi2, 0.7);
  EXPECT_LT(chi2, 1.4);
}

// Issue 20 (8): the reported relative standard deviations hold at every sample rate and length:
// 40 recordings of the lifting four-bar (1 % white torque noise added to exact torques, positions
// only, viscous and Coulomb friction identified) per rate and duration; the mean square of the
// errors over their reported standard deviations is near 1 (0.5 .. 1.8: at the high rates only 2
// parameters are well identified, 80 errors, two per recording and correlated, whose mean square
// scatters by about 0.22: 0.66 to 1.29 over five noise seeds). Before, the filter's noise
// bandwidth was integrated on a grid of 4096 steps over half the sample rate, which at high rates
// does not resolve a pass band of a few Hz: %sigma came out 1e2 (100 kHz: kappa 2e5 instead of 11)
// to 1e4 times too large, a mean square of 1e-4 to 1e-8; and the degrees of freedom of the
// residual ignored the correlation of the filtered rows (r - b instead of r - kappa b).
struct SpreadCase {
  double hz, seconds;
};
class ReportedSpread : public testing::TestWithParam<SpreadCase> {};
TEST_P(ReportedSpread, MatchesTheErrorsAcrossRatesAndLengths) {
  const Model m = load_model(source_path("robots/lifting_fourbar.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const SpreadCase sc = GetParam();
  const Recording clean = simulate_recording(m, standard_parameters(m).values, excitation(m, sc.hz, sc.seconds));
  std::mt19937_64 rng(17);
  std::normal_distribution<double> gauss;
  const double sigma = 0.01 * std::sqrt(clean.tau.col(0).squaredNorm() / static_cast<double>(clean.t.size()));
  double sum = 0;
  int count = 0;
  for (int s = 0; s < 40; ++s) {
    Recording rec = clean;
    for (Eigen::Index k = 0; k < rec.tau.rows(); ++k) rec.tau(k, 0) += sigma * gauss(rng);
    const IdentificationResult r = identify(m, base, rec, {});
    const Eigen::VectorXd expected = truth(r.parameters, {});
    for (int c = 0; c < r.parameters.size(); ++c) {
      if (!(r.std_rel[c] < 10)) continue;  // badly identified: its error is not Gaussian-small
      const double z = (r.theta[c] - expected[c]) / (r.std_rel[c] / 100 * std::abs(r.theta[c]));
      sum += z * z;
      ++count;
    }
  }
  ASSERT_GT(count, 40);
  const double chi2 = sum / count;
  std::printf("[   info   ] %g Hz, %g s: mean square of the normalised errors %.3f over %d\n", sc.hz, sc.seconds, chi2,
              count);
  EXPECT_GT(chi2, 0.5);
  EXPECT_LT(chi2, 1.8);
}
INSTANTIATE_TEST_SUITE_P(Rates, ReportedSpread,
                         ::testing::Values(SpreadCase{100, 1000}, SpreadCase{1000, 20}, SpreadCase{100000, 1},
                                           SpreadCase{1000000, 0.2}),
                         [](const testing::TestParamInfo<SpreadCase>& i) {
                           return fmt::format("at_{:.0f}_Hz_for_{:.0f}_ms", i.param.hz, i.param.seconds * 1000);
                         });

// A light flange (its inertial data scaled by 1/200: ZZ5 = 0.011 kg m^2) seen through drives of 5 N m
// noise each: WLS returns, for 14 of 30 noise seeds, a negative ZZ5, base parameters that no physical
// robot has. The consistent estimate returns physical bodies (every pseudo-inertia positive
// semidefinite), ZZ5 >= 0 (within 4 % of the truth for all 14), and fits almost as well: its weighted
// residual exceeds the WLS one by 0.3 to 7.1 % (median 1.8 %; the constraints bind on other light
// bodies too), by less than 5 % for the first seed found (4: 0.8 %).
TEST(Identify, ConsistentEstimateOfAnUnderExcitedBodyIsPhysical) {
  Model m = load_model(source_path("robots/kr700pa.yaml"));
  for (Body& b : m.bodies)
    if (b.frame == 5)
      for (double& x : b.standard) x /= 200;
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const Recording motion = excitation(m, 200, 10);
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 30 && found == 0; ++seed) {
    // the same noise on every drive (the torque resolution of a drive is its own, not the joint's
    // share of the torques): 5 N m, of the order of the flange's inertial torques
    Recording rec = simulate_recording(m, X, motion);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0, 5);
    for (Eigen::Index k = 0; k < rec.tau.size(); ++k) rec.tau.data()[k] += noise(rng);
    IdentificationOptions o;
    o.friction = {false, false, false};
    const IdentificationResult wls = identify(m, base, rec, o);
    const int zz5 = static_cast<int>(std::find(wls.parameters.names.begin(), wls.parameters.names.end(), "ZZ5") -
                                     wls.parameters.names.begin());
    ASSERT_LT(zz5, wls.parameters.size());
    if (!(wls.theta[zz5] < 0)) continue;  // this noise happened to leave it physical
    ++found;
    o.method = EstimationMethod::Consistent;
    const IdentificationResult c = identify(m, base, rec, o);
    EXPECT_GE(c.theta[zz5], -1e-9);
    for (const IdentifiedBody& b : c.bodies)
      EXPECT_GT(b.min_eigenvalue, -1e-7 * std::max(1.0, b.standard[9])) << b.name;
    EXPECT_LT(c.cost_increase, 0.05);
    std::cout << "[   info   ] seed " << seed << ": WLS ZZ5 = " << wls.theta[zz5] << " (%sigma " << wls.std_rel[zz5]
              << "), consistent " << c.theta[zz5] << " (true " << wls.parameters.file_values[static_cast<size_t>(zz5)]
              << "), weighted residual +" << 100 * c.cost_increase << " %\n";
  }
  EXPECT_EQ(found, 1) << "no seed gave a non-physical WLS estimate: the test does not test";
}

/// A motion of two sines per active coordinate, q = c + A (sin(2 pi f1 t + p) + 1/2 sin(2 pi f2 t + 2 p)),
/// with its exact rates, within a quarter of each coordinate's range around its centre (the
/// reference, for coordinates without limits: +-0.25 rad or m), sampled at `hz` for `seconds`.
Recording two_sines(const Model& m, double f1, double f2, double hz, double seconds) {
  Recording r;
  const auto N = static_cast<Eigen::Index>(std::floor(seconds * hz)) + 1;
  const int n1 = m.n_active;
  r.file = fmt::format("{:g} + {:g} Hz, {:g} s at {:g} Hz", f1, f2, seconds, hz);
  r.t.resize(N);
  r.q.resize(N, n1);
  r.qd.resize(N, n1);
  r.qdd.resize(N, n1);
  r.tau = Eigen::MatrixXd::Zero(N, n1);
  r.has_qd.assign(static_cast<size_t>(n1), true);
  r.has_qdd.assign(static_cast<size_t>(n1), true);
  const double w1 = 2 * M_PI * f1, w2 = 2 * M_PI * f2;
  for (int j = 0; j < n1; ++j) {
    const auto& lim = m.limits[static_cast<size_t>(j)];
    const double centre = lim ? 0.5 * ((*lim)[0] + (*lim)[1]) : m.q_ref[static_cast<size_t>(j)];
    const double A = (lim ? 0.25 * ((*lim)[1] - (*lim)[0]) : 0.5) / 1.5 / 2, p = 0.7 + 1.3 * j;
    for (Eigen::Index k = 0; k < N; ++k) {
      const double t = static_cast<double>(k) / hz;
      r.t[k] = t;
      r.q(k, j) = centre + A * (std::sin(w1 * t + p) + 0.5 * std::sin(w2 * t + 2 * p));
      r.qd(k, j) = A * (w1 * std::cos(w1 * t + p) + 0.5 * w2 * std::cos(w2 * t + 2 * p));
      r.qdd(k, j) = -A * (w1 * w1 * std::sin(w1 * t + p) + 0.5 * w2 * w2 * std::sin(w2 * t + 2 * p));
    }
  }
  return r;
}

/// The torques stacked sample-major (as the regressor's rows).
Eigen::VectorXd stacked_torques(const Eigen::MatrixXd& tau) {
  Eigen::VectorXd v(tau.size());
  for (Eigen::Index k = 0; k < tau.rows(); ++k) v.segment(k * tau.cols(), tau.cols()) = tau.row(k).transpose();
  return v;
}

class NoiseFreeSweep : public RobotFileTest {};

// Issue 20 (7): noise-free recordings (exact torques of the exact motion, positions only, viscous
// and Coulomb friction on every axis) at the default settings (cutoff from the positions'
// spectrum, WLS), on every shipped robot and fixture and for slow, fast, short and long motions:
// - the identified model reproduces the torques to 1e-9 (the preprocessing is exact to that:
//   1e-12 to 1e-10 is left);
// - every parameter comes back to 1e-6 relative (a parameter that is 0 in truth measured against
//   1e-3 of the largest one) or, where the motion excites it too little for that, its error
//   explains less than 1e-6 of the torques (these sines excite the palletizers' badly identified
//   first moments at condition numbers of 1e5 to 5e7, which turn the residual into 1e-5 to 1e-3 of
//   such a parameter: no property of the estimator; reported);
// - the cases, the lifting four-bar and the Bennett linkage, every parameter within 1e-6.
// Before the parallel filtering (the torques were filtered at the cutoff, the regressor not) the
// lifting four-bar's ZZR3 came out 41 % off on the slow motion (0.3 + 1.1 Hz: the default cutoff
// 5.5 Hz attenuated the torques' harmonics the regressor kept), the residual 1e-6 of the torques;
// the fast motion's Coulomb terms 2e-4 off (its curvature counted as position noise).
TEST_P(NoiseFreeSweep, DefaultSettingsRecoverTheParameters) {
  const Model m = load_model(source_path(GetParam()));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  if (base.parameters.empty()) GTEST_SKIP() << "no base parameters";
  const bool strict =
      GetParam().find("lifting_fourbar") != std::string::npos || GetParam().find("bennett") != std::string::npos;
  const Eigen::VectorXd X = standard_parameters(m).values;
  SimulationNoise n;
  n.viscous.assign(static_cast<size_t>(m.n_active), 20.0);
  n.coulomb.assign(static_cast<size_t>(m.n_active), 30.0);
  struct Motion {
    const char* name;
    double f1, f2, hz, seconds;
  };
  for (const Motion& mo : {Motion{"slow", 0.3, 1.1, 1000, 60}, Motion{"fast", 2.1, 4.7, 1000, 8},
                           Motion{"short", 0.6, 1.7, 1000, 4}, Motion{"long", 0.03, 0.11, 50, 900}}) {
    const Recording rec = simulate_recording(m, X, two_sines(m, mo.f1, mo.f2, mo.hz, mo.seconds), n);
    ASSERT_FALSE(rec.has_qd[0]);  // positions and torques only: the rates come from the positions
    const IdentificationResult r = identify(m, base, rec, {});
    const Eigen::VectorXd expected = truth(r.parameters, n);
    const double scale = expected.cwiseAbs().maxCoeff();
    const Eigen::VectorXd y = stacked_torques(r.data.front().tau);
    double worst = 0, worst_share = 0, residual = 0;
    int within = 0;
    std::string worst_name;
    for (int c = 0; c < r.parameters.size(); ++c) {
      const double error = std::abs(r.theta[c] - expected[c]), size = std::max(std::abs(expected[c]), 1e-3 * scale);
      const double share = error * r.data.front().Phi.col(c).norm() / y.norm();  // of the torques it explains
      const std::string& name = r.parameters.names[static_cast<size_t>(c)];
      within += error <= 1e-6 * size ? 1 : 0;
      if (error / size > worst) {
        worst = error / size;
        worst_share = share;
        worst_name = name;
      }
      if (strict) EXPECT_LE(error, 1e-6 * size) << GetParam() << " " << mo.name << ": " << name;
      else if (error > 1e-6 * size) EXPECT_LT(share, 1e-6) << GetParam() << " " << mo.name << ": " << name;
    }
    for (int j = 0; j < m.n_active; ++j)
      residual = std::max(residual, r.residual_rms[static_cast<size_t>(j)] / r.torque_rms[static_cast<size_t>(j)]);
    EXPECT_LT(residual, 1e-9) << GetParam() << " " << mo.name;
    std::printf("[   info   ] %s %s motion: cutoff %.3g Hz, residual %.2g of the torques, condition %.3g; %d of %d "
                "parameters within 1e-6, the farthest %s %.2e relative (its error explains %.2g of the torques)\n",
                GetParam().c_str(), mo.name, r.data.front().cutoff_hz, residual, r.condition, within,
                r.parameters.size(), worst_name.c_str(), worst, worst_share);
  }
}
INSTANTIATE_TEST_SUITE_P(Robots, NoiseFreeSweep, ::testing::ValuesIn(robot_files()), param_name);

// The preprocessing: a recording at rest has nothing to identify (an error naming the file), and
// one shorter than the filter's transients is refused with the time it needs.
TEST(Identify, TooShortOrUnexcitingRecordingsAreErrors) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  Recording rec = simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10));
  Recording short_one = rec;
  const Eigen::Index keep = 200;  // 1 s at 200 Hz: 50 equations of 4 joints for 30 parameters, before trimming
  short_one.t.conservativeResize(keep);
  short_one.q.conservativeResize(keep, Eigen::NoChange);
  short_one.qd.conservativeResize(keep, Eigen::NoChange);
  short_one.qdd.conservativeResize(keep, Eigen::NoChange);
  short_one.tau.conservativeResize(keep, Eigen::NoChange);
  IdentificationOptions o;
  o.preprocess.cutoff_hz = 2;
  EXPECT_THROW(identify(m, base, short_one, o), InputError);
}

/// The first `keep` samples of r.
Recording first_samples(const Recording& r, Eigen::Index keep) {
  Recording s = r;
  s.t.conservativeResize(keep);
  s.q.conservativeResize(keep, Eigen::NoChange);
  s.qd.conservativeResize(keep, Eigen::NoChange);
  s.qdd.conservativeResize(keep, Eigen::NoChange);
  s.tau.conservativeResize(keep, Eigen::NoChange);
  return s;
}

/// Whether some message of `v` contains `part`.
bool mentions(const std::vector<std::string>& v, const std::string& part) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& w) { return w.find(part) != std::string::npos; });
}

// Issue 20 (9): the estimate scales with the torques, whatever their size: torques times 1e300 or
// 1e-300 give the parameters times that factor and the same %sigma, by OLS and WLS (before, WLS on
// 1e300 squared the residuals to infinity and returned zeros blaming "rank 0"; on 1e-300 they
// underflowed and %sigma came out 0). All-zero torques are an input error; one zero column a warning;
// the consistent estimate refuses torques of another size than the description's.
TEST(Identify, TheEstimateScalesWithTheTorques) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  SimulationNoise n = realistic_noise(m, 5);
  const Recording rec = simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10), n);
  for (EstimationMethod method : {EstimationMethod::OLS, EstimationMethod::WLS}) {
    IdentificationOptions o;
    o.method = method;
    const IdentificationResult one = identify(m, base, rec, o);
    for (double factor : {1e300, 1e-300}) {
      Recording scaled = rec;
      scaled.tau *= factor;
      const IdentificationResult r = identify(m, base, scaled, o);
      for (int c = 0; c < r.parameters.size(); ++c) {
        const std::string& name = r.parameters.names[static_cast<size_t>(c)];
        // 1e300 is no power of two: each torque is rounded by half an ulp, which the condition
        // number (1e4 to 1e5 here) turns into up to 1e-11 of the largest parameter
        EXPECT_NEAR(r.theta[c] / factor, one.theta[c], 1e-10 * one.theta.cwiseAbs().maxCoeff())
            << estimation_method_name(method) << " x" << factor << " " << name;
        EXPECT_NEAR(r.std_rel[c], one.std_rel[c], 1e-6 * one.std_rel[c]) << name;
        EXPECT_GT(r.std_rel[c], 0) << name;
      }
      EXPECT_TRUE(mentions(r.warnings, "times those the description predicts")) << factor;
      IdentificationOptions c = o;
      c.method = EstimationMethod::Consistent;
      EXPECT_THROW(identify(m, base, scaled, c), InputError) << factor;
    }
  }
  Recording zero = rec;
  zero.tau.setZero();
  EXPECT_THROW(identify(m, base, zero, {}), InputError);
  Recording one_zero = rec;
  one_zero.tau.col(3).setZero();
  EXPECT_TRUE(mentions(identify(m, base, one_zero, {}).warnings, "tau_q4 is zero in every sample"));
  // validation against zero torques: the relative error is undefined, not 0
  const IdentificationResult r = identify(m, base, rec, {});
  const Validation v = validate(m, r, zero);
  for (size_t j = 0; j < v.errors.all.rms.size(); ++j) {
    EXPECT_GT(v.errors.all.rms[j], 0);
    EXPECT_TRUE(std::isnan(v.errors.all.rms_relative[j])) << j;
  }
}

// Issue 20 (10): recorded rates are checked against the positions: a qd_ column in deg/s (57.3
// times the rate of its position) or qdd_ unrelated to qd_ gives a warning with the factor found;
// consistent rates none.
TEST(Identify, RecordedRatesAreCheckedAgainstThePositions) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  SimulationNoise n;
  n.with_rates = true;
  n.torque_noise = 0.01;
  const Recording rec = simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10), n);
  ASSERT_TRUE(rec.has_qd[1]);
  EXPECT_FALSE(mentions(identify(m, base, rec, {}).warnings, "recorded"));
  Recording degrees = rec;
  degrees.qd.col(1) *= 180 / M_PI;
  const IdentificationResult r = identify(m, base, degrees, {});
  EXPECT_TRUE(mentions(r.warnings, "the recorded qd_q2 is 57.3 times the rate of q2 (degrees instead of radians?)"))
      << ::testing::PrintToString(r.warnings);
  Recording shuffled = rec;
  shuffled.qdd.col(0) = rec.qdd.col(2);
  EXPECT_TRUE(
      mentions(identify(m, base, shuffled, {}).warnings, "the recorded qdd_q1 does not match the rate of qd_q1"));
}

// Issue 20 (12): the consistent estimate meets the description's bounds exactly (the solver meets
// them to its tolerance only: a mass of 6.99998 for [7, 9], 2.7e-5 kg with the centre of mass 872 m
// away for [0, 0]) and says it projected its point.
TEST(Identify, ConsistentEstimateMeetsTheBoundsExactly) {
  Model m = load_model(source_path("robots/kr700pa.yaml"));
  for (Body& b : m.bodies) {
    if (b.frame == 5) {  // the flange, 55 kg: [7, 9] binds, and a centre of mass within x in [0.02, 0.03]
      b.mass_bounds = std::array<double, 2>{7, 9};
      b.com_bounds[0] = std::array<double, 2>{0.02, 0.03};
    }
    if (b.frame == 6) b.mass_bounds = std::array<double, 2>{0, 0};  // the rod DC massless
  }
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Recording rec =
      simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10), realistic_noise(m, 3));
  IdentificationOptions o;
  o.method = EstimationMethod::Consistent;
  const IdentificationResult r = identify(m, base, rec, o);
  int seen = 0;
  for (const IdentifiedBody& b : r.bodies) {
    const double mass = b.standard[9];
    if (b.frame == 5) {
      ++seen;
      EXPECT_GE(mass, 7.0);
      EXPECT_LE(mass, 9.0);
      EXPECT_GE(b.standard[6], 0.02 * mass);
      EXPECT_LE(b.standard[6], 0.03 * mass);
    }
    if (b.frame == 6) {
      ++seen;
      EXPECT_EQ(mass, 0.0);
      for (int k = 6; k < 9; ++k) EXPECT_EQ(b.standard[static_cast<size_t>(k)], 0.0) << k;
    }
    EXPECT_GE(b.min_eigenvalue, -1e-12 * std::max(1.0, mass)) << b.name;
  }
  EXPECT_EQ(seen, 2);
  EXPECT_TRUE(mentions(r.notes, "projected")) << ::testing::PrintToString(r.notes);
}

// Issue 20 (5, 15, 16): recordings that cannot be identified are input errors naming the file, found
// before anything of the filter's size is allocated: 3 and 11 samples (before: "default_cutoff:
// positions.rows() is 3, expected at least 16", an internal error), a robot at rest ("no column
// moves above its noise floor", a numerical error), a cutoff of 1e-9 Hz (whose filter memory of
// 1e10 samples was computed first), and positions in degrees.
TEST(Identify, UnidentifiableRecordingsAreInputErrors) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Recording rec = simulate_recording(m, standard_parameters(m).values, excitation(m, 200, 10));
  const auto message = [&](const Recording& r, double cutoff = 0) {
    IdentificationOptions o;
    o.preprocess.cutoff_hz = cutoff;
    try {
      identify(m, base, r, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no InputError");
  };
  EXPECT_NE(message(first_samples(rec, 3)).find("3 samples are too few"), std::string::npos);
  EXPECT_NE(message(first_samples(rec, 11)).find("11 samples are too few"), std::string::npos);
  Recording still = rec;
  for (Eigen::Index k = 0; k < still.q.rows(); ++k) still.q.row(k) = rec.q.row(0);
  EXPECT_NE(message(still).find("no position moves above its noise floor"), std::string::npos);
  EXPECT_NE(message(rec, 1e-9).find("too short for the low-pass filter at 1e-09 Hz"), std::string::npos);
  Recording degrees = rec;
  degrees.q *= 180 / M_PI;
  const std::string d = message(degrees);
  EXPECT_NE(d.find("the positions look like degrees: q1 ranges over"), std::string::npos) << d;
  EXPECT_NE(d.find("convert them to radians"), std::string::npos) << d;
}

/// A box of `mass` kg on frame `frame`, its centre `com` (m, frame axes), sides a x b x c (m).
Payload box(int frame, double mass, Vec3<double> com, double a, double b, double c) {
  Payload p;
  p.frame = frame;
  p.name = "box";
  const double Ixx = mass * (b * b + c * c) / 12, Iyy = mass * (a * a + c * c) / 12, Izz = mass * (a * a + b * b) / 12;
  // about the frame origin (Steiner): I_O = I_C + m (|c|^2 E - c c^T); off-diagonals -integral(x y dm)
  const double cc = dot(com, com);
  p.standard = {Ixx + mass * (cc - com.x * com.x),
                -mass * com.x * com.y,
                -mass * com.x * com.z,
                Iyy + mass * (cc - com.y * com.y),
                -mass * com.y * com.z,
                Izz + mass * (cc - com.z * com.z),
                mass * com.x,
                mass * com.y,
                mass * com.z,
                mass};
  return p;
}

// Issue 21 (4): identified from a recording with a known 630 kg box on the flange, the parameters
// describe the robot alone (the description's values without the box, to the noise), where an
// identification that ignores the box gets the flange's base parameters with the box in them (ZZ5
// 111 instead of 2.2): the xb the generated feedforward takes with the box as its run-time input.
// The same box given per recording (LoadedRecording) and as the description's payload agree.
TEST(Identify, AKnownLoadIsMovedToTheTorqueSide) {
  const Model robot = load_model(source_path("robots/kr700pa.yaml"));
  Model loaded = robot;
  loaded.payload = box(5, 630, {0.05, -0.1, 0.4}, 1.2, 0.8, 0.6);
  const BaseParameterSet base = symbolic_base_parameters(robot, GravityCase::File);
  SimulationNoise n = realistic_noise(robot, 4);
  const Recording rec = simulate_recording(loaded, standard_parameters(loaded).values, excitation(robot, 200, 20), n);
  const IdentificationResult with_load = identify(loaded, base, rec, {});  // the description's payload is the load
  const IdentificationResult given = identify(robot, base, {{rec, loaded.payload}}, {});
  const IdentificationResult ignored = identify(robot, base, {{rec, std::nullopt}}, {});
  const int zz5 = index_of(with_load.parameters, "ZZ5");
  ASSERT_LT(zz5, with_load.parameters.size());
  const double truth_zz5 = with_load.parameters.file_values[static_cast<size_t>(zz5)];
  EXPECT_NEAR(truth_zz5, 2.2275, 1e-9);  // the robot's own value, without the box
  EXPECT_NEAR(with_load.theta[zz5], truth_zz5, 4 * with_load.std_rel[zz5] / 100 * truth_zz5);
  EXPECT_GT(ignored.theta[zz5], 50);  // the box's inertia about the flange axis in it
  for (int c = 0; c < given.parameters.size(); ++c)
    EXPECT_NEAR(given.theta[c], with_load.theta[c], 1e-9 * (1 + std::abs(with_load.theta[c])))
        << given.parameters.names[static_cast<size_t>(c)];
  // the prediction with the box put back reproduces the recording
  const Validation v = validate(
      loaded, with_load,
      simulate_recording(loaded, standard_parameters(loaded).values, cycle(robot, 200), realistic_noise(robot, 9)));
  for (size_t j = 0; j < 3; ++j) EXPECT_LT(v.errors.moving.rms_relative[j], 0.02) << j;
}

// Issue 21 (4): two recordings, without and with a known load, in one identification: the rows of
// both, each load on its torque side; the estimate agrees with the truth to its reported spread, and
// the load-dependent parameters (of the flange) come out better determined than from either alone.
TEST(Identify, RecordingsWithDifferentLoadsIdentifyTogether) {
  const Model robot = load_model(source_path("robots/kr700pa.yaml"));
  Model loaded = robot;
  loaded.payload = box(5, 400, {0.2, 0.1, 0.3}, 1.0, 0.6, 0.5);
  const BaseParameterSet base = symbolic_base_parameters(robot, GravityCase::File);
  const Recording empty = simulate_recording(robot, standard_parameters(robot).values, excitation(robot, 200, 10, 3),
                                             realistic_noise(robot, 1));
  const Recording full = simulate_recording(loaded, standard_parameters(loaded).values, excitation(robot, 200, 10, 5),
                                            realistic_noise(robot, 2));
  const IdentificationResult both = identify(robot, base, {{empty, std::nullopt}, {full, loaded.payload}}, {});
  const IdentificationResult alone = identify(robot, base, {{empty, std::nullopt}}, {});
  ASSERT_EQ(both.data.size(), 2u);
  EXPECT_EQ(both.samples_used, static_cast<int>(both.data[0].tau.rows() + both.data[1].tau.rows()));
  const Eigen::VectorXd expected = truth(both.parameters, realistic_noise(robot, 1));
  for (const char* name : {"ZZ5", "MX5", "MY5"}) {
    const int c = index_of(both.parameters, name);
    ASSERT_LT(c, both.parameters.size()) << name;
    const double sd = both.std_rel[c] / 100 * std::abs(both.theta[c]);
    EXPECT_LT(std::abs(both.theta[c] - expected[c]), 4 * sd) << name;
    EXPECT_LT(both.std_rel[c], alone.std_rel[c]) << name;
  }
}

// Issue 21 (3): a palletizing cycle dwells at pick and place. There the recorded torque holds a
// static friction anywhere within +-FC (stiction), which sign(0) = 0 cannot predict: the errors are
// reported for the moving samples and the resting ones apart, with the fraction at rest; the moving
// samples carry the model's accuracy. Exact positions: a joint rests where it does not move at all.
TEST(Identify, MovingAndRestingSamplesAreReportedApart) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  SimulationNoise n;
  n.torque_noise = 0.005;
  n.coulomb = {60, 80, 100, 120};
  n.viscous = {40, 55, 70, 85};
  const IdentificationResult r = identify(m, base, simulate_recording(m, X, excitation(m, 200, 20), n), {});
  Recording test = simulate_recording(m, X, cycle(m, 200), n);
  // stiction: at rest the friction torque is anywhere within +-FC, here a slowly varying value
  // (the recording has positions only: a joint rests where its position does not change)
  int resting = 0;
  for (Eigen::Index k = 1; k + 1 < test.t.size(); ++k)
    for (int j = 0; j < m.n_active; ++j)
      if (test.q(k - 1, j) == test.q(k, j) && test.q(k + 1, j) == test.q(k, j)) {
        test.tau(k, j) += 0.7 * n.coulomb[static_cast<size_t>(j)] * std::sin(3.0 * test.t[k] + j);
        ++resting;
      }
  ASSERT_GT(resting, 0) << "the cycle has no dwell";
  const Validation v = validate(m, r, test);
  const Validation clean = validate(m, r, simulate_recording(m, X, cycle(m, 200), n));
  for (int j = 0; j < m.n_active; ++j) {
    const auto jj = static_cast<size_t>(j);
    EXPECT_GT(v.errors.rest.samples[jj], 0) << j;
    EXPECT_GT(v.errors.rest_fraction[jj], 0.05) << j;
    EXPECT_EQ(v.errors.rest.samples[jj] + v.errors.moving.samples[jj], v.errors.all.samples[jj]);
    // the rest errors carry the stiction (up to 0.7 FC, RMS 0.49 FC), the moving ones the model's
    // accuracy: as without stiction, apart from the filter's spread of the steps at starts and
    // stops beyond the cutoff period the mask leaves out (measured: at most 1.15 times)
    EXPECT_GT(v.errors.rest.rms[jj], 0.3 * n.coulomb[jj]) << j;
    EXPECT_LT(v.errors.moving.rms[jj], 1.3 * clean.errors.moving.rms[jj]) << j;
    EXPECT_LT(v.errors.moving.rms_relative[jj], 0.03) << j;
    EXPECT_EQ(v.data.rest_speed[jj], 0.0);  // exact positions
  }
}

// Issue 21 (5): the quality gate: a short recording (condition number above 1e6), a mass of the
// consistent estimate at its bound, and a validation error above 20 % are problems, each named; a
// good identification has none. Correlated parameters are named together, the essential ones
// found, and --essential re-estimates only those.
TEST(Identify, TheQualityGateNamesWhatIsPoor) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const Recording rec = simulate_recording(m, X, excitation(m, 200, 20), realistic_noise(m, 6));
  const IdentificationResult good = identify(m, base, rec, {});
  const Validation v = validate(m, good, simulate_recording(m, X, cycle(m, 200), realistic_noise(m, 7)));
  EXPECT_TRUE(quality_problems(m, good, &v, {}).empty()) << ::testing::PrintToString(quality_problems(m, good, &v, {}));
  // a validation on another robot's torques (the torques doubled): the error is named per joint
  Validation bad = v;
  for (double& e : bad.errors.moving.rms_relative) e = 0.4;
  const std::vector<std::string> pv = quality_problems(m, good, &bad, {});
  ASSERT_EQ(pv.size(), 4u);
  EXPECT_NE(pv[0].find("the validation error of q1 on its moving samples is 40 %"), std::string::npos) << pv[0];
  // too short: condition number
  const IdentificationResult short_one = identify(m, base, first_samples(rec, 900), {});
  const std::vector<std::string> ps = quality_problems(m, short_one, nullptr, {});
  ASSERT_FALSE(ps.empty());
  EXPECT_NE(ps[0].find("the condition number"), std::string::npos) << ps[0];
  EXPECT_GT(short_one.condition, 1e6);
  // a mass at its bound
  Model bounded = m;
  for (Body& b : bounded.bodies)
    if (b.frame == 5) b.mass_bounds = std::array<double, 2>{7, 9};
  IdentificationOptions c;
  c.method = EstimationMethod::Consistent;
  const IdentificationResult at_bound = identify(bounded, base, rec, c);
  const std::vector<std::string> pb = quality_problems(bounded, at_bound, nullptr, {});
  ASSERT_EQ(pb.size(), 1u) << ::testing::PrintToString(pb);
  EXPECT_NE(pb[0].find("the mass of body 'flange' (frame 5) is at its bound 9 kg"), std::string::npos) << pb[0];
  // correlated groups and essential parameters
  for (const auto& g : good.correlated) EXPECT_GE(g.size(), 2u);
  int essential = 0;
  for (bool e : good.essential) essential += e;
  EXPECT_GT(essential, 0);
  EXPECT_LT(essential, good.parameters.size());
  IdentificationOptions e;
  e.essential = true;
  const IdentificationResult only = identify(m, base, rec, e);
  EXPECT_TRUE(only.essential_only);
  for (int k = 0; k < only.parameters.size(); ++k)
    if (!good.essential[static_cast<size_t>(k)]) {
      EXPECT_EQ(only.theta[k], good.parameters.file_values[static_cast<size_t>(k)]);
      EXPECT_TRUE(std::isnan(only.std_rel[k]));
    }
}
}  // namespace
}  // namespace loopdyn::test
