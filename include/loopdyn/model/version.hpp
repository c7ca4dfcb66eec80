#pragma once
/// \file version.hpp
/// The library's version, from CMake's project() (e.g. "0.1.0").

namespace loopdyn {

const char* version();

}  // namespace loopdyn
