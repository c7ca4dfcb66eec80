// The SVG plotting of the report (tools/svg_plot.cpp): escaping and number formats, the choice of
// ticks (nice steps, covering the data, degenerate ranges), the mapping of data to pixels, gaps
// and thinning of series, the legend, the box-plot statistics and the scatter plot's labels.
// Expected values are computed by hand from the rules in svg_plot.hpp.

#include "svg_plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace svg = loopdyn::cli::svg;
using svg::Axis;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

size_t count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

/// The elements `<tag ...>` of `doc`, in order.
std::vector<std::string> elements(const std::string& doc, const std::string& tag) {
  std::vector<std::string> out;
  for (size_t p = doc.find("<" + tag + " "); p != std::string::npos; p = doc.find("<" + tag + " ", p + 1))
    out.push_back(doc.substr(p, doc.find('>', p) - p + 1));
  return out;
}

/// The value of attribute `name` in the element `el`.
std::string attr(const std::string& el, const std::string& name) {
  const size_t p = el.find(" " + name + "=\"");
  if (p == std::string::npos) return "";
  const size_t v = p + name.size() + 3;
  return el.substr(v, el.find('"', v) - v);
}

/// The text of every <text> element, in order.
std::vector<std::string> texts(const std::string& doc) {
  std::vector<std::string> out;
  for (size_t p = doc.find("<text "); p != std::string::npos; p = doc.find("<text ", p + 1)) {
    const size_t b = doc.find('>', p) + 1;
    out.push_back(doc.substr(b, doc.find("</text>", b) - b));
  }
  return out;
}

/// The part of `doc` inside <g class="legend">.
std::string legend(const std::string& doc) {
  const size_t p = doc.find("<g class=\"legend\">");
  return p == std::string::npos ? "" : doc.substr(p, doc.find("</g>", p) - p);
}

void expect_ticks(const Axis& a, const std::vector<double>& expected) {
  ASSERT_EQ(a.major.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(a.major[i], expected[i], 1e-12 * std::max(1.0, std::abs(expected[i]))) << "tick " << i;
}

/// An axis with the given range and pixels, no ticks.
Axis axis(double lo, double hi, double p0, double p1, bool log = false) {
  Axis a;
  a.lo = lo, a.hi = hi, a.p0 = p0, a.p1 = p1, a.log = log;
  return a;
}

// ---------------------------------------------------------------------------------------------
// Text

TEST(SvgText, EscapesMarkupAndControlCharacters) {
  EXPECT_EQ(svg::esc("a&b<c>\"d\" 'e'"), "a&amp;b&lt;c&gt;&quot;d&quot; &#39;e&#39;");
  EXPECT_EQ(svg::esc("&amp;"), "&amp;amp;");  // escaped once more: text, not markup
  EXPECT_EQ(svg::esc(std::string("x\x01y\tz\n\x1f") + '\0'), "x y\tz\n  ");
  EXPECT_EQ(svg::esc("– × ±"), "– × ±");  // UTF-8 passes unchanged
  EXPECT_EQ(svg::esc(""), "");
}

TEST(SvgText, ThreeSignificantDigits) {
  EXPECT_EQ(svg::sig3(1234.5), "1230");
  EXPECT_EQ(svg::sig3(12.345), "12.3");
  EXPECT_EQ(svg::sig3(1), "1.00");
  EXPECT_EQ(svg::sig3(-2.5), "-2.50");
  EXPECT_EQ(svg::sig3(0.0012345), "0.00123");
  EXPECT_EQ(svg::sig3(999.6), "1000");       // rounding carries into the next decade
  EXPECT_EQ(svg::sig3(999999), "1.00e+06");  // ... and out of the plain range
  EXPECT_EQ(svg::sig3(0.000999), "9.99e-04");
  EXPECT_EQ(svg::sig3(123456), "123000");
  EXPECT_EQ(svg::sig3(0), "0");
  EXPECT_EQ(svg::sig3(kNaN), "–");
  EXPECT_EQ(svg::sig3(-kInf), "–");
}

TEST(SvgText, WidthCountsCodePoints) {
  EXPECT_DOUBLE_EQ(svg::text_width("abc"), 3 * 7.2);
  EXPECT_DOUBLE_EQ(svg::text_width("–×"), 2 * 7.2);  // 5 bytes, 2 code points
  EXPECT_DOUBLE_EQ(svg::text_width("ab", 10), 12.0);
  EXPECT_DOUBLE_EQ(svg::text_width(""), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Ticks

TEST(SvgTicks, NiceStepIsOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(svg::nice_step(1), 1);
  EXPECT_DOUBLE_EQ(svg::nice_step(1.2), 1);
  EXPECT_DOUBLE_EQ(svg::nice_step(1.6), 2);
  EXPECT_DOUBLE_EQ(svg::nice_step(2.9), 2);
  EXPECT_DOUBLE_EQ(svg::nice_step(3.1), 5);
  EXPECT_DOUBLE_EQ(svg::nice_step(6.5), 5);
  EXPECT_DOUBLE_EQ(svg::nice_step(7.5), 10);
  EXPECT_DOUBLE_EQ(svg::nice_step(420), 500);
  EXPECT_DOUBLE_EQ(svg::nice_step(0.034), 0.05);
  EXPECT_DOUBLE_EQ(svg::nice_step(1.3e-7), 1e-7);
  for (const double bad : {0.0, -3.0, kNaN, kInf}) EXPECT_EQ(svg::nice_step(bad), 1) << bad;
}

TEST(SvgTicks, LinearAxisOnMultiplesOfTheStep) {
  // 10 / 5 = 2: ticks 0, 2, ..., 10
  Axis a = svg::linear_axis(0, 10, 0, 5);
  EXPECT_FALSE(a.log);
  EXPECT_DOUBLE_EQ(a.step, 2);
  EXPECT_DOUBLE_EQ(a.lo, 0);
  EXPECT_DOUBLE_EQ(a.hi, 10);
  expect_ticks(a, {0, 2, 4, 6, 8, 10});
  EXPECT_TRUE(a.minor.empty());

  // 11.1 / 8 = 1.39 -> 1: the range is rounded outwards to -4 .. 8
  a = svg::linear_axis(-3.2, 7.9, 0, 8);
  EXPECT_DOUBLE_EQ(a.step, 1);
  EXPECT_DOUBLE_EQ(a.lo, -4);
  EXPECT_DOUBLE_EQ(a.hi, 8);
  EXPECT_EQ(a.major.size(), 13u);

  // negative data: 8 / 4 = 2, -10 .. -2
  a = svg::linear_axis(-10, -2, 0, 4);
  expect_ticks(a, {-10, -8, -6, -4, -2});
}

TEST(SvgTicks, LinearAxisPadding) {
  // [2, 12] +- 10 % = [1, 13]; 12 / 5 = 2.4 -> 2; outwards to 0 .. 14
  Axis a = svg::linear_axis(2, 12, 0.1, 5);
  EXPECT_DOUBLE_EQ(a.step, 2);
  expect_ticks(a, {0, 2, 4, 6, 8, 10, 12, 14});
  // non-negative data are not padded below zero: [0.5, 10.5] -> [0, 11.5]; 2.3 -> 2; 0 .. 12
  a = svg::linear_axis(0.5, 10.5, 0.1, 5);
  EXPECT_DOUBLE_EQ(a.lo, 0);
  EXPECT_DOUBLE_EQ(a.hi, 12);
  // negative data are: [-10.5, -0.5] -> [-11.5, 0.5]; 12 / 5 = 2.4 -> 2; -12 .. 2
  a = svg::linear_axis(-10.5, -0.5, 0.1, 5);
  EXPECT_DOUBLE_EQ(a.lo, -12);
  EXPECT_DOUBLE_EQ(a.hi, 2);
}

TEST(SvgTicks, DegenerateRanges) {
  // a constant: +-10 % of it, [4.5, 5.5]; 1 / 6 -> 0.2; outwards to 4.4 .. 5.6
  Axis a = svg::linear_axis(5, 5, 0.04, 6);
  EXPECT_NEAR(a.step, 0.2, 1e-16);
  EXPECT_NEAR(a.lo, 4.4, 1e-14);
  EXPECT_NEAR(a.hi, 5.6, 1e-14);
  EXPECT_EQ(a.major.size(), 7u);
  // a negative constant: [-5.5, -4.5]
  a = svg::linear_axis(-5, -5, 0, 6);
  EXPECT_NEAR(a.lo, -5.6, 1e-14);
  EXPECT_NEAR(a.hi, -4.4, 1e-14);
  // zero: +-1; 2 / 6 -> 0.5
  a = svg::linear_axis(0, 0, 0, 6);
  EXPECT_DOUBLE_EQ(a.step, 0.5);
  expect_ticks(a, {-1, -0.5, 0, 0.5, 1});
  // nearly constant (1e-13 relative) is constant
  a = svg::linear_axis(1, 1 + 1e-13, 0, 6);
  EXPECT_NEAR(a.lo, 0.9, 1e-14);
  EXPECT_NEAR(a.hi, 1.1, 1e-14);
  // reversed or non-finite: [0, 1]; 1 / 5 -> 0.2
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{3, 1}, {kNaN, 1}, {0, kInf}, {-kInf, kInf}}) {
    a = svg::linear_axis(lo, hi, 0, 5);
    EXPECT_DOUBLE_EQ(a.lo, 0) << lo << " " << hi;
    EXPECT_DOUBLE_EQ(a.hi, 1) << lo << " " << hi;
    EXPECT_EQ(a.major.size(), 6u);
  }
  // a single data point: [6.3, 7.7]; 1.4 / 6 = 0.233 -> 0.2; outwards to 6.2 .. 7.8
  a = svg::data_axis({7.0}, false, 0.05);
  EXPECT_NEAR(a.lo, 6.2, 1e-14);
  EXPECT_NEAR(a.hi, 7.8, 1e-14);
  // no finite data at all: [0, 1], 6 ticks
  for (const std::vector<double>& none : {std::vector<double>{}, std::vector<double>{kNaN, kInf, -kInf}}) {
    a = svg::data_axis(none, true, 0.05);
    EXPECT_FALSE(a.log);
    EXPECT_DOUBLE_EQ(a.lo, 0);
    EXPECT_DOUBLE_EQ(a.hi, 1);
    EXPECT_NEAR(a.step, 0.2, 1e-16);
  }
}

TEST(SvgTicks, RandomRangesAreCoveredWithNiceEvenTicks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, 12 * u(rng) - 6);
    const double lo = scale * (4 * u(rng) - 2), hi = lo + scale * u(rng);
    const int n = 2 + trial % 9;
    const Axis a = svg::linear_axis(lo, hi, 0, n);
    SCOPED_TRACE(testing::Message() << "lo " << lo << " hi " << hi << " n " << n);
    ASSERT_GE(a.major.size(), 2u);
    EXPECT_LE(a.lo, lo);
    EXPECT_GE(a.hi, hi);
    EXPECT_EQ(a.major.front(), a.lo);
    EXPECT_NEAR(a.major.back(), a.hi, 1e-9 * a.step);
    // the step: 1, 2 or 5 times a power of ten
    const double mantissa = a.step / std::pow(10.0, std::floor(std::log10(a.step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9)
        << a.step;
    for (size_t i = 1; i < a.major.size(); ++i) EXPECT_NEAR(a.major[i] - a.major[i - 1], a.step, 1e-9 * a.step);
    // about n intervals: with raw = (hi - lo) / n = f 10^k, 1 <= f < 10, the step is 1, 2, 5 or
    // 10 times 10^k for f below 1.5, 3, 7 or above: between raw / 1.5 and raw * 5 / 3
    const double intervals = (a.hi - a.lo) / a.step;
    EXPECT_GE(intervals, 0.6 * n - 1e-9);
    EXPECT_LE(intervals, 1.5 * n + 2 + 1e-9);
  }
}

TEST(SvgTicks, LogAxisOverWholeDecades) {
  // 0.003 .. 45: decades 1e-3 .. 1e2, minor ticks 2..9 in each of the five
  Axis a = svg::log_axis(0.003, 45);
  EXPECT_TRUE(a.log);
  EXPECT_DOUBLE_EQ(a.lo, 1e-3);
  EXPECT_DOUBLE_EQ(a.hi, 100);
  expect_ticks(a, {1e-3, 1e-2, 1e-1, 1, 10, 100});
  ASSERT_EQ(a.minor.size(), 40u);
  EXPECT_DOUBLE_EQ(a.minor.front(), 2e-3);  // m 10^k: to the rounding of 10^k
  EXPECT_DOUBLE_EQ(a.minor[7], 9e-3);
  EXPECT_DOUBLE_EQ(a.minor[8], 2e-2);
  EXPECT_DOUBLE_EQ(a.minor.back(), 90);
  // exact decades stay: 10 .. 100
  a = svg::log_axis(10, 100);
  expect_ticks(a, {10, 100});
  // a single value still spans one decade
  a = svg::log_axis(1, 1);
  expect_ticks(a, {1, 10});
  EXPECT_EQ(a.minor.size(), 8u);
  // twelve decades: every second one labelled, no minor ticks
  a = svg::log_axis(1e-8, 1e4);
  expect_ticks(a, {1e-8, 1e-6, 1e-4, 1e-2, 1, 1e2, 1e4});
  EXPECT_TRUE(a.minor.empty());
}

TEST(SvgTicks, DataAxisChoosesLogForMoreThanTwoDecades) {
  // NaN and inf are left out: linear 1 .. 3
  Axis a = svg::data_axis({1, kNaN, 3, kInf}, true, 0, 2);
  EXPECT_FALSE(a.log);
  EXPECT_DOUBLE_EQ(a.lo, 1);
  EXPECT_DOUBLE_EQ(a.hi, 3);
  // 500 = 5 / 0.01 > 100: log, 0.01 .. 10
  a = svg::data_axis({0.01, 5}, true, 0.05);
  EXPECT_TRUE(a.log);
  EXPECT_DOUBLE_EQ(a.lo, 0.01);
  EXPECT_DOUBLE_EQ(a.hi, 10);
  // exactly two decades, or log not allowed: linear
  EXPECT_FALSE(svg::data_axis({0.1, 10}, true, 0.05).log);
  EXPECT_FALSE(svg::data_axis({0.01, 5}, false, 0.05).log);
  // zeros do not count for the ratio but lie below the range
  a = svg::data_axis({0, 0.001, 1}, true, 0.05);
  EXPECT_TRUE(a.log);
  EXPECT_DOUBLE_EQ(a.lo, 1e-3);
  EXPECT_DOUBLE_EQ(a.hi, 1);
  EXPECT_TRUE(a.below(0));
  EXPECT_FALSE(a.below(0.001));
  // at most eight decades below the largest value
  a = svg::data_axis({1e-12, 1}, true, 0.05);
  EXPECT_DOUBLE_EQ(a.lo, 1e-8);
  EXPECT_TRUE(a.below(1e-12));
}

TEST(SvgTicks, Labels) {
  Axis a;
  a.step = 0.5;
  EXPECT_EQ(a.label(1.5), "1.5");
  EXPECT_EQ(a.label(2), "2.0");
  EXPECT_EQ(a.label(-1e-12), "0");  // no "-0.0"
  a.step = 2;
  EXPECT_EQ(a.label(4), "4");
  a.step = 0.05;
  EXPECT_EQ(a.label(0.15), "0.15");
  a.step = 10;
  EXPECT_EQ(a.label(-40), "-40");
  a.step = 5e5;
  EXPECT_EQ(a.label(1.5e6), "1.5e+06");
  a.step = 2e-6;
  EXPECT_EQ(a.label(4e-6), "4e-06");
  a.log = true;
  EXPECT_EQ(a.label(1e-5), "1e-5");
  EXPECT_EQ(a.label(1e-4), "0.0001");
  EXPECT_EQ(a.label(0.1), "0.1");
  EXPECT_EQ(a.label(1), "1");
  EXPECT_EQ(a.label(1e5), "100000");
  EXPECT_EQ(a.label(1e6), "1e6");
  // the widest label: "0", "0.5", "1.0", "1.5" -> three characters
  EXPECT_DOUBLE_EQ(svg::linear_axis(0, 1.5, 0, 3).max_label_width(), 3 * 7.2);
  EXPECT_DOUBLE_EQ(svg::log_axis(1e-4, 1).max_label_width(), 6 * 7.2);  // "0.0001"
}

// ---------------------------------------------------------------------------------------------
// Scales

TEST(SvgScale, LinearMapsDataToPixels) {
  const Axis x = axis(0, 10, 100, 300);
  EXPECT_DOUBLE_EQ(x.map(0), 100);
  EXPECT_DOUBLE_EQ(x.map(10), 300);
  EXPECT_DOUBLE_EQ(x.map(2.5), 150);
  EXPECT_DOUBLE_EQ(x.map(20), 310);  // clamped 5 % beyond the ends
  EXPECT_DOUBLE_EQ(x.map(-5), 90);
  // a y axis grows upwards: bottom 400 at lo, top 100 at hi
  const Axis y = axis(-1, 1, 400, 100);
  EXPECT_DOUBLE_EQ(y.map(-1), 400);
  EXPECT_DOUBLE_EQ(y.map(1), 100);
  EXPECT_DOUBLE_EQ(y.map(0), 250);
  EXPECT_DOUBLE_EQ(y.map(0.5), 175);
  EXPECT_DOUBLE_EQ(y.map(3), 85);
  EXPECT_DOUBLE_EQ(y.map(-3), 415);
  // non-finite data and a degenerate range: p0
  for (const double bad : {kNaN, kInf, -kInf}) EXPECT_DOUBLE_EQ(y.map(bad), 400) << bad;
  EXPECT_DOUBLE_EQ(axis(2, 2, 50, 10).map(2), 50);
  EXPECT_FALSE(y.below(-100));  // only log axes have values below
}

TEST(SvgScale, LogMapsDecadesEvenly) {
  const Axis y = axis(1, 1000, 300, 0, true);
  EXPECT_DOUBLE_EQ(y.map(1), 300);
  EXPECT_NEAR(y.map(10), 200, 1e-12);
  EXPECT_NEAR(y.map(100), 100, 1e-12);
  EXPECT_NEAR(y.map(1000), 0, 1e-12);
  EXPECT_NEAR(y.map(std::sqrt(10.0)), 250, 1e-12);
  EXPECT_NEAR(y.map(1e6), -15, 1e-12);  // clamped
  // values at or below zero and below lo lie on the lower edge
  for (const double v : {0.5, 0.0, -1.0, kNaN}) EXPECT_DOUBLE_EQ(y.map(v), 300) << v;
  EXPECT_TRUE(y.below(0.5));
  EXPECT_TRUE(y.below(0));
  EXPECT_FALSE(y.below(1));
  EXPECT_FALSE(y.below(1 - 1e-13));  // rounding of lo itself is not below
}

// ---------------------------------------------------------------------------------------------
// Drawing

TEST(SvgDocument, FirstLineSizeAndElements) {
  svg::Svg s;
  s.w = 320.4, s.h = 199.6;
  s.text(1.24, 2, "a<b", "fill=\"red\"");
  s.line(0, 1, 2.26, 3, "#123456", 1.5, " stroke-dasharray=\"2 2\"");
  s.notes({"first", "second"}, 100);
  const std::string doc = s.str("<!-- marker -->");
  EXPECT_EQ(doc.substr(0, doc.find('\n')), "<!-- marker -->");
  EXPECT_NE(doc.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"320\" height=\"200\" viewBox=\"0 0 320 200\""),
            std::string::npos);
  EXPECT_NE(doc.find("<rect x=\"0\" y=\"0\" width=\"320\" height=\"200\" fill=\"#ffffff\"/>"), std::string::npos);
  EXPECT_NE(doc.find("<text x=\"1.2\" y=\"2.0\" fill=\"red\">a&lt;b</text>\n"), std::string::npos);
  EXPECT_NE(doc.find("<line x1=\"0.0\" y1=\"1.0\" x2=\"2.3\" y2=\"3.0\" stroke=\"#123456\" stroke-width=\"1.5\" "
                     "stroke-dasharray=\"2 2\"/>\n"),
            std::string::npos);
  EXPECT_NE(doc.find("<text x=\"12.0\" y=\"100.0\" font-size=\"11\" fill=\"#555\">first</text>"), std::string::npos);
  EXPECT_NE(doc.find("<text x=\"12.0\" y=\"115.0\" font-size=\"11\" fill=\"#555\">second</text>"), std::string::npos);
  EXPECT_EQ(doc.substr(doc.size() - 7), "</svg>\n");
  EXPECT_EQ(s.str("").substr(0, 5), "<svg ");
}

TEST(SvgDocument, AxesDrawGridTicksAndLabels) {
  Axis x = svg::linear_axis(0, 10, 0, 5);  // 0, 2, ..., 10
  Axis y = svg::linear_axis(0, 1, 0, 2);   // 0, 0.5, 1
  x.p0 = 100, x.p1 = 600;
  y.p0 = 300, y.p1 = 50;
  svg::Svg s;
  svg::draw_axes(s, x, y, "time (s)", "torque <N m>");
  const std::string doc = s.str("");
  EXPECT_NE(doc.find("<clipPath id=\"plotarea\"><rect x=\"100.0\" y=\"50.0\" width=\"500.0\" height=\"250.0\"/>"),
            std::string::npos);
  EXPECT_EQ(count(doc, "stroke=\"#dddddd\""), 6u + 3u);  // grid: one line per major tick
  EXPECT_NE(doc.find("<line x1=\"200.0\" y1=\"50.0\" x2=\"200.0\" y2=\"300.0\" stroke=\"#dddddd\""), std::string::npos);
  EXPECT_NE(doc.find("<line x1=\"100.0\" y1=\"175.0\" x2=\"600.0\" y2=\"175.0\" stroke=\"#dddddd\""),
            std::string::npos);
  const std::vector<std::string> t = texts(doc);
  const std::vector<std::string> expected = {
      "0", "0.5", "1.0", "0", "2", "4", "6", "8", "10", "time (s)", "torque &lt;N m&gt;"};
  EXPECT_EQ(t, expected);
  // x labels 18 px below the bottom, y labels 8 px left of the axis
  EXPECT_NE(doc.find("<text x=\"600.0\" y=\"318.0\" text-anchor=\"middle\">10</text>"), std::string::npos);
  EXPECT_NE(doc.find("<text x=\"92.0\" y=\"179.0\" text-anchor=\"end\">0.5</text>"), std::string::npos);

  svg::Svg c;  // categorical x: no x grid, ticks or label
  svg::draw_axes(c, x, y, "ignored", "y", false);
  const std::string cat = c.str("");
  EXPECT_EQ(count(cat, "stroke=\"#dddddd\""), 3u);
  EXPECT_EQ(cat.find("ignored"), std::string::npos);
}

TEST(SvgSeries, NonFiniteValuesMakeGapsAndLonePointsDots) {
  const Axis x = axis(0, 5, 0, 500), y = axis(0, 5, 500, 0);
  svg::Series se;
  se.style.colour = "#ff0000";
  se.x = {0, 1, 2, 3, 4, 5, 6};
  se.y = {1, 2, kNaN, 3, kInf, 4};  // the shorter length counts
  svg::Svg s;
  svg::draw_series(s, x, y, se);
  const std::string doc = s.str("");
  const std::vector<std::string> lines = elements(doc, "polyline"), dots = elements(doc, "circle");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(attr(lines[0], "points"), "0.0,400.0 100.0,300.0");
  EXPECT_EQ(attr(lines[0], "stroke"), "#ff0000");
  EXPECT_EQ(attr(lines[0], "stroke-width"), "1.5");
  EXPECT_EQ(attr(lines[0], "stroke-dasharray"), "");
  ASSERT_EQ(dots.size(), 2u);
  EXPECT_EQ(dots[0], "<circle cx=\"300.0\" cy=\"200.0\" r=\"1.5\" fill=\"#ff0000\"/>");
  EXPECT_EQ(dots[1], "<circle cx=\"500.0\" cy=\"100.0\" r=\"1.5\" fill=\"#ff0000\"/>");

  // a gap in x too; width and dash
  se.x = {0, 1, kNaN, 3, 4};
  se.y = {1, 1, 1, 2, 2};
  se.width = 3;
  se.style.dash = "6 3";
  svg::Svg d;
  svg::draw_series(d, x, y, se);
  const std::vector<std::string> l2 = elements(d.str(""), "polyline");
  ASSERT_EQ(l2.size(), 2u);
  EXPECT_EQ(attr(l2[0], "points"), "0.0,400.0 100.0,400.0");
  EXPECT_EQ(attr(l2[1], "points"), "300.0,300.0 400.0,300.0");
  EXPECT_EQ(attr(l2[1], "stroke-width"), "3");
  EXPECT_EQ(attr(l2[1], "stroke-dasharray"), "6 3");

  // nothing finite: nothing drawn
  se.y = {kNaN, kNaN, kNaN, kNaN, kNaN};
  svg::Svg e;
  svg::draw_series(e, x, y, se);
  EXPECT_EQ(e.str("").find("<polyline"), std::string::npos);
  EXPECT_EQ(e.str("").find("<circle"), std::string::npos);
}

TEST(SvgSeries, DenseRunsKeepFirstExtremesAndLastPerPixelColumn) {
  // 16 px wide, so runs of more than 32 points are thinned; 5 points per pixel column with the
  // pattern y = 5, 1, 9, 3, 4: kept are the first (5), the two extremes in order (1, 9) and the
  // last (4); pixels are exact (powers of two), y pixel = 16 - y
  const Axis x = axis(0, 16, 0, 16), y = axis(0, 16, 16, 0);
  const double pattern[5] = {5, 1, 9, 3, 4};
  svg::Series se;
  for (int c = 0; c < 16; ++c)
    for (int o = 0; o < 5; ++o) {
      se.x.push_back(c + o / 5.0);
      se.y.push_back(pattern[o]);
    }
  svg::Svg s;
  svg::draw_series(s, x, y, se);
  std::string expected;
  for (int c = 0; c < 16; ++c)
    expected += fmt::format("{}{}.0,11.0 {}.2,15.0 {}.4,7.0 {}.8,12.0", c ? " " : "", c, c, c, c);
  const std::vector<std::string> lines = elements(s.str(""), "polyline");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(attr(lines[0], "points"), expected);

  // monotone within each column: first = one extreme, last = the other; each point once
  svg::Series mono;
  for (int k = 0; k < 50; ++k) {
    mono.x.push_back(k / 5.0);  // 5 per column, 10 columns
    mono.y.push_back(k / 5.0);
  }
  svg::Svg m;
  svg::draw_series(m, x, y, mono);
  std::string expected_mono;
  for (int c = 0; c < 10; ++c)
    expected_mono += fmt::format("{}{}.0,{}.0 {}.8,{}.2", c ? " " : "", c, 16 - c, c, 15 - c);  // k = 5c, 5c + 4
  EXPECT_EQ(attr(elements(m.str(""), "polyline")[0], "points"), expected_mono);

  // 32 points on 16 px: not thinned
  svg::Series few;
  for (int k = 0; k < 32; ++k) {
    few.x.push_back(k / 2.0);
    few.y.push_back(k % 3);
  }
  svg::Svg f;
  svg::draw_series(f, x, y, few);
  EXPECT_EQ(count(attr(elements(f.str(""), "polyline")[0], "points"), ","), 32u);
}

TEST(SvgLinePlot, LegendInSeriesOrderWithStyles) {
  svg::Series a, b;
  a.name = "full";
  a.width = 3;
  a.x = {0, 1, 2};
  a.y = {0, 1, 4};
  b.name = "rods <&> \"x\"";
  b.style = {"#1f77b4", "6 3"};
  b.x = {0, 1, 2};
  b.y = {1, 1, 1};
  const std::string doc = svg::line_plot({"title & more", "time (s)", "torque", {"a note"}}, {a, b}, false, {}).str("");
  const std::string leg = legend(doc);
  const std::vector<std::string> lines = elements(leg, "line");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(attr(lines[0], "stroke"), "#000000");
  EXPECT_EQ(attr(lines[0], "stroke-width"), "3");
  EXPECT_EQ(attr(lines[1], "stroke"), "#1f77b4");
  EXPECT_EQ(attr(lines[1], "stroke-width"), "2");  // at least 2 px in the legend
  EXPECT_EQ(attr(lines[1], "stroke-dasharray"), "6 3");
  const std::vector<std::string> names = texts(leg);
  EXPECT_EQ(names, (std::vector<std::string>{"full", "rods &lt;&amp;&gt; &quot;x&quot;"}));
  // entries 18 px apart, the box 10 + 18 n high
  EXPECT_DOUBLE_EQ(std::stod(attr(lines[1], "y1")) - std::stod(attr(lines[0], "y1")), 18);
  EXPECT_EQ(attr(elements(leg, "rect")[0], "height"), "46.0");
  EXPECT_NE(doc.find(">title &amp; more</text>"), std::string::npos);
  EXPECT_NE(doc.find(">a note</text>"), std::string::npos);
  EXPECT_EQ(doc.find("No data to plot."), std::string::npos);
  EXPECT_EQ(doc.find("stroke=\"#888888\""), std::string::npos);  // no zero line asked for
  // one polyline per series, clipped to the plot area
  EXPECT_EQ(count(doc.substr(doc.find("<g clip-path=\"url(#plotarea)\">")), "<polyline"), 2u);
}

TEST(SvgLinePlot, ZeroLineAndNoData) {
  svg::Series a;
  a.x = {0, 1};
  a.y = {2, 3};
  // the zero line widens the y range to include 0; it is drawn only when 0 is inside
  const std::string above = svg::line_plot({"t", "x", "y", {}}, {a}, true, {}).str("");
  EXPECT_EQ(above.find("stroke=\"#888888\""), std::string::npos);  // 0 is the lower end
  a.y = {-2, 3};
  const std::string across = svg::line_plot({"t", "x", "y", {}}, {a}, true, {}).str("");
  EXPECT_EQ(count(across, "stroke=\"#888888\""), 1u);

  a.y = {kNaN, kInf};
  const std::string none = svg::line_plot({"t", "x", "y", {"kept"}}, {a}, false, {0, 2, 4}).str("");
  EXPECT_NE(none.find(">kept</text>"), std::string::npos);
  EXPECT_NE(none.find(">No data to plot.</text>"), std::string::npos);
  EXPECT_EQ(none.find("<polyline"), std::string::npos);
  // the x axis still covers the hint 0 .. 4 (8 ticks: step 0.5), y covers -1 .. 1
  const std::vector<std::string> t = texts(none);
  EXPECT_NE(std::find(t.begin(), t.end(), "4.0"), t.end());
  EXPECT_NE(std::find(t.begin(), t.end(), "-1.0"), t.end());
  EXPECT_EQ(std::find(t.begin(), t.end(), "4.5"), t.end());
}

// ---------------------------------------------------------------------------------------------
// Box plots

TEST(SvgBoxPlot, Type7Quantiles) {
  const std::vector<double> d = {1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(svg::quantile(d, 0), 1);
  EXPECT_DOUBLE_EQ(svg::quantile(d, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(svg::quantile(d, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(svg::quantile(d, 0.75), 3.25);  // h = 2.25
  EXPECT_DOUBLE_EQ(svg::quantile(d, 0.9), 3.7);    // h = 2.7
  EXPECT_DOUBLE_EQ(svg::quantile(d, 1), 4);
  EXPECT_DOUBLE_EQ(svg::quantile({10}, 0.3), 10);
  EXPECT_DOUBLE_EQ(svg::quantile({-1, 1}, 0.5), 0);
  EXPECT_TRUE(std::isnan(svg::quantile({}, 0.5)));
}

TEST(SvgBoxPlot, StatisticsOfOneToHundredAndOne) {
  std::vector<double> d;
  for (int k = 1; k <= 101; ++k) d.push_back(k);  // h = 100 p: x = 1 + 100 p
  const svg::BoxStats b = svg::box_stats(d);
  EXPECT_EQ(b.n, 101u);
  EXPECT_DOUBLE_EQ(b.q1, 26);
  EXPECT_DOUBLE_EQ(b.median, 51);
  EXPECT_DOUBLE_EQ(b.q3, 76);
  EXPECT_DOUBLE_EQ(b.whisker_lo, 3.5);
  EXPECT_DOUBLE_EQ(b.whisker_hi, 98.5);
  EXPECT_DOUBLE_EQ(b.p95, 96);
  EXPECT_EQ(b.beyond, (std::vector<double>{1, 2, 3, 99, 100, 101}));

  const svg::BoxStats one = svg::box_stats({0.7});
  EXPECT_DOUBLE_EQ(one.q1, 0.7);
  EXPECT_DOUBLE_EQ(one.whisker_hi, 0.7);
  EXPECT_TRUE(one.beyond.empty());
}

TEST(SvgBoxPlot, AtMostTwoHundredSamplesBeyondTheWhiskers) {
  std::vector<double> d;
  for (int k = 0; k <= 10000; ++k) d.push_back(k);
  const svg::BoxStats b = svg::box_stats(d);
  EXPECT_DOUBLE_EQ(b.whisker_lo, 250);
  EXPECT_DOUBLE_EQ(b.whisker_hi, 9750);
  // 500 beyond (0..249, 9751..10000), thinned to 200 evenly: index (k 499 + 99) / 199
  ASSERT_EQ(b.beyond.size(), 200u);
  EXPECT_EQ(b.beyond.front(), 0);
  EXPECT_EQ(b.beyond[1], 3);       // (499 + 99) / 199 = 3
  EXPECT_EQ(b.beyond[99], 248);    // (49401 + 99) / 199 = 248
  EXPECT_EQ(b.beyond[100], 9752);  // 251 -> the second above
  EXPECT_EQ(b.beyond.back(), 10000);
  for (size_t k = 1; k < b.beyond.size(); ++k) EXPECT_LT(b.beyond[k - 1], b.beyond[k]);
  for (const double v : b.beyond) EXPECT_TRUE(v < b.whisker_lo || v > b.whisker_hi) << v;
}

TEST(SvgBoxPlot, BoxesOnTheAxisAndEmptySlots) {
  std::vector<double> d;
  for (int k = 0; k <= 100; ++k) d.push_back(k);  // quartiles 25, 50, 75; whiskers 2.5, 97.5; p95 95
  Axis y = axis(0, 100, 0, 1);
  y.step = 50;
  y.major = {0, 50, 100};
  const std::vector<svg::BoxCategory> cats = {{"a", "#ff0000", svg::box_stats(d)}, {"b <2>", "#00ff00", std::nullopt}};
  const std::string doc = svg::box_plot({"boxes", "", "error (%)", {"n1"}}, "%", cats, y).str("");
  // 2 slots of 310 px (the 620 px minimum); left = 16 + 12 + width("100") + 12 = 61.6; the axis
  // runs from 410 (0) up to 70 (100): y = 410 - 3.4 v
  const std::string plot = doc.substr(doc.find("<g clip-path"));
  const std::vector<std::string> rects = elements(plot, "rect");
  ASSERT_EQ(rects.size(), 1u);
  EXPECT_EQ(attr(rects[0], "x"), "186.6");  // centre 61.6 + 155 = 216.6, 60 px wide
  EXPECT_EQ(attr(rects[0], "width"), "60.0");
  EXPECT_EQ(attr(rects[0], "y"), "155.0");       // q3 = 75
  EXPECT_EQ(attr(rects[0], "height"), "170.0");  // down to q1 = 25 at 325
  EXPECT_EQ(attr(rects[0], "fill"), "#ff0000");
  EXPECT_NE(plot.find("<line x1=\"186.6\" y1=\"240.0\" x2=\"246.6\" y2=\"240.0\" stroke=\"#000000\" "
                      "stroke-width=\"2.5\"/>"),
            std::string::npos);  // the median at 50
  EXPECT_NE(plot.find("<line x1=\"216.6\" y1=\"401.5\" x2=\"216.6\" y2=\"325.0\" stroke=\"#ff0000\""),
            std::string::npos);             // the lower whisker from 2.5 to q1
  EXPECT_EQ(count(plot, "r=\"1.8\""), 6u);  // 0, 1, 2 and 98, 99, 100 beyond the whiskers
  EXPECT_NE(plot.find("<title>p95 95.0 %</title>"), std::string::npos);
  EXPECT_EQ(count(doc, ">no samples</text>"), 1u);
  EXPECT_NE(doc.find("<text x=\"526.6\" y=\"240.0\" text-anchor=\"middle\" fill=\"#888888\" font-style=\"italic\">"
                     "no samples</text>"),
            std::string::npos);  // in the second slot
  EXPECT_NE(doc.find(">b &lt;2&gt;</text>"), std::string::npos);
  EXPECT_EQ(doc.find("rotate(-35)"), std::string::npos);
  EXPECT_EQ(texts(legend(doc)), (std::vector<std::string>{"quartiles", "median", "whiskers: 2.5th–97.5th percentile",
                                                          "p95", "beyond the whiskers"}));
  EXPECT_NE(doc.find(">n1</text>"), std::string::npos);

  // names too long for their slots are rotated
  std::vector<svg::BoxCategory> many;
  for (int i = 0; i < 8; ++i) many.push_back({"a-rather-long-category-name-" + std::to_string(i), "#000000", {}});
  EXPECT_EQ(count(svg::box_plot({"t", "", "y", {}}, "", many, y).str(""), "rotate(-35)"), 8u);
}

// ---------------------------------------------------------------------------------------------
// Scatter plot

TEST(SvgScatter, MarkersJoinedAndLabelledOnce) {
  const Axis x = axis(0, 100, 0, 1), y = axis(0, 10, 0, 1);
  std::vector<svg::PairedPoint> pts = {
      {"apart", "#ff0000", 20, 2, 8}, {"together", "#0000ff", 80, 5, 5.05}, {"only-open", "#00ff00", 50, kNaN, 3}};
  const std::string doc =
      svg::paired_scatter({"cost", "ops", "error", {}}, "filled: median", "open: model <err>", pts, x, y).str("");
  EXPECT_EQ(texts(legend(doc)), (std::vector<std::string>{"filled: median", "open: model &lt;err&gt;"}));
  EXPECT_EQ(count(doc, "stroke-dasharray=\"3 3\""), 2u);  // the points with both markers
  EXPECT_EQ(count(doc, "r=\"4.5\" fill=\"#ff0000\""), 1u);
  EXPECT_EQ(count(doc, "fill=\"#ffffff\" stroke=\"#00ff00\""), 1u);
  EXPECT_EQ(count(doc, "r=\"4.5\" fill=\"#00ff00\""), 0u);
  EXPECT_EQ(count(doc, ">apart</text>"), 2u);     // one label per marker
  EXPECT_EQ(count(doc, ">together</text>"), 1u);  // markers 1.9 px apart: one label
  EXPECT_EQ(count(doc, ">only-open</text>"), 1u);
  // left = 16 + 12 + 0 (no tick labels) + 12 = 40, the plot 680 x 380 from y = 80: "apart" at
  // x = 40 + 0.2 * 680 = 176, its circle at y = 460 - 0.2 * 380 = 384, its square at 156
  EXPECT_NE(doc.find("<line x1=\"176.0\" y1=\"384.0\" x2=\"176.0\" y2=\"156.0\" stroke=\"#ff0000\""),
            std::string::npos);
  EXPECT_NE(doc.find("<circle cx=\"176.0\" cy=\"384.0\" r=\"4.5\" fill=\"#ff0000\"/>"), std::string::npos);
  EXPECT_NE(doc.find("<rect x=\"170.5\" y=\"150.5\" width=\"11\" height=\"11\" fill=\"#ffffff\" stroke=\"#ff0000\""),
            std::string::npos);
  // nothing near: each label at the first candidate place, 9 px right and 4 px below its marker,
  // in the point's colour
  EXPECT_NE(doc.find("<text x=\"185.0\" y=\"388.0\" text-anchor=\"start\" fill=\"#ff0000\">apart</text>"),
            std::string::npos);
  EXPECT_NE(doc.find("<text x=\"185.0\" y=\"160.0\" text-anchor=\"start\" fill=\"#ff0000\">apart</text>"),
            std::string::npos);
  EXPECT_EQ(doc.find("#999999"), std::string::npos);  // no leader lines
}

TEST(SvgScatter, CrowdedLabelsMoveApartWithLeaderLines) {
  const Axis x = axis(0, 10, 0, 1), y = axis(0, 10, 0, 1);
  std::vector<svg::PairedPoint> pts;
  for (int i = 0; i < 6; ++i) pts.push_back({"variant-" + std::to_string(i), svg::kPalette[i], 5, 5, kNaN});
  const std::string doc = svg::paired_scatter({"t", "x", "y", {}}, "f", "o", pts, x, y).str("");
  // six labels on one spot: all at different places, some of them with a leader line
  std::vector<std::pair<std::string, std::string>> places;
  for (const std::string& el : elements(doc, "text"))
    if (el.find("fill=\"#") != std::string::npos && el.find("font-size") == std::string::npos)
      places.emplace_back(attr(el, "x"), attr(el, "y"));
  ASSERT_EQ(places.size(), 6u);
  for (size_t i = 0; i < places.size(); ++i)
    for (size_t j = i + 1; j < places.size(); ++j) EXPECT_NE(places[i], places[j]) << i << " " << j;
  EXPECT_GE(count(doc, "stroke=\"#999999\""), 1u);
}

}  // namespace
