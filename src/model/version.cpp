#include "loopdyn/model/version.hpp"

namespace loopdyn {

const char* version() { return LOOPDYN_VERSION_STRING; }

}  // namespace loopdyn
