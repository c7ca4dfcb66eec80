#include "chart_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/markup.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace {

namespace fs = std::filesystem;

/// loopdyn's part of the page: builds the charts from the JSON, adds the zoom, checks the data.
/// Plain ES2017 without modules; no console output (the browser tests fail on any).
constexpr const char* kRuntime = R"JS((function () {
  'use strict';
  var fmt = function (v) {
    if (v === null || v === undefined || !isFinite(v)) return '\u2013';
    return String(Number(Number(v).toPrecision(4)));
  };
  var withUnit = function (v, u) { return u ? fmt(v) + ' ' + u : fmt(v); };
  var spec = JSON.parse(document.getElementById('loopdyn-charts').textContent);
  var problems = [];
  var charts = {};
  var made = 0;

  function numberOrNaN(v) { return v === null || v === undefined ? NaN : v; }

  // The data as Chart.js points; on a log axis values <= 0 become gaps.
  function points(c, s) {
    var xs = s.x || c.t || [];
    var pts = [];
    if (s.y.length !== xs.length) problems.push(c.id + ': ' + s.label + ' has ' + s.y.length + ' values for ' + xs.length + ' x');
    var n = Math.min(s.y.length, xs.length);
    for (var i = 0; i < n; ++i) {
      var x = numberOrNaN(xs[i]), y = numberOrNaN(s.y[i]);
      if (c.x.log && !(x > 0)) x = NaN;
      if (c.y.log && !(y > 0)) y = NaN;
      if (typeof x !== 'number' || typeof y !== 'number') problems.push(c.id + ': ' + s.label + ': not a number at ' + i);
      pts.push({x: x, y: y});
    }
    return pts;
  }

  function logTick(v) {
    var m = v / Math.pow(10, Math.floor(Math.log10(v) + 1e-9));
    return Math.abs(m - 1) < 1e-6 || Math.abs(m - 2) < 1e-6 || Math.abs(m - 5) < 1e-6 ? fmt(v) : '';
  }

  // a log axis over whole decades (unless zoomed), so that no point sits on its edge
  function decades(s) {
    if (s.type !== 'logarithmic' || s.options.min !== undefined || s.options.max !== undefined) return;
    if (s.max > 0) s.max = Math.pow(10, Math.ceil(Math.log10(s.max) - 1e-9));
    if (s.min > 0) s.min = Math.pow(10, Math.floor(Math.log10(s.min) + 1e-9));
  }

  function axis(a, ticksLimit, tight, grace) {
    return {
      type: a.log ? 'logarithmic' : 'linear', bounds: tight ? 'data' : 'ticks', grace: grace && !a.log ? '5%' : 0,
      afterDataLimits: decades,
      title: {display: !!a.label, text: a.label || ''},
      ticks: {callback: a.log ? logTick : fmt, maxTicksLimit: ticksLimit},
      grid: {color: function (ctx) { return ctx.tick && ctx.tick.value === 0 && !a.log ? '#888888' : '#e6e6e6'; }}
    };
  }

  // Zoom: drag in the plot area; a mostly horizontal drag zooms x (and fits y to what is
  // visible), a rectangle zooms both; double click or the button resets.
  function fitY(chart, x0, x1) {
    var lo = Infinity, hi = -Infinity;
    chart.data.datasets.forEach(function (ds, k) {
      if (!chart.isDatasetVisible(k)) return;
      ds.data.forEach(function (p) {
        if (p.x >= x0 && p.x <= x1 && isFinite(p.y)) { lo = Math.min(lo, p.y); hi = Math.max(hi, p.y); }
      });
    });
    if (!(lo <= hi)) return null;
    if (chart.options.scales.y.type === 'logarithmic') return [lo / 1.1, hi * 1.1];
    var pad = hi > lo ? 0.05 * (hi - lo) : Math.max(1e-12, 0.05 * Math.abs(hi));
    return [lo - pad, hi + pad];
  }

  function zoomTo(chart, x0, x1, y0, y1) {
    var s = chart.options.scales;
    if (x0 !== null && x1 !== null) {
      s.x.min = Math.min(x0, x1);
      s.x.max = Math.max(x0, x1);
      if (y0 === null || y1 === null) {
        var f = fitY(chart, s.x.min, s.x.max);
        if (f) { y0 = f[0]; y1 = f[1]; }
      }
    }
    if (y0 !== null && y1 !== null) {
      s.y.min = Math.min(y0, y1);
      s.y.max = Math.max(y0, y1);
    }
    chart.update('none');
    if (chart.$reset) chart.$reset.hidden = false;
  }

  function resetZoom(chart) {
    var s = chart.options.scales;
    delete s.x.min; delete s.x.max; delete s.y.min; delete s.y.max;
    chart.update('none');
    if (chart.$reset) chart.$reset.hidden = true;
  }

  function addZoom(chart, box) {
    var canvas = chart.canvas, start = null;
    var local = function (e) {
      var r = canvas.getBoundingClientRect();
      var a = chart.chartArea;
      return {x: Math.min(Math.max(e.clientX - r.left, a.left), a.right), y: Math.min(Math.max(e.clientY - r.top, a.top), a.bottom),
              inside: e.clientX - r.left >= a.left && e.clientX - r.left <= a.right && e.clientY - r.top >= a.top && e.clientY - r.top <= a.bottom};
    };
    var show = function (p) {
      var horizontal = Math.abs(p.y - start.y) < 12, a = chart.chartArea;
      var y0 = horizontal ? a.top : Math.min(p.y, start.y), y1 = horizontal ? a.bottom : Math.max(p.y, start.y);
      box.style.left = canvas.offsetLeft + Math.min(p.x, start.x) + 'px';
      box.style.top = canvas.offsetTop + y0 + 'px';
      box.style.width = Math.abs(p.x - start.x) + 'px';
      box.style.height = y1 - y0 + 'px';
      box.hidden = false;
    };
    canvas.addEventListener('mousedown', function (e) {
      if (e.button !== 0) return;
      var p = local(e);
      if (!p.inside) return;
      start = p;
      e.preventDefault();
    });
    window.addEventListener('mousemove', function (e) { if (start) show(local(e)); });
    window.addEventListener('mouseup', function (e) {
      if (!start) return;
      var p = local(e), x = chart.scales.x, y = chart.scales.y;
      box.hidden = true;
      var dx = Math.abs(p.x - start.x), dy = Math.abs(p.y - start.y);
      if (dx >= 5 && dy < 12) zoomTo(chart, x.getValueForPixel(start.x), x.getValueForPixel(p.x), null, null);
      else if (dx >= 5 && dy >= 12)
        zoomTo(chart, x.getValueForPixel(start.x), x.getValueForPixel(p.x), y.getValueForPixel(start.y), y.getValueForPixel(p.y));
      start = null;
    });
    canvas.addEventListener('dblclick', function () { resetZoom(chart); });
  }

  function byIndex(a, b) { return a.datasetIndex - b.datasetIndex; }

  function make(c) {
    var canvas = document.getElementById('chart-' + c.id);
    if (!canvas) { problems.push(c.id + ': no canvas'); return; }
    var scatter = c.kind === 'scatter';
    // later series drawn on top (Chart.js draws the lowest order last); legend and tooltips keep the given order
    var datasets = c.series.map(function (s, k) {
      return {
        order: -k,
        label: s.label, data: points(c, s), borderColor: s.color || '#000000',
        backgroundColor: s.fill || s.color || '#000000', borderWidth: s.width || 1.5, borderDash: s.dash || [],
        pointRadius: scatter ? 6 : 0, pointHoverRadius: scatter ? 8 : 4, pointHitRadius: scatter ? 8 : 4,
        pointStyle: s.point_style || 'circle', pointBorderColor: s.color, pointBorderWidth: 2,
        showLine: !scatter || !!s.line, fill: false, tension: 0, spanGaps: false,
        $tips: s.tips, $v: s.v
      };
    });
    var labels = {
      id: 'loopdynLabels',
      afterDatasetsDraw: function (chart) {
        if (!scatter) return;
        var ctx = chart.ctx;
        ctx.save();
        ctx.font = '12px sans-serif';
        chart.data.datasets.forEach(function (ds, k) {
          if (!chart.isDatasetVisible(k)) return;
          var el = chart.getDatasetMeta(k).data[0];
          if (!el || !isFinite(el.x) || !isFinite(el.y)) return;
          ctx.fillStyle = ds.borderColor;
          ctx.fillText(ds.label, el.x + 9, el.y - 6);
        });
        ctx.restore();
      }
    };
    var config = {
      type: scatter ? 'scatter' : 'line',
      data: {datasets: datasets},
      plugins: [labels],
      options: {
        animation: false, responsive: true, maintainAspectRatio: false, parsing: false, normalized: true,
        interaction: scatter ? {mode: 'nearest', intersect: true}
                             : {mode: 'nearest', axis: c.interaction === 'xy' ? 'xy' : 'x', intersect: false},
        scales: {x: axis(c.x, 12, !scatter && !c.interaction, scatter), y: axis(c.y, 8, false, scatter)},
        plugins: {
          title: {display: true, text: c.title, font: {size: 14}},
          legend: {position: 'top', labels: {boxHeight: 2, usePointStyle: scatter, sort: byIndex}},
          decimation: {enabled: !scatter, algorithm: 'min-max'},
          tooltip: {
            itemSort: byIndex,
            callbacks: {
              title: function (items) {
                if (!items.length) return '';
                if (scatter) return items[0].dataset.label;
                return (c.x.name || 'x') + ' = ' + withUnit(items[0].parsed.x, c.x.unit);
              },
              label: function (item) {
                var ds = item.dataset, i = item.dataIndex;
                var v = ds.$v && ds.$v[i] !== undefined ? ds.$v[i] : item.parsed.y;
                if (scatter)
                  return (ds.$tips ? ds.$tips[i] : 'y') + ': ' + withUnit(v, c.y.unit) + ' at ' + fmt(item.parsed.x) + (c.x.unit ? ' ' + c.x.unit : '');
                return ds.label + ': ' + withUnit(v, c.y.unit);
              }
            }
          }
        }
      }
    };
    var chart = new Chart(canvas, config);
    var fig = canvas.closest('figure');
    var box = fig ? fig.querySelector('.zoombox') : null;
    var reset = fig ? fig.querySelector('button.reset') : null;
    if (reset) {
      chart.$reset = reset;
      reset.addEventListener('click', function () { resetZoom(chart); });
    }
    if (box) addZoom(chart, box);
    if (chart.data.datasets.length !== c.series.length) problems.push(c.id + ': ' + chart.data.datasets.length + ' datasets');
    charts[c.id] = chart;
    ++made;
  }

  if (typeof Chart === 'undefined') problems.push('Chart.js missing');
  else spec.forEach(function (c) {
    try { make(c); } catch (e) { problems.push(c.id + ': ' + e.message); }
  });
  window.loopdynCharts = {charts: charts, zoomTo: zoomTo, resetZoom: resetZoom, fmt: fmt};
  document.body.setAttribute('data-charts', String(made));
  document.body.setAttribute('data-check', problems.length ? problems.join('; ') : 'ok');
})();
)JS";

std::string read_file(const std::string& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string chartjs_path() {
  const char* env = std::getenv("LOOPDYN_CHARTJS");
  return env && *env ? std::string(env) : std::string("/usr/share/javascript/chart.js/chart.min.js");
}

std::string chartjs_source() {
  const std::string path = chartjs_path();
  bool ok = false;
  std::string text = read_file(path, ok);
  if (!ok || text.empty())
    throw InputError(fmt::format("error: --report needs Chart.js, inlined into the page, and cannot read {}: install "
                                 "Debian's package libjs-chart.js (apt-get install libjs-chart.js), or set "
                                 "LOOPDYN_CHARTJS to a chart.umd.js / chart.min.js of Chart.js 3 or 4",
                                 path));
  if (text.find("Chart") == std::string::npos || text.find("function") == std::string::npos)
    throw InputError(fmt::format("error: --report: {} does not look like Chart.js (no 'Chart' in it); point "
                                 "LOOPDYN_CHARTJS at chart.min.js of Chart.js 3 or 4, or unset it",
                                 path));
  return inline_script(std::move(text));
}

std::string inline_script(std::string text) {
  // inside <script> nothing may close it: "</script" is only possible in a string, comment or
  // regular expression, where "<\/" means the same
  for (size_t p = 0; (p = text.find("</", p)) != std::string::npos; p += 3) text.replace(p, 2, "<\\/");
  return text;
}

std::string sig3(double v) {
  if (!std::isfinite(v)) return "–";
  if (v == 0) return "0";
  int e = static_cast<int>(std::floor(std::log10(std::abs(v))));
  const double scale = std::pow(10.0, e - 2);
  const double rv = std::round(v / scale) * scale;
  e = static_cast<int>(std::floor(std::log10(std::abs(rv))));
  if (e < -3 || e >= 6) return fmt::format("{:.2e}", rv);
  return fmt::format("{:.{}f}", rv, std::max(0, 2 - e));
}

nlohmann::json chart_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::stod(fmt::format("{:.6g}", v));
}

std::string script_json(const nlohmann::json& j) {
  const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string o;
  o.reserve(s.size() + 64);
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '<') o += "\\u003c";
    else if (c == '>') o += "\\u003e";
    else if (c == '&') o += "\\u0026";
    else if (static_cast<unsigned char>(c) == 0xE2 && i + 2 < s.size() &&
             static_cast<unsigned char>(s[i + 1]) == 0x80 &&
             (static_cast<unsigned char>(s[i + 2]) == 0xA8 || static_cast<unsigned char>(s[i + 2]) == 0xA9)) {
      o += static_cast<unsigned char>(s[i + 2]) == 0xA8 ? "\\u2028" : "\\u2029";  // line separators
      i += 2;
    } else o += c;
  }
  return o;
}

std::string chart_style() {
  return "figure.chart{margin:1.2em 0;max-width:1100px}\n"
         "figure.chart .plot{position:relative;height:380px;border:1px solid #ddd;background:#fff}\n"
         "figure.chart .zoombox{position:absolute;background:rgba(31,119,180,0.15);border:1px solid #1f77b4;"
         "pointer-events:none}\n"
         "figure.chart button.reset{position:absolute;right:6px;bottom:6px;font-size:0.8em}\n"
         "figure.chart figcaption{font-size:0.9em;color:#444;max-width:62em;margin-top:0.3em}\n";
}

std::string chart_figure(const std::string& id, const std::string& caption_html) {
  return fmt::format("<figure class=\"chart\"><div class=\"plot\"><canvas id=\"chart-{0}\" aria-label=\"chart {0}\" "
                     "role=\"img\"></canvas><div class=\"zoombox\" hidden=\"\"></div><button class=\"reset\" "
                     "type=\"button\" hidden=\"\">reset zoom</button></div><figcaption>{1}</figcaption></figure>\n",
                     xml_escaped(id), caption_html);
}

std::string charts_script(const std::string& chartjs, const nlohmann::json& charts) {
  return "<script>\n" + chartjs + "\n</script>\n<script type=\"application/json\" id=\"loopdyn-charts\">" +
         script_json(charts) + "</script>\n<script>\n" + kRuntime + "</script>\n";
}

std::vector<std::string> stale_report_plots(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  const fs::path d(dir.empty() ? std::string(".") : dir);
  if (!fs::is_directory(d, ec)) return out;
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::path& p = it->path();
    if (p.extension() != ".svg" || !it->is_regular_file(ec)) continue;
    std::ifstream in(p, std::ios::binary);
    std::string first;
    std::getline(in, first);
    if (first.find(kOwnedFileMarker) != std::string::npos && first.find("(the report option)") != std::string::npos)
      out.push_back(p.string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string stale_report_note(const std::string& dir) {
  const std::vector<std::string> stale = stale_report_plots(dir);
  if (stale.empty()) return "";
  std::string names;
  for (size_t i = 0; i < stale.size() && i < 4; ++i) names += (i ? ", " : "") + fs::path(stale[i]).filename().string();
  if (stale.size() > 4) names += ", ...";
  return fmt::format("note: --report {}: {} {} of an older loopdyn report ({}) {} no longer written nor shown: the "
                     "charts are inside index.html now; delete {} when you no longer need {}",
                     dir, stale.size(), stale.size() == 1 ? "plot" : "plots", names, stale.size() == 1 ? "is" : "are",
                     stale.size() == 1 ? "it" : "them", stale.size() == 1 ? "it" : "them");
}

}  // namespace loopdyn::cli
