#include "parameter_set.hpp"

#include <algorithm>
#include <fstream>
#include <system_error>

#include <fmt/format.h>

#include "loopdyn/model/errors.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kTag = "Parameter set: ";
constexpr std::size_t kMaxRead = 16u << 20;

/// The first line of a file (at most 4096 characters).
std::string first_line(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string line;
  char c = 0;
  while (line.size() < 4096 && in.get(c) && c != '\n') line += c;
  return line;
}

/// "codegen" or "identify" from the marker line of a file loopdyn wrote ("" for another writer or
/// a file that is not loopdyn's).
std::string writer_of(const fs::path& p) {
  const std::string line = first_line(p);
  if (line.find(kOwnedFileMarker) == std::string::npos) return "";
  for (const char* w : {"codegen", "identify"})
    if (line.find(fmt::format("(loopdyn {})", w)) != std::string::npos) return w;
  return "";
}

std::string set_text(const std::optional<XbSet>& s) {
  return s ? s->summary() : std::string("no parameter set named: written by an older loopdyn");
}

/// "a, b, c" or "a, b, c and 4 more".
std::string some(const std::vector<fs::path>& files) {
  std::string s;
  const size_t shown = std::min<size_t>(files.size(), 4);
  for (size_t i = 0; i < shown; ++i) s += (i ? ", " : "") + files[i].string();
  if (files.size() > shown) s += fmt::format(" and {} more", files.size() - shown);
  return s;
}

}  // namespace

std::string XbSet::summary() const {
  return fmt::format("{}, {} base parameter{}", model, names.size(), names.size() == 1 ? "" : "s");
}

std::string parameter_set_line(const XbSet& set) {
  std::string list;
  for (const std::string& n : set.names) list += (list.empty() ? "" : ", ") + n;
  return fmt::format("{}{}; xb = [{}]", kTag, set.model, list);
}

std::optional<XbSet> read_parameter_set(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text(kMaxRead, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  const size_t at = text.find(kTag);
  if (at == std::string::npos) return std::nullopt;
  const size_t end = text.find('\n', at);
  const std::string line =
      text.substr(at + std::char_traits<char>::length(kTag),
                  (end == std::string::npos ? text.size() : end) - at - std::char_traits<char>::length(kTag));
  const size_t semi = line.find("; xb = [");
  const size_t close = line.find(']', semi == std::string::npos ? 0 : semi);
  if (semi == std::string::npos || close == std::string::npos) return std::nullopt;
  XbSet s;
  s.model = line.substr(0, semi);
  const std::string list = line.substr(semi + 8, close - semi - 8);
  size_t from = 0;
  while (!list.empty() && from <= list.size()) {
    const size_t comma = std::min(list.find(", ", from), list.size());
    s.names.push_back(list.substr(from, comma - from));
    from = comma + 2;
  }
  return s;
}

bool takes_parameter_set(const std::string& filename, const std::string& id) {
  if (filename == id + ".xml") return true;
  if (filename == id + "_xb.h" || filename == id + "_xb.st" || filename == id + "_types.st") return true;
  for (const char* fn :
       {"feedforward", "regressor", "mass", "coriolis", "gravity", "passive", "base_parameters", "payload_box"})
    for (const char* ext : {".h", ".c", ".st", ".m"})
      if (filename == fmt::format("{}_{}{}", id, fn, ext)) return true;
  return false;
}

std::vector<StaleFile> check_parameter_set(const std::string& command, const std::string& option,
                                           const std::string& dir, const std::string& id, const XbSet& set,
                                           const std::vector<std::string>& names) {
  const fs::path d(dir.empty() ? std::string(".") : dir);
  std::vector<StaleFile> stale;
  std::error_code ec;
  if (!fs::is_directory(d, ec)) return stale;
  // the files of the id that loopdyn's codegen or identify wrote, by name (a stable order)
  std::vector<fs::path> files;
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
    if (takes_parameter_set(it->path().filename().string(), id) && fs::is_regular_file(it->path(), ec))
      files.push_back(it->path());
  std::sort(files.begin(), files.end());
  std::vector<fs::path> other_code, identified;  // files that stop this run
  std::optional<XbSet> other_code_set, identified_set;
  for (const fs::path& f : files) {
    const std::string writer = writer_of(f);
    if (writer.empty()) continue;  // not loopdyn's (write_owned_files decides), or no xb file of codegen/identify
    // a C source names no set: it is its header's (it includes it, and both are written together)
    const fs::path named = f.extension() == ".c" ? fs::path(f).replace_extension(".h") : f;
    const std::optional<XbSet> found = read_parameter_set(named);
    if (found && *found == set) continue;  // the same set: consistent
    const bool rewritten = std::find(names.begin(), names.end(), f.filename().string()) != names.end();
    if (writer == command && (rewritten || command == "codegen")) {
      if (!rewritten) stale.push_back({f, found});  // codegen's own, not written again: removed afterwards
      continue;
    }
    if (writer == "identify") {
      identified.push_back(f);
      identified_set = found;
    } else {
      other_code.push_back(f);
      other_code_set = found;
    }
  }
  if (!other_code.empty())
    throw InputError(fmt::format(
        "error: {} {}: {} {} code generated for '{}' with another parameter set ({}) than {} writes ({}): its xb would "
        "not fit that code; choose another {} directory or --name, or generate the code of this set there first "
        "(loopdyn codegen ... --out {} --name {})",
        option, dir, some(other_code), other_code.size() == 1 ? "holds" : "hold", id, set_text(other_code_set), command,
        set.summary(), option, dir, id));
  if (!identified.empty()) {
    std::vector<fs::path> replaced;
    for (const fs::path& f : identified)
      if (std::find(names.begin(), names.end(), f.filename().string()) != names.end()) replaced.push_back(f);
    throw InputError(fmt::format(
        "error: {} {}: {} {} base parameters identified by loopdyn identify for '{}' with another parameter set ({}) "
        "than this codegen writes ({}): {}; choose another {} directory or --name, or remove {}",
        option, dir, some(identified), identified.size() == 1 ? "holds" : "hold", id, set_text(identified_set),
        set.summary(),
        replaced.empty() ? std::string("they do not fit the code this run writes")
                         : fmt::format("they do not fit the code this run writes, and {} would be replaced by the "
                                       "description's values",
                                       some(replaced)),
        option, identified.size() == 1 ? "it" : "them"));
  }
  return stale;
}

std::string remove_stale_files(const std::vector<StaleFile>& stale, const std::string& id,
                               std::vector<std::string>& removed) {
  if (stale.empty()) return "";
  std::vector<fs::path> gone;
  std::string sets;
  for (const StaleFile& f : stale) {
    std::error_code ec;
    if (!fs::remove(f.path, ec) || ec) continue;
    gone.push_back(f.path);
    removed.push_back(f.path.string());
    const std::string t = set_text(f.set);
    if (sets.find(t) == std::string::npos) sets += (sets.empty() ? "" : "; ") + t;
  }
  if (gone.empty()) return "";
  return fmt::format("removed {} stale file{} of an earlier codegen of '{}' with another parameter set ({}): {}",
                     gone.size(), gone.size() == 1 ? "" : "s", id, sets, some(gone));
}

}  // namespace loopdyn::cli
