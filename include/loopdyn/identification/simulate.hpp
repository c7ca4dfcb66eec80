#pragma once
/// \file simulate.hpp
/// A recording made by the model itself: the joint forces of the closed chain along a given motion
/// (inverse dynamics with the description's bodies, payload and drives, plus friction of the
/// coordinates), with the imperfections of a real recording: quantised positions, torque noise.
/// For trying the identification workflow before a robot is at hand, and for its tests.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/identification/recording.hpp"
#include "loopdyn/model/model.hpp"
#include "loopdyn/study/trajectories.hpp"

namespace loopdyn {

struct SimulationNoise {
  /// Torque noise: Gaussian, standard deviation this fraction of each joint's RMS torque (with
  /// motor_side: of each motor's).
  double torque_noise = 0;
  /// Position resolution (rad or m): the recorded positions are rounded to its multiples; 0: exact.
  /// With motor_side the resolution of the motor encoders instead (rad of the motor angle).
  double quantization = 0;
  /// Simulate what the drives measure (a recording to be written on the motor side): the motor
  /// angles theta = G (q1 - zero) (motor_matrix, drive_zeros) are rounded to multiples of
  /// `quantization` and the recorded positions are their joint side q1 = G^-1 theta + zero; the
  /// torque noise is added to the motor torques tau_m = G^-T tau1 (a fraction of each motor's RMS
  /// torque). The Recording keeps the joint side. Needs a drive on every active coordinate
  /// (has_motor_side), else std::invalid_argument.
  bool motor_side = false;
  std::uint64_t seed = 1;
  /// Friction added per active coordinate (to the drives' own): tau += FV qd + FC sign(qd) + FO, or,
  /// on a coordinate whose drive is coupled, along that drive's speed as the drive's own friction
  /// (friction_direction, parametrization.hpp). Empty: none; else n_active entries each.
  std::vector<double> viscous, coulomb, offset;
  /// Record the exact velocities and accelerations too (qd_, qdd_ columns); else positions only.
  bool with_rates = false;
};

/// The motion of a study trajectory as a recording (its first `samples` samples, all by default):
/// t, q, qd, qdd exact (has_qd, has_qdd set), torques zero; `file` is the trajectory's name.
Recording motion_recording(const study::Trajectory& tr, size_t samples = static_cast<size_t>(-1));

/// `r` with the velocities and accelerations it lacks, by sixth-order central differences of the
/// positions (second order at the three samples of each end; motions are smooth, a sine of 1 Hz at
/// 1 kHz comes out to 1e-15 relative; for measured, noisy positions the identification filters
/// first). Throws InputError naming the file when it has too few samples for that (3 for a first
/// derivative, 4 for a second).
Recording with_rates(const Recording& r);

/// Why positions quantised to `quantization` lose the motion: a resolution not below the range of
/// a coordinate that moves ("" when it is 0 or below every moving coordinate's range).
std::string quantization_problem(const Recording& motion, double quantization);

/// The same for the positions simulate_recording quantises: with `motor_side` (and a drive on every
/// active coordinate) the motor angles theta = G (q1 - zero) against a motor encoder's resolution,
/// named by the drive's coordinate; else quantization_problem(motion, quantization).
std::string quantization_problem(const Model& model, const Recording& motion, double quantization, bool motor_side);

/// The recording of `motion` (t, q, qd, qdd of the active coordinates; its torques are ignored)
/// on the model with standard parameters X (standard_parameters order). Throws NumericalError
/// naming the sample where a loop cannot close; InputError for negative or non-finite friction
/// (the description's rule for drives), a negative torque noise or resolution, or a resolution
/// that is not below the motion (quantization_problem; with motor_side of the motor angles). Quantised positions never
/// print as -0.
Recording simulate_recording(const Model& model, const Eigen::VectorXd& X, const Recording& motion,
                             const SimulationNoise& noise = {});

}  // namespace loopdyn
