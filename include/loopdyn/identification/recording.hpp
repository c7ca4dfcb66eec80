#pragma once
/// \file recording.hpp
/// Measured joint data for identification: reading a recording (CSV or MATLAB .mat) into the
/// model's active coordinates, checking it, making its sampling uniform, and writing it back as
/// CSV. The format and the sampling policy in full: docs/recording.md.
///
/// Columns (CSV) or variables (.mat), by name, in any order; `<var>` is an active coordinate's
/// name as written in the description (`var:`, Model::coord_name):
///   t            time (s), strictly increasing                                required
///   <var>        position (rad revolute, m prismatic)                         required, each active
///   tau_<var>    measured joint force (N m revolute, N prismatic)             required, each active
///   qd_<var>     velocity (rad/s, m/s)                                        optional
///   qdd_<var>    acceleration (rad/s^2, m/s^2)                                optional
/// or, from a drive log, the motor side of the same quantities (`<var>` names the drive by its own
/// coordinate; every active coordinate needs a drive, Model::drives, has_motor_side):
///   motor_<var>          motor angle theta (rad)                               instead of <var>
///   motor_tau_<var>      motor torque tau_m (N m)                              instead of tau_<var>
///   motor_current_<var>  motor current i (A; tau_m = Kt i, Drive::torque_constant) or motor_tau_<var>
///   motor_qd_<var>       motor velocity (rad/s)                                optional, all or none
///   motor_qdd_<var>      motor acceleration (rad/s^2)                          optional, all or none
/// converted to the joint side with G (motor_matrix, dynamics/drive_train.hpp) and the encoder
/// zeros (drive_zeros): q1 = G^-1 theta + zero, qd1 = G^-1 theta_dot, qdd1 = G^-1 theta_ddot,
/// tau1 = G^T tau_m. Each kind (positions, velocities, accelerations, forces) is given on one side:
/// a file that mixes joint and motor columns of a kind is refused, so is a motor column of a
/// coordinate without a drive or a current of a drive without a torque constant.
/// Anything else is ignored and listed (Recording::ignored_columns); columns named after a
/// passive coordinate (`<passive>`, `qd_`, `qdd_`, `tau_<passive>`) are ignored with a note, since
/// the passive coordinates follow from the active ones by the loop closure.
///
/// Every error is an InputError whose message names the place: `FILE:LINE:COL: error: ...` for a
/// CSV file (COL: the 1-based character column where the field starts; the message names the
/// column and the field number), `FILE: error: variable 'q2': ...` for a .mat file, `FILE: error:
/// ...` for what concerns the whole file.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// A recording of the active coordinates. `t` has one entry per sample; q, qd, qdd and tau have
/// one row per sample and one column per active coordinate, in the model's order (column i is
/// Model::coord_name[i]). As returned by read_recording the samples are uniform in time (see
/// RecordingOptions for the policy) and there are at least 2 of them. A recording of the motor side
/// holds its joint side (converted on reading; motor_side tells).
struct Recording {
  std::string file;                          ///< where it was read from (for messages)
  Eigen::VectorXd t;                         ///< time (s), strictly increasing
  Eigen::MatrixXd q;                         ///< positions (rad or m), samples x n_active
  Eigen::MatrixXd qd;                        ///< velocities, samples x n_active; zero columns where !has_qd
  Eigen::MatrixXd qdd;                       ///< accelerations, samples x n_active; zero columns where !has_qdd
  Eigen::MatrixXd tau;                       ///< measured joint forces (N m or N), samples x n_active
  std::vector<bool> has_qd;                  ///< per active coordinate: qd_<var> was in the file (else compute it)
  std::vector<bool> has_qdd;                 ///< per active coordinate: qdd_<var> was in the file (else compute it)
  std::vector<std::string> ignored_columns;  ///< the other columns (variables), in file order
  std::vector<std::string> notes;            ///< what the reader did or noticed, one sentence each
  /// What looks wrong but does not stop the reading, one sentence each: the file's comment
  /// `# loopdyn recording: NAME` names another robot than the model; a column (variable) that
  /// reads as the rate or force of a coordinate the model does not have (`tau_psi`), with the
  /// nearest active coordinate's column ("did you mean").
  std::vector<std::string> warnings;
  /// The file held motor-side columns (motor_<var>, motor_tau_<var>, ...): q, qd, qdd and tau are their
  /// joint side, converted by the drives' G (a note says which columns and G).
  bool motor_side = false;

  int samples() const { return static_cast<int>(t.size()); }
  /// The mean step (t_last - t_0) / (samples - 1) in s: the grid step of a resampled recording,
  /// the mean of steps that are uniform within RecordingOptions::uniform_tolerance otherwise; 0
  /// for fewer than 2 samples (never the case for a Recording from read_recording).
  double sample_period() const;
};

/// The largest recording read_recording and parse_recording_csv accept, in bytes (2 GiB): a CSV
/// file of that size, or the used variables of a .mat file as doubles (a compressed file expands).
/// A drive log of 10 minutes at 8 kHz (4.8 million samples) with 30 columns of 10 characters is
/// about 1.4 GB; the reader holds the text and the used columns in memory (docs/recording.md).
inline constexpr std::uint64_t kMaxRecordingBytes = std::uint64_t{1} << 31;

/// What the reader accepts. The sampling policy, on the steps dt_k = t_{k+1} - t_k and their
/// median h:
/// - every |dt_k - h| <= uniform_tolerance * h: the samples are kept as measured (uniform; a
///   note gives the jitter when it exceeds 1e-6 h);
/// - else, when every dt_k <= max_step * h: every column is resampled to the grid t_0 + k h
///   (k = 0 ... floor((t_last - t_0) / h)) by not-a-knot cubic spline interpolation, with a note.
///   Cubic rather than linear because the positions are differentiated twice afterwards:
///   linear interpolation errs by up to h^2/8 |qdd| between the samples, which a second
///   difference divides by h^2 again (an error of the order of qdd itself), a cubic spline by
///   O(h^4);
/// - else samples were lost: an error naming the two lines (elements) of the largest gap.
struct RecordingOptions {
  /// Refuse recordings with fewer samples (after resampling); 2 are always needed (a period).
  int min_samples = 0;
  /// Why min_samples are needed, for the message, e.g. "one per base parameter (22)".
  std::string min_samples_reason;
  /// Steps within this fraction of the median step count as uniform (default 1 %).
  double uniform_tolerance = 0.01;
  /// A step longer than this many median steps is a gap (lost samples) and refused.
  double max_step = 1.5;
  /// Require the tau_<var> columns (a measurement). false: a motion (t and positions, optionally
  /// qd_, qdd_), e.g. for `loopdyn simulate`; tau then holds the columns present, zero elsewhere.
  bool torques = true;
};

/// Reads a recording of the model's active coordinates from `path`, by its extension
/// (case-insensitive): `.csv` or `.txt` as CSV (parse_recording_csv), `.mat` as MATLAB (v4, v5
/// and v7.3 through libmatio: every used variable a real double vector, all of the same length,
/// row or column). Before anything is read, the path must name a regular file (not a directory,
/// a device or a FIFO) of at most kMaxRecordingBytes; a CSV file must be text (no NUL byte, not
/// UTF-16), a .mat file must not be text nor end inside a variable (v4, v5, v7). Throws InputError
/// when the file cannot be read, has another extension, or fails a check (the list in
/// docs/recording.md); std::invalid_argument for options out of range (min_samples < 0,
/// uniform_tolerance outside [0, 0.5), max_step <= 1 + uniform_tolerance).
Recording read_recording(const Model& model, const std::string& path, const RecordingOptions& o = {});

/// Parses the text of a CSV recording; `file` names it in messages and in Recording::file.
/// A header line of column names, then one line per sample. The delimiter is the one of `,`
/// `;` and tab that occurs in the header outside quotes (the most frequent if several do); `.` is
/// the decimal point; fields may be padded with spaces; any field may be "quoted" (RFC 4180: it
/// may hold the delimiter, "" is a quote; not across lines). Lines whose first non-blank character
/// is `#` are comments (also before the header), blank lines are ignored, CRLF line ends and a
/// UTF-8 byte-order mark are accepted; line ends of CR alone, NUL bytes (binary content, a .mat
/// file) and UTF-16 are refused with what was found. Fields of ignored columns are not
/// interpreted (they may hold text); every used field must be a finite number. A comment
/// `# loopdyn recording: NAME` of another robot than `model` is a warning (Recording::warnings).
Recording parse_recording_csv(const Model& model, const std::string& text, const std::string& file,
                              const RecordingOptions& o = {});

/// Which columns write_recording_csv writes.
struct RecordingColumns {
  /// The velocities and accelerations too: qd_<var> where Recording::has_qd, qdd_<var> where has_qdd
  /// (motor side: motor_qd_<var> when every has_qd, motor_qdd_<var> when every has_qdd).
  bool rates = false;
  /// The motor side of r (as a drive logs it) instead of the joint side: motor_<var> = theta = G (q1 -
  /// zero), motor_qd_<var> = G qd1, motor_qdd_<var> = G qdd1 and motor_tau_<var> = tau_m = G^-T tau1
  /// (motor_matrix, drive_zeros); needs a drive on every active coordinate (has_motor_side).
  bool motor_side = false;
};

/// Writes `r` in the format parse_recording_csv reads: a comment line `# loopdyn recording:
/// <robot name>`, a comment line on the units (on the motor side also one with G and the zeros),
/// the header, then one line per sample, comma delimited, every number with 17 significant digits
/// (reading it back gives the same doubles; on the motor side the conversion back to the joint
/// side rounds, to about 1e-16 relative). Joint-side columns: t, the positions, with `rates`
/// qd_<var> where r.has_qd and qdd_<var> where r.has_qdd, then tau_<var>; motor-side columns: see
/// RecordingColumns. Throws std::invalid_argument when r's sizes do not fit the model, it holds a
/// value that is not finite, or the motor side is asked for without a drive on every active
/// coordinate or with the rates of only some coordinates.
void write_recording_csv(const Model& model, const Recording& r, std::ostream& out, const RecordingColumns& columns);

/// write_recording_csv(model, r, out, {with_rates, false}): the joint side.
void write_recording_csv(const Model& model, const Recording& r, std::ostream& out, bool with_rates);

}  // namespace loopdyn
