#pragma once
/// \file load_model.hpp
/// Reading robot description files (YAML, format version 1; see docs/format.md).

#include <string>

#include "loopdyn/model/description.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Parses a description without semantic checks. `file` is used in messages.
/// Throws InputError("FILE:LINE:COL: error: ...") for malformed YAML, unknown keys, wrong types,
/// unresolved names, NaN/Inf.
Description parse_description(const std::string& text, const std::string& file);

/// Reads, parses and builds the model from a file.
Model load_model(const std::string& path, const BuildOptions& options = {});

/// Same, from text (tests, tools that generate descriptions).
Model load_model_from_string(const std::string& text, const std::string& file = "<string>",
                            const BuildOptions& options = {});

}  // namespace loopdyn
