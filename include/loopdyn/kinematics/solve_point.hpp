#pragma once
/// \file solve_point.hpp
/// The closed-chain kinematics at one point by a chosen method: the passive coordinates, and their
/// rates and accelerations, from the active ones.
///   TE: trigonometric elimination (explicit form; rates by exact jets of it);
///   DE: direct elimination (the explicit form's angles by atan2, unwrapped towards a hint);
///   IC: implicit constraints: Newton continuation from `previous` (or the reference), rates by
///       qd2 = B qd1 and qdd2 = B qdd1 + Bdot qd1 with B = -J2^-1 J1.

#include <span>
#include <string>
#include <vector>

#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn {

enum class KinematicsMethod { IC, TE, DE };

/// "ic", "te", "de".
const char* method_name(KinematicsMethod m);

/// TE when every loop has an explicit form under `options`, else IC.
KinematicsMethod default_method(const Model& model, const ExplicitOptions& options = {});

/// The solution at one point: all coordinates.
struct PointSolution {
  std::vector<double> q;              ///< all n coordinates
  std::vector<double> qd, qdd;        ///< all n coordinates, or empty when qd1 (qdd1) was not given
  double residual = 0;                ///< max |h| of the loop-closure equations at q (0 without loops)
  double singularity = 1;             ///< s(q) = sigma_min / sigma_max of J2 (implicit_constraints.hpp)
  std::vector<std::string> warnings;  ///< near a singular pose (s < kSingularWarning)
};

/// Solves the loops at q1 (n1 entries) by `method`; qd1 and qdd1 (n1 entries each) may be empty
/// (then no rates, no accelerations; qdd1 needs qd1). `previous` (all n coordinates, or empty: the
/// reference) is where IC continues from and the hint of DE. Throws NumericalError where a loop
/// cannot close, at a singular pose (s(q) < kSingularError, for every method alike), or when the
/// result is not finite; warns when s(q) < kSingularWarning; InputError when TE/DE is asked for a
/// model without an explicit form.
PointSolution solve_point(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                          std::span<const double> qdd1, KinematicsMethod method, const ExplicitOptions& options = {},
                          std::span<const double> previous = {});

}  // namespace loopdyn
