#pragma once
/// Expressions as people read and write them: in the syntax of a description file (`pi/2 - phi78`,
/// `x/BC`, `sqrt(a^2 + b^2)`), with the angle identities applied that GiNaC leaves alone
/// (`sin(-x)` is `-sin(x)`, `cos(pi/2 + x)` is `-sin(x)`).

#include <string>

#include <ginac/ginac.h>

namespace loopdyn {

/// Applies, everywhere in `e`: sin, cos and tan of an argument r + k*pi/2 (k an integer) reduced to
/// sin, cos or tan of r (sin(r + pi/2) = cos(r), cos(r + pi) = -cos(r), tan(r + pi) = tan(r), ...), and
/// the parity of sin, cos and tan for an argument with a negative leading sign (sin(-x) = -sin(x),
/// cos(-x) = cos(x)). Exact identities: the value is unchanged.
GiNaC::ex simplify_angles(const GiNaC::ex& e);

/// `e` after simplify_angles, expanded (a sum of monomials: one form, so the same expression always
/// prints the same; file_syntax orders the terms and factors by their text).
GiNaC::ex readable(const GiNaC::ex& e);

/// `e` printed in the expression syntax of docs/format.md: pi (not Pi), rational multiples as pi/2 or
/// 3*pi/4, negative powers as division (x/BC), a power 1/2 as sqrt(...), " + " and " - " between
/// terms. The text reads back (description parser) to the same expression.
std::string file_syntax(const GiNaC::ex& e);

}  // namespace loopdyn
