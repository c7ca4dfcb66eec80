#pragma once
/// \file svg_plot.hpp
/// Hand-written standalone SVG plots (used by the report of `loopdyn compare --report`, see
/// html_report.hpp): axes with nice ticks, linear or logarithmic; line plots of series with gaps
/// and a legend; box plots of samples per category; a scatter plot of two values per item with
/// labels placed so that they do not overlap. Standard library and fmt only.
///
/// Coordinates are pixels with y growing downwards; an Axis maps data to pixels, and a plot's y
/// axis has p0 at the bottom of the plot area and p1 at its top. Numbers are written with one
/// decimal (0.1 px). The plots are built in a fixed order, so the same input gives the same bytes.

#include <fmt/format.h>

#include <iterator>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace loopdyn::cli::svg {

// ---------------------------------------------------------------------------------------------
// Text

/// Escapes text for HTML and XML (content and attribute values): & < > " ' become entities;
/// control characters that XML does not allow (below 0x20 except tab and newline) become spaces.
std::string esc(std::string_view s);

/// Three significant digits, plain notation for magnitudes in [1e-3, 1e6) ("0.00123", "1230",
/// "0"), else "1.23e+06"; "–" (an en dash) for a non-finite value.
std::string sig3(double v);

/// Approximate width in pixels of the UTF-8 text `s` at font size `font_size`: 0.6 em per code
/// point (no font metrics).
double text_width(std::string_view s, double font_size = 12);

// ---------------------------------------------------------------------------------------------
// Axes

/// A data range [lo, hi] shown on the pixel interval from p0 (at lo) to p1 (at hi), with major
/// ticks (labelled) and minor ticks (log only).
struct Axis {
  double lo = 0, hi = 1;  ///< data range shown (log: positive)
  bool log = false;
  double p0 = 0, p1 = 1;  ///< pixel positions of lo and hi (a y axis: p0 > p1)
  double step = 1;        ///< linear: tick spacing
  std::vector<double> major, minor;

  /// The pixel position of the data value v: linear or logarithmic interpolation between p0 and
  /// p1, clamped to 5 % of the length beyond either end. A log axis shows values below lo at lo.
  /// Non-finite data (NaN, +-inf) and a degenerate range (lo == hi) map to p0.
  double map(double v) const;
  /// Whether v lies below the range of a logarithmic axis (map() draws it on the lower edge).
  bool below(double v) const;
  /// The tick label of v: log axes "0.0001" .. "100000" for the decades 1e-4..1e5, else "1e6"; linear
  /// axes with as many decimals as `step` needs, "0" for |v| < 1e-9 step, %g for |v| >= 1e6 or
  /// step < 1e-5.
  std::string label(double v) const;
  /// The widest major tick label (text_width at 12 px).
  double max_label_width() const;
};

/// A "nice" tick spacing near `raw` > 0: 1, 2, 5 or 10 times a power of ten (the mantissa f of
/// raw rounds to 1 below 1.5, 2 below 3, 5 below 7, else 10). Non-positive or non-finite: 1.
double nice_step(double raw);

/// A linear axis covering [lo, hi] widened on both sides by `pad` times the range (the lower end
/// not below zero when lo >= 0), with about `n_ticks` intervals of nice_step(); lo and hi become
/// multiples of the step, with a tick at each. A (nearly, 1e-12 relative) constant range gets
/// +-10 % of its value, or +-1 around zero; a non-finite or reversed range is [0, 1]. Pixel range
/// unset (0..1).
Axis linear_axis(double lo, double hi, double pad, int n_ticks);

/// A logarithmic axis over whole decades around [lo, hi] (0 < lo <= hi), at least one decade;
/// major ticks every decade (every k-th when more than eight), minor ticks at 2..9 times each
/// decade when it spans at most six decades.
Axis log_axis(double lo, double hi);

/// The axis for the finite entries of `values` (the others are ignored): logarithmic when
/// `allow_log` and the largest value exceeds 100 times the smallest positive one (at most eight
/// decades below the largest are shown; smaller values lie below()), else
/// linear_axis(min, max, pad, n_ticks). No finite value: linear_axis(0, 1, 0, n_ticks).
Axis data_axis(const std::vector<double>& values, bool allow_log, double pad, int n_ticks = 6);

// ---------------------------------------------------------------------------------------------
// Drawing

/// Ten distinct colours for categories (cycled by the callers).
inline constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                           "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

/// The stroke of a series.
struct Style {
  std::string colour = "#000000";
  std::string dash;  ///< stroke-dasharray, e.g. "6 3"; empty: solid
};

/// An SVG document of width w and height h (pixels) with a white background: elements are
/// appended to its body, str() writes the whole document.
class Svg {
 public:
  double w = 800, h = 400;

  /// Appends fmt-formatted markup (not escaped: the caller escapes text).
  template <typename... T>
  void add(fmt::format_string<T...> f, T&&... args) {
    fmt::format_to(std::back_inserter(body_), f, std::forward<T>(args)...);
  }
  /// A <text> element at (x, y) with the escaped text `s` and the raw attributes `attrs`.
  void text(double x, double y, std::string_view s, std::string_view attrs = "");
  /// A <line> from (x1, y1) to (x2, y2); `extra`: raw attributes appended (with a leading space).
  void line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
            std::string_view extra = "");
  /// The bold title centred at the top (y = 24).
  void title(std::string_view s);
  /// Grey 11 px lines from the left edge (x = 12), the first at baseline y, 15 px apart.
  void notes(const std::vector<std::string>& lines, double y);
  /// The document: `first_line` (when not empty, e.g. an XML comment) on a line of its own, then
  /// the <svg> element.
  std::string str(std::string_view first_line) const;

 private:
  std::string body_;
};

/// Grid, frame, ticks and labels of the plot area [x.p0, x.p1] x [y.p1, y.p0]; the x axis
/// (grid, ticks, labels, `xlabel`) only when `x_numeric`. Also defines the clip path "plotarea".
void draw_axes(Svg& s, const Axis& x, const Axis& y, std::string_view xlabel, std::string_view ylabel,
               bool x_numeric = true);

/// A polyline through the points (x[k], y[k]).
struct Series {
  std::string name;  ///< in the legend
  Style style;
  double width = 1.5;        ///< stroke width (px)
  std::vector<double> x, y;  ///< the shorter length counts; a non-finite x or y: a gap
};

/// Draws `se` on the axes: one polyline per run of finite points, a dot (radius max(1.5, width))
/// for a run of one point; runs with more points than twice the pixel width of the x axis are
/// reduced to first, minimum, maximum and last per pixel column (the shape is kept).
void draw_series(Svg& s, const Axis& x, const Axis& y, const Series& se);

/// What a plot says: its title, axis labels and notes written below it.
struct PlotText {
  std::string title, xlabel, ylabel;
  std::vector<std::string> notes;
};

/// A 700 x 320 px line plot of `series` with their legend on the right (a short line in each
/// series' style and its name, in order) and the notes below. The x axis (linear_axis, about 8
/// intervals) covers the finite points, the y axis (about 6) them with 4 % margins, and also zero
/// when `zero_line`, with a grey line at zero when it lies inside. Without any finite point the
/// note "No data to plot." is added and the axes cover [0, 1] and the finite entries of `x_hint`
/// by [-1, 1].
Svg line_plot(const PlotText& text, const std::vector<Series>& series, bool zero_line,
              const std::vector<double>& x_hint);

// ---------------------------------------------------------------------------------------------
// Box plots

/// The type-7 quantile of sorted data (linear interpolation between order statistics:
/// h = (n - 1) p, x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h])); NaN for no data.
double quantile(const std::vector<double>& sorted, double p);

/// The statistics drawn by box_plot().
struct BoxStats {
  double q1 = 0, median = 0, q3 = 0;      ///< 25th, 50th, 75th percentile (the box, its line)
  double whisker_lo = 0, whisker_hi = 0;  ///< 2.5th and 97.5th percentile
  double p95 = 0;                         ///< 95th percentile (a diamond)
  std::vector<double> beyond;             ///< samples outside the whiskers, at most 200 (evenly thinned)
  size_t n = 0;                           ///< number of samples
};

/// The statistics of the sorted, finite, non-empty `sorted`.
BoxStats box_stats(const std::vector<double>& sorted);

/// One slot of a box plot.
struct BoxCategory {
  std::string name;             ///< label under the slot
  std::string colour;           ///< of its box, whiskers and dots
  std::optional<BoxStats> box;  ///< none: "no samples" is written in the slot
};

/// Box plots side by side, one slot per category (at least 620 px in all, 70..150 px per slot by
/// the longest name; names rotated when they do not fit), on the axis `y` (its pixels are set
/// here); a symbol legend under the title and the notes below (text.xlabel is not used). The
/// diamond's tooltip gives the 95th percentile (sig3) followed by `unit`.
Svg box_plot(const PlotText& text, std::string_view unit, const std::vector<BoxCategory>& categories, Axis y);

// ---------------------------------------------------------------------------------------------
// Scatter plot

/// An item of paired_scatter(): two values at the same x.
struct PairedPoint {
  std::string name;    ///< its label
  std::string colour;  ///< of its markers and label
  double x = 0;
  double filled = std::numeric_limits<double>::quiet_NaN();  ///< y of a filled circle; non-finite: none
  double open = std::numeric_limits<double>::quiet_NaN();    ///< y of an open square; non-finite: none
};

/// A 680 x 380 px scatter plot on the axes `x` and `y` (their pixels are set here): per point a
/// filled circle and an open square joined by a dashed line, each labelled with the name (once
/// when the two lie within 12 px) at the first of a list of candidate places that overlaps no
/// marker or label and stays inside the plot area (else the least overlapping), with a leader
/// line when the label is placed away from its marker. Under the title a legend explains the two
/// markers with `filled_legend` and `open_legend`; the notes below.
Svg paired_scatter(const PlotText& text, std::string_view filled_legend, std::string_view open_legend,
                   const std::vector<PairedPoint>& points, Axis x, Axis y);

}  // namespace loopdyn::cli::svg
