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

/// When an identification is too poor to hand to a PLC (quality_problems): the bounds, documented
/// in docs/identification.md ("The quality gate").
struct QualityGate {
  /// the column-scaled condition number of the weighted regressor above which the motion does not
  /// separate the parameters (good excitations: 1e2 .. 1e4; a relative torque error e can then move a
  /// parameter by up to condition e relative to the largest)
  double max_condition = 1e6;
  /// the largest relative validation error (RMS over the moving samples, per joint) accepted
  double max_validation_error = 0.2;
};

struct IdentificationOptions {
  EstimationMethod method = EstimationMethod::WLS;
  FrictionTerms friction;
  PreprocessOptions preprocess;
  QualityGate quality;
  /// re-estimate only the essential parameters (IdentificationResult::essential), the others fixed at
  /// the description's values (WLS and OLS)
  bool essential = false;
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
  /// Per kept sample and joint: the direction of the joint's friction speed (+1, -1), 0 at rest
  /// (the position changes within rest_band, see the Coulomb columns: Coulomb friction at rest is
  /// anything within the static friction band and not predictable) or within a cutoff period
  /// of rest (the filtered torque there still carries the static friction of the rest next to it).
  Eigen::MatrixXd motion;
  /// Per joint: the speed (rad/s, m/s) below which the joint counts as at rest: rest_band over the
  /// time of the widest window that looks for a start (0 for exact positions: only a joint that
  /// does not move at all rests).
  std::vector<double> rest_speed;
  /// The torques of the known load (the payload the robot carried; identify.hpp, LoadedRecording),
  /// filtered like the torques, samples x n1; zero without a load.
  Eigen::MatrixXd load_tau;
};

/// A training recording and the load the robot carried while it was made: its 10 standard
/// parameters about the origin of its frame (Payload), known (weighed, from a drawing, or identified
/// with identify-payload). The identification moves the load's torques to the torque side, so that
/// the identified parameters describe the robot alone, the xb the generated feedforward takes with
/// its payload as an input (payload_included: false).
struct LoadedRecording {
  Recording recording;
  std::optional<Payload> load;  ///< none: the robot carried nothing
};

/// An error (prediction minus measurement) per joint over a set of samples.
struct ErrorStats {
  std::vector<double> rms;           ///< RMS of the error
  std::vector<double> rms_relative;  ///< rms / RMS of the measured torque (NaN: undefined, no samples or torque 0)
  std::vector<double> max;           ///< largest |error|
  std::vector<int> samples;          ///< how many
};

/// The same error over all samples, over the samples where the joint moves and where it rests
/// (Preprocessed::motion), and the fraction at rest per joint.
struct ErrorSplit {
  ErrorStats all, moving, rest;
  std::vector<double> rest_fraction;
};

/// The error statistics of predicted against measured torques (both samples x n1) split by
/// `motion` (samples x n1, 0 at rest).
ErrorSplit split_errors(const Eigen::MatrixXd& predicted, const Eigen::MatrixXd& measured,
                        const Eigen::MatrixXd& motion);

/// Preprocesses a recording for `p` (throws NumericalError naming the sample and time where a loop
/// cannot close or the pose is singular); with a known `load`, also its torques (load_tau).
Preprocessed preprocess(const Model& model, const IdentifiedParameters& p, const Recording& r,
                        const PreprocessOptions& o = {}, const Payload* load = nullptr);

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
  /// per training recording and joint, 1 / sigma (1 / (N m), 1 / N; 1 for OLS)
  std::vector<std::vector<double>> weights;
  std::vector<double> residual_rms;  ///< per joint, of tau - Phi theta on the preprocessed data (all recordings)
  std::vector<double> torque_rms;    ///< per joint, of the preprocessed torques
  ErrorSplit training;               ///< the residual on the training data, moving and resting samples apart
  int samples_used = 0;              ///< over all recordings
  PreprocessOptions preprocess;      ///< as used (validate preprocesses the same way)
  std::vector<Preprocessed> data;    ///< one per training recording
  /// Groups of parameters (indices into `parameters`) whose estimates are correlated above 0.99:
  /// the motion tells only their combination (e.g. MY2 = -1442 and MY6 = +1452 cancelling).
  std::vector<std::vector<int>> correlated;
  /// Per parameter: essential (Pham & Gautier 1991, as in FloBaRoID): removing it (fixing it at the
  /// description's value) changes the prediction by more than the noise; the others are not.
  std::vector<bool> essential;
  bool essential_only = false;         ///< the non-essential ones were fixed (IdentificationOptions::essential)
  std::vector<IdentifiedBody> bodies;  ///< consistent: every body's standard parameters
  std::vector<double> rotor_inertias;  ///< consistent: IAk per declared drive (drive order)
  std::vector<double> springs;         ///< consistent: the springs' standard parameters (X order: K, KL, F ...)
  double cost_increase = 0;            ///< consistent: weighted residual norm / the WLS one - 1
  std::string solver_status;           ///< consistent: the SDP solver's verdict in words
  double dsdp_difference = 0;          ///< consistent with cross_check_dsdp: max |x_SDPA - x_DSDP| (scaled)
  std::vector<std::string> notes;      ///< what was done beyond the estimate, e.g. a projection onto the bounds
  std::vector<std::string> warnings;   ///< with the preprocessing's (Preprocessed::warnings)
};

/// Identifies the parameters of the robot (model without its payload) from recordings, each with the
/// load it carried (LoadedRecording): the rows of all recordings stacked, each preprocessed on its
/// own (its own default cutoff unless one is given). Throws InputError for recordings that cannot
/// identify anything (too few samples: names how many are needed; a load on a frame without a body)
/// and NumericalError where the kinematics fails.
IdentificationResult identify(const Model& model, const BaseParameterSet& base,
                              const std::vector<LoadedRecording>& recordings, const IdentificationOptions& o = {});

/// One recording made with the description's payload (model.payload, when it has one) as its load.
IdentificationResult identify(const Model& model, const BaseParameterSet& base, const Recording& r,
                              const IdentificationOptions& o = {});

/// What makes an identification too poor to hand to a PLC, one sentence each with what to do
/// (empty: none): a rank-deficient regressor, a condition number above the gate's bound, a mass of
/// the consistent estimate at its bound, and with a validation a relative error on the moving
/// samples above the bound.
struct Validation;
std::vector<std::string> quality_problems(const Model& model, const IdentificationResult& id,
                                          const Validation* validation, const QualityGate& gate);

struct Validation {
  /// per joint: prediction error RMS, that / the measured RMS (NaN where the measured torque is 0:
  /// undefined), max |error|, over all samples, the moving ones and the resting ones
  ErrorSplit errors;
  std::vector<std::string> warnings;  ///< the preprocessing's (Preprocessed::warnings)
  Preprocessed data;
  Eigen::MatrixXd predicted;  ///< samples x n1
};

/// The prediction of the identified model on another recording, preprocessed like the training
/// data (filter order, decimation rule, loop solution) with the cutoff `cutoff_hz`; 0: the default
/// cutoff of this recording's positions (a validation motion, e.g. a palletizing cycle, has its own
/// bandwidth: the training's cutoff would distort it, and the distortion would count as error).
/// The recording was made with the description's payload as its load (model.payload).
Validation validate(const Model& model, const IdentificationResult& id, const Recording& r, double cutoff_hz = 0);

/// The recording made with its own load.
Validation validate(const Model& model, const IdentificationResult& id, const LoadedRecording& r, double cutoff_hz = 0);

}  // namespace loopdyn
