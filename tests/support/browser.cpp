#include "support/browser.hpp"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <utility>

#include <fmt/format.h>

namespace loopdyn::test {

namespace fs = std::filesystem;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Single quotes for sh.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// The console lines of a Chromium log: "[pid:tid:time:INFO:CONSOLE:N] "text", source: URL (N)".
std::vector<std::string> console_lines(const std::string& log) {
  std::vector<std::string> v;
  std::istringstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(":CONSOLE") != std::string::npos) v.push_back(line);
  return v;
}

}  // namespace

std::string browser_path() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser", "/usr/bin/google-chrome"})
    if (fs::exists(p)) return p;
  return "";
}

bool browser_available() { return !browser_path().empty(); }

bool skip_without_browser() {
  if (browser_available()) return false;
  const char* require = std::getenv("LOOPDYN_REQUIRE_BROWSER");
  if (require && std::string(require) == "1")
    ADD_FAILURE() << "no browser (LOOPDYN_REQUIRE_BROWSER=1): apt-get install chromium";
  return true;
}

double Screenshot::drawn_fraction(int tolerance) const {
  if (width <= 0 || height <= 0 || rgba.size() < 4) return 0;
  const std::uint8_t* bg = rgba.data();
  size_t drawn = 0;
  const size_t n = static_cast<size_t>(width) * static_cast<size_t>(height);
  for (size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = rgba.data() + 4 * i;
    for (int c = 0; c < 3; ++c)
      if (std::abs(int(p[c]) - int(bg[c])) > tolerance) {
        ++drawn;
        break;
      }
  }
  return static_cast<double>(drawn) / static_cast<double>(n);
}

int Screenshot::distinct_colors() const {
  std::set<int> colors;
  for (size_t i = 0; i + 3 < rgba.size(); i += 4)
    colors.insert((rgba[i] >> 4) << 8 | (rgba[i + 1] >> 4) << 4 | (rgba[i + 2] >> 4));
  return static_cast<int>(colors.size());
}

namespace {

/// Hue in degrees [0, 360) and saturation (HSV) of 8-bit RGB.
std::pair<double, double> hue_saturation(int r, int g, int b) {
  const int mx = std::max({r, g, b}), mn = std::min({r, g, b});
  if (mx == 0 || mx == mn) return {0.0, 0.0};
  const double d = mx - mn;
  double h = mx == r ? (g - b) / d : mx == g ? 2 + (b - r) / d : 4 + (r - g) / d;
  h *= 60;
  if (h < 0) h += 360;
  return {h, d / mx};
}

}  // namespace

size_t Screenshot::pixels_of_hue(std::uint32_t rgb, double hue_degrees) const {
  const auto [hue, sat] = hue_saturation(rgb >> 16 & 0xff, rgb >> 8 & 0xff, rgb & 0xff);
  size_t n = 0;
  for (size_t i = 0; i + 3 < rgba.size(); i += 4) {
    const auto [h, s] = hue_saturation(rgba[i], rgba[i + 1], rgba[i + 2]);
    const double dh = std::min(std::abs(h - hue), 360 - std::abs(h - hue));
    if (s > 0.5 * sat && dh <= hue_degrees && std::max({rgba[i], rgba[i + 1], rgba[i + 2]}) > 40) ++n;
  }
  return n;
}

Screenshot read_png(const fs::path& file) {
  Screenshot s;
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return s;
  image.format = PNG_FORMAT_RGBA;
  std::vector<std::uint8_t> buffer(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, buffer.data(), 0, nullptr)) {
    png_image_free(&image);
    return s;
  }
  s.width = static_cast<int>(image.width);
  s.height = static_cast<int>(image.height);
  s.rgba = std::move(buffer);
  return s;
}

PageLoad load_page(const fs::path& page, const fs::path& png, int width, int height, int budget_ms) {
  PageLoad r;
  const std::string chromium = browser_path();
  if (chromium.empty()) {
    r.failure = "no browser installed (apt-get install chromium)";
    return r;
  }
  std::random_device rd;
  const fs::path work = fs::temp_directory_path() / fmt::format("loopdyn-browser-{:08x}{:08x}", rd(), rd());
  fs::create_directories(work);
  const fs::path shot = png.empty() ? work / "shot.png" : png;
  const std::string url = "file://" + fs::absolute(page).string();
  // software WebGL (SwiftShader): a CI machine has no GPU; a fresh profile per load, so that
  // tests running in parallel do not share one
  const std::string common =
      fmt::format("timeout 120 {} --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader "
                  "--no-first-run --disable-extensions --hide-scrollbars --enable-logging=stderr --v=0 "
                  "--window-size={},{} --virtual-time-budget={} --user-data-dir={}",
                  quoted(chromium), width, height, budget_ms, quoted((work / "profile").string()));
  const std::string take = fmt::format("{} --screenshot={} {} >{} 2>{}", common, quoted(shot.string()), quoted(url),
                                       quoted((work / "shot.out").string()), quoted((work / "shot.log").string()));
  const int take_status = std::system(take.c_str());
  const std::string dump = fmt::format("{} --dump-dom {} >{} 2>{}", common, quoted(url),
                                       quoted((work / "dom.html").string()), quoted((work / "dom.log").string()));
  const int dump_status = std::system(dump.c_str());
  r.console = console_lines(read_text(work / "shot.log"));
  r.dom = read_text(work / "dom.html");
  r.shot = read_png(shot);
  if (take_status != 0 || dump_status != 0 || r.shot.width == 0 || r.dom.empty())
    r.failure = fmt::format("chromium exited with {} (screenshot) and {} (DOM); log: {}", take_status, dump_status,
                            read_text(work / "shot.log"));
  else r.ok = true;
  std::error_code ec;
  fs::remove_all(work, ec);
  return r;
}

}  // namespace loopdyn::test
