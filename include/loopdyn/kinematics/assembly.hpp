#pragma once
/// \file assembly.hpp
/// Solving the loop closures for the passive coordinates (implicit form, "IC").
///
/// Damped Newton with a backtracking line search on ||h||, started from the reference or from
/// the previous solution. Along a path (`assemble`), the active coordinates move in small
/// steps so that every loop stays on the assembly mode selected by the reference; a change of
/// sign of det(J2) between steps means the path crossed a singular pose, where the other
/// assembly mode branches off, and is reported instead of silently switching branch.

#include <span>
#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

struct NewtonReport {
  int iterations = 0;
  double residual = 0;  ///< max |h| at the solution
};

/// One Newton solve for q2 at the active values q1 (n1 entries), starting from `q_start` (all n
/// coordinates; its active part is replaced by q1). Throws NumericalError naming the loop when it
/// cannot close. `report`, when not null, receives the iterations and the residual.
std::vector<double> newton_passive(const Model& model, std::span<const double> q1, std::span<const double> q_start,
                                   NewtonReport* report = nullptr);

/// Continuation from a closed configuration `q_from` (all n coordinates; empty: the reference) to
/// q1 (n1 entries) in steps of at most `max_step` (rad or m) per coordinate; throws
/// NumericalError at a branch change.
std::vector<double> assemble(const Model& model, std::span<const double> q1, std::span<const double> q_from = {},
                             double max_step = 0.05, NewtonReport* report = nullptr);

/// Sign of det(J2) at a configuration: 0 when J2 is not square or singular within rounding
/// (|det| <= 1e-12 times the product of its column norms).
int passive_jacobian_sign(const Model& model, std::span<const double> q);

}  // namespace loopdyn
