#pragma once
/// \file spring_law.hpp
/// The force laws of the springs (model.hpp, `Spring`) as functions of the length l, per unit
/// parameter, so that the potential and its derivative are linear in the spring's standard
/// parameters (model/parameters.hpp):
///   linear, parameters (K, KL):  V = 1/2 K l^2 - KL l (+ 1/2 K l0^2),  dV/dl = K l - KL;
///   gas, parameter F0:           V = -F0 g(l),  dV/dl = -F0 f(l),
///     f(l) = (volume / u(l))^n,  u(l) = volume - area (reference_length - l) (the gas volume),
///     g(l) = integral_{reference_length}^{l} f = volume/area (r^(1-n) - 1)/(1-n), r = u/volume
///     (volume/area ln r for n = 1).
/// A gas spring needs u(l) > 0: a length that leaves no gas volume throws NumericalError.

#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// The gas volume u(l) = volume - area (reference_length - l) of a gas spring (m^3).
double gas_volume(const Spring& spring, double l);

/// f(l) = F(l) / F0 of a gas spring (dimensionless; 1 at reference_length). Throws NumericalError
/// naming the spring when u(l) <= 0.
double gas_force_shape(const Spring& spring, double l);

/// dV/dl per unit parameter (the spring's parameters in X order): linear {l, -1}, gas {-f(l)}.
std::vector<double> spring_force_coefficients(const Spring& spring, double l);

/// V per unit parameter: linear {l^2/2, -l}, gas {-g(l)} (the linear law's constant 1/2 K l0^2 left
/// out).
std::vector<double> spring_potential_coefficients(const Spring& spring, double l);

}  // namespace loopdyn
