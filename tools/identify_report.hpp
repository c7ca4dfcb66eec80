#pragma once
/// \file identify_report.hpp
/// The HTML report of `loopdyn identify --report`: one self-contained page, index.html, with the
/// parameters and their relative standard deviations (a table and a chart on a log scale, which
/// does not cap: 300 % and 30000 % stay apart), the torques per joint, the identified bodies of the
/// consistent estimate (mass, centre of mass, inertia per body beside the description's), and
/// charts per joint of the measured and predicted torques and the residuals, of the training
/// recording and, with --validate, of the validation recording. Chart.js and the data inlined
/// (chart_page.hpp).

#include <string>
#include <vector>

#include "loopdyn/identification/identify.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn::cli {

/// Writes index.html into `dir` (created if missing). Plots (*.svg) an older loopdyn wrote there
/// stay (stale_report_plots). Throws InputError when index.html is not loopdyn's (unless `force`)
/// or Chart.js cannot be read. Returns the paths written.
std::vector<std::string> write_identify_report(const Model& model, const IdentificationResult& r, const Validation* v,
                                               const std::string& dir, bool force);

}  // namespace loopdyn::cli
