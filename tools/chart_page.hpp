#pragma once
/// \file chart_page.hpp
/// The interactive charts of the report pages (`loopdyn compare --report`, `loopdyn identify
/// --report`): Chart.js (Debian's libjs-chart.js, read at run time and inlined, so that a page is
/// one self-contained file) and a small script of loopdyn's that builds the charts from a JSON
/// description embedded in the page, with zoom (drag a rectangle, or a range along x; double
/// click or the button resets), tooltips in 4 significant digits with units, and legends whose
/// entries toggle their series (Chart.js). Once the charts exist the script sets
/// `data-charts="N"` (how many) and `data-check` ("ok", or what is wrong with the embedded data)
/// on <body>; it writes nothing to the console. Its functions are reachable as
/// `window.loopdynCharts` {charts (by id), zoomTo(chart, x0, x1, y0, y1), resetZoom(chart), fmt}.
///
/// The JSON (charts_script's argument) is an array of charts:
///   {"id", "kind": "line"|"scatter", "title", "notes": [text],
///    "x": {"label", "name", "unit", "log"}, "y": {"label", "unit", "log"},
///    "t": [shared x of the series],
///    "series": [{"label", "y": [...], "x": [own x, else t], "color", "width", "dash": [on, off],
///                "v": [values shown in tooltips instead of y], "tips": [per point label],
///                "point_style": [per point], "fill": [per point], "line": bool (scatter)}]}
/// with null for a missing value; `name` is the x quantity's short name in tooltips ("t").

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace loopdyn::cli {

/// Where Chart.js is read from: the environment variable LOOPDYN_CHARTJS when set and not empty
/// (systems without Debian's package), else /usr/share/javascript/chart.js/chart.min.js.
std::string chartjs_path();

/// The text of Chart.js (chartjs_path()), its license header included. Throws InputError when the
/// file cannot be read (the message names the Debian package libjs-chart.js and LOOPDYN_CHARTJS)
/// or does not look like Chart.js 3 or 4 (no `Chart` global).
std::string chartjs_source();

/// Three significant digits, plain notation for magnitudes in [1e-3, 1e6) ("0.00123", "1230",
/// "0"), else "1.23e+06"; "–" (an en dash) for a non-finite value.
std::string sig3(double v);

/// `v` rounded to 6 significant digits (the page's numbers: 1e-6 relative is far below what a
/// chart shows and keeps the page about three times smaller than 17 digits); null when not finite.
nlohmann::json chart_number(double v);

/// JavaScript text that may stand inside a <script> element: every "</" written "<\/" (the same
/// text inside a string, comment or regular expression), so that nothing closes the element.
std::string inline_script(std::string text);

/// `j` as text that may stand inside a <script> element: '<', '>' and '&' (only inside JSON
/// strings) written as \u003c, \u003e, \u0026, so no "</script" or "<!--" can end it.
std::string script_json(const nlohmann::json& j);

/// The <style> of the charts (to go into <head>).
std::string chart_style();

/// A chart's place in the page: <figure> with a <canvas id="chart-ID">, a reset button and the
/// caption `caption_html` (already escaped).
std::string chart_figure(const std::string& id, const std::string& caption_html);

/// The scripts that go at the end of <body>: Chart.js (`chartjs`, from chartjs_source()), the
/// charts' JSON in <script type="application/json" id="loopdyn-charts"> and loopdyn's script.
std::string charts_script(const std::string& chartjs, const nlohmann::json& charts);

/// The plots (*.svg) an older loopdyn wrote into the report directory `dir` (their first line
/// has kOwnedFileMarker and "(the report option)"): reports are single pages now, and these are
/// left in place (never deleted) but no longer linked. Sorted paths; empty when none.
std::vector<std::string> stale_report_plots(const std::string& dir);

/// A note for stderr about stale_report_plots(dir) (they may be deleted); "" when there are none.
std::string stale_report_note(const std::string& dir);

}  // namespace loopdyn::cli
