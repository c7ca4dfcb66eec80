#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>

namespace loopdyn::cli::svg {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string dash_attr(const Style& s) {
  return s.dash.empty() ? std::string() : fmt::format(" stroke-dasharray=\"{}\"", s.dash);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Text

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
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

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

double text_width(std::string_view s, double font_size) {
  int n = 0;
  for (const char c : s)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return 0.6 * font_size * n;
}

// ---------------------------------------------------------------------------------------------
// Axes

double Axis::map(double v) const {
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

bool Axis::below(double v) const { return log && v < lo * (1 - 1e-12); }

std::string Axis::label(double v) const {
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

double Axis::max_label_width() const {
  double w = 0;
  for (const double v : major) w = std::max(w, text_width(label(v)));
  return w;
}

double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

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

Axis data_axis(const std::vector<double>& values, bool allow_log, double pad, int n_ticks) {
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
// Drawing

void Svg::text(double x, double y, std::string_view s, std::string_view attrs) {
  add("<text x=\"{:.1f}\" y=\"{:.1f}\"{}{}>{}</text>\n", x, y, attrs.empty() ? "" : " ", attrs, esc(s));
}

void Svg::line(double x1, double y1, double x2, double y2, std::string_view stroke, double width,
               std::string_view extra) {
  add("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" stroke-width=\"{:g}\"{}/>\n", x1, y1,
      x2, y2, stroke, width, extra);
}

void Svg::title(std::string_view s) {
  text(w / 2, 24, s, "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"");
}

void Svg::notes(const std::vector<std::string>& lines, double y) {
  for (const std::string& l : lines) {
    text(12, y, l, "font-size=\"11\" fill=\"#555\"");
    y += 15;
  }
}

std::string Svg::str(std::string_view first_line) const {
  return (first_line.empty() ? std::string() : std::string(first_line) + "\n") +
         fmt::format(
             "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
             "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"DejaVu Sans, Arial, Helvetica, sans-serif\" "
             "font-size=\"12\">\n<rect x=\"0\" y=\"0\" width=\"{0:.0f}\" height=\"{1:.0f}\" fill=\"#ffffff\"/>\n",
             w, h) +
         body_ + "</svg>\n";
}

void draw_axes(Svg& s, const Axis& x, const Axis& y, std::string_view xlabel, std::string_view ylabel, bool x_numeric) {
  const double L = x.p0, R = x.p1, B = y.p0, T = y.p1;
  s.add("<defs><clipPath id=\"plotarea\"><rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" "
        "height=\"{:.1f}\"/></clipPath></defs>\n",
        L, T, R - L, B - T);
  for (const double v : y.major) s.line(L, y.map(v), R, y.map(v), "#dddddd", 1);
  if (x_numeric) {
    for (const double v : x.major) s.line(x.map(v), T, x.map(v), B, "#dddddd", 1);
  }
  s.add("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"none\" stroke=\"#444444\" "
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
  const double yx = L - 8 - y.max_label_width() - 12;
  s.add("<text transform=\"translate({:.1f},{:.1f}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n", yx, (T + B) / 2,
        esc(ylabel));
}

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
    if (std::isfinite(se.x[k]) && std::isfinite(se.y[k])) run.emplace_back(x.map(se.x[k]), y.map(se.y[k]));
    else flush();
  }
  flush();
}

Svg line_plot(const PlotText& text, const std::vector<Series>& series, bool zero_line,
              const std::vector<double>& x_hint) {
  std::vector<std::string> notes = text.notes;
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
  for (const Series& se : series) name_w = std::max(name_w, text_width(se.name));
  const double left = 16 + 12 + y.max_label_width() + 12, top = 44, plot_w = 700, plot_h = 320;
  const double legend_x = left + plot_w + 16, legend_w = 44 + name_w, legend_h = 10 + 18.0 * series.size();
  Svg s;
  s.w = legend_x + legend_w + 12;
  const double bottom = top + plot_h;
  s.h = std::max(bottom + 56 + 15.0 * notes.size(), top + legend_h + 12);
  x.p0 = left, x.p1 = left + plot_w;
  y.p0 = bottom, y.p1 = top;
  s.title(text.title);
  draw_axes(s, x, y, text.xlabel, text.ylabel);
  s.add("<g clip-path=\"url(#plotarea)\">\n");
  if (zero_line && y.lo < 0 && y.hi > 0) s.line(x.p0, y.map(0), x.p1, y.map(0), "#888888", 1);
  for (const Series& se : series) draw_series(s, x, y, se);
  s.add("</g>\n");
  // legend
  if (!series.empty()) {
    s.add("<g class=\"legend\">\n<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#ffffff\" "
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
  return s;
}

// ---------------------------------------------------------------------------------------------
// Box plots

double quantile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

BoxStats box_stats(const std::vector<double>& sorted) {
  BoxStats b;
  b.q1 = quantile(sorted, 0.25);
  b.median = quantile(sorted, 0.5);
  b.q3 = quantile(sorted, 0.75);
  b.whisker_lo = quantile(sorted, 0.025);
  b.whisker_hi = quantile(sorted, 0.975);
  b.p95 = quantile(sorted, 0.95);
  b.n = sorted.size();
  std::vector<double> out;
  for (const double x : sorted)
    if (x < b.whisker_lo || x > b.whisker_hi) out.push_back(x);
  if (out.size() > 200) {
    for (size_t k = 0; k < 200; ++k) b.beyond.push_back(out[(k * (out.size() - 1) + 99) / 199]);
  } else {
    b.beyond = out;
  }
  return b;
}

Svg box_plot(const PlotText& text, std::string_view unit, const std::vector<BoxCategory>& categories, Axis y) {
  const size_t n = categories.size();
  double name_w = 0;
  for (const BoxCategory& c : categories) name_w = std::max(name_w, text_width(c.name));
  double slot = std::clamp(name_w + 16, 70.0, 150.0);
  const double plot_w = std::max(slot * std::max<size_t>(n, 1), 620.0);
  slot = plot_w / static_cast<double>(std::max<size_t>(n, 1));
  const bool rotate = name_w > slot - 8;
  const double label_h = rotate ? 0.6 * name_w + 24 : 26;
  const double left = 16 + 12 + y.max_label_width() + 12, top = 70, plot_h = 340;
  Svg s;
  s.w = left + plot_w + 20;
  const double bottom = top + plot_h;
  s.h = bottom + label_h + 12 + 15.0 * text.notes.size();
  Axis x;  // categorical: only its pixels are used
  x.p0 = left, x.p1 = left + plot_w;
  y.p0 = bottom, y.p1 = top;
  s.title(text.title);
  // symbol legend
  {
    double lx = left;
    const double ly = 48;
    s.add("<g class=\"legend\">\n");
    s.add("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"14\" height=\"10\" fill=\"#888888\" fill-opacity=\"0.25\" "
          "stroke=\"#444444\"/>\n",
          lx, ly - 9);
    s.text(lx + 19, ly, "quartiles");
    lx += 19 + text_width("quartiles") + 16;
    s.line(lx, ly - 4, lx + 16, ly - 4, "#000000", 2.5);
    s.text(lx + 21, ly, "median");
    lx += 21 + text_width("median") + 16;
    s.line(lx + 6, ly - 10, lx + 6, ly + 2, "#444444", 1.2);
    s.line(lx + 2, ly - 10, lx + 10, ly - 10, "#444444", 1.2);
    s.line(lx + 2, ly + 2, lx + 10, ly + 2, "#444444", 1.2);
    s.text(lx + 16, ly, "whiskers: 2.5th–97.5th percentile");
    lx += 16 + text_width("whiskers: 2.5th–97.5th percentile") + 16;
    s.add("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#ffffff\" "
          "stroke=\"#000000\" stroke-width=\"1.3\"/>\n",
          lx + 5, ly - 9, lx + 10, ly - 4, lx + 5, ly + 1, lx, ly - 4);
    s.text(lx + 15, ly, "p95");
    lx += 15 + text_width("p95") + 16;
    s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"2\" fill=\"#444444\"/>\n", lx + 3, ly - 4);
    s.text(lx + 10, ly, "beyond the whiskers");
    s.add("</g>\n");
  }
  draw_axes(s, x, y, "", text.ylabel, false);
  for (size_t i = 0; i < n; ++i) {
    const double cx = left + slot * (static_cast<double>(i) + 0.5);
    s.line(cx, bottom, cx, bottom + 5, "#444444", 1);
    if (rotate)
      s.add("<text transform=\"translate({:.1f},{:.1f}) rotate(-35)\" text-anchor=\"end\">{}</text>\n", cx + 4,
            bottom + 16, esc(categories[i].name));
    else s.text(cx, bottom + 18, categories[i].name, "text-anchor=\"middle\"");
  }
  s.add("<g clip-path=\"url(#plotarea)\">\n");
  for (size_t i = 0; i < n; ++i) {
    if (!categories[i].box) continue;
    const BoxStats& b = *categories[i].box;
    const double cx = left + slot * (static_cast<double>(i) + 0.5), bw = std::min(0.5 * slot, 60.0);
    const std::string& c = categories[i].colour;
    s.line(cx, y.map(b.whisker_lo), cx, y.map(b.q1), c, 1.3);
    s.line(cx, y.map(b.q3), cx, y.map(b.whisker_hi), c, 1.3);
    s.line(cx - bw / 4, y.map(b.whisker_lo), cx + bw / 4, y.map(b.whisker_lo), c, 1.3);
    s.line(cx - bw / 4, y.map(b.whisker_hi), cx + bw / 4, y.map(b.whisker_hi), c, 1.3);
    const double yt = y.map(b.q3), yb = y.map(b.q1);
    s.add("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" fill-opacity=\"0.25\" "
          "stroke=\"{}\" stroke-width=\"1.5\"/>\n",
          cx - bw / 2, yt, bw, std::max(yb - yt, 0.5), c, c);
    s.line(cx - bw / 2, y.map(b.median), cx + bw / 2, y.map(b.median), "#000000", 2.5);
    for (size_t k = 0; k < b.beyond.size(); ++k) {
      const double jitter = (std::fmod(static_cast<double>(k) * 0.618034, 1.0) - 0.5) * bw * 0.5;
      s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.8\" fill=\"{}\" fill-opacity=\"0.7\"/>\n", cx + jitter,
            y.map(b.beyond[k]), c);
    }
    const double py = y.map(b.p95);
    s.add("<polygon points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"#ffffff\" "
          "stroke=\"#000000\" stroke-width=\"1.3\"><title>p95 {}{}{}</title></polygon>\n",
          cx, py - 5, cx + 5, py, cx, py + 5, cx - 5, py, sig3(b.p95), unit.empty() ? "" : " ", esc(unit));
  }
  s.add("</g>\n");
  for (size_t i = 0; i < n; ++i)
    if (!categories[i].box)
      s.text(left + slot * (static_cast<double>(i) + 0.5), (top + bottom) / 2, "no samples",
             "text-anchor=\"middle\" fill=\"#888888\" font-style=\"italic\"");
  s.notes(text.notes, bottom + label_h + 14);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Scatter plot

Svg paired_scatter(const PlotText& text, std::string_view filled_legend, std::string_view open_legend,
                   const std::vector<PairedPoint>& points, Axis x, Axis y) {
  const double left = 16 + 12 + y.max_label_width() + 12, top = 80, plot_w = 680, plot_h = 380;
  Svg s;
  s.w = left + plot_w + 30;
  const double bottom = top + plot_h;
  s.h = bottom + 56 + 15.0 * text.notes.size();
  x.p0 = left, x.p1 = left + plot_w;
  y.p0 = bottom, y.p1 = top;
  s.title(text.title);
  {
    const double lx = left, ly = 46;
    s.add("<g class=\"legend\">\n");
    s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"#666666\"/>\n", lx + 5.5, ly - 4);
    s.text(lx + 17, ly, filled_legend);
    s.add("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"#ffffff\" stroke=\"#666666\" "
          "stroke-width=\"2\"/>\n",
          lx, ly + 16 - 9.5);
    s.text(lx + 17, ly + 16, open_legend);
    s.add("</g>\n");
  }
  draw_axes(s, x, y, text.xlabel, text.ylabel);
  struct Box {
    double x0, y0, x1, y1;
  };
  std::vector<Box> placed;
  auto overlap = [](const Box& a, const Box& b) {
    return std::max(0.0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0)) *
           std::max(0.0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
  };
  struct Mark {
    size_t p;  ///< index into points
    double px, py;
    bool circle;
  };
  std::vector<Mark> marks;
  for (size_t i = 0; i < points.size(); ++i) {
    const PairedPoint& p = points[i];
    const double px = x.map(p.x);
    const bool hs = std::isfinite(p.filled), hm = std::isfinite(p.open);
    if (hs && hm)
      s.line(px, y.map(p.filled), px, y.map(p.open), p.colour, 1, " stroke-dasharray=\"3 3\" stroke-opacity=\"0.6\"");
    if (hs) marks.push_back({i, px, y.map(p.filled), true});
    if (hm) marks.push_back({i, px, y.map(p.open), false});
  }
  for (const bool circles : {false, true})  // the filled circles on top, framed by a coinciding square
    for (const Mark& m : marks) {
      if (m.circle != circles) continue;
      const std::string& c = points[m.p].colour;
      if (m.circle) s.add("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4.5\" fill=\"{}\"/>\n", m.px, m.py, c);
      else
        s.add("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"11\" height=\"11\" fill=\"#ffffff\" stroke=\"{}\" "
              "stroke-width=\"2\"/>\n",
              m.px - 5.5, m.py - 5.5, c);
      placed.push_back({m.px - 7, m.py - 7, m.px + 7, m.py + 7});
    }
  // labels: one per marker (one per point where its two markers nearly coincide), at the first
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
          return o.p == m.p && o.circle && std::hypot(o.px - m.px, o.py - m.py) < 12;
        }))
      continue;
    const std::string& name = points[m.p].name;
    const double w = text_width(name);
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
                       points[m.p].colour));
  }
  s.notes(text.notes, bottom + 58);
  return s;
}

}  // namespace loopdyn::cli::svg
