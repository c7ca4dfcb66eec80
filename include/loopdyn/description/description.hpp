#pragma once
/// \file description.hpp
/// A parsed description file before semantic checks: what the user wrote, with positions.
/// `parse_description` (description/parse.hpp) produces it; `build_model` (build/build_model.hpp)
/// turns it into a `Model` (loops, reference, loop plans).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "loopdyn/model/model.hpp"
#include "loopdyn/model/symbolic_geometry.hpp"

namespace loopdyn {

struct Description {
  std::string file;
  std::string name;
  Vec3<double> gravity{0, 0, -9.81};
  std::vector<Constant> constants;
  std::vector<ConstantSymbol> constant_symbols;  ///< one per constant

  struct FrameSpec {
    Frame frame;                   ///< id, pred, type, active, var, parameters, closes (coord and poses unset)
    FrameExpressions expressions;  ///< the parameters as written
    SourceLoc pred_loc, closes_loc, active_loc, var_loc;
  };
  std::vector<FrameSpec> frames;  ///< in file order (ids 1..N)
  std::vector<Body> bodies;
  std::vector<SourceLoc> body_frame_locs;

  struct DriveSpec {
    std::string coord;
    Drive drive;                                           ///< coord, coupling and speed unset
    std::vector<std::pair<std::string, double>> coupling;  ///< coordinate names and ratios, as written
    std::vector<SourceLoc> coupling_locs;                  ///< of each coupling entry
  };
  std::vector<DriveSpec> drives;
  std::optional<Payload> payload;
  SourceLoc payload_frame_loc;

  struct SpringSpec {
    Spring spring;                           ///< length_ref unset
    SourceLoc from_frame_loc, to_frame_loc;  ///< of the two 'frame:' values
  };
  std::vector<SpringSpec> springs;

  struct Value {
    std::string name;
    double value = 0;
    SourceLoc loc;
  };
  bool has_reference = false;
  SourceLoc reference_loc;
  std::vector<double> reference_q;
  SourceLoc reference_q_loc;
  std::vector<Value> reference_passive;

  struct Limit {
    std::string name;
    double lo = 0, hi = 0;
    SourceLoc loc;
  };
  std::vector<Limit> limits;
};

}  // namespace loopdyn
