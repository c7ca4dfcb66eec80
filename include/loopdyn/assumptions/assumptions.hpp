#pragma once
/// \file assumptions.hpp
/// Simplifying assumptions on bodies (seed 4.3) as linear parametrizations of the standard
/// parameters: X_body = A theta, so the regressor of the simplified model is Y A.
///
/// Per body, with c the centre of mass and J_C the inertia about it (tensor, body-frame axes):
///   thin plate (sides a, b in the plane normal to an axis, centre c): J_C = M diag-in-plate
///     (b^2/12, a^2/12, (a^2 + b^2)/12), one parameter M;
///   slender rod (ends p1, p2): c = (p1 + p2) / 2, J_C = M L^2 / 12 (E - u u^T), one parameter M;
///   point mass (at c): J_C = 0, one parameter M;
///   and then X = M (J_C/M + |c|^2 E - c c^T, c, 1) (Steiner), linear in M because c is given;
///   symmetric: XY = XZ = YZ = 0 (the frame axes are principal axes at the frame origin);
///   centre of mass on an axis: the two other first moments are zero;
///   massless rod: all ten parameters zero.
/// At most one of thin plate, slender rod, point mass, massless rod per body; symmetric and
/// centre of mass on an axis combine with each other.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// Every kind, in the order variants list them.
const std::vector<Assumption::Kind>& assumption_kinds();

/// The YAML key ("thin_plate", ...).
const char* assumption_key(Assumption::Kind k);
/// The variant that applies it ("thin-plates", "slender-rods", "point-masses", "symmetric",
/// "com-on-axis", "massless-rods").
const char* assumption_variant(Assumption::Kind k);

/// The kind a name means: its variant ("massless-rods") or its key ("massless_rod"), with '-' and
/// '_' alike (so "massless_rods" and "point-mass" work too); nullopt for anything else.
std::optional<Assumption::Kind> assumption_kind_named(const std::string& name);

/// Which assumption applies to which body (index into model.bodies).
struct ModelVariant {
  std::string name;                               ///< "full", "thin-plates+massless-rods", ...
  std::vector<std::vector<Assumption>> per_body;  ///< applied assumptions, one list per body
  std::string description;                        ///< e.g. "thin plate: bodies 6, 8"
};

/// "full", or variant names joined by '+'. Each kind applies to every body that declares it.
/// Throws InputError for an unknown name, a kind no body declares, or a conflict on one body.
ModelVariant parse_variant(const Model& m, const std::string& spec);

/// "full" and one variant per assumption kind declared in the model, in a fixed order.
std::vector<std::string> declared_variants(const Model& m);

/// X = A theta (p x k) for the whole model: the bodies' parametrizations, drives unchanged.
struct ParameterMap {
  Eigen::MatrixXd A;
  std::vector<std::string> names;  ///< of theta: "XX2" for a kept standard parameter, "M6" for a body's mass
  std::vector<int> preference;     ///< theta columns in Khalil's preference order (base choice)
  Eigen::VectorXd theta;           ///< the file's data projected onto the parametrization (least squares)
};
/// Throws InputError when an assumption is applied to the body that carries the payload (the
/// payload's parameters are not those of the assumed shape).
ParameterMap parameter_map(const Model& m, const ModelVariant& v);

/// Declares `a` on the body of `frame` (replacing a declaration of the same kind on that body), as
/// if it were written in the file's `assume:`. Throws InputError when no body sits on `frame`.
void add_assumption(Model& m, int frame, const Assumption& a);

}  // namespace loopdyn
