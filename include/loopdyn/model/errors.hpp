#pragma once
/// \file errors.hpp
/// The kinds of failure loopdyn reports, and how it checks its own invariants.
///
/// `InputError`: the user's file or command line is wrong (exit code 2). The message is
/// complete and already carries its place, e.g. `robots/x.yaml:12:7: error: ...` or
/// `error: --q: expected 4 values, got 3`.
/// `NumericalError`: the input is well-formed but the computation cannot succeed here, e.g. a
/// loop that cannot close at the requested pose or a singular constraint Jacobian (exit 1).
/// `std::invalid_argument`: a library function was called with arguments that do not fit the
/// model (e.g. a state vector of the wrong size): a programming error of the caller; the message
/// names the function and the argument.
/// `std::logic_error` (from LOOPDYN_ASSERT): an internal invariant does not hold, a bug of loopdyn.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace loopdyn {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Results that are not finite although the pose is regular: the rates or accelerations given are
/// of a size that overflows double precision. An input error (exit code 2); the message names the
/// values, a caller that knows where they came from (a command-line option) says so.
struct OverflowError : InputError {
  using InputError::InputError;
};

/// A position in a description file, 1-based; line 0 means "no position known".
struct SourceLoc {
  int line = 0;
  int col = 0;
};

/// Formats `FILE:LINE:COL: error: MESSAGE` (or `FILE: error: MESSAGE` without a position). A
/// file name longer than kMaxPathChars (it cannot name a file) is shortened by excerpt().
std::string located_message(const std::string& file, SourceLoc loc, const std::string& message);

/// The longest path a message quotes in full (Linux's PATH_MAX: a longer one names no file).
inline constexpr std::size_t kMaxPathChars = 4096;

/// User text (a field, a name, an option value) as messages quote it: `text` itself when it has
/// at most `max_chars` characters, else its first `max_chars` characters (cut at a UTF-8
/// character boundary), "..." and how long it was: excerpt(a 40000-character header, 20) is
/// "t,q1,q2,c3,c4,c5,c6,... (40000 characters)". Characters are UTF-8 code points (bytes that do
/// not continue a multi-byte sequence), so the count is exact for UTF-8 text.
std::string excerpt(std::string_view text, std::size_t max_chars = 60);

/// Checks the size of a vector argument of a public function: throws std::invalid_argument
/// "FUNCTION: ARGUMENT has N entries, the model has M WHAT" (e.g. "closed_state: qd1 has 3
/// entries, the model has 4 active coordinates") unless size == expected, or size == 0 when
/// `may_be_empty` (an argument that is not given).
void check_size(const char* function, const char* argument, size_t size, size_t expected, const char* what,
                bool may_be_empty = false);

/// A count with its noun in the right number: counted(1, "loop") is "1 loop", counted(2, "loop") "2 loops",
/// counted(2, "body", "bodies") "2 bodies" (the plural given where it is not the noun + "s").
std::string counted(long long n, const std::string& one, const std::string& many = "");

/// Throws std::logic_error "internal error: FILE:LINE: MESSAGE (CONDITION)"; used by LOOPDYN_ASSERT.
[[noreturn]] void assertion_failed(const char* file, int line, const char* condition, const std::string& message);

}  // namespace loopdyn

/// An internal invariant: when `condition` is false, throws std::logic_error naming the place, the
/// condition and `message` (a std::string or literal). Always checked (also in release builds):
/// the cost is negligible where it is used, and a violated invariant must not go on silently.
#define LOOPDYN_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::loopdyn::assertion_failed(__FILE__, __LINE__, #condition, (message)))
