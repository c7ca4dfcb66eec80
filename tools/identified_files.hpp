#pragma once
/// \file identified_files.hpp
/// What `loopdyn identify` writes: --out (the identified values for the PLC and for the other
/// commands) and --report (one self-contained HTML page with interactive charts, chart_page.hpp).
/// Never overwrites a file loopdyn did not write (owned_files.hpp).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "loopdyn/identification/identify.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::cli {

/// The description that carries the identified values (ID_identified.yaml) and what loopdyn codegen
/// makes of it: the model as read back (`written_as` names it in messages) and its base parameters
/// (of the robot without the description's payload; xb in codegen's order and values).
struct IdentifiedDescription {
  std::string text;
  Model model;
  BaseParameterSet base;
};

/// The description `file` with the identified values: bodies (consistent: the estimate's; ols, wls:
/// the description's standard parameters with each identified base parameter's own column moved
/// to give the identified value), rotor inertias, springs, and the viscous and Coulomb friction of
/// every active coordinate on its drive (a coordinate without a drive gets one with friction only).
/// Read back, every identified term must be a base parameter of it with the identified value;
/// throws NumericalError listing the terms that have no place (and InputError for the friction
/// offsets, which have none).
IdentifiedDescription identified_description_of(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const std::string& file,
                                                const std::string& written_as);

/// Into `dir`:
///   ID_identified.json   the JSON output of the command (`result`);
///   ID_xb.h, ID_xb.st    the base parameters xb of ID_identified.yaml (the robot alone), in the order
///                        of its generated feedforward (loopdyn codegen ID_identified.yaml --name ID):
///                        a C header and an IEC 61131-3 global constant in a CONFIGURATION;
///   ID_identified.yaml   (every method) identified_description_of.
/// Returns the paths written.
std::vector<std::string> write_identified_files(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const nlohmann::json& result,
                                                const std::string& file, const std::string& id, const std::string& dir,
                                                bool force);

}  // namespace loopdyn::cli
