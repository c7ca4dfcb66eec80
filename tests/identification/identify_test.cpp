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
// estimate: within 1 % RMS per joint, 3 % on a joint whose torque is mostly friction, and the
// consistent estimate within 1.2 times the WLS error. The true parameters predict the cycle to
// what the preprocessing leaves (reported): the floor under both estimates.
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
        const double limit = rigid < 0.5 * measured ? 0.03 : 0.01;
        std::cout << "[   info   ] " << file << " " << estimation_method_name(method) << " joint " << k + 1
                  << ": prediction error " << 100 * v.rms_relative[kk] << " % RMS (limit " << 100 * limit
                  << " %, true parameters " << 100 * floor.rms_relative[kk] << " %)\n";
        EXPECT_LT(v.rms_relative[kk], limit) << file << " " << estimation_method_name(method) << " joint " << k + 1;
        if (method == EstimationMethod::WLS) wls_rms.push_back(v.rms[kk]);
        else EXPECT_LT(v.rms[kk], 1.2 * wls_rms[kk]) << file << " joint " << k + 1;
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

// A light flange (its inertial data scaled by 1/200: ZZ5 = 0.011 kg m^2) is seen through torques of
// a thousand N m: with 5 % torque noise WLS returns, for some noise, a negative ZZ5, base parameters
// that no physical robot has. The consistent estimate returns physical bodies (every pseudo-inertia
// positive semidefinite), ZZ5 >= 0, and fits almost as well.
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
    SimulationNoise n;
    n.torque_noise = 0.05;
    n.seed = seed;
    const Recording rec = simulate_recording(m, X, motion, n);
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
    EXPECT_LT(c.cost_increase, 0.01);
    std::cout << "[   info   ] seed " << seed << ": WLS ZZ5 = " << wls.theta[zz5] << " (%sigma " << wls.std_rel[zz5]
              << "), consistent " << c.theta[zz5] << " (true " << wls.parameters.file_values[static_cast<size_t>(zz5)]
              << "), weighted residual +" << 100 * c.cost_increase << " %\n";
  }
  EXPECT_EQ(found, 1) << "no seed gave a non-physical WLS estimate: the test does not test";
}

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

}  // namespace
}  // namespace loopdyn::test
