#pragma once
/// \file parameter_set.hpp
/// The base-parameter set xb that generated files take or hold, named in their headers, and the
/// check that `loopdyn codegen` and `loopdyn identify` run before they write files of an ID into a
/// directory: a feedforward and an xb of different sets (e.g. the 20 base parameters of the
/// variant massless-rods beside the 22 of the full model) must not end up side by side.
///
/// Every file of generated code of an ID (ID_feedforward.c ... ID_base_parameters.m, ID.xml) and
/// every xb file (ID_xb.h, ID_xb.st, from codegen --variant or identify) states its set in one
/// header line, "Parameter set: full model; xb = [ZZR1, MXR1, ...]" (a C source ID_FUNCTION.c is of
/// the set of the header ID_FUNCTION.h it includes). Before writing, the files of
/// the same ID already in the directory are read:
///   - a file of the same set stays (e.g. the C code beside new ST code; identify's xb beside the
///     full model's code);
///   - a file of another set (or an older file naming none) that codegen wrote and this codegen
///     run does not rewrite is stale: it is removed after the new files are written, and the
///     command lists it;
///   - any other file of another set (a feedforward of another set when identify writes xb, an
///     identified xb when codegen would replace or contradict it) stops the command with an
///     InputError naming the files, both sets and what to do; nothing is written.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace loopdyn::cli {

struct XbSet {
  std::string model;               ///< "full model", "variant massless-rods", "full model, payload input on frame 3"
  std::vector<std::string> names;  ///< the order of xb
  bool operator==(const XbSet& o) const { return model == o.model && names == o.names; }
  /// "variant massless-rods, 20 base parameters"
  std::string summary() const;
};

/// The header line: "Parameter set: MODEL; xb = [A, B, C]".
std::string parameter_set_line(const XbSet& set);

/// The set a file names (the first parameter_set_line in its first 16 MB), if any.
std::optional<XbSet> read_parameter_set(const std::filesystem::path& file);

/// Whether `filename` is one that codegen or identify writes for `id` and that takes or holds xb:
/// ID_{feedforward,regressor,mass,coriolis,gravity,passive,base_parameters,payload_box}.{h,c,st,m},
/// ID_xb.{h,st}, ID.xml.
bool takes_parameter_set(const std::string& filename, const std::string& id);

/// A file of an earlier codegen run of another set, to remove.
struct StaleFile {
  std::filesystem::path path;
  std::optional<XbSet> set;  ///< none: an older loopdyn's file that names no set
};

/// Checks `dir` before `command` ("codegen" or "identify") writes the files `names` of `id` with
/// the set `set` (the rules above). Throws InputError (naming `option`, e.g. "--out") when a file
/// must not be kept or replaced; returns the stale files (codegen's own of another set that this
/// run does not write), to remove after writing (remove_stale_files).
std::vector<StaleFile> check_parameter_set(const std::string& command, const std::string& option,
                                           const std::string& dir, const std::string& id, const XbSet& set,
                                           const std::vector<std::string>& names);

/// Removes the stale files, appending their paths to `removed`; returns a line saying which and
/// why ("" when there are none), e.g. "removed 2 stale files of an earlier codegen of 'kr' with
/// another parameter set (variant massless-rods, 20 base parameters): g/kr_xb.h, g/kr_xb.st" (at
/// most four named, then "and N more").
std::string remove_stale_files(const std::vector<StaleFile>& stale, const std::string& id,
                               std::vector<std::string>& removed);

}  // namespace loopdyn::cli
