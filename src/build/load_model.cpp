#include "loopdyn/build/load_model.hpp"

#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "loopdyn/build/build_model.hpp"
#include "loopdyn/description/parse.hpp"

namespace loopdyn {

Model load_model_from_string(const std::string& text, const std::string& file) {
  return build_model(parse_description(text, file));
}

Model load_model(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("error: cannot open '{}': no such file or not readable", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return load_model_from_string(ss.str(), path);
}

}  // namespace loopdyn
