#pragma once
/// \file compiled_timer.hpp
/// `loopdyn compare`'s timing of the generated feedforwards: each one emitted as C99, compiled with
/// the system's C compiler into a shared object in a temporary directory, loaded and called along
/// the palletizing cycle. The library itself never runs a compiler (study::CompareOptions::
/// time_feedforward is this hook); without a compiler, the library's interpreted timing is used.

#include <string>
#include <vector>

#include "loopdyn/study/compare.hpp"

namespace loopdyn::cli {

/// A study::FeedforwardTimer: `cc -std=c99 -O2 -shared -fPIC`, dlopen, best of 3; falls back to
/// study::time_interpreted (and says so in `how`) when no compiler or loader works.
double time_compiled(const codegen::Program& feedforward, const study::Trajectory& cycle,
                     const std::vector<double>& theta, std::string& how);

}  // namespace loopdyn::cli
