#pragma once
/// \file load_model.hpp
/// Reading a robot description file (YAML, format version 1; see docs/format.md) and building
/// its model: parse_description (description/parse.hpp) + build_model (build/build_model.hpp).

#include <cstddef>
#include <string>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// The largest description file loopdyn reads (64 MiB; robot descriptions are kilobytes).
inline constexpr std::size_t kMaxDescriptionBytes = 64u << 20;

/// Reads, parses and builds the model from a file. Throws InputError `FILE: error: ...` for a
/// missing file, a directory, a file larger than kMaxDescriptionBytes (read no further, so
/// /dev/zero stops at once; a pipe such as <(generator) is read like a file) and binary content
/// (a NUL byte).
Model load_model(const std::string& path);

/// Same, from text (tests, tools that generate descriptions). `file` is used in messages.
Model load_model_from_string(const std::string& text, const std::string& file = "<string>");

/// Reads a load file (description/parse.hpp, parse_payload: a description's `payload:` block on its
/// own) for `model`: its frame must exist, and it must be a physical body. Throws InputError naming
/// the file (and the place).
Payload load_payload(const Model& model, const std::string& path);

}  // namespace loopdyn
