#pragma once
/// \file symbolic_geometry.hpp
/// The geometry of a model as GiNaC expressions in the symbols of its named constants, beside the
/// numeric `Model` (model.hpp), which needs no GiNaC. The symbolic base parameters
/// (regressor/symbolic_base.hpp) are written in these symbols.

#include <vector>

#include <ginac/ginac.h>

#include "loopdyn/model/model.hpp"

namespace loopdyn {

/// The seven modified-DH quantities of one frame as written (0 where not given).
struct FrameExpressions {
  GiNaC::ex offset = 0, beta = 0, b = 0, alpha = 0, a = 0, theta = 0, d = 0;
};

/// A named constant: its symbol and its expression in the symbols of earlier constants.
struct ConstantSymbol {
  GiNaC::symbol symbol;
  GiNaC::ex expr = 0;
};

struct SymbolicGeometry {
  std::vector<ConstantSymbol> constants;  ///< one per Model::constants, same order
  std::vector<FrameExpressions> frames;   ///< one per Model::frames (index = frame id)
};

/// The model's symbolic geometry. Throws std::invalid_argument when the model has none (a Model
/// not made by build_model).
const SymbolicGeometry& symbolic_geometry(const Model& model);

/// The constants' symbols with their values, {symbol == value, ...}, for evaluating expressions at
/// the model's geometry.
GiNaC::lst geometry_values(const Model& model);

}  // namespace loopdyn
