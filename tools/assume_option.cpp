#include "assume_option.hpp"

#include "cli_common.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "loopdyn/assumptions/assumptions.hpp"

namespace loopdyn::cli {

using Kind = Assumption::Kind;

void add_assume_option(Model& m, const std::string& spec) {
  const auto colon = spec.find(':');
  const std::string usage = "use FRAME:symmetric, FRAME:massless_rod, FRAME:point_mass or FRAME:com_on_axis=x|y|z";
  if (colon == std::string::npos) throw InputError(fmt::format("error: --assume '{}': {}", spec, usage));
  int frame = -1;
  try {
    size_t used = 0;
    frame = std::stoi(spec.substr(0, colon), &used);
    if (used != colon) frame = -1;
  } catch (const std::exception&) {
    frame = -1;
  }
  const auto body = std::find_if(m.bodies.begin(), m.bodies.end(), [&](const Body& b) { return b.frame == frame; });
  if (body == m.bodies.end())
    throw InputError(
        fmt::format("error: --assume '{}': no body on frame '{}'; {}", spec, spec.substr(0, colon), usage));
  std::string kind = spec.substr(colon + 1);
  // the variant spelling works too: massless-rods, point-masses, com-on-axis=z
  const std::string name = kind.substr(0, kind.find('='));
  if (const auto k = assumption_kind_named(name)) kind = assumption_key(*k) + kind.substr(name.size());
  Assumption a;
  if (kind == "symmetric") {
    a.kind = Kind::Symmetric;
  } else if (kind == "massless_rod") {
    a.kind = Kind::MasslessRod;
  } else if (kind == "point_mass") {
    if (!(body->standard[9] > 0))
      throw InputError(fmt::format("error: --assume '{}': the body has no mass to place at its centre of mass", spec));
    a.kind = Kind::PointMass;
    a.p1 = {body->standard[6] / body->standard[9], body->standard[7] / body->standard[9],
            body->standard[8] / body->standard[9]};
  } else if (kind.rfind("com_on_axis=", 0) == 0 && kind.size() == 13 &&
             std::string("xyz").find(kind[12]) != std::string::npos) {
    a.kind = Kind::ComOnAxis;
    a.axis = static_cast<int>(std::string("xyz").find(kind[12]));
  } else {
    throw InputError(fmt::format("error: --assume '{}': '{}' is not an assumption that needs no data; {} (thin plates "
                                 "and slender rods need dimensions: declare them in the file)",
                                 spec, kind, usage));
  }
  add_assumption(m, frame, a);
}

void check_variants_declared(const Model& m, const std::vector<std::string>& variants) {
  for (const std::string& spec : variants) {
    if (spec == "full") continue;
    size_t start = 0;
    while (start <= spec.size()) {
      const size_t plus = std::min(spec.find('+', start), spec.size());
      const std::string part = spec.substr(start, plus - start);
      start = plus + 1;
      const std::optional<Kind> kind = assumption_kind_named(part);
      if (!kind) return;  // not a variant: parse_variant says so
      {
        const Kind k = *kind;
        const bool declared = std::any_of(m.bodies.begin(), m.bodies.end(), [&](const Body& b) {
          return std::any_of(b.assumptions.begin(), b.assumptions.end(),
                             [&](const Assumption& a) { return a.kind == k; });
        });
        if (!declared)
          throw InputError(
              fmt::format("error: variant '{}': no body declares '{}'; add 'assume: {{{}: ...}}' to a body "
                          "in the description, or --assume FRAME:{}",
                          spec, part, assumption_key(k), assumption_key(k)));
      }
    }
  }
}

void check_assumptions_used(const std::vector<std::string>& options, const std::vector<std::string>& variants,
                            const std::string& flag) {
  if (variants.empty()) return;
  std::vector<Kind> named;  // the kinds the variants apply
  for (const std::string& spec : variants) {
    size_t start = 0;
    while (start <= spec.size()) {
      const size_t plus = std::min(spec.find('+', start), spec.size());
      if (const auto k = assumption_kind_named(spec.substr(start, plus - start))) named.push_back(*k);
      start = plus + 1;
    }
  }
  std::string list;
  for (const std::string& v : variants) list += (list.empty() ? "'" : ", '") + v + "'";
  for (const std::string& o : options)
    for (const std::string& one : split_list(o)) {
      const auto colon = one.find(':');
      if (one.empty() || colon == std::string::npos) continue;  // add_assume_option refused it already
      const std::string kind = one.substr(colon + 1), name = kind.substr(0, kind.find('='));
      const std::optional<Kind> k = assumption_kind_named(name);
      if (!k || std::find(named.begin(), named.end(), *k) != named.end()) continue;
      throw InputError(fmt::format(
          "error: --assume '{}': the variant{} {} {} not apply '{}' assumptions, so the declaration would change "
          "nothing; name the kind in the variant (e.g. {} {}) or leave --assume '{}' out",
          one, variants.size() == 1 ? "" : "s", list, variants.size() == 1 ? "does" : "do", assumption_key(*k), flag,
          assumption_variant(*k), one));
    }
}

void add_assume_options(Model& m, const std::vector<std::string>& options) {
  for (const std::string& o : options)
    for (const std::string& one : split_list(o))
      if (!one.empty()) add_assume_option(m, one);
}

}  // namespace loopdyn::cli
