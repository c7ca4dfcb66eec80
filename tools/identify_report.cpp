#include "identify_report.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "cli_common.hpp"
#include "loopdyn/model/markup.hpp"
#include "loopdyn/model/version.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace {

using nlohmann::json;

std::string esc(std::string_view s) { return xml_escaped(s); }

std::string report_marker() {
  return std::string("<!-- ") + kOwnedFileMarker + " " + version() +
         " identify (the report option); regenerate instead of editing. -->";
}

Eigen::MatrixXd per_sample(const Eigen::VectorXd& stacked, int n1) {
  Eigen::MatrixXd m(stacked.size() / n1, n1);
  for (Eigen::Index k = 0; k < m.rows(); ++k) m.row(k) = stacked.segment(k * n1, n1).transpose();
  return m;
}

json column(const Eigen::MatrixXd& m, int j) {
  json a = json::array();
  for (Eigen::Index k = 0; k < m.rows(); ++k) a.push_back(chart_number(m(k, j)));
  return a;
}

json values(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(chart_number(v[k]));
  return a;
}

/// A line chart of joint j against time: the measured torque (black) and the prediction (red,
/// dashed), or (`residual`) their difference.
json torque_chart(const std::string& id, const std::string& title, const Eigen::VectorXd& t,
                  const Eigen::MatrixXd& measured, const Eigen::MatrixXd& predicted, int j, const std::string& unit,
                  bool residual) {
  json series = json::array();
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

/// Every parameter's %sigma on a log scale (not capped: 300 % and 30000 % stay apart), green up
/// to 20 %, red above; a parameter of infinite or undefined %sigma has no point (named in a note).
json sigma_chart(const IdentificationResult& r) {
  const IdentifiedParameters& p = r.parameters;
  json good_x = json::array(), good_y = json::array(), good_tips = json::array();
  json bad_x = json::array(), bad_y = json::array(), bad_tips = json::array();
  std::string missing;
  for (int c = 0; c < p.size(); ++c) {
    const double s = r.std_rel[c];
    const std::string& name = p.names[static_cast<size_t>(c)];
    if (!std::isfinite(s) || !(s > 0)) {
      missing += (missing.empty() ? "" : ", ") + name;
      continue;
    }
    const bool good = s <= 20;
    (good ? good_x : bad_x).push_back(c + 1);
    (good ? good_y : bad_y).push_back(chart_number(s));
    (good ? good_tips : bad_tips).push_back(name);
  }
  json notes = json::array({"log scale: every value is shown as it is (no cap at 100 %)"});
  if (!missing.empty()) notes.push_back("no finite %σ (not shown): " + missing);
  return {{"id", "sigma"},
          {"kind", "scatter"},
          {"title", "Relative standard deviation per parameter"},
          {"notes", notes},
          {"x", {{"label", "parameter (the table's order)"}, {"name", "#"}}},
          {"y", {{"label", "%σ (%)"}, {"unit", "%"}, {"log", true}}},
          {"t", json::array()},
          {"series",
           {{{"label", "%σ ≤ 20 %"}, {"x", good_x}, {"y", good_y}, {"tips", good_tips}, {"color", "#2ca02c"}},
            {{"label", "%σ > 20 %"}, {"x", bad_x}, {"y", bad_y}, {"tips", bad_tips}, {"color", "#d62728"}}}}};
}

/// The table bar of a %sigma: 40 px per decade from 0.1 % (1 % = 40 px, 100 % = 120 px, 10^4 % =
/// 200 px), not capped, so that every value keeps its place on the scale.
double sigma_bar(double s) { return std::isfinite(s) && s > 0 ? std::max(1.0, 40 * (std::log10(s) + 1)) : 0.0; }

/// The bodies of the consistent estimate beside the description's: mass, centre of mass (MX, MY,
/// MZ over M) and the inertia about the frame origin, one row each.
std::string bodies_table(const Model& model, const IdentificationResult& r) {
  if (r.bodies.empty()) return "";
  auto cells = [](const std::array<double, 10>& x) {
    const double m = x[9];
    std::string s = fmt::format("<td>{}</td>", sig3(m));
    for (int k = 6; k < 9; ++k) s += fmt::format("<td>{}</td>", m > 0 ? sig3(x[static_cast<size_t>(k)] / m) : "–");
    for (int k = 0; k < 6; ++k) s += fmt::format("<td>{}</td>", sig3(x[static_cast<size_t>(k)]));
    return s;
  };
  std::string rows;
  for (const IdentifiedBody& b : r.bodies) {
    const Body* file = nullptr;
    for (const Body& fb : model.bodies)
      if (fb.frame == b.frame) file = &fb;
    const int span = file ? 2 : 1;
    rows += fmt::format(
        "<tr class=\"identified\" data-frame=\"{0}\"><td class=\"l\" rowspan=\"{1}\">{0}</td><td class=\"l\" "
        "rowspan=\"{1}\">{2}</td><td class=\"l\">identified</td>{3}<td rowspan=\"{1}\">{4}</td></tr>\n",
        b.frame, span, esc(b.name), cells(b.standard), sig3(b.min_eigenvalue));
    if (file)
      rows += fmt::format("<tr class=\"file\"><td class=\"l\">description</td>{}</tr>\n", cells(file->standard));
  }
  return fmt::format(
      "<h2>Identified bodies</h2>\n<p>The consistent estimate's bodies (every body's standard parameters, "
      "physically consistent: a positive semi-definite pseudo-inertia), beside the description's values. Centre of "
      "mass in the body's frame, m; inertia about the frame's origin (not the centre of mass), kg m&#178;; "
      "its weighted residual is {:+.3g} % above the unconstrained (WLS) estimate's.</p>\n"
      "<table id=\"bodies\"><tr><th class=\"l\">frame</th><th class=\"l\">body</th><th class=\"l\"></th><th>mass "
      "(kg)</th><th>com x</th><th>com y</th><th>com z</th><th>XX</th><th>XY</th><th>XZ</th><th>YY</th><th>YZ</th>"
      "<th>ZZ</th><th>smallest eigenvalue of the pseudo-inertia</th></tr>\n{}</table>\n",
      100 * r.cost_increase, rows);
}

}  // namespace

std::vector<std::string> write_identify_report(const Model& model, const IdentificationResult& r, const Validation* v,
                                               const std::string& dir, bool force) {
  const int n1 = model.n_active;
  check_owned_files("--report", dir, {"index.html"}, force);
  const std::string chartjs = chartjs_source();
  const Eigen::MatrixXd predicted = per_sample(r.data.front().Phi * r.theta, n1) + r.data.front().load_tau;
  json charts = json::array();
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
      charts.push_back(torque_chart("validation_residual" + n, "Validation residual: tau_" + var, v->data.t,
                                    v->data.tau, v->predicted, j, unit, true));
      figures += chart_figure("validation_residual" + n,
                              fmt::format("Validation residual of {}: prediction − measurement ({}); its RMS is the "
                                          "table's validation error RMS.{}",
                                          esc(var), esc(unit), interact));
    }
  }
  charts.push_back(sigma_chart(r));
  const std::string sigma_figure =
      chart_figure("sigma", "The relative standard deviation of every parameter, on a log scale (not capped); point "
                            "at a point for its parameter." +
                                interact);
  std::string rows;
  const IdentifiedParameters& p = r.parameters;
  for (int c = 0; c < p.size(); ++c) {
    const double s = r.std_rel[c], fv = p.file_values[static_cast<size_t>(c)];
    rows += fmt::format(
        "<tr><td class=\"l\">{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l\"><span class=\"bar\" "
        "style=\"width:{:.1f}px;background:{}\"></span></td></tr>\n",
        esc(p.names[static_cast<size_t>(c)]), sig3(r.theta[c]), std::isfinite(s) ? sig3(s) : "∞",
        std::isfinite(fv) ? sig3(fv) : "–", sigma_bar(s), std::isfinite(s) && s <= 20 ? "#2ca02c" : "#d62728");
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
<table id="parameters"><tr><th class="l">name</th><th>value</th><th>%σ</th><th>file</th><th class="l">%σ (bar: log scale, 40 px per decade: 1 % = 40 px, 100 % = 120 px, 10000 % = 200 px; red above 20 %)</th></tr>
{9}</table>
{16}
{17}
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
      esc(kOwnedFileMarker), charts_script(chartjs, charts), sigma_figure, bodies_table(model, r));
  return write_owned_files("--report", dir, {{"index.html", html}}, force);
}

}  // namespace loopdyn::cli
