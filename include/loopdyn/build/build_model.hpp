#pragma once
/// \file build_model.hpp
/// From a parsed description to a `Model`: semantic checks, loop detection, reference refinement,
/// mobility, loop classification and the explicit loop plans.

#include "loopdyn/description/description.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Semantic checks, loop detection, reference refinement, loop classification and the explicit
/// plans (a parallelogram gets both: its identities and the circle intersection).
/// Throws InputError (with FILE:LINE:COL) for inconsistent descriptions.
Model build_model(const Description& d);

}  // namespace loopdyn
