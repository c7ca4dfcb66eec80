// The report pages (tools/html_report.cpp, tools/chart_page.cpp, tools/identified_files.cpp):
// compare --report on a synthetic result: one self-contained page, well-formed (a small tag-stack
// checker), its embedded chart data equal to the study's numbers, identical variants drawn once,
// names escaped (also inside the script), the rule never to overwrite a file loopdyn did not write;
// and both pages (identify's made by the command-line tool) in headless Chromium: no console
// message, charts drawn, zoom, legend and tooltips working.

#include "html_report.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "loopdyn/model/errors.hpp"
#include "support/browser.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::cli::write_html_report;
using loopdyn::study::CompareResult;
using loopdyn::study::VariantResult;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// ---------------------------------------------------------------------------------------------
// A tiny checker of the markup the report emits: balanced tags on a stack, quoted attributes,
// only known elements, entities among the five XML ones (and &#NN;), no '<' in text, <style> and
// <script> raw text. Returns "" when fine, else what is wrong. Also collects the attribute values.

struct Markup {
  std::set<std::string> elements;  ///< allowed
  std::set<std::string> void_elements;
  std::string root;
};

const Markup kHtml{{"html", "head",  "meta",   "title",      "style",  "body",   "h1",     "h2",      "h3",      "p",
                    "b",    "table", "tr",     "th",         "td",     "span",   "div",    "details", "summary", "ol",
                    "ul",   "li",    "figure", "figcaption", "canvas", "button", "script", "hr"},
                   {"meta", "hr", "br"},
                   "html"};

bool valid_entities(const std::string& s, std::string& why) {
  for (size_t i = s.find('&'); i != std::string::npos; i = s.find('&', i + 1)) {
    const size_t semi = s.find(';', i);
    const std::string ent = semi == std::string::npos ? s.substr(i, 8) : s.substr(i, semi - i + 1);
    static const std::set<std::string> named{"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"};
    bool ok = named.count(ent) > 0;
    if (!ok && ent.size() > 3 && ent[1] == '#')
      ok = std::all_of(ent.begin() + 2, ent.end() - 1,
                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (!ok) {
      why = "bad entity '" + ent + "'";
      return false;
    }
  }
  return true;
}

std::string check_markup(const std::string& doc, const Markup& m, std::vector<std::string>* attr_values = nullptr) {
  std::vector<std::string> stack;
  bool seen_root = false;
  size_t i = 0;
  auto is_name = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == ':' || c == '_'; };
  while (i < doc.size()) {
    const size_t lt = doc.find('<', i);
    const std::string text = doc.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    std::string why;
    if (!valid_entities(text, why)) return why + " in text";
    if (text.find('>') != std::string::npos) return "raw '>' in text near: " + text.substr(0, 60);
    if (stack.empty() && text.find_first_not_of(" \t\r\n") != std::string::npos)
      return "text outside the root element: " + text.substr(0, 60);
    if (lt == std::string::npos) break;
    if (doc.compare(lt, 4, "<!--") == 0) {
      const size_t end = doc.find("-->", lt + 4);
      if (end == std::string::npos) return "unterminated comment";
      if (doc.substr(lt + 4, end - lt - 4).find("--") != std::string::npos) return "'--' inside a comment";
      i = end + 3;
      continue;
    }
    if (doc.compare(lt, 9, "<!DOCTYPE") == 0) {
      if (seen_root) return "DOCTYPE after the root";
      i = doc.find('>', lt) + 1;
      continue;
    }
    size_t p = lt + 1;
    const bool closing = p < doc.size() && doc[p] == '/';
    if (closing) ++p;
    const size_t n0 = p;
    while (p < doc.size() && is_name(doc[p])) ++p;
    const std::string name = doc.substr(n0, p - n0);
    if (name.empty()) return "empty tag name at " + std::to_string(lt);
    if (!m.elements.count(name)) return "unexpected element <" + name + ">";
    if (closing) {
      while (p < doc.size() && std::isspace(static_cast<unsigned char>(doc[p]))) ++p;
      if (p >= doc.size() || doc[p] != '>') return "malformed end tag </" + name;
      if (stack.empty() || stack.back() != name)
        return "end tag </" + name + "> does not match <" + (stack.empty() ? std::string("none") : stack.back()) + ">";
      stack.pop_back();
      i = p + 1;
      continue;
    }
    // attributes
    std::set<std::string> attrs;
    bool self_closing = false;
    for (;;) {
      while (p < doc.size() && std::isspace(static_cast<unsigned char>(doc[p]))) ++p;
      if (p >= doc.size()) return "unterminated tag <" + name;
      if (doc[p] == '>') break;
      if (doc.compare(p, 2, "/>") == 0) {
        self_closing = true;
        ++p;
        break;
      }
      const size_t a0 = p;
      while (p < doc.size() && is_name(doc[p])) ++p;
      const std::string an = doc.substr(a0, p - a0);
      if (an.empty()) return "bad attribute in <" + name + "> at " + std::to_string(p);
      if (!attrs.insert(an).second) return "duplicate attribute " + an + " in <" + name + ">";
      if (doc.compare(p, 2, "=\"") != 0) return "attribute " + an + " in <" + name + "> not quoted";
      p += 2;
      const size_t close = doc.find('"', p);
      if (close == std::string::npos) return "unterminated attribute value";
      const std::string value = doc.substr(p, close - p);
      if (value.find('<') != std::string::npos) return "'<' in attribute " + an;
      if (!valid_entities(value, why)) return why + " in attribute " + an;
      if (attr_values) attr_values->push_back(value);
      p = close + 1;
    }
    if (stack.empty()) {
      if (seen_root) return "second root element <" + name + ">";
      if (name != m.root) return "root is <" + name + ">, expected <" + m.root + ">";
      seen_root = true;
    }
    if (!self_closing && !m.void_elements.count(name)) stack.push_back(name);
    i = p + 1;
    if (name == "style" && !self_closing) {  // raw text up to </style>
      const size_t end = doc.find("</style>", i);
      if (end == std::string::npos) return "unterminated <style>";
      if (doc.substr(i, end - i).find_first_of("<&") != std::string::npos) return "markup in <style>";
      i = end;
    }
    if (name == "script" && !self_closing) {  // raw text up to the first </script (HTML's rule)
      const size_t end = doc.find("</script", i);
      if (end == std::string::npos) return "unterminated <script>";
      if (doc.substr(i, end - i).find("<!--") != std::string::npos) return "'<!--' in a <script>";
      i = end;
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (!seen_root) return "no root element";
  return "";
}

// ---------------------------------------------------------------------------------------------
// A synthetic result: 2 joints, "full" and two simplified variants, 41 cycle samples, 60 Monte
// Carlo samples per variant; "point-masses" has sensitivities spanning three decades.

VariantResult variant(const std::string& name, const std::vector<std::vector<double>>& tau_full, double err,
                      double sens_centre, double sens_decades, std::mt19937& rng) {
  VariantResult v;
  v.name = name;
  v.description = name == "full" ? "no assumption" : "assumption '" + name + "' on the arm <links 2-4>";
  v.parameters = name == "full" ? 40 : 28;
  v.base = name == "full" ? 24 : 17;
  v.base_symbolic = v.base;
  for (int k = 0; k < v.base; ++k) v.base_names.push_back("XX" + std::to_string(k + 1) + "R");
  v.ops_add = name == "full" ? 900 : 500 + static_cast<int>(1000 * err);
  v.ops_mul = name == "full" ? 1100 : 600;
  v.ops_div = 2;
  v.ops_fcn = 12;
  v.ops_ratio = (v.ops_add + v.ops_mul) / 2000.0;
  v.time_ns = 800 * v.ops_ratio;
  v.time_ratio = v.ops_ratio;
  std::normal_distribution<double> nd(0, 1);
  v.tau = tau_full;
  for (size_t k = 0; k < v.tau.size(); ++k)
    for (size_t j = 0; j < v.tau[k].size(); ++j) v.tau[k][j] += err * std::sin(3.0 * k / 10.0 + j) * (j + 1);
  for (int j = 0; j < 2; ++j) {
    v.rms_error.push_back(err * 0.7 * (j + 1));
    v.max_error.push_back(err * (j + 1));
    v.rms_error_exciting.push_back(err * 0.9 * (j + 1));
    v.max_error_exciting.push_back(err * 1.3 * (j + 1));
  }
  v.rms_relative = err / 50;
  for (int s = 0; s < 60; ++s)
    v.sensitivity.push_back(sens_centre * std::pow(10.0, sens_decades * (s / 59.0 - 0.5) + 0.02 * nd(rng)));
  std::vector<double> sorted = v.sensitivity;
  std::sort(sorted.begin(), sorted.end());
  v.sensitivity_median = sorted[30];
  v.sensitivity_p95 = sorted[56];
  v.condition = name == "full" ? 1234.5 : 87.6;
  return v;
}

CompareResult synthetic(const std::string& third = "point-masses") {
  CompareResult r;
  r.robot = "test palletizer";
  r.joints = {"q1", "q2"};
  r.cycle.name = "palletizing";
  r.cycle.description = "pick -> lift -> turn 150 deg -> place and back";
  r.exciting.name = "fourier";
  r.exciting.description = "5 harmonics, period 10 s";
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    r.cycle.t.push_back(t);
    r.tau_full.push_back({300 * std::sin(1.5 * t), 1200 + 400 * std::cos(t)});
  }
  for (int k = 0; k <= 100; ++k) r.exciting.t.push_back(0.1 * k);
  std::mt19937 rng(7);
  r.variants.push_back(variant("full", r.tau_full, 0, 0.004, 0.5, rng));
  r.variants.push_back(variant("thin-plates", r.tau_full, 4, 0.006, 0.6, rng));
  r.variants.push_back(variant(third, r.tau_full, 25, 0.003, 3.0, rng));  // 1e-4.5 .. 1e-1.5
  r.options.samples = 60;
  r.options.seed = 42;
  r.options.payload_mass = 300;
  r.options.payload_offset = 0.2;
  r.timing_note = "median of 9 runs of 1000 calls, -O2";
  r.seconds = 3.25;
  return r;
}

/// The charts' JSON embedded in a page, parsed back.
json embedded_charts(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"loopdyn-charts\">";
  const size_t a = page.find(open);
  if (a == std::string::npos) return json();
  const size_t b = page.find("</script>", a);
  return json::parse(page.substr(a + open.size(), b - a - open.size()));
}

const json& chart(const json& charts, const std::string& id) {
  for (const json& c : charts)
    if (c["id"] == id) return c;
  static const json none;
  ADD_FAILURE() << "no chart " << id;
  return none;
}

const json& series(const json& c, const std::string& label) {
  for (const json& s : c["series"])
    if (s["label"] == label) return s;
  static const json none = {{"y", json::array()}};
  ADD_FAILURE() << "no series '" << label << "' in " << c["id"];
  return none;
}

/// The page stores 6 significant digits: within half a unit of the 6th.
void expect_close(const json& got, double want, const std::string& what) {
  ASSERT_TRUE(got.is_number()) << what << ": " << got;
  EXPECT_LE(std::abs(got.get<double>() - want), 5e-6 * std::abs(want) + 1e-300) << what;
}

class HtmlReport : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("loopdyn_html_report_" + std::to_string(rd()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path dir_;
};

TEST_F(HtmlReport, WritesOneSelfContainedPage) {
  const std::vector<std::string> paths = write_html_report(synthetic(), dir_.string(), false);
  ASSERT_EQ(paths.size(), 1u);
  EXPECT_EQ(fs::path(paths[0]).filename(), "index.html");
  const std::string page = slurp(paths[0]);
  EXPECT_NE(first_line(page).find("Generated by loopdyn"), std::string::npos);
  // only the page, no temporaries
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  std::vector<std::string> values;
  EXPECT_EQ(check_markup(page, kHtml, &values), "");
  for (const std::string& v : values) {
    EXPECT_EQ(v.find("http"), std::string::npos) << v;  // nothing loaded from elsewhere
    EXPECT_EQ(v.find(".svg"), std::string::npos) << v;
  }
  for (const char* external : {"<script src", "<link", "<img", "@import"})
    EXPECT_EQ(page.find(external), std::string::npos);
  // Chart.js inlined with its license header; three scripts: the library, the data, loopdyn's
  EXPECT_NE(page.find("Chart.js v"), std::string::npos);
  EXPECT_NE(page.find("Released under the MIT License"), std::string::npos);
  size_t scripts = 0;
  for (size_t p = page.find("<script"); p != std::string::npos; p = page.find("<script", p + 1)) ++scripts;
  EXPECT_EQ(scripts, 3u);
  EXPECT_NE(page.find("<title>loopdyn compare: test palletizer</title>"), std::string::npos);
  EXPECT_NE(page.find("pick -&gt; lift"), std::string::npos);
  EXPECT_NE(page.find("5 harmonics, period 10 s"), std::string::npos);
  EXPECT_NE(page.find("median of 9 runs"), std::string::npos);
  EXPECT_NE(page.find("<td>1230</td>"), std::string::npos);  // condition to 3 significant digits
  EXPECT_NE(page.find("<details>"), std::string::npos);
  for (const char* id : {"torque1", "error1", "torque2", "error2", "sensitivity", "cost"})
    EXPECT_NE(page.find(fmt::format("<canvas id=\"chart-{}\"", id)), std::string::npos) << id;
}

// The numbers in the page are the study's: torques, errors, Monte Carlo samples, costs.
TEST_F(HtmlReport, EmbeddedDataAreTheStudysNumbers) {
  const CompareResult r = synthetic();
  write_html_report(r, dir_.string(), false);
  const json charts = embedded_charts(slurp(dir_ / "index.html"));
  ASSERT_TRUE(charts.is_array());
  ASSERT_EQ(charts.size(), 6u);
  for (size_t j = 0; j < 2; ++j) {
    const json& t = chart(charts, fmt::format("torque{}", j + 1));
    const json& e = chart(charts, fmt::format("error{}", j + 1));
    EXPECT_EQ(t["title"], fmt::format("joint q{}: palletizing cycle", j + 1));
    ASSERT_EQ(t["t"].size(), r.cycle.t.size());
    for (size_t k = 0; k < r.cycle.t.size(); ++k) expect_close(t["t"][k], r.cycle.t[k], "t");
    ASSERT_EQ(t["series"].size(), 3u);  // no two variants alike here
    for (const VariantResult& v : r.variants) {
      const json& ts = series(t, v.name);
      ASSERT_EQ(ts["y"].size(), r.tau_full.size()) << v.name;
      for (size_t k = 0; k < r.tau_full.size(); ++k) {
        const double full = r.tau_full[k][j], mine = v.name == "full" ? full : v.tau[k][j];
        expect_close(ts["y"][k], mine, v.name + " torque");
        if (v.name != "full") expect_close(series(e, v.name)["y"][k], mine - full, v.name + " error");
      }
    }
    EXPECT_EQ(series(t, "full")["width"], 3.0);
    EXPECT_EQ(series(t, "full")["color"], "#000000");
    EXPECT_EQ(e["series"].size(), 2u);  // the full model has no error curve
  }
  const json& s = chart(charts, "sensitivity");
  EXPECT_TRUE(s["x"]["log"].get<bool>());  // point-masses spans three decades
  for (const VariantResult& v : r.variants) {
    std::vector<double> sorted = v.sensitivity;
    std::sort(sorted.begin(), sorted.end());
    const json& ss = series(s, v.name);
    ASSERT_EQ(ss["x"].size(), sorted.size());
    for (size_t k = 0; k < sorted.size(); ++k) {
      expect_close(ss["x"][k], 100 * sorted[k], v.name + " sample");
      expect_close(ss["y"][k], (k + 1.0) / sorted.size(), v.name + " fraction");
    }
    const json& cs = series(chart(charts, "cost"), v.name);
    expect_close(cs["x"][0], v.ops_add + v.ops_mul, "ops");
    expect_close(cs["v"][0], 100 * v.sensitivity_median, "median");
    if (v.rms_relative > 0) expect_close(cs["v"][1], 100 * v.rms_relative, "model error");
  }
  EXPECT_FALSE(chart(charts, "sensitivity")["x"].contains("min"));
  CompareResult narrow = synthetic();
  narrow.variants.pop_back();  // the wide one
  write_html_report(narrow, (dir_ / "narrow").string(), false);
  EXPECT_FALSE(chart(embedded_charts(slurp(dir_ / "narrow" / "index.html")), "sensitivity")["x"]["log"].get<bool>());
}

TEST(IdenticalCurves, GroupsByToleranceAndGaps) {
  using loopdyn::cli::identical_curves;
  const double nan = std::nan("");
  const std::vector<std::vector<double>> c = {{1, 2, 3},   {1, 2 + 1e-10, 3}, {1, 2.001, 3},
                                              {1, nan, 3}, {1, nan, 3},       {1, 2}};
  const auto g = identical_curves(c, 1e-9);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[0], (std::vector<size_t>{0, 1}));
  EXPECT_EQ(g[1], (std::vector<size_t>{2}));
  EXPECT_EQ(g[2], (std::vector<size_t>{3, 4}));  // gaps at the same sample
  EXPECT_EQ(g[3], (std::vector<size_t>{5}));     // another length
  EXPECT_EQ(identical_curves(c, 0.01).size(), 3u);
  EXPECT_DOUBLE_EQ(loopdyn::cli::identical_curve_tolerance({{-3000, 2}, {nan, 100}}),
                   3000 * loopdyn::cli::kIdenticalRelative);
}

// Variants whose torques coincide (an assumption that changes nothing) get one legend entry
// "a = b", dashed, and a note; a variant that differs by 1e-7 of the torque stays apart.
TEST_F(HtmlReport, IdenticalVariantsShareOneLegendEntry) {
  CompareResult r = synthetic();
  r.variants.push_back(r.variants[1]);
  r.variants.back().name = "symmetric";  // = thin-plates
  r.variants.push_back(r.variants[0]);
  r.variants.back().name = "com-on-axis";  // = full, but for rounding
  for (auto& row : r.variants.back().tau = r.tau_full)
    for (double& x : row) x *= 1 + 1e-14;
  r.variants.push_back(r.variants[1]);
  r.variants.back().name = "slender-rods";  // thin-plates + 1e-7 of the largest torque
  for (auto& row : r.variants.back().tau) row[1] += 1e-7 * 1600;
  write_html_report(r, dir_.string(), false);
  const std::string page = slurp(dir_ / "index.html");
  const json charts = embedded_charts(page);
  const json& t2 = chart(charts, "torque2");
  std::vector<std::string> labels;
  for (const json& s : t2["series"]) labels.push_back(s["label"]);
  EXPECT_EQ(labels, (std::vector<std::string>{"full = com-on-axis", "thin-plates = symmetric", "point-masses",
                                              "slender-rods"}));
  EXPECT_EQ(series(t2, "thin-plates = symmetric")["dash"], json({8, 3}));
  EXPECT_FALSE(series(t2, "slender-rods").contains("dash"));
  // on q1 slender-rods is thin-plates
  EXPECT_EQ(chart(charts, "torque1")["series"].size(), 3u);
  std::vector<std::string> e2;
  for (const json& s : chart(charts, "error2")["series"]) e2.push_back(s["label"]);
  EXPECT_EQ(e2, (std::vector<std::string>{"thin-plates = symmetric", "point-masses", "com-on-axis", "slender-rods"}));
  EXPECT_NE(page.find("Identical curves"), std::string::npos);
  EXPECT_NE(page.find("full = com-on-axis; thin-plates = symmetric."), std::string::npos);  // the note on every joint
}

TEST_F(HtmlReport, RefusesToOverwriteForeignFile) {
  fs::create_directories(dir_);
  put(dir_ / "index.html", "<html>my own notes</html>\n");
  try {
    write_html_report(synthetic(), dir_.string(), false);
    FAIL() << "expected InputError";
  } catch (const loopdyn::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("index.html"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--report"), std::string::npos) << msg;
    EXPECT_NE(msg.find("remove"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  }
  EXPECT_EQ(slurp(dir_ / "index.html"), "<html>my own notes</html>\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  write_html_report(synthetic(), dir_.string(), true);
  EXPECT_NE(first_line(slurp(dir_ / "index.html")).find("Generated by loopdyn"), std::string::npos);
}

// A report directory of an older loopdyn keeps its SVG plots (they are loopdyn's, but deleting is
// not the report's business); they are listed for the note, the user's own SVGs are not.
TEST_F(HtmlReport, RerunReplacesOwnPageAndLeavesOtherFiles) {
  fs::create_directories(dir_);
  const std::string old_plot =
      "<!-- Generated by loopdyn compare (the report option); regenerate instead of editing. -->\n<svg/>\n";
  put(dir_ / "torque_q1.svg", old_plot);
  put(dir_ / "mine.svg", "<svg/>\n");
  put(dir_ / "notes.txt", "mine\n");
  write_html_report(synthetic(), dir_.string(), false);
  const std::string before = slurp(dir_ / "index.html");
  CompareResult r = synthetic();
  r.robot = "second run";
  EXPECT_NO_THROW(write_html_report(r, dir_.string(), false));
  const std::string after = slurp(dir_ / "index.html");
  EXPECT_NE(before, after);
  EXPECT_NE(after.find("loopdyn compare: second run"), std::string::npos);
  EXPECT_EQ(slurp(dir_ / "notes.txt"), "mine\n");
  EXPECT_EQ(slurp(dir_ / "torque_q1.svg"), old_plot);
  EXPECT_EQ(loopdyn::cli::stale_report_plots(dir_.string()),
            std::vector<std::string>{(dir_ / "torque_q1.svg").string()});
  const std::string note = loopdyn::cli::stale_report_note(dir_.string());
  EXPECT_NE(note.find("torque_q1.svg"), std::string::npos) << note;
  EXPECT_NE(note.find("delete"), std::string::npos) << note;
  EXPECT_EQ(loopdyn::cli::stale_report_note((dir_ / "none").string()), "");
}

// Names go into HTML (escaped) and into the script's JSON, where "</script>" must not end it.
TEST_F(HtmlReport, EscapesMarkupInNamesAndScript) {
  const std::string evil = "rods</script><script>alert(1)</script>&\"q\"";
  CompareResult r = synthetic(evil);
  r.robot = "R&D <arm>";
  write_html_report(r, dir_.string(), false);
  const std::string page = slurp(dir_ / "index.html");
  EXPECT_EQ(check_markup(page, kHtml), "");
  EXPECT_EQ(page.find("rods</script>"), std::string::npos);
  EXPECT_EQ(page.find("rods<"), std::string::npos);
  EXPECT_NE(page.find("rods&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(page.find("loopdyn compare: R&amp;D &lt;arm&gt;"), std::string::npos);
  EXPECT_NE(page.find("rods\\u003c/script\\u003e"), std::string::npos);
  const json charts = embedded_charts(page);
  EXPECT_EQ(series(chart(charts, "torque1"), evil)["label"], evil);  // parsed back unchanged
  EXPECT_EQ(loopdyn::cli::script_json(json("\xE2\x80\xA8 <!-- &")), "\"\\u2028 \\u003c!-- \\u0026\"");
}

TEST_F(HtmlReport, EmptyAndConstantDataAreGuarded) {
  CompareResult r = synthetic();
  r.variants[1].tau.clear();
  r.variants[1].sensitivity.clear();
  for (auto& row : r.tau_full) row = {5.0, 5.0};  // constant torques
  r.variants[2].tau = r.tau_full;
  r.variants[0].sensitivity.assign(60, 0.02);  // constant samples
  r.variants[2].sensitivity.assign(60, 0.02);
  r.variants[2].sensitivity[3] = std::nan("");
  r.joints.push_back("q3 / wrist");  // no torques at all for it
  write_html_report(r, dir_.string(), false);
  const std::string page = slurp(dir_ / "index.html");
  EXPECT_EQ(check_markup(page, kHtml), "");
  const json charts = embedded_charts(page);
  ASSERT_EQ(charts.size(), 8u);
  EXPECT_NE(page.find("Not shown (no fitted torques): thin-plates"), std::string::npos);
  EXPECT_NE(page.find("Not shown (no Monte Carlo samples): thin-plates"), std::string::npos);
  EXPECT_NE(page.find("1 non-finite samples left out"), std::string::npos);
  EXPECT_TRUE(chart(charts, "torque3")["series"].empty());
  // the JSON has numbers or null, never NaN (which JSON does not have)
  EXPECT_EQ(embedded_charts(page).dump().find("NaN"), std::string::npos);

  CompareResult empty;
  empty.robot = "nothing";
  EXPECT_NO_THROW(write_html_report(empty, (dir_ / "empty").string(), false));
  const std::string e = slurp(dir_ / "empty" / "index.html");
  EXPECT_EQ(check_markup(e, kHtml), "");
  EXPECT_EQ(embedded_charts(e).size(), 2u);  // sensitivity and cost, both empty
}

// Without Chart.js the report is refused before anything is written, naming the package.
TEST_F(HtmlReport, MissingChartjsNamesThePackage) {
  const char* before = std::getenv("LOOPDYN_CHARTJS");
  const std::string saved = before ? before : "";
  ::setenv("LOOPDYN_CHARTJS", (dir_ / "nowhere" / "chart.min.js").c_str(), 1);
  try {
    write_html_report(synthetic(), dir_.string(), false);
    ADD_FAILURE() << "expected InputError";
  } catch (const loopdyn::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("libjs-chart.js"), std::string::npos) << msg;
    EXPECT_NE(msg.find("LOOPDYN_CHARTJS"), std::string::npos) << msg;
  }
  if (before) ::setenv("LOOPDYN_CHARTJS", saved.c_str(), 1);
  else ::unsetenv("LOOPDYN_CHARTJS");
  EXPECT_FALSE(fs::exists(dir_ / "index.html"));
}

// ---------------------------------------------------------------------------------------------
// In the browser

/// What every report page must show in Chromium: no console message, `charts` charts made from
/// data the page found consistent, something drawn; `selftest` the value the page's test script
/// (if any) left.
void expect_page_works(const loopdyn::test::PageLoad& load, int charts, const std::string& what) {
  ASSERT_TRUE(load.ok) << what << ": " << load.failure;
  EXPECT_TRUE(load.console.empty()) << what << ": " << load.console.size()
                                    << " console messages, the first: " << load.console.front();
  EXPECT_NE(load.dom.find(fmt::format("data-charts=\"{}\"", charts)), std::string::npos)
      << what << ": " << load.dom.substr(load.dom.find("<body"), 200);
  EXPECT_NE(load.dom.find("data-check=\"ok\""), std::string::npos)
      << what << ": " << load.dom.substr(load.dom.find("<body"), 400);
  EXPECT_GT(load.shot.drawn_fraction(), 0.05) << what;
  EXPECT_GT(load.shot.distinct_colors(), 8) << what;
}

/// Appended to a copy of the compare page: every canvas drew, zoom by the API, by dragging (a
/// range, a rectangle: mouse events), reset by double click, the legend toggles, the tooltip shows
/// 4 digits and the unit. Synchronous: Chart.js handles its own mouse events at the next animation
/// frame, which headless Chromium does not reliably run within the page's time. The result goes to
/// <body data-selftest>.
std::string interaction_script(const std::string& tooltip) {
  return R"JS(<script>
(function () {
  var out = [], L = window.loopdynCharts;
  var done = function () { document.body.setAttribute('data-selftest', out.length ? out.join('; ') : 'ok'); };
  if (!L || !L.charts.torque1) { out.push('no charts'); done(); return; }
  var c = L.charts.torque1;
  try {
  var near = function (a, b, what, tol) {
    if (!(Math.abs(a - b) <= (tol || 1e-6 * Math.max(1, Math.abs(b))))) out.push(what + ': ' + a + ' != ' + b);
  };
  // mouse events carry whole pixels: a drag's ends within 1.5 px
  var px = function (s) { return 1.5 * Math.abs(s.getValueForPixel(s.left + s.width / 2 + 1) - s.getValueForPixel(s.left + s.width / 2)); };
  Object.keys(L.charts).forEach(function (id) {
    var cv = L.charts[id].canvas, d = cv.getContext('2d').getImageData(0, 0, cv.width, cv.height).data, n = 0;
    for (var i = 3; i < d.length; i += 4) if (d[i] > 0) ++n;
    if (n < 0.01 * cv.width * cv.height) out.push(id + ' blank');
  });
  L.zoomTo(c, 1, 2, null, null);
  near(c.scales.x.min, 1, 'zoom x min'); near(c.scales.x.max, 2, 'zoom x max');
  L.resetZoom(c);
  near(c.scales.x.min, 0, 'reset x min'); near(c.scales.x.max, 4, 'reset x max');
  var a = c.chartArea, r = c.canvas.getBoundingClientRect();
  var ev = function (type, x, y, target) {
    target.dispatchEvent(new MouseEvent(type, {clientX: r.left + x, clientY: r.top + y, bubbles: true,
                                               cancelable: true, button: 0, view: window}));
  };
  var xa = a.left + 0.25 * (a.right - a.left), xb = a.left + 0.5 * (a.right - a.left), ym = (a.top + a.bottom) / 2;
  var va = c.scales.x.getValueForPixel(xa), vb = c.scales.x.getValueForPixel(xb), tx = px(c.scales.x);
  ev('mousedown', xa, ym, c.canvas); ev('mousemove', xb, ym + 3, window); ev('mouseup', xb, ym + 3, window);
  near(c.scales.x.min, va, 'drag x min', tx); near(c.scales.x.max, vb, 'drag x max', tx);
  if (c.$reset.hidden) out.push('no reset button after zooming');
  ev('dblclick', xa, ym, c.canvas);
  near(c.scales.x.max, 4, 'double-click reset');
  if (!c.$reset.hidden) out.push('reset button after resetting');
  var y0 = a.top + 20, y1 = a.bottom - 20, ty = px(c.scales.y);
  var wa = c.scales.y.getValueForPixel(y0), wb = c.scales.y.getValueForPixel(y1);
  ev('mousedown', xa, y0, c.canvas); ev('mouseup', xb, y1, window);
  near(c.scales.y.max, wa, 'rectangle y max', ty); near(c.scales.y.min, wb, 'rectangle y min', ty);
  L.resetZoom(c);
  // the legend: Chart.js's click handler of an entry (what a click on it calls) hides its series
  var legend = c.legend, item = legend.legendItems[1];
  if (!legend.legendHitBoxes[1] || !(legend.legendHitBoxes[1].width > 0)) out.push('no legend entry 2');
  c.options.plugins.legend.onClick.call(legend, {type: 'click'}, item, legend);
  c.update('none');
  if (c.isDatasetVisible(1)) out.push('the legend did not hide series 2');
  // the tooltip at sample 10 of the first series: the page's callbacks
  var p = c.getDatasetMeta(0).data[10];
  c.tooltip.setActiveElements([{datasetIndex: 0, index: 10}], {x: p.x, y: p.y});
  var lines = [];
  (c.tooltip.body || []).forEach(function (b) { lines = lines.concat(b.lines); });
  if (lines.indexOf(')JS" +
         tooltip + R"JS(') < 0) out.push('tooltip ' + JSON.stringify(lines));
  if ((c.tooltip.title || []).join('') !== 't = 1 s') out.push('tooltip title ' + JSON.stringify(c.tooltip.title));
  done();
  } catch (e) { out.push('exception: ' + e.message); done(); }
})();
</script>
)JS";
}

TEST_F(HtmlReport, ComparePageInChromium) {
  if (loopdyn::test::skip_without_browser()) GTEST_SKIP() << "no browser installed";
  const CompareResult r = synthetic();
  write_html_report(r, dir_.string(), false);
  std::string page = slurp(dir_ / "index.html");
  const std::string tooltip = fmt::format("full: {:.4g} N m", r.tau_full[10][0]);  // 299.2: 4 significant digits
  page.insert(page.rfind("</body>"), interaction_script(tooltip));
  put(dir_ / "selftest.html", page);
  const loopdyn::test::PageLoad load =
      loopdyn::test::load_page(dir_ / "selftest.html", "html_report_compare.png", 1200, 2400);
  expect_page_works(load, 6, "compare page");
  EXPECT_NE(load.dom.find("data-selftest=\"ok\""), std::string::npos) << load.dom.substr(load.dom.find("<body"), 600);
}

/// The exit code of the loopdyn tool with `args` (its output goes to this process's temp directory).
int run(const std::string& args) {
  return loopdyn::test::run_cli(args, loopdyn::test::process_temp_dir("loopdyn_html_report_test")).code;
}

// identify --report as the tool writes it (a recording simulated from the lifting four-bar, a
// validation recording): training, residual and validation charts, all drawn.
TEST_F(HtmlReport, IdentifyPageInChromium) {
  if (loopdyn::test::skip_without_browser()) GTEST_SKIP() << "no browser installed";
  fs::create_directories(dir_);
  const std::string d = dir_.string();
  ASSERT_EQ(run("excite robots/lifting_fourbar.yaml --out '" + d +
                "/exc.csv' --duration 6 --harmonics 3 --sample-rate 200 --starts 1"),
            0);
  ASSERT_EQ(run("simulate robots/lifting_fourbar.yaml '" + d + "/exc.csv' --out '" + d +
                "/rec.csv' --noise 0.005 --viscous 3 --coulomb 5"),
            0);
  ASSERT_EQ(run("identify robots/lifting_fourbar.yaml '" + d + "/rec.csv' --validate '" + d + "/rec.csv' --report '" +
                d + "/report'"),
            0);
  const loopdyn::test::PageLoad load =
      loopdyn::test::load_page(dir_ / "report" / "index.html", "html_report_identify.png", 1200, 1600);
  expect_page_works(load, 5, "identify page");  // torque, residual, validation and its residual; %sigma
}

}  // namespace
