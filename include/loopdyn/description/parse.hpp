#pragma once
/// \file parse.hpp
/// Reading robot description files (YAML, format version 1; see docs/format.md) into a
/// `Description`, without semantic checks (build/build_model.hpp does those).

#include <string>

#include "loopdyn/description/description.hpp"

namespace loopdyn {

/// Parses a description without semantic checks. `file` is used in messages.
/// Throws InputError("FILE:LINE:COL: error: ...") for malformed YAML, unknown keys, wrong types,
/// unresolved names, NaN/Inf.
Description parse_description(const std::string& text, const std::string& file);

/// Parses a load file: a YAML mapping `payload: {frame, mass, com, inertia_com | inertia_origin |
/// standard, name}` (or those keys at the top level), the rules of a description's payload
/// (docs/format.md#payload); numbers may be expressions (pi, sqrt, ...), not a description's constants.
/// Throws InputError("FILE:LINE:COL: error: ...").
Payload parse_payload(const std::string& text, const std::string& file);

}  // namespace loopdyn
