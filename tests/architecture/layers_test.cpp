// The library's layers: every `#include "loopdyn/<area>/..."` in include/ and src/ names an area at
// or below the including file's own area, in the order written once here (and drawn in README.md,
// "Architecture"). The numeric API's headers do not reach GiNaC.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

/// The areas, lowest first: an area may include itself and the areas before it.
const std::vector<std::string> kLayers = {"math",        "model",    "description",    "kinematics",
                                          "build",       "dynamics", "regressor",      "codegen",
                                          "assumptions", "study",    "identification", "export"};

/// Public headers that may include GiNaC (symbolic results, the parsed description); every other
/// public header, and everything it includes, must not.
const std::set<std::string> kSymbolicHeaders = {"model/symbolic_geometry.hpp", "model/expression_text.hpp",
                                                "description/description.hpp", "description/parse.hpp",
                                                "build/build_model.hpp",       "regressor/symbolic_base.hpp",
                                                "codegen/generate.hpp"};

const fs::path kRoot = LOOPDYN_SOURCE_DIR;

int rank_of(const std::string& area) {
  const auto it = std::find(kLayers.begin(), kLayers.end(), area);
  return it == kLayers.end() ? -1 : static_cast<int>(it - kLayers.begin());
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Include {
  std::string target;  // as written between the quotes or brackets
  bool angled = false;
  int line = 0;
};

std::vector<Include> includes_of(const fs::path& p) {
  static const std::regex re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Include> out;
  std::istringstream in(read(p));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (std::regex_search(line, m, re)) out.push_back({m[2].str(), m[1].str() == "<", n});
  }
  return out;
}

/// The library's files with their area: include/loopdyn/<area>/... and src/<area>/...
std::vector<std::pair<fs::path, std::string>> library_files() {
  std::vector<std::pair<fs::path, std::string>> files;
  for (const fs::path& base : {kRoot / "include" / "loopdyn", kRoot / "src"})
    for (const auto& e : fs::recursive_directory_iterator(base)) {
      if (!e.is_regular_file()) continue;
      const fs::path rel = fs::relative(e.path(), base);
      files.emplace_back(e.path(), rel.begin()->string());
    }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Layers, EveryLibraryFileLiesInAKnownArea) {
  const auto files = library_files();
  ASSERT_GT(files.size(), 40u);  // the scan found the tree
  for (const auto& [path, area] : files)
    EXPECT_GE(rank_of(area), 0) << fs::relative(path, kRoot) << " lies in area '" << area
                                << "', which the layer order does not list";
}

TEST(Layers, NoAreaIncludesAHigherOne) {
  int checked = 0;
  for (const auto& [path, area] : library_files()) {
    const int own = rank_of(area);
    for (const Include& inc : includes_of(path)) {
      if (inc.angled || inc.target.rfind("loopdyn/", 0) != 0) continue;
      const std::string target_area = fs::path(inc.target.substr(8)).begin()->string();
      const int target = rank_of(target_area);
      ++checked;
      EXPECT_GE(target, 0) << fs::relative(path, kRoot) << ":" << inc.line << " includes " << inc.target
                           << " from an unknown area";
      EXPECT_LE(target, own) << fs::relative(path, kRoot) << ":" << inc.line << " (area " << area << ") includes "
                             << inc.target << " (area " << target_area
                             << ", a higher layer); the order is math < model < description < kinematics < build < "
                                "dynamics < regressor < codegen < assumptions < study < identification";
    }
  }
  EXPECT_GT(checked, 60);
}

/// The check itself: a higher include is seen (a file that would break the order).
TEST(Layers, TheCheckSeesAViolation) {
  const fs::path tmp = fs::temp_directory_path() / "loopdyn_layers_probe.hpp";
  std::ofstream(tmp) << "#pragma once\n#include <vector>\n  #  include \"loopdyn/study/compare.hpp\"\n";
  const auto inc = includes_of(tmp);
  fs::remove(tmp);
  ASSERT_EQ(inc.size(), 2u);
  EXPECT_TRUE(inc[0].angled);
  EXPECT_EQ(inc[1].target, "loopdyn/study/compare.hpp");
  EXPECT_EQ(inc[1].line, 3);
  EXPECT_GT(rank_of("study"), rank_of("kinematics"));
}

/// Follows the quoted loopdyn includes of a public header (transitively); true when any of them,
/// or the header itself, includes <ginac/...>.
bool reaches_ginac(const std::string& header, std::set<std::string>& seen, std::string& path) {
  if (!seen.insert(header).second) return false;
  for (const Include& inc : includes_of(kRoot / "include" / "loopdyn" / header)) {
    if (inc.angled && inc.target.rfind("ginac/", 0) == 0) {
      path = header;
      return true;
    }
    if (!inc.angled && inc.target.rfind("loopdyn/", 0) == 0 && reaches_ginac(inc.target.substr(8), seen, path)) {
      path = header + " -> " + path;
      return true;
    }
  }
  return false;
}

TEST(Layers, NumericHeadersNeedNoGiNaC) {
  int numeric = 0;
  for (const auto& e : fs::recursive_directory_iterator(kRoot / "include" / "loopdyn")) {
    if (!e.is_regular_file()) continue;
    const std::string h = fs::relative(e.path(), kRoot / "include" / "loopdyn").string();
    std::set<std::string> seen;
    std::string path;
    const bool ginac = reaches_ginac(h, seen, path);
    if (kSymbolicHeaders.count(h)) continue;
    ++numeric;
    EXPECT_FALSE(ginac) << h << " is part of the numeric API but reaches GiNaC: " << path;
  }
  EXPECT_GT(numeric, 15);
  for (const std::string& h : {"model/model.hpp", "build/load_model.hpp", "dynamics/closed_chain.hpp"}) {
    std::set<std::string> seen;
    std::string path;
    EXPECT_FALSE(reaches_ginac(h, seen, path)) << h << ": " << path;
  }
  std::set<std::string> seen;
  std::string path;
  EXPECT_TRUE(reaches_ginac("regressor/symbolic_base.hpp", seen, path));  // the check sees a real one
}

}  // namespace
