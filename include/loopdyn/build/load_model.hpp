#pragma once
/// \file load_model.hpp
/// Reading a robot description file (YAML, format version 1; see docs/format.md) and building
/// its model: parse_description (description/parse.hpp) + build_model (build/build_model.hpp).

#include <string>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Reads, parses and builds the model from a file.
Model load_model(const std::string& path);

/// Same, from text (tests, tools that generate descriptions). `file` is used in messages.
Model load_model_from_string(const std::string& text, const std::string& file = "<string>");

}  // namespace loopdyn
