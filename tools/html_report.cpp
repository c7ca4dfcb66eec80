#include "html_report.hpp"

#include "owned_files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// No "--" inside: XML does not allow it in a comment.
const std::string& marker_line() {
  static const std::string s =
      std::string("<!-- ") + kReportMarker + " compare (the report option); regenerate instead of editing. -->";
  return s;
}

// ---------------------------------------------------------------------------------------------
// Text

/// Escapes text for HTML and XML (content and attribute values); control characters that XML
/// does not allow become spaces.
std::string esc(std::string_view s) {
  std::string o;
  o.reserve(s.size() + 8);
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t')
          o += ' ';
        else
          o += c;
    }
  }
  return o;
}

/// Three significant digits, plain notation between 1e-3 and 1e6; "–" for a non-finite value.
std::string sig3(double v) {
  if (!std::isfinite(v)) return "–";
  if (v == 0) return "0";
  int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  double scale = std::pow(10.0, e - 2);
  const double rv = std::round(v / scale) * scale;
  e = static_cast<int>(std::floor(std::log10(std::abs(rv))));
  if (e < -3 || e >= 6) return fmt::format("{:.2e}", rv);
  return fmt::format("{:.{}f}", rv, std::max(0, 2 - e));
}

std::string pct(double fraction) { return sig3(100 * fraction); }

/// Up to four significant digits without trailing zeros (settings: 1.2, 10, 0.01).
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("–"); }

/// Approximate width of `s` in pixels at font size `fs` (UTF-8 code points x 0.6 em).
double text_w(std::string_view s, double fs = 12) {
  int n = 0;
  for (const char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return 0.6 * fs * n;
}

std::string join(const std::vector<std::string>& v, std::string_view sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? std::string(sep) : "") + v[i];
  return s;
}

// ---------------------------------------------------------------------------------------------
// Axes

struct Axis {
  double lo = 0, hi = 1;  ///< data range shown (log: positive)
  bool log = false;
  double p0 = 0, p1 = 1;  ///< pixel positions of lo and hi
  double step = 1;        ///< linear: tick spacing
  std::vector<double> major, minor;

  double map(double v) const {
    double t = 0;
    if (log) {
      const double a = std::log10(lo), b = std::log10(hi);
      t = (std::log10(std::max(v, lo)) - a) / (b - a);
    } else {
      t = (v - lo) / (hi - lo);
    }
    if (!std::isfinite(t)) t = 0;
    t = std::clamp(t, -0.05, 1.05);
    return p0 + t * (p1 - p0);
  }
  /// Whether v lies below the range of a logarithmic axis (drawn on its lower edge).
  bool below(double v) const { return log && v < lo * (1 - 1e-12); }

  std::string label(double v) const {
    if (log) {
      const int k = static_cast<int>(std::lround(std::log10(v)));
      if (k >= 0 && k <= 5) return fmt::format("{:.0f}", std::pow(10.0, k));
      if (k < 0 && k >= -4) return fmt::format("{:.{}f}", std::pow(10.0, k), -k);
      return fmt::format("1e{}", k);
    }
    if (std::abs(v) < 1e-9 * step) return "0";
    if (std::abs(v) >= 1e6 || step < 1e-5) return fmt::format("{:g}", v);
    const int dec = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    return fmt::format("{:.{}f}", v, dec);
  }
  double max_label_w() const {
    double w = 0;
    for (const double v : major) w = std::max(w, text_w(label(v)));
    return w;
  }
};

double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/// A linear axis over [lo, hi] widened by `pad` of the range (not below zero for non-negative
/// data), with nice ticks; constant data get +-10 % (or +-1 around zero).
Axis linear_axis(double lo, double hi, double pad, int n_ticks) {
  Axis a;
  if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi) lo = 0, hi = 1;
  const double big = std::max(std::abs(lo), std::abs(hi));
  if (hi - lo <= 1e-12 * big || hi == lo) {
    const double d = big > 0 ? 0.1 * big : 1;
    lo -= d;
    hi += d;
  } else {
    const double d = pad * (hi - lo);
    lo = (lo >= 0 && lo - d < 0) ? 0 : lo - d;
    hi += d;
  }
  a.step = nice_step((hi - lo) / n_ticks);
  const double i0 = std::floor(lo / a.step + 1e-9), i1 = std::ceil(hi / a.step - 1e-9);
  a.lo = i0 * a.step;
  a.hi = std::max(i1, i0 + 1) * a.step;
  for (double i = i0; i <= i1 + 0.5 && a.major.size() < 60; ++i) a.major.push_back(i * a.step);
  return a;
}

/// A logarithmic axis over whole decades around [lo, hi] (lo > 0), with minor ticks at 2..9 when
/// it spans at most six decades and at most about eight labelled decades.
Axis log_axis(double lo, double hi) {
  Axis a;
  a.log = true;
  const int d0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int d1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (d1 <= d0) d1 = d0 + 1;
  a.lo = std::pow(10.0, d0);
  a.hi = std::pow(10.0, d1);
  const int every = (d1 - d0 + 7) / 8;
  for (int k = d0; k <= d1; ++k) {
    if ((k - d0) % every == 0) a.major.push_back(std::pow(10.0, k));
    if (k < d1 && d1 - d0 <= 6)
      for (int m = 2; m <= 9; ++m) a.minor.push_back(m * std::pow(10.0, k));
  }
  return a;
}

/// The axis for the finite `values`: logarithmic when `allow_log` and the positive values span
/// more than two decades (at most eight decades are shown; smaller values sit on the lower edge),
/// else linear.
Axis data_axis(const std::vector<double>& values, bool allow_log, double pad, int n_ticks = 6) {
  double lo = kInf, hi = -kInf, minpos = kInf;
  for (const double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (v > 0) minpos = std::min(minpos, v);
  }
  if (lo > hi) return linear_axis(0, 1, 0, n_ticks);
  if (allow_log && std::isfinite(minpos) && hi / minpos > 100) return log_axis(std::max(minpos, hi * 1e-8), hi);
  return linear_axis(lo, hi, pad, n_ticks);
}

// ---------------------------------------------------------------------------------------------
// SVG

const char* const kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

struct Style {
  std::string colour = "#000000";
  std::string dash;  ///< stroke-dasharray, empty: solid
};

std::string dash_attr(const Style& s) {
  return s.dash.empty() ? std::string() : fmt::format(" stroke-dasharray=\"{}\"", s.dash);
}

class Svg {
 public:
  double w = 800, h = 400;

  template <typename... T>
  void add(fmt::format_string<T...> f, T&&... args) {
    fmt::format_to(std::back_inserter(body_), f, std::forward<T>(args)...);
  }
  void text(double x, double y, std::string_view s, std::string_view attrs = "") {
    add("<text x=\"{:.1f}\" y=\"{:.1f}\"{}{}>{}</text>\n", x, y, attrs.empty() ? "" : " ", attrs, esc(s));
  }
  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
            std::string_view extra = "") {
    add("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{:g}\"{}/>\n", x1,
        y1, x2, y2, stroke, width, extra);
  }
  void title(std::string_view s) { text(w / 2, 24, s, "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\""); }
  void notes(const std::vector<std::string>& lines, double y) {
    for (const std::string& l : lines) {
      text(12, y, l, "font-size=\"11\" fill=\"#555\"");
      y += 15;
    }
  }
  std::string str() const {
    return marker_line() + "\n" +
           fmt::format(
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
               "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" "
               "font-size=\"12\">\n<rect x=\"0\" y=\"0\" width=\"{0:.0f}\" height=\"{1:.0f}\" fill=\"#ffffff\"/>\n",
               w, h) +
           body_ + "</svg>\n";
  }

 private:
  std::string body_;
};

/// Grid, frame, ticks and labels of the plot area [x.p0, x.p1] x [y.p1, y.p0]; the x axis only
/// when `x_numeric`. Also defines the clip path "plotarea".
void draw_axes(Svg& s, const Axis& x, const Axis& y, std::string_view xlabel, std::string_view ylabel,
               bool x_numeric = true) {
  const double L = x.p0, R = x.p1, B = y.p0, T = y.p1;
  s.add(
      "<defs><clipPath id=\"plotarea\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
      "height=\"{:.1f}\"/></clipPath></defs>\n",
      L, T, R - L, B - T);
  for (const double v : y.major) s.line(L, y.map(v), R, y.map(v), "#dddddd", 1);
  if (x_numeric) {
    for (const double v : x.major) s.line(x.map(v), T, x.map(v), B, "#dddddd", 1);
  }
  s.add(
      "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#444444\" "
      "stroke-width=\"1\"/>\n",
      L, T, R - L, B - T);
  for (const double v : y.minor) s.line(L - 3, y.map(v), L, y.map(v), "#444444", 1);
  for (const double v : y.major) {
    s.line(L - 5, y.map(v), L, y.map(v), "#444444", 1);
    s.text(L - 8, y.map(v) + 4, y.label(v), "text-anchor=\"end\"");
  }
  if (x_numeric) {
    for (const double v : x.minor) s.line(x.map(v), B, x.map(v), B + 3, "#444444", 1);
    for (const double v : x.major) {
      s.line(x.map(v), B, x.map(v), B + 5, "#444444", 1);
      s.text(x.map(v), B + 18, x.label(v), "text-anchor=\"middle\"");
    }
    s.text((L + R) / 2, B + 38, xlabel, "text-anchor=\"middle\"");
  }
  const double yx = L - 8 - y.max_label_w() - 12;
  s.add("<text transform=\"translate({:.1f},{:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n", yx, (T + B) / 2,
        esc(ylabel));
}

struct Series {
  std::string name;
  Style style;
  double width = 1.5;
  std::vector<double> x, y;  ///< non-finite: a gap
};

/// One polyline per run of finite points; runs with more points than pixel columns are reduced
/// to first, minimum, maximum and last per column (the shape is kept).
void draw_series(Svg& s, const Axis& x, const Axis& y, const Series& se) {
  std::vector<std::pair<double, double>> run;
  auto flush = [&] {
    if (run.size() == 1) {
      s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:g}\" fill=\"{}\"/>\n", run[0].first, run[0].second,
            std::max(1.5, se.width), se.style.colour);
    } else if (run.size() > 1) {
      std::vector<size_t> keep;
      if (run.size() > 2 * static_cast<size_t>(std::abs(x.p1 - x.p0))) {
        for (size_t i = 0; i < run.size();) {
          const double col = std::floor(run[i].first);
          size_t j = i, imin = i, imax = i;
          for (; j < run.size() && std::floor(run[j].first) == col; ++j) {
            if (run[j].second < run[imin].second) imin = j;
            if (run[j].second > run[imax].second) imax = j;
          }
          size_t pick[4] = {i, std::min(imin, imax), std::max(imin, imax), j - 1};
          for (const size_t p : pick)
            if (keep.empty() || keep.back() < p) keep.push_back(p);
          i = j;
        }
      } else {
        for (size_t i = 0; i < run.size(); ++i) keep.push_back(i);
      }
      std::string pts;
      for (const size_t i : keep)
        fmt::format_to(std::back_inserter(pts), "{}{:.1f},{:.1f}", pts.empty() ? "" : " ", run[i].first, run[i].second);
      s.add("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"{:g}\" stroke-linejoin=\"round\"{} points=\"{}\"/>\n",
            se.style.colour, se.width, dash_attr(se.style), pts);
    }
    run.clear();
  };
  const size_t n = std::min(se.x.size(), se.y.size());
  for (size_t k = 0; k < n; ++k) {
    if (std::isfinite(se.x[k]) && std::isfinite(se.y[k]))
      run.emplace_back(x.map(se.x[k]), y.map(se.y[k]));
    else
      flush();
  }
  flush();
}

/// Time series with a legend on the right and notes below.
std::string line_plot(const std::string& title, const std::string& xlabel, const std::string& ylabel,
                      const std::vector<Series>& series, std::vector<std::string> notes, bool zero_line,
                      const std::vector<double>& x_hint) {
  double xlo = kInf, xhi = -kInf, ylo = kInf, yhi = -kInf;
  for (const Series& se : series)
    for (size_t k = 0; k < std::min(se.x.size(), se.y.size()); ++k)
      if (std::isfinite(se.x[k]) && std::isfinite(se.y[k])) {
        xlo = std::min(xlo, se.x[k]);
        xhi = std::max(xhi, se.x[k]);
        ylo = std::min(ylo, se.y[k]);
        yhi = std::max(yhi, se.y[k]);
      }
  if (xlo > xhi) {
    notes.push_back("No data to plot.");
    xlo = 0, xhi = 1, ylo = -1, yhi = 1;
    for (const double t : x_hint)  // the time range all the same
      if (std::isfinite(t)) xlo = std::min(xlo, t), xhi = std::max(xhi, t);
  }
  if (zero_line) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
  Axis x = linear_axis(xlo, xhi, 0, 8);
  Axis y = linear_axis(ylo, yhi, 0.04, 6);

  double name_w = 0;
  for (const Series& se : series) name_w = std::max(name_w, text_w(se.name));
  const double left = 16 + 12 + y.max_label_w() + 12, top = 44, plot_w = 700, plot_h = 320;
  const double legend_x = left + plot_w + 16, legend_w = 44 + name_w, legend_h = 10 + 18.0 * series.size();
  Svg s;
  s.w = legend_x + legend_w + 12;
  const double bottom = top + plot_h;
  s.h = std::max(bottom + 56 + 15.0 * notes.size(), top + legend_h + 12);
  x.p0 = left, x.p1 = left + plot_w;
  y.p0 = bottom, y.p1 = top;
  s.title(title);
  draw_axes(s, x, y, xlabel, ylabel);
  s.add("<g clip-path=\"url(#plotarea)\">\n");
  if (zero_line && y.lo < 0 && y.hi > 0) s.line(x.p0, y.map(0), x.p1, y.map(0), "#888888", 1);
  for (const Series& se : series) draw_series(s, x, y, se);
  s.add("</g>\n");
  // legend
  if (!series.empty()) {
    s.add(
        "<g class=\"legend\">\n<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#ffffff\" "
        "stroke=\"#bbbbbb\"/>\n",
        legend_x, top, legend_w, legend_h);
    for (size_t i = 0; i < series.size(); ++i) {
      const double ly = top + 14 + 18.0 * i;
      s.line(legend_x + 8, ly, legend_x + 32, ly, series[i].style.colour, std::max(series[i].width, 2.0),
             dash_attr(series[i].style));
      s.text(legend_x + 38, ly + 4, series[i].name);
    }
    s.add("</g>\n");
  }
  s.notes(notes, bottom + 58);
  return s.str();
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

/// Type-7 quantile of sorted data (linear interpolation).
double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

struct Report {
  const CompareResult& r;
  size_t full = 0;                                     ///< index of the full model's variant
  std::vector<Style> styles;                           ///< per variant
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
      Style st;
      if (i != full) {
        st.colour = kPalette[k % 10];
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
    std::vector<Series> series;
    std::vector<std::string> skipped;
    const bool have_full = any_finite(r.tau_full, j);
    if (!error) {
      Series f;
      f.name = full_name();
      f.width = 3;
      f.x = t;
      for (size_t k = 0; k < t.size(); ++k) f.y.push_back(at(r.tau_full, k, j));
      if (have_full)
        series.push_back(std::move(f));
      else
        skipped.push_back(full_name() + " (tau_full)");
    }
    for (size_t i = 0; i < r.variants.size(); ++i) {
      if (i == full) continue;
      const VariantResult& v = r.variants[i];
      if (!any_finite(v.tau, j) || (error && !have_full)) {
        skipped.push_back(v.name);
        continue;
      }
      Series se;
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
    return error ? line_plot(fmt::format("joint {}: variant − {}, palletizing cycle", name, full_name()),
                             is_time ? "time (s)" : "sample", "torque error (N m)", series, notes, true, t)
                 : line_plot(fmt::format("joint {}: palletizing cycle", name), is_time ? "time (s)" : "sample",
                             "torque (N m)", series, notes, false, t);
  }

  std::string sensitivity_svg() {
    struct Box {
      size_t v;
      double q1, med, q3, wlo, whi, p95;
      std::vector<double> beyond;
      size_t n;
    };
    std::vector<Box> boxes;
    std::vector<std::string> skipped;
    std::vector<double> all;
    size_t nonfinite = 0;
    for (size_t i = 0; i < r.variants.size(); ++i) {
      std::vector<double> d;
      for (const double x : r.variants[i].sensitivity)
        if (std::isfinite(x))
          d.push_back(100 * x);
        else
          ++nonfinite;
      if (d.empty()) {
        skipped.push_back(r.variants[i].name);
        continue;
      }
      std::sort(d.begin(), d.end());
      Box b{i,
            quantile(d, 0.25),
            quantile(d, 0.5),
            quantile(d, 0.75),
            quantile(d, 0.025),
            quantile(d, 0.975),
            quantile(d, 0.95),
            {},
            d.size()};
      std::vector<double> out;
      for (const double x : d)
        if (x < b.wlo || x > b.whi) out.push_back(x);
      if (out.size() > 200) {
        for (size_t k = 0; k < 200; ++k) b.beyond.push_back(out[(k * (out.size() - 1) + 99) / 199]);
      } else {
        b.beyond = out;
      }
      all.insert(all.end(), d.begin(), d.end());
      boxes.push_back(std::move(b));
    }
    Axis y = data_axis(all, true, 0.05);
    sensitivity_log = y.log;
    std::vector<std::string> notes;
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no Monte Carlo samples): {}.", join(skipped, ", ")));
    if (nonfinite) notes.push_back(fmt::format("{} non-finite samples left out.", nonfinite));
    if (y.log && std::any_of(all.begin(), all.end(), [&](double v) { return y.below(v); }))
      notes.push_back("Samples below the axis range are drawn on its lower edge.");
    sensitivity_note = join(notes, " ");

    const size_t n = r.variants.size();
    double name_w = 0;
    for (const VariantResult& v : r.variants) name_w = std::max(name_w, text_w(v.name));
    double slot = std::clamp(name_w + 16, 70.0, 150.0);
    const double plot_w = std::max(slot * std::max<size_t>(n, 1), 620.0);
    slot = plot_w / static_cast<double>(std::max<size_t>(n, 1));
    const bool rotate = name_w > slot - 8;
    const double label_h = rotate ? 0.6 * name_w + 24 : 26;
    const double left = 16 + 12 + y.max_label_w() + 12, top = 70, plot_h = 340;
    Svg s;
    s.w = left + plot_w + 20;
    const double bottom = top + plot_h;
    s.h = bottom + label_h + 12 + 15.0 * notes.size();
    Axis x;  // categorical: only its pixels are used
    x.p0 = left, x.p1 = left + plot_w;
    y.p0 = bottom, y.p1 = top;
    s.title(fmt::format("Sensitivity to parameter uncertainty (Monte Carlo, {} samples)", r.options.samples));
    // symbol legend
    {
      double lx = left;
      const double ly = 48;
      s.add("<g class=\"legend\">\n");
      s.add(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"10\" fill=\"#888888\" fill-opacity=\"0.25\" "
          "stroke=\"#444444\"/>\n",
          lx, ly - 9);
      s.text(lx + 19, ly, "quartiles");
      lx += 19 + text_w("quartiles") + 16;
      s.line(lx, ly - 4, lx + 16, ly - 4, "#000000", 2.5);
      s.text(lx + 21, ly, "median");
      lx += 21 + text_w("median") + 16;
      s.line(lx + 6, ly - 10, lx + 6, ly + 2, "#444444", 1.2);
      s.line(lx + 2, ly - 10, lx + 10, ly - 10, "#444444", 1.2);
      s.line(lx + 2, ly + 2, lx + 10, ly + 2, "#444444", 1.2);
      s.text(lx + 16, ly, "whiskers: 2.5th–97.5th percentile");
      lx += 16 + text_w("whiskers: 2.5th–97.5th percentile") + 16;
      s.add(
          "<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#ffffff\" "
          "stroke=\"#000000\" stroke-width=\"1.3\"/>\n",
          lx + 5, ly - 9, lx + 10, ly - 4, lx + 5, ly + 1, lx, ly - 4);
      s.text(lx + 15, ly, "p95");
      lx += 15 + text_w("p95") + 16;
      s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2\" fill=\"#444444\"/>\n", lx + 3, ly - 4);
      s.text(lx + 10, ly, "beyond the whiskers");
      s.add("</g>\n");
    }
    draw_axes(s, x, y, "", y.log ? "relative RMS prediction error (%), log scale" : "relative RMS prediction error (%)",
              false);
    for (size_t i = 0; i < n; ++i) {
      const double cx = left + slot * (static_cast<double>(i) + 0.5);
      s.line(cx, bottom, cx, bottom + 5, "#444444", 1);
      if (rotate)
        s.add("<text transform=\"translate({:.1f},{:.1f}) rotate(-35)\" text-anchor=\"end\">{}</text>\n", cx + 4,
              bottom + 16, esc(r.variants[i].name));
      else
        s.text(cx, bottom + 18, r.variants[i].name, "text-anchor=\"middle\"");
    }
    s.add("<g clip-path=\"url(#plotarea)\">\n");
    for (const Box& b : boxes) {
      const double cx = left + slot * (static_cast<double>(b.v) + 0.5), bw = std::min(0.5 * slot, 60.0);
      const std::string& c = styles[b.v].colour;
      s.line(cx, y.map(b.wlo), cx, y.map(b.q1), c, 1.3);
      s.line(cx, y.map(b.q3), cx, y.map(b.whi), c, 1.3);
      s.line(cx - bw / 4, y.map(b.wlo), cx + bw / 4, y.map(b.wlo), c, 1.3);
      s.line(cx - bw / 4, y.map(b.whi), cx + bw / 4, y.map(b.whi), c, 1.3);
      const double yt = y.map(b.q3), yb = y.map(b.q1);
      s.add(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.25\" "
          "stroke=\"{}\" stroke-width=\"1.5\"/>\n",
          cx - bw / 2, yt, bw, std::max(yb - yt, 0.5), c, c);
      s.line(cx - bw / 2, y.map(b.med), cx + bw / 2, y.map(b.med), "#000000", 2.5);
      for (size_t k = 0; k < b.beyond.size(); ++k) {
        const double jitter = (std::fmod(static_cast<double>(k) * 0.618034, 1.0) - 0.5) * bw * 0.5;
        s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.8\" fill=\"{}\" fill-opacity=\"0.7\"/>\n", cx + jitter,
              y.map(b.beyond[k]), c);
      }
      const double py = y.map(b.p95);
      s.add(
          "<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#ffffff\" "
          "stroke=\"#000000\" stroke-width=\"1.3\"><title>p95 {} %</title></polygon>\n",
          cx, py - 5, cx + 5, py, cx, py + 5, cx - 5, py, sig3(b.p95));
    }
    s.add("</g>\n");
    for (size_t i = 0; i < n; ++i)
      if (std::none_of(boxes.begin(), boxes.end(), [&](const Box& b) { return b.v == i; }))
        s.text(left + slot * (static_cast<double>(i) + 0.5), (top + bottom) / 2, "no samples",
               "text-anchor=\"middle\" fill=\"#888888\" font-style=\"italic\"");
    s.notes(notes, bottom + label_h + 14);
    return s.str();
  }

  std::string cost_svg() {
    struct Pt {
      size_t v;
      double x, ys, ym;
    };
    std::vector<Pt> pts;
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
      pts.push_back({i, x, a, b});
      xs.push_back(x);
      if (std::isfinite(a)) ys.push_back(a);
      if (std::isfinite(b)) ys.push_back(b);
    }
    Axis x = data_axis(xs, true, 0.08, 6);
    Axis y = data_axis(ys, true, 0.08, 6);
    cost_log_x = x.log;
    cost_log_y = y.log;
    std::vector<std::string> notes;
    if (!skipped.empty()) notes.push_back(fmt::format("Not shown (no finite errors): {}.", join(skipped, ", ")));
    if (y.log && std::any_of(ys.begin(), ys.end(), [&](double v) { return y.below(v); }))
      notes.push_back("Values below the axis range (e.g. a model error of 0) are drawn on its lower edge.");
    if (x.log && std::any_of(xs.begin(), xs.end(), [&](double v) { return x.below(v); }))
      notes.push_back("Operation counts below the axis range are drawn on its left edge.");
    cost_note = join(notes, " ");

    const double left = 16 + 12 + y.max_label_w() + 12, top = 80, plot_w = 680, plot_h = 380;
    Svg s;
    s.w = left + plot_w + 30;
    const double bottom = top + plot_h;
    s.h = bottom + 56 + 15.0 * notes.size();
    x.p0 = left, x.p1 = left + plot_w;
    y.p0 = bottom, y.p1 = top;
    s.title("Cost vs accuracy");
    {
      const double lx = left, ly = 46;
      s.add("<g class=\"legend\">\n");
      s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"#666666\"/>\n", lx + 5.5, ly - 4);
      s.text(lx + 17, ly, "sensitivity median: relative RMS prediction error under parameter uncertainty");
      s.add(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"#ffffff\" stroke=\"#666666\" "
          "stroke-width=\"2\"/>\n",
          lx, ly + 16 - 9.5);
      s.text(lx + 17, ly + 16, "model error: RMS error / RMS torque after the fit to the full model");
      s.add("</g>\n");
    }
    draw_axes(s, x, y,
              x.log ? "feedforward operations (additions + multiplications), log scale"
                    : "feedforward operations (additions + multiplications)",
              y.log ? "relative RMS error (%), log scale" : "relative RMS error (%)");
    struct Box {
      double x0, y0, x1, y1;
    };
    std::vector<Box> placed;
    auto overlap = [](const Box& a, const Box& b) {
      return std::max(0.0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0)) *
             std::max(0.0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
    };
    struct Mark {
      size_t v;
      double px, py;
      bool circle;
    };
    std::vector<Mark> marks;
    for (const Pt& p : pts) {
      const double px = x.map(p.x);
      const bool hs = std::isfinite(p.ys), hm = std::isfinite(p.ym);
      if (hs && hm)
        s.line(px, y.map(p.ys), px, y.map(p.ym), styles[p.v].colour, 1,
               " stroke-dasharray=\"3 3\" stroke-opacity=\"0.6\"");
      if (hs) marks.push_back({p.v, px, y.map(p.ys), true});
      if (hm) marks.push_back({p.v, px, y.map(p.ym), false});
    }
    for (const bool circles : {false, true})  // the filled circles on top, framed by a coinciding square
      for (const Mark& m : marks) {
        if (m.circle != circles) continue;
        const std::string& c = styles[m.v].colour;
        if (m.circle)
          s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\"/>\n", m.px, m.py, c);
        else
          s.add(
              "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"#ffffff\" stroke=\"{}\" "
              "stroke-width=\"2\"/>\n",
              m.px - 5.5, m.py - 5.5, c);
        placed.push_back({m.px - 7, m.py - 7, m.px + 7, m.py + 7});
      }
    // labels: one per marker (one per variant where its two markers nearly coincide), at the first
    // candidate place that overlaps nothing, else at the least overlapping one; a label placed away
    // from its marker gets a thin leader line
    struct Cand {
      double dx, dy;
      int anchor;  // -1 end, 0 middle, 1 start
    };
    std::vector<Cand> cands = {{9, 4, 1},  {-9, 4, -1}, {0, -10, 0},  {0, 19, 0},
                               {8, -8, 1}, {8, 16, 1},  {-8, -8, -1}, {-8, 16, -1}};
    for (const double d : {22.0, 36.0, 50.0, 64.0}) {
      for (const Cand c : {Cand{10, 4 - d, 1}, Cand{10, 4 + d, 1}, Cand{-10, 4 - d, -1}, Cand{-10, 4 + d, -1},
                           Cand{0, -d, 0}, Cand{0, d + 9, 0}})
        cands.push_back(c);
    }
    for (const Mark& m : marks) {
      if (!m.circle && std::any_of(marks.begin(), marks.end(), [&](const Mark& o) {
            return o.v == m.v && o.circle && std::hypot(o.px - m.px, o.py - m.py) < 12;
          }))
        continue;
      const std::string& name = r.variants[m.v].name;
      const double w = text_w(name);
      double best = kInf;
      Box best_box{};
      Cand best_c = cands[0];
      for (const Cand& c : cands) {
        const double tx = m.px + c.dx, ty = m.py + c.dy;
        const double x0 = c.anchor == 1 ? tx : c.anchor == 0 ? tx - w / 2 : tx - w;
        const Box b{x0, ty - 10, x0 + w, ty + 2};
        double o = 0;
        for (const Box& q : placed) o += overlap(b, q);
        if (b.x0 < x.p0 + 2 || b.x1 > x.p1 - 2 || b.y0 < y.p1 + 2 || b.y1 > y.p0 - 2) o += 1e6;
        if (o < best) best = o, best_box = b, best_c = c;
        if (o == 0) break;
      }
      placed.push_back(best_box);
      const double tx = m.px + best_c.dx, ty = m.py + best_c.dy;
      if (std::abs(best_c.dy) > 20) {
        const double ex = best_c.anchor == 1 ? tx - 2 : best_c.anchor == -1 ? tx + 2 : tx;
        const double ey = best_c.anchor != 0 ? ty - 4 : ty > m.py ? ty - 12 : ty + 3;
        s.line(m.px, m.py, ex, ey, "#999999", 0.8);
      }
      s.text(tx, ty, name,
             fmt::format("text-anchor=\"{}\" fill=\"{}\"",
                         best_c.anchor == 1   ? "start"
                         : best_c.anchor == 0 ? "middle"
                                              : "end",
                         styles[m.v].colour));
    }
    s.notes(notes, bottom + 58);
    return s.str();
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
    add(
        fmt::format("<p>{} variants of the dynamic model compared on {} active joints ({}). The full model is "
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
    else
      row("Payload", "none");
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
      if (v.base_names.empty())
        add("<p class=\"note\">(none listed)</p>\n");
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
