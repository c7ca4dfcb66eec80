#include "loopdyn/model/symbolic_geometry.hpp"

#include <stdexcept>

namespace loopdyn {

const SymbolicGeometry& symbolic_geometry(const Model& model) {
  if (!model.symbolic)
    throw std::invalid_argument("symbolic_geometry: the model has no symbolic geometry (build it with build_model)");
  return *model.symbolic;
}

GiNaC::lst geometry_values(const Model& model) {
  const SymbolicGeometry& g = symbolic_geometry(model);
  GiNaC::lst l;
  for (size_t i = 0; i < model.constants.size(); ++i) l.append(g.constants[i].symbol == model.constants[i].value);
  return l;
}

}  // namespace loopdyn
