#pragma once
/// \file excitation.hpp
/// Excitation design: a periodic trajectory of the active coordinates that makes the identification
/// of theta (parametrization.hpp: the base parameters and the friction terms asked for) well posed.
/// Method, criterion, constraints and measured results: docs/excitation.md.
///
/// Trajectory: a finite Fourier series per active coordinate (Swevers et al. 1997;
/// study::FourierSeries), period T = duration = 1 / base frequency, H harmonics:
///   q_i(t) = q0_i + sum_l a_il / (w l) sin(w l t) - b_il / (w l) cos(w l t),  w = 2 pi / T.
/// Start and end at rest: qd_i(0) = sum_l a_il = 0 and qdd_i(0) = w sum_l l b_il = 0 (so also at
/// t = T, the series being periodic). These linear equality constraints are eliminated exactly:
/// a_i1 = -sum_{l>=2} a_il, b_i1 = -sum_{l>=2} l b_il; the free coefficients are a_il, b_il for
/// l = 2 ... H and q0_i (H >= 2).
///
/// Criterion, on Phi stacked at `criterion_samples` points t_j = j T / M of one period (rows
/// n1 M): D-optimality, maximise log det(Phi^T Phi / rows) (the information per row; theta in its
/// SI units: a fixed scaling of the parameters only adds a constant, so the design does not depend
/// on units), or minimise the condition number of Phi with its columns scaled to unit norm (as the
/// numeric base parameters scale them, base_parameters.hpp). Both figures are reported for both
/// designs.
///
/// Constraints: position limits of the file with a margin, |qd_i| <= velocity limit, |qdd_i| <=
/// acceleration limit at every time t of the period (so at every output sample, whatever the
/// sample rate): checked on an internal grid of excitation_grid(H) intervals per period, fixed by
/// the bandwidth and independent of the output rate, with the Taylor bound h^2 / 8 max|g''| of the
/// excursion between grid points added (h the grid step, max|g''| bounded by the harmonics'
/// amplitudes); they hold by construction (each candidate's coefficients of coordinate i are
/// scaled down by the largest factor <= 1 that satisfies its three bounds, and q0_i is placed in
/// the interval left for it). The optimiser's cost does not depend on the output sample rate, and
/// neither does the designed series: only the written samples do. The loops must close at every criterion sample and
/// keep the singularity measure above `singularity_threshold` there (a candidate that leaves the workspace is
/// infeasible, not an error); the result is checked again at every output sample.
///
/// Singularity measure: s(q) = sigma_min(J2) / sigma_max(J2), the passive constraint Jacobian
/// J2 = dh/dq2 (implicit_constraints.hpp; rows in m and rad, so the measure depends on the
/// robot's size: about 0.07-0.1 on the KR 700 PA type within its limits, 0.0085-0.066 on the
/// MPL800 type, 0.017 on the 0.8 x 0.3 parallelogram 10 deg from its collinear pose); 0 at a
/// singular pose, where qd2 = -J2^-1 J1 qd1 is undefined and an assembly mode branches off.
///
/// Optimiser: NLopt's SBPLX (Rowan's subplex, derivative-free, bound constraints on the free
/// coefficients), `starts` local runs from random starts, the best kept; infeasible candidates get
/// a value worse than any feasible one. Deterministic for a seed unless max_seconds stops it.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/codegen/program.hpp"
#include "loopdyn/identification/parametrization.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/model/model.hpp"
#include "loopdyn/study/trajectories.hpp"

namespace loopdyn {

/// The longest period designed (s): one hour (an excitation period is typically 10 to 60 s).
inline constexpr double kMaxExcitationPeriod = 3600;
/// The highest output sample rate (Hz): 1 MHz (drive controllers sample at 1 to 16 kHz).
inline constexpr double kMaxExcitationSampleRate = 1e6;
/// The most output samples per period (period times rate; the file has one more, the end at rest
/// repeating the start): 2 000 000, e.g. 2 s at 1 MHz or 2000 s at 1 kHz; each is checked (loops
/// closed, singular poses) and kept in memory.
inline constexpr long kMaxExcitationSamples = 2'000'000;
/// The most harmonics per coordinate: 100 (the free coefficients are 2 H - 1 per coordinate; 5 to 10
/// excite well).
inline constexpr int kMaxExcitationHarmonics = 100;

/// Intervals per period of the grid on which the bounds are checked: max(1024, 64 H), at least 64
/// points per period of the highest harmonic: the bound between grid points then widens an
/// extreme by at most (2 pi / 64)^2 / 8 = 1.2e-3 of the summed amplitudes of its harmonics.
long excitation_grid(int harmonics);

enum class ExcitationCriterion {
  DOptimal,  ///< maximise log det(Phi^T Phi / rows)
  Condition  ///< minimise cond(Phi, columns scaled to unit norm)
};

/// "d" or "condition".
const char* criterion_name(ExcitationCriterion c);

struct ExcitationOptions {
  double duration = 10;       ///< the period T = the trajectory's length (s); used when base_frequency is 0
  double base_frequency = 0;  ///< the fundamental frequency 1 / T (Hz); > 0: T = 1 / base_frequency
  int harmonics = 5;          ///< H >= 2 (two are needed for the start and end at rest)
  double sample_rate = 100;   ///< output samples t_k = k / rate, k = 0 ... T rate (an integer), Hz
  std::uint64_t seed = 1;     ///< the start coefficients (random_fourier_series)
  ExcitationCriterion criterion = ExcitationCriterion::DOptimal;
  double margin = 0.05;  ///< kept free at both ends of each position limit, fraction of its range, [0, 0.5)
  /// |qd_i| bound (rad/s or m/s): one value for all active coordinates or one per coordinate;
  /// empty: 1.5 (the comparison study's)
  std::vector<double> velocity_limit;
  /// |qdd_i| bound (rad/s^2 or m/s^2), likewise; empty: 6
  std::vector<double> acceleration_limit;
  FrictionTerms friction;                ///< the friction terms identified with the base parameters
  double singularity_threshold = 0.005;  ///< s(q) must stay above this along the trajectory, [0, 1)
  int criterion_samples = 200;           ///< M: points of the period at which Phi is stacked (>= 2)
  int starts = 4;                        ///< local runs from different random starts (>= 1); the best is kept
  int max_evaluations = 1500;            ///< of the criterion per local run (>= 1)
  double max_seconds = 0;  ///< time limit of the whole design; 0: none (a limit makes the result machine-dependent)
  /// The largest condition number of the scaled regressor accepted (>= 1): a design above it leaves
  /// some combination of the parameters practically unidentifiable (with 1 % torque noise and
  /// thousands of rows its relative standard deviation is hundreds of percent at 1e4 and beyond
  /// 1e4 % at 1e6), and design_excitation throws NumericalError naming that combination instead
  /// of returning it. The shipped robots' designs reach 3 to 2e4.
  double max_condition = 1e6;
  /// Called now and then during the design with the fraction done (0 to 1) and what is being done
  /// ("start 2 of 4", "checking the samples"); empty: nothing is reported.
  std::function<void(double, const std::string&)> progress;
};

/// The criterion's figures of one design.
struct ExcitationQuality {
  double condition = 0;    ///< cond(Phi_scaled) (infinity when Phi loses rank)
  double log_det = 0;      ///< log det(Phi^T Phi / rows), natural logarithm (-infinity when Phi loses rank)
  double singularity = 0;  ///< min s(q) over the criterion samples
};

/// The closest approach of the optimised trajectory to one active coordinate's limits, over its
/// output samples.
struct LimitApproach {
  double lower = 0, upper = 0;                           ///< the position limits of the file
  double margin = 0;                                     ///< the margin (rad or m) kept at both ends
  double q_min = 0, q_max = 0;                           ///< along the trajectory
  double velocity_limit = 0, velocity_peak = 0;          ///< max |qd|
  double acceleration_limit = 0, acceleration_peak = 0;  ///< max |qdd|
  double distance() const { return std::min(q_min - lower, upper - q_max); }  ///< to the nearer position limit
};

struct Excitation {
  study::FourierSeries series;           ///< the optimised coefficients (zero velocity, acceleration at t = 0, T)
  study::FourierSeries start;            ///< the unoptimised start
  study::Trajectory trajectory;          ///< series sampled at the sample rate: t, q, qd, qdd (active coordinates)
  IdentifiedParameters parameters;       ///< theta: the base parameters and friction terms of the criterion
  int criterion_samples = 0;             ///< M
  int rows = 0;                          ///< of the stacked Phi (n1 M)
  ExcitationQuality optimised, initial;  ///< the figures of the result and of the start
  std::vector<LimitApproach> limits;     ///< per active coordinate
  double singularity = 0;                ///< min s(q) over the output samples
  double singularity_time = 0;           ///< where (s)
  double singularity_reference = 0;      ///< s at the model's reference configuration
  double max_residual = 0;               ///< max |h| of the loop closure over the output samples
  KinematicsMethod method = KinematicsMethod::TE;  ///< how the loops were solved (TE, else IC continuation)
  std::string optimizer;                           ///< "NLopt SBPLX"
  std::string stop;                                ///< per local run: its evaluations and why it stopped
  int evaluations = 0;                             ///< criterion evaluations (infeasible ones included)
  int infeasible = 0;  ///< candidates where a loop did not close or came too near a singular pose
  double seconds = 0;  ///< the whole design
  /// The parameters of the weakest direction of the scaled regressor (the right singular vector of
  /// its smallest singular value), components of magnitude >= 0.2: "MY3 (0.71), MY2 (-0.71)".
  std::string weakest;
  std::vector<std::string> warnings;
};

/// Designs the excitation of `model` (every active coordinate needs limits). Throws InputError
/// for options out of range (naming the field; the period, sample rate, samples and harmonics
/// beyond the kMaxExcitation limits above) or a coordinate without limits; NumericalError
/// when no start trajectory keeps the loops closed and away from singular poses, or when the best
/// design's condition number exceeds max_condition (the message names the parameters of the
/// weakest direction).
Excitation design_excitation(const Model& model, const ExcitationOptions& options = {});

/// The figures of the criterion for a series (the same computation as the optimiser's): Phi of
/// `p` stacked at `criterion_samples` points of one period. Throws NumericalError where a loop
/// cannot close, InputError when `p` is empty.
ExcitationQuality excitation_quality(const Model& model, const IdentifiedParameters& p,
                                     const study::FourierSeries& series, int criterion_samples);

/// s(q) = sigma_min(J2) / sigma_max(J2) (kinematics/implicit_constraints.hpp).
using loopdyn::singularity_measure;

/// The trajectory function for the PLC: q(t), qd(t), qdd(t) of `series` (active coordinates of
/// `model`) as a straight-line program, function "excitation", input t[1] (s), outputs q, qd, qdd
/// (n1 each). It is study::fourier_series_at traced on codegen::Sym: sin and cos of w t once, the
/// harmonics by angle addition; 2 function calls, 4 (H - 1) + 6 n1 H multiplications. t outside
/// [0, T] wraps: the series is periodic, so the function continues it period after period (at
/// rest at every multiple of T); for long runs reset t by T after each period, since w t loses
/// digits as t grows (in REAL as much as in LREAL).
codegen::Program excitation_program(const Model& model, const study::FourierSeries& series);

}  // namespace loopdyn
