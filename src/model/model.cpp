#include "loopdyn/model/model.hpp"

namespace loopdyn {

int Model::coord_index(const std::string& nm) const {
  for (size_t i = 0; i < coord_name.size(); ++i)
    if (coord_name[i] == nm) return static_cast<int>(i);
  return -1;
}

}  // namespace loopdyn
