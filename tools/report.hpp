#pragma once
// Text and JSON descriptions of a model for the command-line tool.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/model.hpp"

namespace loopdyn::cli {

/// Human-readable summary of the model (the `check` command).
std::string check_text(const Model& model, const ExplicitOptions& options = {});
/// The same as JSON.
nlohmann::json check_json(const Model& model, const ExplicitOptions& options = {});

/// "loop 1 (frame 11 closes frame 9)".
std::string loop_title(const Loop& loop);
/// Names of the loop's joints in cycle order, e.g. "6 eta16, 2 q2*, 7 eta27" (* = active).
std::string loop_joints(const Model& model, const Loop& loop);
std::string loop_class_name(const Loop& loop);
std::string explicit_description(const Model& model, const Loop& loop, const ExplicitOptions& options = {});

/// A long expression broken before " + " and " - " so that no line is longer than `width` (where
/// a term allows it); the continuation lines start with `indent` spaces.
std::string wrap_expression(const std::string& text, size_t indent, size_t width = 110);

/// 4x4 homogeneous matrix, row-major.
std::vector<double> row_major(const Pose<double>& T);

}  // namespace loopdyn::cli
