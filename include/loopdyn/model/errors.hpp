#pragma once
/// \file errors.hpp
/// The two kinds of failure loopdyn reports.
///
/// `InputError`: the user's file or command line is wrong (exit code 2). The message is
/// complete and already carries its place, e.g. `robots/x.yaml:12:7: error: ...` or
/// `error: --q: expected 4 values, got 3`.
/// `NumericalError`: the input is well-formed but the computation cannot succeed here, e.g. a
/// loop that cannot close at the requested pose or a singular constraint Jacobian (exit 1).

#include <stdexcept>
#include <string>

namespace loopdyn {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A position in a description file, 1-based; line 0 means "no position known".
struct SourceLoc {
  int line = 0;
  int col = 0;
};

/// Formats `FILE:LINE:COL: error: MESSAGE` (or `FILE: error: MESSAGE` without a position).
std::string located_message(const std::string& file, SourceLoc loc, const std::string& message);

}  // namespace loopdyn
