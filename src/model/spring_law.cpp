#include "loopdyn/model/spring_law.hpp"

#include <cmath>

#include <fmt/format.h>

namespace loopdyn {

double gas_volume(const Spring& s, double l) { return s.volume - s.area * (s.reference_length - l); }

namespace {

/// r = u(l) / volume > 0, or NumericalError.
double volume_ratio(const Spring& s, double l) {
  const double u = gas_volume(s, l);
  if (!(u > 0))
    throw NumericalError(fmt::format(
        "error: gas spring '{}' at length {:.6g} m: no gas volume is left (volume - area*(reference_length - l) = "
        "{:.6g} m^3 <= 0; it reaches 0 at l = {:.6g} m); the pose compresses the spring beyond its stroke",
        s.name, l, u, s.reference_length - s.volume / s.area));
  return u / s.volume;
}

}  // namespace

double gas_force_shape(const Spring& s, double l) { return std::pow(volume_ratio(s, l), -s.exponent); }

std::vector<double> spring_force_coefficients(const Spring& s, double l) {
  if (s.law == Spring::Law::Linear) return {l, -1.0};
  return {-gas_force_shape(s, l)};
}

std::vector<double> spring_potential_coefficients(const Spring& s, double l) {
  if (s.law == Spring::Law::Linear) return {0.5 * l * l, -l};
  const double lr = std::log(volume_ratio(s, l)), m = 1 - s.exponent;
  // (r^m - 1) / m = expm1(m ln r) / m, ln r in the limit m -> 0
  const double g = s.volume / s.area * (std::abs(m) < 1e-12 ? lr : std::expm1(m * lr) / m);
  return {-g};
}

}  // namespace loopdyn
