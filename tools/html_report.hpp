#pragma once
/// \file html_report.hpp
/// The HTML report of `loopdyn compare --report DIR`: index.html with the study's settings and
/// tables, and standalone hand-written SVG plots (torque traces and errors per joint, box plots of
/// the Monte Carlo sensitivity, cost versus accuracy) drawn with svg_plot.hpp. Standard library
/// and fmt only.

#include <string>
#include <vector>

#include "loopdyn/study/compare.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

/// Every file write_html_report writes has this on its first line (inside an XML/HTML comment);
/// a file without it is not overwritten unless forced.
inline constexpr const char* kReportMarker = kOwnedFileMarker;

/// Writes the report of `r` into the directory `dir` (created if missing):
///   torque_<joint>.svg        full model (thick black) and every other variant's fitted torques
///   torque_error_<joint>.svg  variant - full per joint
///   sensitivity.svg           box plots of each variant's Monte Carlo relative RMS error (%)
///   cost_accuracy.svg         feedforward ops (add + mul) against sensitivity median and model error
///   index.html                settings, tables and the plots (plain HTML, inline CSS, no scripts)
/// Joint names are reduced to [A-Za-z0-9_.-] in file names. Every target is checked before
/// anything is written: one that exists and whose first line lacks kReportMarker makes it throw
/// InputError (naming the file) unless `force`; a target that is a directory always does. Each
/// file is written to a temporary beside it and renamed into place. Returns the paths written,
/// the SVGs first and index.html last. Also throws InputError when the directory cannot be
/// created or a file cannot be written (the message says to choose a writable directory).
std::vector<std::string> write_html_report(const loopdyn::study::CompareResult& r, const std::string& dir, bool force);

}  // namespace loopdyn::cli
