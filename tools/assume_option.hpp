#pragma once
/// \file assume_option.hpp
/// `loopdyn compare --assume FRAME:KIND` and `--variants`: command-line text to the library's
/// assumptions (assumptions/assumptions.hpp), with messages that name the options.

#include <string>
#include <vector>

#include "loopdyn/model/model.hpp"

namespace loopdyn::cli {

/// Adds a declaration "FRAME:KIND" (KIND symmetric, massless_rod, point_mass at the body's centre of
/// mass, or com_on_axis=x|y|z) to the model. Throws InputError naming --assume.
void add_assume_option(Model& m, const std::string& spec);
/// Every declaration of repeated --assume options, each a comma-separated list (empty entries skipped).
void add_assume_options(Model& m, const std::vector<std::string>& options);

/// Every declaration of repeated --assume `options` must change something: its kind must be named
/// in one of `variants` ("full" names none; an empty list: the study's default variants, which are
/// those declared, so the check passes). Throws InputError naming the declaration, the variants and
/// what to write instead, in `flag` ("--variant", "--variants"); before, `--variant full --assume
/// 3:symmetric` ignored the declaration.
void check_assumptions_used(const std::vector<std::string>& options, const std::vector<std::string>& variants,
                            const std::string& flag);

/// Checks that every kind named in the variants ("thin-plates+symmetric", ...) is declared by some
/// body; throws InputError saying how to declare it (in the file or with --assume). From the first
/// name that is no variant on, the check is left to the library (parse_variant).
void check_variants_declared(const Model& m, const std::vector<std::string>& variants);

}  // namespace loopdyn::cli
