// The static sketch of `loopdyn view --svg` (view_scene.hpp: view_svg): an orthographic view of one
// sample, drawn back to front.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "loopdyn/model/markup.hpp"
#include "view_scene.hpp"

namespace loopdyn::cli {

namespace {

const char* kLoopColor[] = {"#e8590c", "#7048e8", "#0c8599", "#c2255c", "#2f9e44", "#1971c2"};

struct Item {
  double depth = 0;
  std::string svg;
  std::string label;  ///< drawn after every shape, so that no link hides it
};

}  // namespace

std::string view_svg(const Scene& sc, size_t k, double azimuth, double elevation, const std::string& marker) {
  const SceneSample& s = sc.samples.at(k);
  const double az = azimuth * std::numbers::pi / 180, el = elevation * std::numbers::pi / 180;
  // screen axes: right and up; depth towards the viewer
  const Vec3<double> right{-std::sin(az), std::cos(az), 0};
  const Vec3<double> upv{-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
  const Vec3<double> toward{std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const auto dot = [](const Vec3<double>& a, const Vec3<double>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; };

  // the extent of the drawing at this sample
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const auto grow = [&](const Vec3<double>& p) {
    x0 = std::min(x0, dot(p, right));
    x1 = std::max(x1, dot(p, right));
    y0 = std::min(y0, dot(p, upv));
    y1 = std::max(y1, dot(p, upv));
  };
  for (const Pose<double>& T : s.frames) grow(T.p);
  for (const SceneSegment& g : sc.segments) grow(world(s, g.a));
  for (const SceneMass& m : sc.masses) grow(world(s, m.at));
  if (sc.payload) grow(world(s, sc.payload->at));
  const double W = 900, H = 680, margin = 60, top = 50;
  const double span = std::max({x1 - x0, y1 - y0, 1e-6});
  const double scale =
      std::min((W - 2 * margin) / std::max(x1 - x0, span * 0.2), (H - top - margin) / std::max(y1 - y0, span * 0.2));
  const double cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
  const auto X = [&](const Vec3<double>& p) { return W / 2 + (dot(p, right) - cx) * scale; };
  const auto Y = [&](const Vec3<double>& p) { return top + (H - top) / 2 - (dot(p, upv) - cy) * scale; };
  const double r = std::clamp(0.011 * sc.size * scale, 2.0, 9.0);

  std::vector<Item> items;
  for (const SceneSegment& g : sc.segments) {
    const Vec3<double> a = world(s, g.a), b = world(s, g.b);
    if (std::hypot(X(a) - X(b), Y(a) - Y(b)) < 0.5 && std::abs(dot(a - b, toward)) < 1e-9) continue;
    const std::string color = g.loop >= 0 ? kLoopColor[g.loop % 6] : "#8d99ab";
    items.push_back(
        {(dot(a, toward) + dot(b, toward)) / 2,
         fmt::format("<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"{}\" "
                     "stroke-width=\"{:.1f}\" stroke-linecap=\"round\"{}/>",
                     X(a), Y(a), X(b), Y(b), color, g.slide ? r : 2 * r, g.slide ? " stroke-dasharray=\"4 3\"" : "")});
  }
  for (const SceneJoint& q : sc.joints) {
    const Vec3<double> p = s.frames[q.frame].p;
    const std::string stroke = q.active ? "#c92a2a" : (q.loop >= 0 ? kLoopColor[q.loop % 6] : "#495057");
    const std::string shape =
        q.prismatic ? fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"", X(p) - 1.6 * r,
                                  Y(p) - 1.6 * r, 3.2 * r, 3.2 * r)
                    : fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"", X(p), Y(p), 1.6 * r);
    items.push_back({dot(p, toward) + 1e-9,
                     fmt::format("{} fill=\"{}\" stroke=\"{}\" stroke-width=\"2\"/>", shape,
                                 q.active ? "#c92a2a" : "#ffffff", stroke),
                     fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"j\">{}</text>", X(p) + 2.2 * r,
                                 Y(p) - 1.8 * r, xml_escaped(q.var))});
  }
  for (const SceneLoop& l : sc.loops) {
    const Vec3<double> p = s.frames[l.closing].p;
    items.push_back({dot(p, toward) + 2e-9,
                     fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\" fill=\"none\" stroke=\"#e03131\" "
                                 "stroke-width=\"2.5\"/>",
                                 X(p), Y(p), 2.8 * r),
                     fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" class=\"cut\">cut {} \u2261 {}</text>",
                                 X(p) + 2.6 * r, Y(p) + 3.6 * r + 6, l.closing, l.target)});
  }
  const auto mass = [&](const SceneMass& m, const char* fill, bool box) {
    const Vec3<double> p = world(s, m.at);
    const double size = 1.3 * r;
    const std::string shape = box ? fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"",
                                                X(p) - size, Y(p) - size, 2 * size, 2 * size)
                                  : fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"{:.1f}\"", X(p), Y(p), size);
    items.push_back(
        {dot(p, toward) + 3e-9, fmt::format("{} fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1\"><title>{} "
                                            "{:.3g} kg</title></{}>",
                                            shape, fill, xml_escaped(m.name), m.mass, box ? "rect" : "circle")});
  };
  for (const SceneMass& m : sc.masses) mass(m, "#343a40", false);
  if (sc.payload) mass(*sc.payload, "#1971c2", true);
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth < b.depth; });

  std::ostringstream o;
  o << "<!-- " << marker << " -->\n"
    << fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" "
                   "font-family=\"sans-serif\" font-size=\"12\">\n",
                   W, H)
    << "<style>text { paint-order: stroke; stroke: #ffffff; stroke-width: 3px; stroke-linejoin: round; } .j { fill: #212529; } .cut { fill: #c92a2a; font-weight: bold; } .t { font-size: 15px; font-weight: "
       "bold; } .s { fill: #495057; }</style>\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
    << fmt::format("<text x=\"12\" y=\"22\" class=\"t\">{}</text>\n", xml_escaped(sc.robot));
  std::string pose;
  for (size_t i = 0; i < s.q.size() && static_cast<int>(i) < sc.n_active; ++i)
    pose += fmt::format("{}{} = {:.4g}{}", i ? ", " : "", sc.coord_name[i],
                        sc.revolute[i] ? s.q[i] * 180 / std::numbers::pi : s.q[i], sc.revolute[i] ? "\u00b0" : " m");
  o << fmt::format("<text x=\"12\" y=\"40\" class=\"s\">{} (t = {:.3f} s); view from azimuth {}\u00b0, elevation "
                   "{}\u00b0</text>\n",
                   xml_escaped(pose), s.t, azimuth, elevation);
  for (const Item& it : items) o << it.svg << "\n";
  for (const Item& it : items)
    if (!it.label.empty()) o << it.label << "\n";
  // legend
  double ly = H - 14;
  for (size_t l = sc.loops.size(); l-- > 0;) {
    o << fmt::format("<rect x=\"12\" y=\"{:.0f}\" width=\"10\" height=\"10\" fill=\"{}\"/><text x=\"28\" y=\"{:.0f}\" "
                     "class=\"s\">loop {} ({}): frame {} closes frame {}</text>\n",
                     ly - 9, kLoopColor[l % 6], ly, sc.loops[l].index, sc.loops[l].kind, sc.loops[l].closing,
                     sc.loops[l].target);
    ly -= 16;
  }
  o << fmt::format("<text x=\"12\" y=\"{:.0f}\" class=\"s\">filled red: active joints; white: passive; red "
                   "rings: cuts; dark dots: centres of mass; blue square: payload</text>\n",
                   ly);
  o << "</svg>\n";
  return o.str();
}

}  // namespace loopdyn::cli
