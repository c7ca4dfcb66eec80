#pragma once
/// \file browser.hpp
/// Loads a page loopdyn wrote into a real browser (Debian's headless Chromium, software WebGL) and
/// reports what a user would see: every console message (an error, an uncaught exception, a
/// warning or a log line: loopdyn's pages write none, so any is a finding), the page's DOM after its
/// scripts ran, and its screenshot as pixels. The tests of the 3D view (loopdyn view) and of the
/// report pages (compare --report, identify --report) use it.
///
/// Chromium is a test dependency (scripts/test.sh installs it). Without it, browser_available()
/// is false and the tests skip, unless LOOPDYN_REQUIRE_BROWSER=1 (set by scripts/test.sh), which
/// makes a missing browser a failure.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace loopdyn::test {

/// The Chromium executable ("" when none is installed).
std::string browser_path();

/// True when a browser is installed; false means "skip", unless LOOPDYN_REQUIRE_BROWSER=1.
bool browser_available();

/// For a test that needs the browser: false when it is installed; else true (skip the test), after
/// adding a test failure when LOOPDYN_REQUIRE_BROWSER=1. Use: if (skip_without_browser()) GTEST_SKIP();
bool skip_without_browser();

/// A screenshot as 8-bit RGBA pixels, row by row.
struct Screenshot {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
  /// The fraction of pixels that differ from the top-left pixel (the background) by more than
  /// `tolerance` in some channel: 0 for a blank page.
  double drawn_fraction(int tolerance = 8) const;
  /// The number of distinct colours (quantised to 4 bits per channel), at most 4096.
  int distinct_colors() const;
  /// The number of pixels of the colour family of `rgb` (0xRRGGBB, a saturated colour): hue within
  /// `hue_degrees` of its hue and saturation above half of its own, any brightness (shading,
  /// antialiasing and the browser's rendering change brightness, not the hue of a surface).
  size_t pixels_of_hue(std::uint32_t rgb, double hue_degrees = 15) const;
};

/// What one page load showed.
struct PageLoad {
  bool ok = false;                   ///< the browser ran and wrote the screenshot and the DOM
  std::string failure;               ///< why not (!ok): the command and its exit status
  std::vector<std::string> console;  ///< every console message, as Chromium logged it
  std::string dom;                   ///< the serialised DOM after the scripts ran
  Screenshot shot;
};

/// Opens `page` (a file, loaded as file://) at width x height in headless Chromium, lets its
/// scripts run for `budget_ms` of virtual time, and returns the console, the DOM and the
/// screenshot (also written to `png` when it is not empty, for a person to look at).
PageLoad load_page(const std::filesystem::path& page, const std::filesystem::path& png = {}, int width = 1200,
                   int height = 800, int budget_ms = 3000);

/// Reads an RGBA or RGB PNG file (libpng); empty on failure.
Screenshot read_png(const std::filesystem::path& file);

}  // namespace loopdyn::test
