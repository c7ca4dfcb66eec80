#include "identified_files.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "chart_page.hpp"
#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/program.hpp"
#include "loopdyn/model/markup.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/model/version.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "owned_files.hpp"
#include "parameter_set.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;

std::string marker_text() {
  return fmt::format("{} {} (loopdyn identify); do not edit, regenerate instead", kOwnedFileMarker, version());
}

/// The JSON output with the marker as its first line (the file is loopdyn's, so it may rewrite it).
std::string json_file(const nlohmann::json& j) {
  std::string s = json_text(j);
  return "{\"generated\": " + json_text(nlohmann::json(marker_text()), -1) + "," + s.substr(1) + "\n";
}

/// The robot's standard parameters (X order, standard_parameters of the model without its payload)
/// that the identified description carries: the consistent estimate's bodies, rotor inertias and
/// springs; for a least-squares estimate the description's values with each identified base
/// parameter's own standard column moved so that the base parameter takes the identified value
/// (the columns grouped into it keep the description's values: only the combination is identified).
Eigen::VectorXd identified_standard(const Model& robot, const BaseParameterSet& base, const IdentificationResult& r) {
  Eigen::VectorXd x = standard_parameters(robot).values;
  const IdentifiedParameters& p = r.parameters;
  if (r.method == EstimationMethod::Consistent) {
    for (const IdentifiedBody& b : r.bodies)
      for (size_t i = 0; i < robot.bodies.size(); ++i)
        if (robot.bodies[i].frame == b.frame)
          for (int k = 0; k < 10; ++k) x[static_cast<Eigen::Index>(10 * i + k)] = b.standard[static_cast<size_t>(k)];
    const auto nb = static_cast<Eigen::Index>(10 * robot.bodies.size());
    for (size_t d = 0; d < r.rotor_inertias.size() && d < robot.drives.size(); ++d)
      if (robot.drives[d].has_rotor_inertia) x[nb + static_cast<Eigen::Index>(3 * d)] = r.rotor_inertias[d];
    const Eigen::Index springs = spring_parameter_offset(robot, 0);
    for (size_t k = 0; k < r.springs.size() && springs + static_cast<Eigen::Index>(k) < x.size(); ++k)
      x[springs + static_cast<Eigen::Index>(k)] = r.springs[k];
    return x;
  }
  for (int c = 0; c < p.friction_begin; ++c) {
    const BaseParameter& b = base.parameters[static_cast<size_t>(p.base[static_cast<size_t>(c)])];
    x[b.position] += r.theta[c] - b.value;
  }
  return x;
}

/// The identified terms by name, as the generated feedforward's xb names them: the kept base
/// parameters, and the friction FVk, FCk of every active coordinate (identified friction acts on
/// its drive, declared or added).
std::vector<std::pair<std::string, double>> identified_terms(const Model& model, const IdentificationResult& r) {
  const IdentifiedParameters& p = r.parameters;
  std::vector<std::pair<std::string, double>> t;
  for (int c = 0; c < p.friction_begin; ++c) t.emplace_back(p.names[static_cast<size_t>(c)], r.theta[c]);
  const int per = p.friction.count();
  for (int k = 0; k < model.n_active; ++k) {
    int c = p.friction_begin + per * k;
    if (p.friction.viscous) t.emplace_back(fmt::format("FV{}", k + 1), r.theta[c++]);
    if (p.friction.coulomb) t.emplace_back(fmt::format("FC{}", k + 1), r.theta[c++]);
  }
  return t;
}

std::string num17(double v) { return fmt::format("{:.17g}", v); }

/// The description `file` with the robot's standard parameters `x` (bodies as `standard:` lists,
/// rotor inertias, springs) and the identified viscous and Coulomb friction of every active
/// coordinate on its drive: a coordinate without one gets a drive with friction only (no
/// rotor_inertia: no rotor-inertia parameter is invented).
std::string identified_description(const Model& model, const IdentificationResult& r, const std::string& file,
                                   const Eigen::VectorXd& x) {
  YAML::Node root = YAML::LoadFile(file);
  YAML::Node bodies = root["bodies"];
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    long at = -1;
    for (size_t k = 0; bodies && k < bodies.size(); ++k)
      if (bodies[k]["frame"] && bodies[k]["frame"].as<int>() == b.frame) at = static_cast<long>(k);
    if (at < 0) {
      YAML::Node fresh(YAML::NodeType::Map);
      fresh["frame"] = b.frame;
      fresh["name"] = b.name;
      bodies.push_back(fresh);
      at = static_cast<long>(bodies.size()) - 1;
    }
    YAML::Node entry = bodies[static_cast<size_t>(at)];
    for (const char* key : {"mass", "com", "inertia_com", "inertia_origin", "standard"}) entry.remove(key);
    YAML::Node standard(YAML::NodeType::Sequence);
    standard.SetStyle(YAML::EmitterStyle::Flow);
    for (int k = 0; k < 10; ++k) standard.push_back(num17(x[static_cast<Eigen::Index>(10 * i + k)]));
    entry["standard"] = standard;
  }
  if (bodies) root["bodies"] = bodies;
  const IdentifiedParameters& p = r.parameters;
  const int per = p.friction.count();
  const auto nb = static_cast<Eigen::Index>(10 * model.bodies.size());
  YAML::Node drives = root["drives"] ? root["drives"] : YAML::Node(YAML::NodeType::Sequence);
  for (int k = 0; k < model.n_active; ++k) {
    const std::string& var = model.coord_name[static_cast<size_t>(k)];
    long at = -1;
    for (size_t i = 0; i < drives.size(); ++i)
      if (drives[i]["coord"] && drives[i]["coord"].as<std::string>() == var) at = static_cast<long>(i);
    if (at < 0 && !p.friction.viscous && !p.friction.coulomb) continue;
    if (at < 0) {
      YAML::Node fresh(YAML::NodeType::Map);
      fresh["coord"] = var;
      drives.push_back(fresh);
      at = static_cast<long>(drives.size()) - 1;
    }
    YAML::Node d = drives[static_cast<size_t>(at)];
    d.SetStyle(YAML::EmitterStyle::Flow);
    int c = p.friction_begin + per * k;
    if (p.friction.viscous) d["viscous"] = num17(r.theta[c++]);
    if (p.friction.coulomb) d["coulomb"] = num17(r.theta[c++]);
    for (size_t i = 0; i < model.drives.size(); ++i)
      if (model.drives[i].coord == k && model.drives[i].has_rotor_inertia) {
        const double g = model.drives[i].gear_ratio;
        d["rotor_inertia"] = num17(x[nb + static_cast<Eigen::Index>(3 * i)] / (g * g));
      }
  }
  if (drives.size() > 0) root["drives"] = drives;
  if (YAML::Node springs = root["springs"]; springs && springs.IsSequence())
    for (size_t k = 0; k < model.springs.size() && k < springs.size(); ++k) {
      const Spring& sp = model.springs[k];
      const Eigen::Index i = spring_parameter_offset(model, k);
      YAML::Node s = springs[k];
      if (sp.law == Spring::Law::Linear) {
        s["stiffness"] = num17(x[i]);
        s["free_length"] = num17(x[i] != 0 ? x[i + 1] / x[i] : 0.0);
      } else {
        s["force"] = num17(x[i]);
      }
    }
  YAML::Emitter out;
  out << root;
  std::string head = "# " + marker_text() + "\n";
  head += fmt::format("# {} with the values identified by loopdyn identify ({}); the rest as in {}.\n", model.name,
                      estimation_method_name(r.method), fs::path(file).filename().string());
  head += "# payload_included: false: the bodies are of the robot alone (the known loads of the recordings were\n"
          "# moved to the torque side); a payload: block below is the description's, not identified.\n";
  if (r.method != EstimationMethod::Consistent)
    head += "# Least squares identifies only the base parameters (combinations of the standard ones): each body's\n"
            "# 'standard' list carries them, the standard parameters grouped into another keep the description's\n"
            "# values. They need not be a physical body (the parser warns where an inertia is not); loopdyn codegen\n"
            "# of this file gives exactly the identified base parameters.\n";
  return head + out.c_str() + "\n";
}

/// A value equal to the identified one to the round trip of 17 significant digits.
bool same_value(double a, double b, double scale) { return std::abs(a - b) <= 1e-9 * (std::abs(b) + 1e-6 * scale); }

}  // namespace

IdentifiedDescription identified_description_of(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const std::string& file,
                                                const std::string& written_as) {
  const IdentifiedParameters& p = r.parameters;
  if (p.friction.offset)
    throw InputError("error: --out: the friction offsets FOk (--friction offset) have no place in the generated "
                     "feedforward or in a description; identify without 'offset' for --out");
  Model robot = model;
  robot.payload.reset();
  const std::vector<std::pair<std::string, double>> terms = identified_terms(model, r);
  double scale = 0;
  for (const auto& t : terms) scale = std::max(scale, std::abs(t.second));
  Eigen::VectorXd x = identified_standard(robot, base, r);
  IdentifiedDescription out;
  // a least-squares estimate moves each base parameter's own column; a column that also enters
  // another base parameter (numeric loop coefficients) is corrected again until all agree
  for (int round = 0;; ++round) {
    out.text = identified_description(model, r, file, x);
    try {
      out.model = load_model_from_string(out.text, written_as);
    } catch (const InputError& e) {
      throw NumericalError(fmt::format(
          "error: --out: the {} estimate has no place in a description (nothing written; the description that would "
          "carry it is refused: {}){}",
          estimation_method_name(r.method), e.what(),
          r.method == EstimationMethod::Consistent ? "" : "; --method consistent gives physically consistent bodies"));
    }
    Model plain = out.model;
    plain.payload.reset();
    out.base = symbolic_base_parameters(plain, GravityCase::File);
    std::vector<std::string> missing;
    bool moved = false;
    for (const auto& term : terms) {
      const auto& name = term.first;
      const double value = term.second;
      const auto it = std::find_if(out.base.parameters.begin(), out.base.parameters.end(),
                                   [&](const BaseParameter& b) { return b.name == name; });
      if (it == out.base.parameters.end()) {
        missing.push_back(fmt::format("{} = {:.6g} (not a base parameter of the written description)", name, value));
        continue;
      }
      if (same_value(it->value, value, scale)) continue;
      if (r.method != EstimationMethod::Consistent && round < 3 && it->position < x.size()) {
        x[it->position] += value - it->value;
        moved = true;
        continue;
      }
      missing.push_back(fmt::format("{} = {:.6g} (the written description gives {:.6g})", name, value, it->value));
    }
    if (!missing.empty()) {
      std::string text = "error: --out: identified terms without a place in the generated feedforward:";
      for (const std::string& m : missing) text += "\n  - " + m;
      throw NumericalError(text);
    }
    if (!moved) break;
  }
  return out;
}

std::vector<std::string> write_identified_files(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const nlohmann::json& result,
                                                const std::string& file, const std::string& id, const std::string& dir,
                                                bool force) {
  const std::string yaml_name = id + "_identified.yaml";
  const IdentifiedDescription described =
      identified_description_of(model, base, r, file, (fs::path(dir) / yaml_name).string());
  std::vector<double> xb;
  std::vector<std::string> docs;
  for (const BaseParameter& b : described.base.parameters) {
    docs.push_back(b.name);
    xb.push_back(b.value);
  }
  const XbSet set{"full model", docs};  // the set of codegen without --variant and --payload-input
  codegen::EmitOptions eo;
  eo.id = id;
  eo.command = "loopdyn identify";
  eo.banner =
      fmt::format("Robot: {} ({}). Base parameters xb identified from a recording ({}), in the order of the generated\n"
                  "feedforward of the identified description (loopdyn codegen {} --name {}): pass this array as its\n"
                  "xb input.\npayload_included: false (xb describes the robot alone: the known loads of the recordings "
                  "were\nmoved to the torque side; give a load at run time with codegen --payload-input).\n{}",
                  model.name, fs::path(file).filename().string(), estimation_method_name(r.method), yaml_name, id,
                  parameter_set_line(set));
  std::vector<std::pair<std::string, std::string>> files = {
      {id + "_identified.json", json_file(result)},
      {id + "_xb.h", codegen::emit_c_constant_array("xb", xb, docs, eo)},
      {id + "_xb.st", codegen::emit_st_constant_array("xb", xb, docs, eo)},
  };
  files.emplace_back(yaml_name, described.text);
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.first);
  (void)check_parameter_set("identify", "--out", dir, id, set, names);  // refuses code of another set there
  return write_owned_files("--out", dir, files, force);
}

}  // namespace loopdyn::cli
