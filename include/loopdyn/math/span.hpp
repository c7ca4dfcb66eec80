#pragma once
/// \file span.hpp
/// State vectors enter the library as std::span<const double> (a std::vector<double> or a
/// std::array converts by itself); an Eigen vector through as_span.

#include <span>

#include <Eigen/Dense>

namespace loopdyn {

/// The entries of an Eigen vector (contiguous) as a span; valid while `v` lives.
inline std::span<const double> as_span(const Eigen::VectorXd& v) { return {v.data(), static_cast<size_t>(v.size())}; }

}  // namespace loopdyn
