#include "html_report.hpp"

#include "owned_files.hpp"
#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <set>
#include <string_view>
#include <system_error>
#include <utility>

#include "loopdyn/model/errors.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;
using study::CompareResult;
using study::VariantResult;
using svg::esc;
using svg::sig3;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// No "--" inside: XML does not allow it in a comment.
const std::string& marker_line() {
  static const std::string s =
      std::string("<!-- ") + kReportMarker + " compare (the report option); regenerate instead of editing. -->";
  return s;
}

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

bool any_finite(const std::vector<std::vector<double>>& tau, size_t j) {
  for (size_t k = 0; k < tau.size(); ++k)
    if (std::isfinite(at(tau, k, j))) return true;
  return false;
}

// ---------------------------------------------------------------------------------------------
// The report: one object per CompareResult, one method per file

struct Report {
  const CompareResult& r;
  size_t full = 0;                                     ///< index of the full model's variant
  std::vector<svg::Style> styles;                      ///< per variant
  std::vector<std::string> torque_files, error_files;  ///< per joint
  std::vector<std::string> torque_notes, error_notes;  ///< per joint (for the captions)
  std::string sensitivity_note, cost_note;
  bool sensitivity_log = false, cost_log_x = false, cost_log_y = false;

  explicit Report(const CompareResult& res) : r(res) {
    for (size_t i = 0; i < r.variants.size(); ++i)
      if (r.variants[i].name == "full") {
        full = i;
        break;
      }
    size_t k = 0;
    for (size_t i = 0; i < r.variants.size(); ++i) {
      svg::Style st;
      if (i != full) {
        st.colour = svg::kPalette[k % 10];
        if (k >= 10) st.dash = k >= 20 ? "2 2" : "6 3";
        ++k;
      }
      styles.push_back(st);
    }
    std::set<std::string> taken{"index.html", "sensitivity.svg", "cost_accuracy.svg"};
    for (size_t j = 0; j < r.joints.size(); ++j) {
      std::string stem;
      for (const char c : r.joints[j]) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                        c == '-' || c == '.';
        stem += ok ? c : '_';
      }
      if (stem.empty() || stem.find_first_not_of('.') == std::string::npos) stem = fmt::format("joint{}", j + 1);
      std::string unique = stem;
      auto lower = [](std::string t) {
        for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return t;
      };
      for (int n = 2;
           taken.count(lower("torque_" + unique + ".svg")) || taken.count(lower("torque_error_" + unique + ".svg"));
           ++n)
        unique = fmt::format("{}_{}", stem, n);
      torque_files.push_back("torque_" + unique + ".svg");
      error_files.push_back("torque_error_" + unique + ".svg");
      taken.insert(lower(torque_files.back()));
      taken.insert(lower(error_files.back()));
    }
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

  std::string torque_svg(size_t j, bool error) {
    bool is_time = true;
    const std::vector<double> t = times(is_time);
    std::vector<svg::Series> series;
    std::vector<std::string> skipped;
    const bool have_full = any_finite(r.tau_full, j);
    if (!error) {
      svg::Series f;
      f.name = full_name();
      f.width = 3;
      f.x = t;
      for (size_t k = 0; k < t.size(); ++k) f.y.push_back(at(r.tau_full, k, j));
      if (have_full) series.push_back(std::move(f));
      else skipped.push_back(full_name() + " (tau_full)");
    }
    for (size_t i = 0; i < r.variants.size(); ++i) {
      if (i == full) continue;
      const VariantResult& v = r.variants[i];
      if (!any_finite(v.tau, j) || (error && !have_full)) {
        skipped.push_back(v.name);
        continue;
      }
      svg::Series se;
      se.name = v.name;
      se.style = styles[i];
      se.width = 1.5;
      se.x = t;
      for (size_t k = 0; k < t.size(); ++k)
        se.y.push_back(error ? at(v.tau, k, j) - at(r.tau_full, k, j) : at(v.tau, k, j));
      series.push_back(std::move(se));
    }
    std::vector<std::string> notes;
    if (!skipped.empty()) {
      const std::string note = fmt::format("Not shown (no {}torques): {}.",
                                           error && !have_full ? "full-model " : "fitted ", join(skipped, ", "));
      notes.push_back(note);
      (error ? error_notes : torque_notes)[j] = note;
    }
    const std::string& name = r.joints[j];
    const svg::PlotText text{error ? fmt::format("joint {}: variant − {}, palletizing cycle", name, full_name())
                                   : fmt::format("joint {}: palletizing cycle", name),
                             is_time ? "time (s)" : "sample", error ? "torque error (N m)" : "torque (N m)", notes};
    return svg::line_plot(text, series, error, t).str(marker_line());
  }

  std::string sensitivity_svg() {
    std::vector<svg::BoxCategory> categories;
    std::vector<std::string> skipped;
    std::vector<double> all;
    size_t nonfinite = 0;
    for (size_t i = 0; i < r.variants.size(); ++i) {
      svg::BoxCategory c{r.variants[i].name, styles[i].colour, std::nullopt};
      std::vector<double> d;
      for (const double x : r.variants[i].sensitivity)
        if (std::isfinite(x)) d.push_back(100 * x);
        else ++nonfinite;
      if (d.empty()) {
        skipped.push_back(r.variants[i].name);
      } else {
        std::sort(d.begin(), d.end());
        c.box = svg::box_stats(d);
        all.insert(all.end(), d.begin(), d.end());
      }
      categories.push_back(std::move(c));
    }
    const svg::Axis y = svg::data_axis(all, true, 0.05);
    sensitivity_log = y.log;
    std::vector<std::string> notes;
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no Monte Carlo samples): {}.", join(skipped, ", ")));
    if (nonfinite) notes.push_back(fmt::format("{} non-finite samples left out.", nonfinite));
    if (y.log && std::any_of(all.begin(), all.end(), [&](double v) { return y.below(v); }))
      notes.push_back("Samples below the axis range are drawn on its lower edge.");
    sensitivity_note = join(notes, " ");
    const svg::PlotText text{
        fmt::format("Sensitivity to parameter uncertainty (Monte Carlo, {} samples)", r.options.samples), "",
        y.log ? "relative RMS prediction error (%), log scale" : "relative RMS prediction error (%)", notes};
    return svg::box_plot(text, "%", categories, y).str(marker_line());
  }

  std::string cost_svg() {
    std::vector<svg::PairedPoint> pts;
    std::vector<double> xs, ys;
    std::vector<std::string> skipped;
    for (size_t i = 0; i < r.variants.size(); ++i) {
      const VariantResult& v = r.variants[i];
      const double x = static_cast<double>(v.ops_add) + static_cast<double>(v.ops_mul);
      const double a = 100 * v.sensitivity_median, b = 100 * v.rms_relative;
      if (!std::isfinite(a) && !std::isfinite(b)) {
        skipped.push_back(v.name);
        continue;
      }
      pts.push_back({v.name, styles[i].colour, x, a, b});
      xs.push_back(x);
      if (std::isfinite(a)) ys.push_back(a);
      if (std::isfinite(b)) ys.push_back(b);
    }
    const svg::Axis x = svg::data_axis(xs, true, 0.08, 6);
    const svg::Axis y = svg::data_axis(ys, true, 0.08, 6);
    cost_log_x = x.log;
    cost_log_y = y.log;
    std::vector<std::string> notes;
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no finite errors): {}.", join(skipped, ", ")));
    if (y.log && std::any_of(ys.begin(), ys.end(), [&](double v) { return y.below(v); }))
      notes.push_back("Values below the axis range (e.g. a model error of 0) are drawn on its lower edge.");
    if (x.log && std::any_of(xs.begin(), xs.end(), [&](double v) { return x.below(v); }))
      notes.push_back("Operation counts below the axis range are drawn on its left edge.");
    cost_note = join(notes, " ");
    const svg::PlotText text{"Cost vs accuracy",
                             x.log ? "feedforward operations (additions + multiplications), log scale"
                                   : "feedforward operations (additions + multiplications)",
                             y.log ? "relative RMS error (%), log scale" : "relative RMS error (%)", notes};
    return svg::paired_scatter(text, "sensitivity median: relative RMS prediction error under parameter uncertainty",
                               "model error: RMS error / RMS torque after the fit to the full model", pts, x, y)
        .str(marker_line());
  }

  // -------------------------------------------------------------------------------------------
  // index.html

  std::string index_html() const {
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
        "figure{margin:1.2em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}\n"
        "figcaption{font-size:0.9em;color:#444;max-width:62em}\n"
        "details{margin:0.25em 0}summary{cursor:pointer}ol.names{columns:4;font-size:0.85em;font-family:monospace}\n"
        ".note{font-size:0.9em;color:#555}.sw{display:inline-block;width:0.8em;height:0.8em;margin-right:0.3em;"
        "vertical-align:baseline}\n"
        "</style>\n</head>\n<body>\n");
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
          styles[i].colour, esc(v.name), esc(v.description), v.parameters, v.base, v.base_symbolic,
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

    // figures
    auto figure = [&](const std::string& file, const std::string& alt, const std::string& caption) {
      add(fmt::format("<figure><img src=\"{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n", esc(file), esc(alt),
                      esc(caption)));
    };
    add("<h2>Plots</h2>\n<h3>Torques along the palletizing cycle</h3>\n");
    if (r.joints.empty()) add("<p class=\"note\">No active joints.</p>\n");
    for (size_t j = 0; j < r.joints.size(); ++j) {
      const std::string& jn = r.joints[j];
      figure(torque_files[j], "torques of joint " + jn,
             fmt::format("Joint {}: torque (N m) over time along the palletizing cycle: the full model ({}, thick "
                         "black) and every other variant's torques after the least-squares fit to it.{}",
                         jn, full_name(), torque_notes[j].empty() ? "" : " " + torque_notes[j]));
      figure(error_files[j], "torque errors of joint " + jn,
             fmt::format("Joint {}: the difference variant − {} (N m) along the same cycle: the model error each "
                         "simplifying assumption leaves after the fit.{}",
                         jn, full_name(), error_notes[j].empty() ? "" : " " + error_notes[j]));
    }
    add("<h3>Sensitivity to parameter uncertainty</h3>\n");
    figure("sensitivity.svg", "box plots of the sensitivity",
           fmt::format("Relative RMS prediction error (%) of each variant over {} Monte Carlo identifications with "
                       "perturbed parameters and noisy torques. Box: 25th to 75th percentile; black line: median; "
                       "whiskers: 2.5th and 97.5th percentiles; dots: samples beyond the whiskers (at most 200 per "
                       "variant shown, evenly thinned); diamond: 95th percentile.{}{}",
                       o.samples, sensitivity_log ? " Logarithmic scale: the values span more than two decades." : "",
                       sensitivity_note.empty() ? "" : " " + sensitivity_note));
    add("<h3>Cost vs accuracy</h3>\n");
    figure("cost_accuracy.svg", "cost versus accuracy",
           fmt::format("Each variant's feedforward cost (additions + multiplications of the generated code) against "
                       "its accuracy: filled circle: median sensitivity (relative RMS prediction error, %); open "
                       "square: model error (RMS error / RMS torque after the fit to the full model, %). Lower left is "
                       "better.{}{}{}",
                       cost_log_y ? " Logarithmic error axis: the values span more than two decades." : "",
                       cost_log_x ? " Logarithmic cost axis." : "", cost_note.empty() ? "" : " " + cost_note));
    add(fmt::format("<hr>\n<p class=\"note\">{} compare --report. Regenerate instead of editing.</p>\n",
                    esc(kReportMarker)));
    add("</body>\n</html>\n");
    return h;
  }
};

// ---------------------------------------------------------------------------------------------
// Files

}  // namespace

std::vector<std::string> write_html_report(const CompareResult& r, const std::string& dir, bool force) {
  const fs::path d(dir.empty() ? std::string(".") : dir);
  std::error_code ec;
  if (fs::exists(d, ec) && !fs::is_directory(d, ec))
    throw InputError(
        fmt::format("error: --report {}: exists and is not a directory; choose another --report directory", dir));

  Report rep(r);
  std::vector<std::pair<std::string, std::string>> files;  // name, text
  for (size_t j = 0; j < r.joints.size(); ++j) {
    files.emplace_back(rep.torque_files[j], rep.torque_svg(j, false));
    files.emplace_back(rep.error_files[j], rep.torque_svg(j, true));
  }
  files.emplace_back("sensitivity.svg", rep.sensitivity_svg());
  files.emplace_back("cost_accuracy.svg", rep.cost_svg());
  files.emplace_back("index.html", rep.index_html());  // last: uses the notes of the plots

  return write_owned_files("--report", dir, files, force);
}

}  // namespace loopdyn::cli
