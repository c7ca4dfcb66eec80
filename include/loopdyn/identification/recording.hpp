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
/// RecordingOptions for the policy) and there are at least 2 of them.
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

/// Writes `r` in the format parse_recording_csv reads: a comment line `# loopdyn recording:
/// <robot name>`, a comment line on the units, the header, then one line per sample, comma
/// delimited, every number with 17 significant digits (reading it back gives the same doubles).
/// Columns: t, the positions, with `with_rates` qd_<var> where r.has_qd and qdd_<var> where
/// r.has_qdd, then tau_<var>. Throws std::invalid_argument when r's sizes do not fit the model or
/// it holds a value that is not finite.
void write_recording_csv(const Model& model, const Recording& r, std::ostream& out, bool with_rates);

}  // namespace loopdyn
