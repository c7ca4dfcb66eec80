#pragma once
/// \file identified_files.hpp
/// What `loopdyn identify` writes: --out (the identified values for the PLC and for the other
/// commands) and --report (one self-contained HTML page with interactive charts, chart_page.hpp).
/// Never overwrites a file loopdyn did not write (owned_files.hpp).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "loopdyn/identification/identify.hpp"

namespace loopdyn::cli {

/// Into `dir`:
///   ID_identified.json   the JSON output of the command (`result`);
///   ID_xb.h, ID_xb.st    the base parameters xb in the order of the generated feedforward
///                        (loopdyn codegen ... --name ID): a C header and an IEC 61131-3 constant
///                        (VAR_GLOBAL CONSTANT ID_XB : ARRAY[1..n] OF LREAL);
///   ID_identified.yaml   (consistent) the description `file` with the identified bodies and the
///                        identified friction as drives, a file `loopdyn check` accepts.
/// Returns the paths written.
std::vector<std::string> write_identified_files(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const nlohmann::json& result,
                                                const std::string& file, const std::string& id, const std::string& dir,
                                                bool force);

/// index.html: the parameters with their relative standard deviations, the torques per joint, and
/// charts of the measured and predicted torques per joint (training, and validation when given)
/// and of the residuals, Chart.js and the data inlined. Plots (*.svg) an older loopdyn wrote there
/// stay (stale_report_plots). Throws InputError when index.html is not loopdyn's (unless `force`)
/// or Chart.js cannot be read. Returns the paths written.
std::vector<std::string> write_identification_report(const Model& model, const IdentificationResult& r,
                                                     const Validation* validation, const std::string& dir, bool force);

}  // namespace loopdyn::cli
