#include "loopdyn/build/load_model.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "loopdyn/build/build_model.hpp"
#include "loopdyn/description/parse.hpp"

namespace loopdyn {

Model load_model_from_string(const std::string& text, const std::string& file) {
  return build_model(parse_description(text, file));
}

namespace {

/// The text of a YAML file of the kind `what` ("description", "load"), refused when it is a
/// directory, binary or larger than kMaxDescriptionBytes.
std::string yaml_file_text(const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st))
    throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  if (fs::is_directory(st))
    throw InputError(located_message(
        path, {}, fmt::format("this is a directory, not a {} file (a YAML file, docs/format.md)", what)));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  // read at most one byte more than the limit, in blocks, stopping at a NUL byte
  std::string text;
  char block[1 << 16];
  while (in && text.size() <= kMaxDescriptionBytes) {
    in.read(block, sizeof block);
    const auto got = static_cast<size_t>(in.gcount());
    if (const void* nul = std::memchr(block, '\0', got))
      throw InputError(
          located_message(path, {},
                          fmt::format("binary content (a NUL byte at byte {}): a {} file is YAML text (docs/format.md)",
                                      text.size() + static_cast<size_t>(static_cast<const char*>(nul) - block), what)));
    text.append(block, got);
  }
  if (in.bad()) throw InputError(located_message(path, {}, "cannot read the file (read error)"));
  if (text.size() > kMaxDescriptionBytes)
    throw InputError(located_message(path, {},
                                     fmt::format("the file is larger than {} MiB; a {} file is a few kilobytes "
                                                 "of YAML (docs/format.md)",
                                                 kMaxDescriptionBytes >> 20, what)));
  return text;
}

}  // namespace

Model load_model(const std::string& path) { return load_model_from_string(yaml_file_text(path, "description"), path); }

Payload load_payload(const Model& model, const std::string& path) {
  Payload p = parse_payload(yaml_file_text(path, "load"), path);
  if (p.frame < 1 || p.frame >= static_cast<int>(model.frames.size()))
    throw InputError(located_message(path, p.loc,
                                     fmt::format("payload.frame {} does not exist in '{}' (its frames are 1..{})",
                                                 p.frame, model.name, model.frames.size() - 1)));
  const double m = p.standard[9];
  Eigen::Matrix4d J;  // the pseudo-inertia [[tr(I)/2 E - I, h], [h^T, m]] must be positive semidefinite
  const auto& x = p.standard;
  const double tr = x[0] + x[3] + x[5];
  J << tr / 2 - x[0], -x[1], -x[2], x[6], -x[1], tr / 2 - x[3], -x[4], x[7], -x[2], -x[4], tr / 2 - x[5], x[8], x[6],
      x[7], x[8], m;
  const double ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J).eigenvalues()[0];
  if (!(m >= 0) || ev < -1e-9 * std::max(1.0, J.cwiseAbs().maxCoeff()))
    throw InputError(located_message(path, p.loc,
                                     "the load is no physical body (negative mass, or an inertia that no mass "
                                     "distribution has: check mass, com and inertia_com)"));
  return p;
}

}  // namespace loopdyn
