#include "loopdyn/model/errors.hpp"

#include <fmt/format.h>

namespace loopdyn {

std::string located_message(const std::string& file, SourceLoc loc, const std::string& message) {
  if (loc.line > 0) return fmt::format("{}:{}:{}: error: {}", file, loc.line, loc.col, message);
  return fmt::format("{}: error: {}", file, message);
}

}  // namespace loopdyn
