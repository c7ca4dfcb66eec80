#include "loopdyn/build/load_model.hpp"

#include <cstring>
#include <filesystem>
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
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st))
    throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  if (fs::is_directory(st))
    throw InputError(
        located_message(path, {}, "this is a directory, not a description file (a YAML file, docs/format.md)"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  // read at most one byte more than the limit, in blocks, stopping at a NUL byte
  std::string text;
  char block[1 << 16];
  while (in && text.size() <= kMaxDescriptionBytes) {
    in.read(block, sizeof block);
    const auto got = static_cast<size_t>(in.gcount());
    if (const void* nul = std::memchr(block, '\0', got))
      throw InputError(located_message(
          path, {},
          fmt::format("binary content (a NUL byte at byte {}): a description file is YAML text (docs/format.md)",
                      text.size() + static_cast<size_t>(static_cast<const char*>(nul) - block))));
    text.append(block, got);
  }
  if (in.bad()) throw InputError(located_message(path, {}, "cannot read the file (read error)"));
  if (text.size() > kMaxDescriptionBytes)
    throw InputError(
        located_message(path, {},
                        fmt::format("the file is larger than {} MiB; a description file is a few kilobytes "
                                    "of YAML (docs/format.md)",
                                    kMaxDescriptionBytes >> 20)));
  return load_model_from_string(text, path);
}

}  // namespace loopdyn
