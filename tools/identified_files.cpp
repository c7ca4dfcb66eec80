#include "identified_files.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "chart_page.hpp"
#include "cli_common.hpp"
#include "loopdyn/codegen/program.hpp"
#include "loopdyn/model/markup.hpp"
#include "loopdyn/model/version.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "owned_files.hpp"
#include "parameter_set.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;
std::string esc(std::string_view s) { return xml_escaped(s); }

std::string marker_text() {
  return fmt::format("{} {} (loopdyn identify); do not edit, regenerate instead", kOwnedFileMarker, version());
}

/// The JSON output with the marker as its first line (the file is loopdyn's, so it may rewrite it).
std::string json_file(const nlohmann::json& j) {
  std::string s = json_text(j);
  return "{\"generated\": " + json_text(nlohmann::json(marker_text()), -1) + "," + s.substr(1) + "\n";
}

/// The description with the identified bodies (standard parameters about the frame origins, of the
/// robot alone: the identification moved the known loads to the torque side) and the identified
/// viscous and Coulomb friction as drives.
std::string identified_description(const Model& model, const IdentificationResult& r, const std::string& file) {
  YAML::Node root = YAML::LoadFile(file);
  YAML::Node bodies = root["bodies"];
  for (const IdentifiedBody& b : r.bodies) {
    const std::array<double, 10>& x = b.standard;
    long at = -1;
    for (size_t i = 0; bodies && i < bodies.size(); ++i)
      if (bodies[i]["frame"] && bodies[i]["frame"].as<int>() == b.frame) at = static_cast<long>(i);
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
    for (double v : x) standard.push_back(fmt::format("{:.17g}", v));
    entry["standard"] = standard;
  }
  root["bodies"] = bodies;
  // friction per active coordinate as drives (existing drives keep gear ratio and rotor inertia,
  // which is the identified one)
  const IdentifiedParameters& p = r.parameters;
  const int per = p.friction.count();
  if (p.friction.viscous || p.friction.coulomb) {
    YAML::Node drives = root["drives"] ? root["drives"] : YAML::Node(YAML::NodeType::Sequence);
    for (int k = 0; k < model.n_active; ++k) {
      const std::string& var = model.coord_name[static_cast<size_t>(k)];
      long at = -1;
      for (size_t i = 0; i < drives.size(); ++i)
        if (drives[i]["coord"] && drives[i]["coord"].as<std::string>() == var) at = static_cast<long>(i);
      if (at < 0) {
        YAML::Node fresh(YAML::NodeType::Map);
        fresh["coord"] = var;
        drives.push_back(fresh);
        at = static_cast<long>(drives.size()) - 1;
      }
      YAML::Node d = drives[static_cast<size_t>(at)];
      d.SetStyle(YAML::EmitterStyle::Flow);
      int c = p.friction_begin + per * k;
      if (p.friction.viscous) d["viscous"] = fmt::format("{:.17g}", r.theta[c++]);
      if (p.friction.coulomb) d["coulomb"] = fmt::format("{:.17g}", r.theta[c++]);
      for (size_t i = 0; i < model.drives.size(); ++i)
        if (model.drives[i].coord == k && model.drives[i].has_rotor_inertia && i < r.rotor_inertias.size()) {
          const double g = model.drives[i].gear_ratio;
          d["rotor_inertia"] = fmt::format("{:.17g}", g != 0 ? r.rotor_inertias[i] / (g * g) : 0.0);
        }
    }
    root["drives"] = drives;
  }
  YAML::Emitter out;
  out << root;
  std::string head = "# " + marker_text() + "\n";
  head += fmt::format("# {} with the bodies and friction identified by loopdyn identify ({}); the rest as in {}.\n",
                      model.name, estimation_method_name(r.method), fs::path(file).filename().string());
  if (p.friction.offset) head += "# The friction offsets FOk have no place in a description: see the JSON file.\n";
  return head + out.c_str() + "\n";
}

}  // namespace

std::vector<std::string> write_identified_files(const Model& model, const BaseParameterSet& base,
                                                const IdentificationResult& r, const nlohmann::json& result,
                                                const std::string& file, const std::string& id, const std::string& dir,
                                                bool force) {
  const std::vector<double> xb = feedforward_base_values(model, base, r.parameters, r.theta);
  std::vector<std::string> docs;
  for (const BaseParameter& b : base.parameters) docs.push_back(b.name);
  const XbSet set{"full model", docs};  // the set of codegen without --variant and --payload-input
  codegen::EmitOptions eo;
  eo.id = id;
  eo.command = "loopdyn identify";
  eo.banner =
      fmt::format("Robot: {} ({}). Base parameters xb identified from a recording ({}), in the order of the generated\n"
                  "feedforward (loopdyn codegen {} --name {}): pass this array as its xb input.\n{}",
                  model.name, fs::path(file).filename().string(), estimation_method_name(r.method),
                  fs::path(file).filename().string(), id, parameter_set_line(set));
  std::vector<std::pair<std::string, std::string>> files = {
      {id + "_identified.json", json_file(result)},
      {id + "_xb.h", codegen::emit_c_constant_array("xb", xb, docs, eo)},
      {id + "_xb.st", codegen::emit_st_constant_array("xb", xb, docs, eo)},
  };
  if (r.method == EstimationMethod::Consistent)
    files.emplace_back(id + "_identified.yaml", identified_description(model, r, file));
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.first);
  (void)check_parameter_set("identify", "--out", dir, id, set, names);  // refuses code of another set there
  return write_owned_files("--out", dir, files, force);
}

namespace {

std::string report_marker() {
  return std::string("<!-- ") + kOwnedFileMarker + " " + version() +
         " identify (the report option); regenerate instead of editing. -->";
}

Eigen::MatrixXd per_sample(const Eigen::VectorXd& stacked, int n1) {
  Eigen::MatrixXd m(stacked.size() / n1, n1);
  for (Eigen::Index k = 0; k < m.rows(); ++k) m.row(k) = stacked.segment(k * n1, n1).transpose();
  return m;
}

nlohmann::json column(const Eigen::MatrixXd& m, int j) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < m.rows(); ++k) a.push_back(chart_number(m(k, j)));
  return a;
}

nlohmann::json values(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(chart_number(v[k]));
  return a;
}

/// A line chart of joint j against time: the measured torque (black) and the prediction (red,
/// dashed), or (`residual`) their difference.
nlohmann::json torque_chart(const std::string& id, const std::string& title, const Eigen::VectorXd& t,
                            const Eigen::MatrixXd& measured, const Eigen::MatrixXd& predicted, int j,
                            const std::string& unit, bool residual) {
  nlohmann::json series = nlohmann::json::array();
  if (residual) {
    const Eigen::MatrixXd e = predicted - measured;
    series.push_back({{"label", "predicted − measured"}, {"y", column(e, j)}, {"color", "#1f77b4"}, {"width", 1.5}});
  } else {
    series.push_back(
        {{"label", "measured (filtered)"}, {"y", column(measured, j)}, {"color", "#000000"}, {"width", 2}});
    series.push_back({{"label", "identified model"},
                      {"y", column(predicted, j)},
                      {"color", "#d62728"},
                      {"width", 1.5},
                      {"dash", {6, 3}}});
  }
  return {{"id", id},
          {"kind", "line"},
          {"title", title},
          {"x", {{"label", "time (s)"}, {"name", "t"}, {"unit", "s"}}},
          {"y", {{"label", (residual ? "torque error (" : "torque (") + unit + ")"}, {"unit", unit}}},
          {"t", values(t)},
          {"series", std::move(series)}};
}

}  // namespace

std::vector<std::string> write_identification_report(const Model& model, const IdentificationResult& r,
                                                     const Validation* v, const std::string& dir, bool force) {
  const int n1 = model.n_active;
  check_owned_files("--report", dir, {"index.html"}, force);
  const std::string chartjs = chartjs_source();
  const Eigen::MatrixXd predicted = per_sample(r.data.front().Phi * r.theta, n1) + r.data.front().load_tau;
  nlohmann::json charts = nlohmann::json::array();
  std::string figures;
  const std::string interact =
      " Drag across a chart to zoom into a time range (a rectangle zooms both axes), double-click or &#8220;reset "
      "zoom&#8221; to go back; click a legend entry to hide or show its curve; point at a curve for its values.";
  for (int j = 0; j < n1; ++j) {
    const std::string var = model.coord_name[static_cast<size_t>(j)], unit = model.is_revolute(j) ? "N m" : "N";
    figures += fmt::format("<h3>{}</h3>\n", esc(var));
    const std::string n = std::to_string(j + 1);
    charts.push_back(torque_chart("torque" + n, "Training: tau_" + var, r.data.front().t, r.data.front().tau, predicted,
                                  j, unit, false));
    figures += chart_figure("torque" + n,
                            fmt::format("Training recording: the measured torque of {} (low-pass filtered as for the "
                                        "identification) and the identified model's prediction ({}).{}",
                                        esc(var), esc(unit), interact));
    charts.push_back(torque_chart("residual" + n, "Training residual: tau_" + var, r.data.front().t, r.data.front().tau,
                                  predicted, j, unit, true));
    figures += chart_figure("residual" + n,
                            fmt::format("Training residual of {}: prediction − measurement ({}); its RMS is the "
                                        "table's residual RMS.{}",
                                        esc(var), esc(unit), interact));
    if (v) {
      charts.push_back(torque_chart("validation" + n, "Validation: tau_" + var, v->data.t, v->data.tau, v->predicted, j,
                                    unit, false));
      figures += chart_figure("validation" + n,
                              fmt::format("Validation recording (not used by the identification): measured and "
                                          "predicted torque of {} ({}).{}",
                                          esc(var), esc(unit), interact));
    }
  }
  std::string rows;
  const IdentifiedParameters& p = r.parameters;
  for (int c = 0; c < p.size(); ++c) {
    const double s = r.std_rel[c], fv = p.file_values[static_cast<size_t>(c)];
    const double bar = std::isfinite(s) ? std::min(100.0, s) : 100.0;
    rows +=
        fmt::format("<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\"><span class=\"bar\" "
                    "style=\"width:{:.1f}px;background:{}\"></span></td></tr>\n",
                    esc(p.names[static_cast<size_t>(c)]), sig3(r.theta[c]), std::isfinite(s) ? sig3(s) : "∞",
                    std::isfinite(fv) ? sig3(fv) : "–", 2 * bar, std::isfinite(s) && s <= 20 ? "#2ca02c" : "#d62728");
  }
  std::string joints;
  for (int j = 0; j < n1; ++j)
    joints += fmt::format(
        "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td>{}</tr>\n", esc(model.coord_name[static_cast<size_t>(j)]),
        sig3(r.torque_rms[static_cast<size_t>(j)]), sig3(r.residual_rms[static_cast<size_t>(j)]),
        v ? fmt::format("<td>{}</td><td>{} %</td><td>{}</td>", sig3(v->errors.all.rms[static_cast<size_t>(j)]),
                        sig3(100 * v->errors.all.rms_relative[static_cast<size_t>(j)]),
                        sig3(v->errors.all.max[static_cast<size_t>(j)]))
          : "");
  std::string warnings;
  for (const std::string& w : r.warnings) warnings += "<li>" + esc(w) + "</li>\n";
  const std::string html = fmt::format(
      R"({0}
<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{1}: identification</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1500px}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}} .l{{text-align:left}}
.bar{{display:inline-block;height:10px}}
{13}</style></head><body>
<h1>{1}: identified by {2}</h1>
<p>{3} samples used (recording {4} Hz, low-pass {5} Hz, decimated by {6}); condition number {7}.</p>
{8}
<h2>Parameters</h2>
<table><tr><th class="l">name</th><th>value</th><th>%σ</th><th>file</th><th class="l">%σ (bar: 100 % = 200 px; red above 20 %)</th></tr>
{9}</table>
<h2>Torques per joint</h2>
<table><tr><th class="l">joint</th><th>torque RMS</th><th>residual RMS</th>{10}</tr>
{11}</table>
<h2>Torques</h2>
{12}
<hr>
<p>{14} identify --report. Regenerate instead of editing. Charts: Chart.js (MIT license, inlined below).</p>
{15}</body></html>
)",
      report_marker(), esc(model.name), estimation_method_name(r.method), r.samples_used,
      sig3(r.data.front().sample_hz), sig3(r.data.front().cutoff_hz), r.data.front().decimation, sig3(r.condition),
      warnings.empty() ? "" : "<h2>Warnings</h2><ul>\n" + warnings + "</ul>", rows,
      v ? "<th>validation error RMS</th><th>relative</th><th>max</th>" : "", joints, figures, chart_style(),
      esc(kOwnedFileMarker), charts_script(chartjs, charts));
  return write_owned_files("--report", dir, {{"index.html", html}}, force);
}

}  // namespace loopdyn::cli
