#pragma once
/// \file html_report.hpp
/// The HTML report of `loopdyn compare --report`: one self-contained page, index.html, with the
/// study's settings and tables and interactive charts (chart_page.hpp: Chart.js inlined): torque
/// traces and errors per joint, the distribution of the Monte Carlo sensitivity, cost versus
/// accuracy. Curves of variants that coincide are drawn once, labelled "a = b".

#include <string>
#include <vector>

#include "loopdyn/study/compare.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

/// Every file write_html_report writes has this on its first line (inside an HTML comment); a
/// file without it is not overwritten unless forced.
inline constexpr const char* kReportMarker = kOwnedFileMarker;

/// Two curves of a chart are the same when they differ nowhere by more than this fraction of the
/// largest |value| of the chart's curves. Fits of one model agree to rounding (cond * eps: on the
/// KR 700 PA type 4e-11 N m of 26 000 N m, 1.5e-15), while the smallest difference a simplifying
/// assumption makes on the shipped robots is 2.6e-7 (thin plates, joint q1): 1e-9 lies between,
/// with more than two decades to either side, and far below what a chart can show.
inline constexpr double kIdenticalRelative = 1e-9;

/// kIdenticalRelative times the largest finite |value| of `curves` (0 when none).
double identical_curve_tolerance(const std::vector<std::vector<double>>& curves);

/// The curves grouped by equality (same length, non-finite at the same samples, elsewhere
/// |a - b| <= tolerance to the group's first curve), groups and members in the order of `curves`.
std::vector<std::vector<size_t>> identical_curves(const std::vector<std::vector<double>>& curves, double tolerance);

/// Writes the report of `r` into the directory `dir` (created if missing): index.html, with
/// Chart.js (chartjs_source()) and the charts' data (JSON) inside. A target that exists and whose
/// first line lacks kReportMarker makes it throw InputError (naming the file) unless `force`; one
/// that is a directory always does. The page is written to a temporary beside it and renamed into
/// place. Plots (*.svg) of an older loopdyn's report stay where they are (stale_report_plots).
/// Returns the paths written (index.html). Also throws InputError when Chart.js cannot be read,
/// the directory cannot be created or the file cannot be written (the message says what to do).
std::vector<std::string> write_html_report(const loopdyn::study::CompareResult& r, const std::string& dir, bool force);

}  // namespace loopdyn::cli
