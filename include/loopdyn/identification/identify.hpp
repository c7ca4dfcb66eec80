#pragma once
/// \file identify.hpp
/// Identification of the dynamic parameters from a recording (Gautier 1990; Swevers, Ganseman et
/// al. 1997; Khalil & Dombre 2002, ch. 12; for the physically consistent estimate Sousa &
/// Cortesao 2014 and Wensing, Kim & Slotine 2017).
///
/// Preprocessing (the same for identification and validation):
///   1. the positions are low-pass filtered, zero phase (Butterworth, forward-backward), and
///      differentiated (central differences) for the velocities and accelerations; given
///      velocities / accelerations are filtered the same way instead;
///   2. the same filter is applied to the torques;
///   3. both are decimated to about ten samples per cutoff period, the filter's transients at the
///      ends trimmed;
///   4. the loops are solved at every kept sample (the explicit form where it exists, else Newton
///      continuation from the previous sample) and the identification regressor Phi
///      (parametrization.hpp) is stacked;
///   5. parallel filtering: the same low-pass (designed for the decimated rate) is applied,
///      forward-backward, to the torques and to every column of the stacked regressor, and the
///      ends trimmed again.
/// Estimators:
///   OLS: theta = argmin ||Phi theta - tau||;
///   WLS: each joint's rows weighted by 1 / sigma_j, sigma_j^2 = ||rho_j||^2 / (r_j - b_j) from the
///        OLS residual rho_j of joint j (r_j rows, b_j the parameters that act on it) (Gautier);
///   consistent: the standard parameters of every body (10 each, about the frame origin; also the
///        parallelogram rods that the torques see only through the base parameters), the rotor
///        inertias of declared drives, the springs' parameters and the friction terms, minimising the
///        WLS objective subject to each body's pseudo-inertia J = [[tr(I)/2 E - I, h], [h^T, m]] >= 0,
///        rotor inertias, spring parameters (K, K l0, F0), viscous and Coulomb coefficients >= 0 and
///        the bounds of the description (`bounds:` of a
///        body: mass range, centre of mass in a box), a semidefinite program on the QR-compressed
///        regressor (sdp.hpp); the base parameters follow from the standard ones (regrouping).
/// Relative standard deviations (Khalil & Dombre 12.5): with the weighted regressor Phi_w and
/// residual rho_w, sigma_rho^2 = kappa ||rho_w||^2 / (r - kappa b), C = sigma_rho^2 (Phi_w^T Phi_w)^-1,
/// %sigma_k = 100 sqrt(C_kk) / |theta_k|, where kappa = decimated rate / (2 B) >= 1 (B the noise
/// bandwidth of the filter) accounts for the correlation of the filtered noise between decimated
/// rows (without it %sigma comes out 2-3 times too small: tests/identification).

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/identification/parametrization.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/kinematics/solve_point.hpp"

namespace loopdyn {

enum class EstimationMethod { OLS, WLS, Consistent };

/// "ols", "wls", "consistent".
const char* estimation_method_name(EstimationMethod m);

struct PreprocessOptions {
  double cutoff_hz = 0;  ///< low-pass cutoff; 0: default_cutoff of the positions (reported)
  int order = 4;         ///< Butterworth order (forward-backward: twice that)
  int decimation = 0;    ///< keep every k-th sample; 0: about ten samples per cutoff period
  ExplicitOptions explicit_options;
  bool standard_form = false;  ///< also the regressor in the standard parameters (the consistent estimate)
};

struct IdentificationOptions {
  EstimationMethod method = EstimationMethod::WLS;
  FrictionTerms friction;
  PreprocessOptions preprocess;
  /// consistent: a small pull of the standard parameters towards the description's values that
  /// makes the physical solution unique where the data cannot (parameters the torques see only
  /// regrouped, or not at all): a deviation of 100 % of every parameter costs this fraction of the
  /// squared weighted torques (identify.cpp); 0 for none (the SDP may then have no bounded solution).
  double regularization = 1e-6;
  bool cross_check_dsdp = false;  ///< consistent: also solve with DSDP and report the difference
};

/// The preprocessed data of one recording: kept samples, their torques and the regressor.
struct Preprocessed {
  double cutoff_hz = 0, sample_hz = 0, decimated_hz = 0;
  double position_cutoff_hz = 0;  ///< of the positions' filter (twice the cutoff, below 0.45 sample_hz)
  double antialias_hz = 0;        ///< of the torques' anti-aliasing filter (0: none, no decimation)
  double noise_bandwidth_hz = 0;  ///< of the torques' filter chain: int |H_aa|^4 |H|^4 df
  int decimation = 1;
  int derivative_spacing = 1;  ///< samples between the points of the derivative stencils
  Eigen::VectorXd t;           ///< times of the kept samples
  Eigen::MatrixXd tau;         ///< filtered torques, samples x n1
  Eigen::MatrixXd Phi;         ///< filtered regressor, (samples n1) x theta, sample-major rows
  /// With PreprocessOptions::standard_form: the same rows in the standard form (10 per body, IAk
  /// per declared drive, then the friction terms), filtered the same way.
  Eigen::MatrixXd Phi_standard;
  /// Per active coordinate (with Coulomb friction): the change of the raw position within +-2
  /// samples (or the recorded velocity) below which the joint counts as at rest (its Coulomb
  /// column 0 there).
  std::vector<double> rest_band;
  std::vector<std::string> notes;
  std::vector<std::string> warnings;  ///< e.g. recorded rates that do not match the positions
};

/// Preprocesses a recording for `p` (throws NumericalError naming the sample and time where a loop
/// cannot close or the pose is singular).
Preprocessed preprocess(const Model& model, const IdentifiedParameters& p, const Recording& r,
                        const PreprocessOptions& o = {});

struct IdentifiedBody {
  int frame = 0;
  std::string name;
  std::array<double, 10> standard{};  ///< XX XY XZ YY YZ ZZ MX MY MZ M about the frame origin
  double min_eigenvalue = 0;          ///< of its pseudo-inertia (>= 0 up to the solver's tolerance)
};

struct IdentificationResult {
  EstimationMethod method = EstimationMethod::WLS;
  IdentifiedParameters parameters;
  Eigen::VectorXd theta;    ///< the identified parameters (names in `parameters`)
  Eigen::VectorXd std_rel;  ///< relative standard deviation, % (inf where theta is 0)
  double condition = 0;     ///< of the column-scaled weighted regressor
  /// decimated rate / (2 x the filter's noise bandwidth), at least 1: how many decimated rows one
  /// independent noise sample spans; the covariance (std_rel) is multiplied by it
  double correlation_factor = 1;
  std::vector<double> weights;       ///< per joint, 1 / sigma_j (1 for OLS)
  std::vector<double> residual_rms;  ///< per joint, of tau - Phi theta on the preprocessed data
  std::vector<double> torque_rms;    ///< per joint, of the preprocessed torques
  int samples_used = 0;
  PreprocessOptions preprocess;  ///< as used (validate preprocesses the same way)
  Preprocessed data;
  std::vector<IdentifiedBody> bodies;  ///< consistent: every body's standard parameters
  std::vector<double> rotor_inertias;  ///< consistent: IAk per declared drive (drive order)
  std::vector<double> springs;         ///< consistent: the springs' standard parameters (X order: K, KL, F ...)
  double cost_increase = 0;            ///< consistent: weighted residual norm / the WLS one - 1
  std::string solver_status;           ///< consistent: the SDP solver's verdict in words
  double dsdp_difference = 0;          ///< consistent with cross_check_dsdp: max |x_SDPA - x_DSDP| (scaled)
  std::vector<std::string> notes;      ///< what was done beyond the estimate, e.g. a projection onto the bounds
  std::vector<std::string> warnings;   ///< with the preprocessing's (Preprocessed::warnings)
};

/// Identifies the parameters from one recording. Throws InputError for a recording that cannot
/// identify anything (too few samples: names how many are needed) and NumericalError where the
/// kinematics fails.
IdentificationResult identify(const Model& model, const BaseParameterSet& base, const Recording& r,
                              const IdentificationOptions& o = {});

struct Validation {
  /// per joint: prediction error RMS, that / the measured RMS (NaN where the measured torque is 0:
  /// undefined), max |error|
  std::vector<double> rms, rms_relative, max;
  std::vector<std::string> warnings;  ///< the preprocessing's (Preprocessed::warnings)
  Preprocessed data;
  Eigen::MatrixXd predicted;  ///< samples x n1
};

/// The prediction of the identified model on another recording, preprocessed like the training
/// data (filter order, decimation rule, loop solution) with the cutoff `cutoff_hz`; 0: the default
/// cutoff of this recording's positions (a validation motion, e.g. a palletizing cycle, has its own
/// bandwidth: the training's cutoff would distort it, and the distortion would count as error).
Validation validate(const Model& model, const IdentificationResult& id, const Recording& r, double cutoff_hz = 0);

}  // namespace loopdyn
