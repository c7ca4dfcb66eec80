#include "loopdyn/model/parameters.hpp"

#include <fmt/format.h>

namespace loopdyn {

ParameterSet standard_parameters(const Model& model) {
  const auto& base = kStandardKinds;
  ParameterSet p;
  const size_t nb = model.bodies.size(), nd = model.drives.size();
  p.values.resize(standard_parameter_count(model));
  for (size_t b = 0; b < nb; ++b) {
    const Body& body = model.bodies[b];
    for (int k = 0; k < 10; ++k) {
      p.names.push_back(fmt::format("{}{}", base[k], body.frame));
      double v = body.standard[static_cast<size_t>(k)];
      if (model.payload && model.payload->frame == body.frame) v += model.payload->standard[static_cast<size_t>(k)];
      p.values[static_cast<Eigen::Index>(10 * b + k)] = v;
    }
  }
  for (size_t d = 0; d < nd; ++d) {
    const Drive& dr = model.drives[d];
    const auto i = static_cast<Eigen::Index>(10 * nb + 3 * d);
    p.names.push_back(fmt::format("IA{}", dr.coord + 1));
    p.names.push_back(fmt::format("FV{}", dr.coord + 1));
    p.names.push_back(fmt::format("FC{}", dr.coord + 1));
    p.values[i] = dr.has_rotor_inertia ? dr.gear_ratio * dr.gear_ratio * dr.rotor_inertia : 0.0;
    p.values[i + 1] = dr.viscous;
    p.values[i + 2] = dr.coulomb;
  }
  for (size_t k = 0; k < model.springs.size(); ++k) {
    const Spring& sp = model.springs[k];
    const Eigen::Index i = spring_parameter_offset(model, k);
    if (sp.law == Spring::Law::Linear) {
      p.names.push_back("K_" + sp.name);
      p.names.push_back("KL_" + sp.name);
      p.values[i] = sp.stiffness;
      p.values[i + 1] = sp.stiffness * sp.free_length;
    } else {
      p.names.push_back("F_" + sp.name);
      p.values[i] = sp.force;
    }
  }
  return p;
}

int spring_parameter_count(const Spring& spring) { return spring.law == Spring::Law::Linear ? 2 : 1; }

int spring_parameter_offset(const Model& model, size_t index) {
  int o = static_cast<int>(10 * model.bodies.size() + 3 * model.drives.size());
  for (size_t k = 0; k < index && k < model.springs.size(); ++k) o += spring_parameter_count(model.springs[k]);
  return o;
}

int standard_parameter_count(const Model& model) { return spring_parameter_offset(model, model.springs.size()); }

std::vector<int> preference_order(const Model& m) {
  static const int per_body[10] = {0, 1, 2, 4, 5, 6, 7, 3, 8, 9};
  std::vector<int> order;
  for (size_t b = 0; b < m.bodies.size(); ++b)
    for (int k : per_body) order.push_back(static_cast<int>(10 * b) + k);
  for (int k = static_cast<int>(10 * m.bodies.size()); k < standard_parameter_count(m); ++k) order.push_back(k);
  return order;
}

}  // namespace loopdyn
