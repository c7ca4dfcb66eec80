#include "html_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string_view>
#include <system_error>
#include <utility>

#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/markup.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using study::CompareResult;
using study::VariantResult;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string esc(std::string_view s) { return xml_escaped(s); }

/// No "--" inside: XML does not allow it in a comment.
const std::string& marker_line() {
  static const std::string s =
      std::string("<!-- ") + kReportMarker + " compare (the report option); regenerate instead of editing. -->";
  return s;
}

/// Ten distinct colours for the variants other than the full model (black), cycled.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

// ---------------------------------------------------------------------------------------------
// Text

std::string pct(double fraction) { return sig3(100 * fraction); }

/// Up to four significant digits without trailing zeros (settings: 1.2, 10, 0.01).
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("–"); }

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? std::string(sep) : "") + v[i];
  return s;
}

// ---------------------------------------------------------------------------------------------
// Data

double at(const std::vector<std::vector<double>>& tau, size_t k, size_t j) {
  if (k >= tau.size() || j >= tau[k].size()) return kNaN;
  return tau[k][j];
}

bool any_finite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (const double x : v) a.push_back(chart_number(x));
  return a;
}

}  // namespace

double identical_curve_tolerance(const std::vector<std::vector<double>>& curves) {
  double scale = 0;
  for (const auto& c : curves)
    for (const double x : c)
      if (std::isfinite(x)) scale = std::max(scale, std::abs(x));
  return kIdenticalRelative * scale;
}

std::vector<std::vector<size_t>> identical_curves(const std::vector<std::vector<double>>& curves, double tolerance) {
  std::vector<std::vector<size_t>> groups;
  auto same = [&](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k) {
      const bool fa = std::isfinite(a[k]), fb = std::isfinite(b[k]);
      if (fa != fb) return false;
      if (fa && !(std::abs(a[k] - b[k]) <= tolerance)) return false;
    }
    return true;
  };
  for (size_t i = 0; i < curves.size(); ++i) {
    bool placed = false;
    for (auto& g : groups)
      if (same(curves[g.front()], curves[i])) {  // the same as the group's first curve
        g.push_back(i);
        placed = true;
        break;
      }
    if (!placed) groups.push_back({i});
  }
  return groups;
}

namespace {

// ---------------------------------------------------------------------------------------------
// The report: the charts' JSON and the page

struct Report {
  const CompareResult& r;
  size_t full = 0;                                     ///< index of the full model's variant
  std::vector<std::string> colour;                     ///< per variant
  std::vector<std::string> torque_notes, error_notes;  ///< per joint (for the captions)
  std::string sensitivity_note, cost_note, identical_note;
  bool sensitivity_log = false, cost_log_x = false, cost_log_y = false;
  json charts = json::array();

  explicit Report(const CompareResult& res) : r(res) {
    for (size_t i = 0; i < r.variants.size(); ++i)
      if (r.variants[i].name == "full") {
        full = i;
        break;
      }
    size_t k = 0;
    for (size_t i = 0; i < r.variants.size(); ++i) colour.push_back(i == full ? "#000000" : kPalette[k++ % 10]);
    torque_notes.resize(r.joints.size());
    error_notes.resize(r.joints.size());
  }

  const std::string& full_name() const {
    static const std::string f = "full";
    return full < r.variants.size() ? r.variants[full].name : f;
  }

  /// The time axis of the cycle: cycle.t, or the sample index when it is missing.
  std::vector<double> times(bool& is_time) const {
    size_t n = r.tau_full.size();
    for (const VariantResult& v : r.variants) n = std::max(n, v.tau.size());
    is_time = !r.cycle.t.empty();
    if (is_time) return r.cycle.t;
    std::vector<double> t(n);
    for (size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k);
    return t;
  }

  /// Joint j's torque (or, `error`, torque - full's) of every variant along t; the full model's
  /// own entry in the error chart is left empty.
  std::vector<std::vector<double>> curves(size_t j, size_t n, bool error) const {
    std::vector<std::vector<double>> c(r.variants.size());
    for (size_t i = 0; i < r.variants.size(); ++i) {
      const auto& tau = i == full ? r.tau_full : r.variants[i].tau;
      if (error && i == full) continue;
      for (size_t k = 0; k < n; ++k) c[i].push_back(error ? at(tau, k, j) - at(r.tau_full, k, j) : at(tau, k, j));
    }
    return c;
  }

  /// The torque chart of joint j (or its error chart): one series per group of variants whose
  /// curves coincide (identical_curves), labelled "a = b".
  void torque_chart(size_t j, bool error) {
    bool is_time = true;
    const std::vector<double> t = times(is_time);
    const std::vector<std::vector<double>> c = curves(j, t.size(), error);
    // the tolerance from the torques themselves (also for the errors: what is zero is relative to them)
    const double tol = identical_curve_tolerance(curves(j, t.size(), false));
    std::vector<size_t> shown;  // variants with data, in order
    std::vector<std::string> skipped;
    bool have_full = false;
    for (size_t k = 0; k < t.size(); ++k) have_full = have_full || std::isfinite(at(r.tau_full, k, j));
    for (size_t i = 0; i < r.variants.size(); ++i) {
      if (error && i == full) continue;
      if (!any_finite(c[i]) || (error && !have_full))
        skipped.push_back(i == full ? full_name() + " (tau_full)" : r.variants[i].name);
      else shown.push_back(i);
    }
    std::vector<std::vector<double>> sc;
    for (const size_t i : shown) sc.push_back(c[i]);
    json series = json::array();
    std::vector<std::string> same;
    for (const std::vector<size_t>& g : identical_curves(sc, tol)) {
      std::vector<std::string> names;
      for (const size_t m : g) names.push_back(r.variants[shown[m]].name);
      const size_t first = shown[g.front()];
      if (g.size() > 1) same.push_back(join(names, " = "));
      json s = {{"label", join(names, " = ")},
                {"y", numbers(c[first])},
                {"color", colour[first]},
                {"width", first == full ? 3.0 : 1.5}};
      if (g.size() > 1 && first != full) s["dash"] = {8, 3};
      series.push_back(std::move(s));
    }
    std::vector<std::string> notes;
    if (!same.empty())
      notes.push_back(fmt::format("Identical curves (differences below {} N m, 1e-9 of the joint's largest torque), "
                                  "one legend entry each, dashed: {}.",
                                  sig3(tol), join(same, "; ")));
    if (!skipped.empty())
      notes.push_back(fmt::format("Not shown (no {}torques): {}.", error && !have_full ? "full-model " : "fitted ",
                                  join(skipped, ", ")));
    (error ? error_notes : torque_notes)[j] = join(notes, " ");
    const std::string& name = r.joints[j];
    charts.push_back({{"id", fmt::format("{}{}", error ? "error" : "torque", j + 1)},
                      {"kind", "line"},
                      {"title", error ? fmt::format("joint {}: variant − {}, palletizing cycle", name, full_name())
                                      : fmt::format("joint {}: palletizing cycle", name)},
                      {"x",
                       {{"label", is_time ? "time (s)" : "sample"},
                        {"name", is_time ? "t" : "sample"},
                        {"unit", is_time ? "s" : ""}}},
                      {"y", {{"label", error ? "torque error (N m)" : "torque (N m)"}, {"unit", "N m"}}},
                      {"t", numbers(t)},
                      {"series", std::move(series)}});
  }

  /// Whether values spanning more than two decades get a log axis; the floor below which values
  /// are drawn on its lower edge.
  static bool wants_log(const std::vector<double>& v, double& floor) {
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (const double x : v)
      if (std::isfinite(x) && x > 0) lo = std::min(lo, x), hi = std::max(hi, x);
    floor = std::max(lo, 1e-6 * hi);
    return hi > 0 && hi / lo > 100;
  }

  /// The Monte Carlo samples of every variant as a cumulative distribution (sorted errors against
  /// the fraction of samples up to each): a box plot's quartiles are where it crosses 0.25, 0.5
  /// and 0.75, and every sample is there to be pointed at.
  void sensitivity_chart() {
    std::vector<std::string> skipped;
    std::vector<double> all;
    size_t nonfinite = 0;
    std::vector<std::vector<double>> sorted(r.variants.size());
    for (size_t i = 0; i < r.variants.size(); ++i) {
      for (const double x : r.variants[i].sensitivity)
        if (std::isfinite(x)) sorted[i].push_back(100 * x);
        else ++nonfinite;
      std::sort(sorted[i].begin(), sorted[i].end());
      if (sorted[i].empty()) skipped.push_back(r.variants[i].name);
      all.insert(all.end(), sorted[i].begin(), sorted[i].end());
    }
    double floor = 0;
    sensitivity_log = wants_log(all, floor);
    json series = json::array();
    std::vector<size_t> shown;
    std::vector<std::vector<double>> samples;
    for (size_t i = 0; i < r.variants.size(); ++i)
      if (!sorted[i].empty()) shown.push_back(i), samples.push_back(sorted[i]);
    std::vector<std::string> same;
    for (const std::vector<size_t>& g : identical_curves(samples, identical_curve_tolerance(samples))) {
      const size_t i = shown[g.front()];
      std::vector<std::string> names;
      for (const size_t m : g) names.push_back(r.variants[shown[m]].name);
      if (g.size() > 1) same.push_back(join(names, " = "));
      std::vector<double> f;
      const double n = static_cast<double>(sorted[i].size());
      for (size_t k = 0; k < sorted[i].size(); ++k) f.push_back((static_cast<double>(k) + 1) / n);
      series.push_back({{"label", join(names, " = ")},
                        {"x", numbers(sorted[i])},
                        {"y", numbers(f)},
                        {"color", colour[i]},
                        {"width", i == full ? 2.5 : 1.5}});
    }
    std::vector<std::string> notes;
    if (!same.empty())
      notes.push_back(fmt::format("Identical distributions, one legend entry each: {}.", join(same, "; ")));
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no Monte Carlo samples): {}.", join(skipped, ", ")));
    if (nonfinite) notes.push_back(fmt::format("{} non-finite samples left out.", nonfinite));
    if (sensitivity_log && std::any_of(all.begin(), all.end(), [](double v) { return !(v > 0); }))
      notes.push_back("Samples of 0 have no place on the logarithmic axis and are left out.");
    sensitivity_note = join(notes, " ");
    charts.push_back(
        {{"id", "sensitivity"},
         {"kind", "line"},
         {"interaction", "xy"},
         {"title", fmt::format("Sensitivity to parameter uncertainty (Monte Carlo, {} samples)", r.options.samples)},
         {"x",
          {{"label",
            sensitivity_log ? "relative RMS prediction error (%), log scale" : "relative RMS prediction error (%)"},
           {"name", "error"},
           {"unit", "%"},
           {"log", sensitivity_log}}},
         {"y", {{"label", "fraction of the samples with a smaller or equal error"}, {"unit", ""}}},
         {"series", std::move(series)}});
  }

  void cost_chart() {
    std::vector<std::string> skipped;
    std::vector<double> xs, ys;
    for (const VariantResult& v : r.variants) {
      xs.push_back(static_cast<double>(v.ops_add) + static_cast<double>(v.ops_mul));
      for (const double y : {100 * v.sensitivity_median, 100 * v.rms_relative})
        if (std::isfinite(y)) ys.push_back(y);
    }
    double xfloor = 0, yfloor = 0;
    cost_log_x = wants_log(xs, xfloor);
    cost_log_y = wants_log(ys, yfloor);
    bool clamped = false;
    json series = json::array();
    for (size_t i = 0; i < r.variants.size(); ++i) {
      const VariantResult& v = r.variants[i];
      const double a = 100 * v.sensitivity_median, b = 100 * v.rms_relative;
      if (!std::isfinite(a) && !std::isfinite(b)) {
        skipped.push_back(v.name);
        continue;
      }
      auto shown = [&](double y) {
        if (cost_log_y && std::isfinite(y) && y < yfloor) {
          clamped = true;
          return yfloor;
        }
        return y;
      };
      series.push_back({{"label", v.name},
                        {"x", numbers({xs[i], xs[i]})},
                        {"y", numbers({shown(a), shown(b)})},
                        {"v", numbers({a, b})},
                        {"tips", {"sensitivity median", "model error"}},
                        {"point_style", {"circle", "rect"}},
                        {"fill", {colour[i], "#ffffff"}},
                        {"color", colour[i]},
                        {"line", true},
                        {"dash", {3, 3}},
                        {"width", 1}});
    }
    std::vector<std::string> notes;
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no finite errors): {}.", join(skipped, ", ")));
    if (clamped)
      notes.push_back("Errors below a millionth of the largest (e.g. a model error of 0) are drawn on the lower edge; "
                      "their tooltips give the value.");
    cost_note = join(notes, " ");
    charts.push_back({{"id", "cost"},
                      {"kind", "scatter"},
                      {"title", "Cost vs accuracy"},
                      {"x",
                       {{"label", cost_log_x ? "feedforward operations (additions + multiplications), log scale"
                                             : "feedforward operations (additions + multiplications)"},
                        {"name", "ops"},
                        {"unit", "ops"},
                        {"log", cost_log_x}}},
                      {"y",
                       {{"label", cost_log_y ? "relative RMS error (%), log scale" : "relative RMS error (%)"},
                        {"unit", "%"},
                        {"log", cost_log_y}}},
                      {"series", std::move(series)}});
  }

  /// The variants whose fitted torques coincide on every joint (for the note under the table).
  void identical_variants() {
    bool is_time = true;
    const size_t n = times(is_time).size();
    if (r.joints.empty() || n == 0 || r.variants.size() < 2) return;
    std::vector<std::vector<double>> all(r.variants.size());
    double tol = 0;
    for (size_t j = 0; j < r.joints.size(); ++j) {
      const auto c = curves(j, n, false);
      for (size_t i = 0; i < c.size(); ++i) {
        // each joint scaled by its own tolerance, so that one comparison covers all joints
        const double tj = identical_curve_tolerance(c);
        for (const double x : c[i]) all[i].push_back(tj > 0 ? x / tj : x);
      }
      tol = 1;
    }
    std::vector<std::string> same;
    for (const auto& g : identical_curves(all, tol))
      if (g.size() > 1) {
        std::vector<std::string> names;
        for (const size_t m : g) names.push_back(r.variants[m].name);
        same.push_back(join(names, " = "));
      }
    if (!same.empty())
      identical_note = fmt::format("Variants with identical fitted torques on every joint of the cycle (differences "
                                   "below 1e-9 of each joint's largest torque, rounding of the fit): {}.",
                                   join(same, "; "));
  }

  // -------------------------------------------------------------------------------------------
  // index.html

  std::string index_html(const std::string& chartjs) const {
    const study::CompareOptions& o = r.options;
    std::string h;
    auto add = [&h](std::string_view s) { h += s; };
    add(marker_line() + "\n");
    add("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    add(fmt::format("<title>loopdyn compare: {}</title>\n", esc(r.robot)));
    add("<style>\n"
        "body{font-family:\"DejaVu Sans\",Arial,Helvetica,sans-serif;color:#222;max-width:1400px;margin:1.5em "
        "auto;padding:0 1em;line-height:1.4}\n"
        "h1{font-size:1.6em}h2{font-size:1.25em;margin-top:1.8em;border-bottom:1px solid #ddd}h3{font-size:1.05em}\n"
        "table{border-collapse:collapse;margin:0.6em 0 1em;font-size:0.84em}\n"
        "th,td{border:1px solid #ccc;padding:0.2em 0.4em;text-align:right;vertical-align:top}\n"
        "th{background:#f3f3f3}th.l,td.l{text-align:left}td.l{white-space:nowrap}td.d{text-align:left;min-width:12em;"
        "max-width:30em}\n.wide{overflow-x:auto}\n"
        "table.settings th{text-align:left;font-weight:normal;background:#f7f7f7}table.settings td{text-align:left}\n"
        "figure{margin:1.2em 0}figcaption{font-size:0.9em;color:#444;max-width:62em}\n"
        "details{margin:0.25em 0}summary{cursor:pointer}ol.names{columns:4;font-size:0.85em;font-family:monospace}\n"
        ".note{font-size:0.9em;color:#555}.sw{display:inline-block;width:0.8em;height:0.8em;margin-right:0.3em;"
        "vertical-align:baseline}\n" +
        chart_style() + "</style>\n</head>\n<body>\n");
    add(fmt::format("<h1>loopdyn compare: {}</h1>\n", esc(r.robot)));
    add(fmt::format("<p>{} variants of the dynamic model compared on {} active joints ({}). The full model is "
                    "<b>{}</b>; every other variant is fitted to it by least squares.</p>\n",
                    r.variants.size(), r.joints.size(), esc(join(r.joints, ", ")), esc(full_name())));

    // settings
    add("<h2>Study settings</h2>\n<table class=\"settings\">\n");
    auto row = [&](std::string_view k, const std::string& v_html) {
      add(fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", esc(k), v_html));
    };
    row("Monte Carlo samples", fmt::format("{}", o.samples));
    row("Seed", fmt::format("{}", o.seed));
    if (o.payload_mass > 0)
      row("Payload", esc(fmt::format("{} kg, a uniform box {} × {} × {} m (along the flange frame's axes) with its "
                                     "centre of mass {} m below the origin of {}",
                                     num(o.payload_mass), num(o.payload_box.x), num(o.payload_box.y),
                                     num(o.payload_box.z), num(o.payload_offset),
                                     o.payload_frame < 0 ? std::string("the frame of the last active coordinate")
                                                         : fmt::format("frame {}", o.payload_frame))));
    else row("Payload", "none");
    row("Torque noise", esc(fmt::format("standard deviation {} % of each joint's RMS torque", num(100 * o.noise))));
    row("Parameter spreads (uniform)",
        esc(fmt::format("mass ±{} % per body, centre of mass ±{} mm per axis and body, inertia ±{} % per body",
                        num(100 * o.mass_spread), num(1000 * o.com_spread), num(100 * o.inertia_spread))));
    auto traj = [&](const study::Trajectory& t) {
      std::string s = t.description.empty() ? std::string("(no description)") : t.description;
      if (!t.t.empty()) s += fmt::format(" — {} samples over {} s", t.t.size(), num(t.t.back() - t.t.front()));
      return esc(s);
    };
    row(fmt::format("Palletizing cycle{}", r.cycle.name.empty() ? "" : " (" + r.cycle.name + ")"), traj(r.cycle));
    row(fmt::format("Exciting trajectory{}", r.exciting.name.empty() ? "" : " (" + r.exciting.name + ")"),
        traj(r.exciting));
    row("Timing", o.time_calls ? esc(r.timing_note.empty() ? std::string("(no note)") : r.timing_note)
                               : std::string("not measured"));
    if (r.seconds > 0) row("Study run time", esc(fmt::format("{} s", num(r.seconds))));
    add("</table>\n");

    // variants
    add("<h2>Variants</h2>\n<div class=\"wide\"><table>\n<tr><th class=\"l\">variant</th><th "
        "class=\"l\">description</th>"
        "<th>params</th><th>base</th><th>base (symbolic)</th><th>ops add+mul</th><th>div</th><th>fcn</th>"
        "<th>ops ratio</th><th>time (ns)</th><th>time ratio</th><th>model error (%)</th><th>max error (N m)</th>"
        "<th>sensitivity median (%)</th><th>sensitivity p95 (%)</th><th>condition</th></tr>\n");
    for (size_t i = 0; i < r.variants.size(); ++i) {
      const VariantResult& v = r.variants[i];
      double maxe = kNaN;
      for (const double e : v.max_error)
        if (std::isfinite(e)) maxe = std::isfinite(maxe) ? std::max(maxe, e) : e;
      add(fmt::format(
          "<tr><td class=\"l\"><span class=\"sw\" style=\"background:{}\"></span>{}</td><td class=\"d\">{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
          "<td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
          colour[i], esc(v.name), esc(v.description), v.parameters, v.base, v.base_symbolic,
          static_cast<long long>(v.ops_add) + v.ops_mul, v.ops_div, v.ops_fcn, sig3(v.ops_ratio),
          o.time_calls ? sig3(v.time_ns) : "–", o.time_calls ? sig3(v.time_ratio) : "–", pct(v.rms_relative),
          sig3(maxe), pct(v.sensitivity_median), pct(v.sensitivity_p95), sig3(v.condition)));
    }
    add("</table></div>\n<p class=\"note\">params: identifiable parameters before reduction; base: numeric rank of the "
        "reduced regressor; base (symbolic): rank from the symbolic regrouping composed with the assumptions. ops: "
        "operations of the generated feedforward (ratio of additions + multiplications to the full model's); time: per "
        "call of the generated feedforward. Model error: RMS error / RMS torque over all joints on the palletizing "
        "cycle "
        "after a least-squares fit to the full model; max error: the largest over the joints. Sensitivity: relative "
        "RMS "
        "prediction error over the Monte Carlo identifications with uncertain parameters and noisy torques. Condition: "
        "of the column-scaled base regressor on the exciting trajectory. Numbers to 3 significant digits.</p>\n");
    if (!identical_note.empty()) add(fmt::format("<p class=\"note\">{}</p>\n", esc(identical_note)));

    // per joint
    auto joint_table = [&](bool exciting) {
      add("<div class=\"wide\"><table>\n<tr><th class=\"l\" rowspan=\"2\">variant</th>");
      for (const std::string& j : r.joints) add(fmt::format("<th colspan=\"2\">{}</th>", esc(j)));
      add("</tr>\n<tr>");
      for (size_t j = 0; j < r.joints.size(); ++j) add("<th>RMS</th><th>max</th>");
      add("</tr>\n");
      for (const VariantResult& v : r.variants) {
        const auto& rms = exciting ? v.rms_error_exciting : v.rms_error;
        const auto& mx = exciting ? v.max_error_exciting : v.max_error;
        add(fmt::format("<tr><td class=\"l\">{}</td>", esc(v.name)));
        for (size_t j = 0; j < r.joints.size(); ++j)
          add(fmt::format("<td>{}</td><td>{}</td>", sig3(j < rms.size() ? rms[j] : kNaN),
                          sig3(j < mx.size() ? mx[j] : kNaN)));
        add("</tr>\n");
      }
      add("</table></div>\n");
    };
    add("<h2>Model error per joint (N m)</h2>\n<h3>Palletizing cycle</h3>\n");
    joint_table(false);
    const bool any_exciting = std::any_of(r.variants.begin(), r.variants.end(), [](const VariantResult& v) {
      return !v.rms_error_exciting.empty() || !v.max_error_exciting.empty();
    });
    if (any_exciting) {
      add("<h3>Exciting trajectory</h3>\n");
      joint_table(true);
    }
    add("<p class=\"note\">RMS and maximum absolute difference between each variant's fitted torques and the full "
        "model's, per joint.</p>\n");

    // base parameters
    add("<h2>Base parameters</h2>\n");
    for (const VariantResult& v : r.variants) {
      add(fmt::format("<details><summary><b>{}</b>: {} base parameters</summary>\n", esc(v.name), v.base_names.size()));
      if (v.base_names.empty()) add("<p class=\"note\">(none listed)</p>\n");
      else {
        add("<ol class=\"names\">\n");
        for (const std::string& b : v.base_names) add(fmt::format("<li>{}</li>\n", esc(b)));
        add("</ol>\n");
      }
      add("</details>\n");
    }

    // charts
    const std::string interact =
        " Drag across the chart to zoom into a range along x (a rectangle zooms both axes), double-click or "
        "&#8220;reset zoom&#8221; to go back; click a legend entry to hide or show its curve; point at a curve for "
        "its values.";
    auto figure = [&](const std::string& id, const std::string& caption) {
      add(chart_figure(id, esc(caption) + interact));
    };
    add("<h2>Plots</h2>\n<h3>Torques along the palletizing cycle</h3>\n");
    if (r.joints.empty()) add("<p class=\"note\">No active joints.</p>\n");
    if (!identical_note.empty()) add(fmt::format("<p class=\"note\">{}</p>\n", esc(identical_note)));
    for (size_t j = 0; j < r.joints.size(); ++j) {
      const std::string& jn = r.joints[j];
      figure(fmt::format("torque{}", j + 1),
             fmt::format("Joint {}: torque (N m) over time along the palletizing cycle: the full model ({}, thick "
                         "black) and every other variant's torques after the least-squares fit to it.{}",
                         jn, full_name(), torque_notes[j].empty() ? "" : " " + torque_notes[j]));
      figure(fmt::format("error{}", j + 1),
             fmt::format("Joint {}: the difference variant − {} (N m) along the same cycle: the model error each "
                         "simplifying assumption leaves after the fit.{}",
                         jn, full_name(), error_notes[j].empty() ? "" : " " + error_notes[j]));
    }
    add("<h3>Sensitivity to parameter uncertainty</h3>\n");
    figure("sensitivity",
           fmt::format("Relative RMS prediction error (%) of each variant over {} Monte Carlo identifications with "
                       "perturbed parameters and noisy torques, as a cumulative distribution: the height of a curve at "
                       "an error is the fraction of the samples with that error or less. Its median is where it "
                       "crosses 0.5, its 95th percentile where it crosses 0.95; further left is better.{}{}",
                       o.samples, sensitivity_log ? " Logarithmic scale: the values span more than two decades." : "",
                       sensitivity_note.empty() ? "" : " " + sensitivity_note));
    add("<h3>Cost vs accuracy</h3>\n");
    figure("cost",
           fmt::format("Each variant's feedforward cost (additions + multiplications of the generated code) against "
                       "its accuracy: filled circle: median sensitivity (relative RMS prediction error, %); open "
                       "square: model error (RMS error / RMS torque after the fit to the full model, %). Lower left is "
                       "better.{}{}{}",
                       cost_log_y ? " Logarithmic error axis: the values span more than two decades." : "",
                       cost_log_x ? " Logarithmic cost axis." : "", cost_note.empty() ? "" : " " + cost_note));
    add(fmt::format("<hr>\n<p class=\"note\">{} compare --report. Regenerate instead of editing. Charts: Chart.js "
                    "(MIT license, inlined below).</p>\n",
                    esc(kReportMarker)));
    add(charts_script(chartjs, charts));
    add("</body>\n</html>\n");
    return h;
  }
};

}  // namespace

std::vector<std::string> write_html_report(const CompareResult& r, const std::string& dir, bool force) {
  const fs::path d(dir.empty() ? std::string(".") : dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw InputError(
        fmt::format("error: --report {}: exists and is not a directory; choose another --report directory", dir));
  const std::string chartjs = chartjs_source();  // before anything is written: the page needs it

  Report rep(r);
  for (size_t j = 0; j < r.joints.size(); ++j) {
    rep.torque_chart(j, false);
    rep.torque_chart(j, true);
  }
  rep.sensitivity_chart();
  rep.cost_chart();
  rep.identical_variants();
  return write_owned_files("--report", dir, {{"index.html", rep.index_html(chartjs)}}, force);
}

}  // namespace loopdyn::cli
