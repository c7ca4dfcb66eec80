#pragma once
/// \file octave_reader.hpp
/// A reader of emitted Octave/MATLAB function files, written independently of the emitter. It
/// accepts the form the emitter is meant to write: function [outs] = <id>_<function>(ins), each
/// output set to zeros(rows, cols), assignments to temporaries t = ...; and to elements X(i) or
/// X(i, j), + - * / and unary minus, and the functions sin, cos, sqrt, atan2, sign; then end.

#include <string>

#include "loopdyn/codegen/program.hpp"
#include "support/code_reader.hpp"

namespace loopdyn::test {

/// Reads the Octave text `text` that emit_octave wrote for `p` with options `o`: the function's
/// name and its input and output lists (p's arrays, in order), the zeros() of every output with
/// its size, indices within bounds, temporaries assigned once before use, every output element
/// assigned once. Every problem goes into `pr` with its line. The returned code can be run()
/// when `pr` stays empty.
Code read_octave(const std::string& text, const codegen::Program& p, const codegen::EmitOptions& o, Problems& pr);

}  // namespace loopdyn::test
