#pragma once
/// \file st_reader.hpp
/// A conformance checker and reader of emitted IEC 61131-3 (3rd edition) Structured Text, written
/// independently of the emitter from the standard's grammar (the facts used are listed, with
/// their places in the MatIEC compiler, in st_reader.cpp). It accepts the subset the emitter is
/// meant to write: TYPE blocks of named array types (emit_st_types), then one FUNCTION_BLOCK
/// FB_<ID>_<FUNCTION> with VAR_INPUT, VAR_OUTPUT and VAR_TEMP
/// sections, assignments, IF/ELSIF/ELSE, + - * /, comparisons, AND, and the standard functions
/// SIN, COS, SQRT, ATAN, ABS.

#include <string>

#include "loopdyn/codegen/program.hpp"
#include "support/code_reader.hpp"

namespace loopdyn::test {

/// Checks the ST text `text` that emit_st wrote for `p` with options `o` (LREAL, or REAL when
/// o.real32): lexical rules (identifiers, literals, comments), the block's name and interface
/// (names and bounds of p's arrays; interface arrays of named types declared before their use, a
/// one-element array a scalar), declarations, types, indices, the standard functions, and
/// that every temporary and output element is assigned exactly once on every path and read only
/// after. Every problem goes into `pr` with its line. The returned code can be run() when `pr`
/// stays empty.
Code check_st(const std::string& text, const codegen::Program& p, const codegen::EmitOptions& o, Problems& pr);

}  // namespace loopdyn::test
