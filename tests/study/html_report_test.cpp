// The HTML report of `loopdyn compare --report` (tools/html_report.cpp) on a synthetic result:
// the files, their well-formedness (a small tag-stack checker), names and escaping, and the rule
// never to overwrite a file loopdyn did not write.

#include "html_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "loopdyn/model/errors.hpp"

namespace {

namespace fs = std::filesystem;
using loopdyn::cli::write_html_report;
using loopdyn::study::CompareResult;
using loopdyn::study::VariantResult;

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
// only known elements, entities among the five XML ones (and &#NN;), no '<' in text. Returns ""
// when fine, else what is wrong. Also collects the attribute values.

struct Markup {
  std::set<std::string> elements;  ///< allowed
  std::set<std::string> void_elements;
  std::string root;
};

const Markup kSvg{
    {"svg", "defs", "clipPath", "rect", "line", "polyline", "polygon", "circle", "text", "g", "title"}, {}, "svg"};
const Markup kHtml{
    {"html", "head", "meta", "title", "style",   "body",    "h1", "h2", "h3",     "p",          "b",   "table", "tr",
     "th",   "td",   "span", "div",   "details", "summary", "ol", "li", "figure", "figcaption", "img", "hr"},
    {"meta", "img", "hr", "br"},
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
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (!seen_root) return "no root element";
  return "";
}

/// The text of every <g class="legend"> group.
std::string legends(const std::string& svg) {
  std::string out;
  for (size_t p = svg.find("<g class=\"legend\">"); p != std::string::npos; p = svg.find("<g class=\"legend\">", p + 1))
    out += svg.substr(p, svg.find("</g>", p) - p);
  return out;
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

const std::vector<std::string> kExpected = {"torque_q1.svg",       "torque_error_q1.svg", "torque_q2.svg",
                                            "torque_error_q2.svg", "sensitivity.svg",     "cost_accuracy.svg",
                                            "index.html"};

TEST_F(HtmlReport, WritesAllFilesWithMarker) {
  const std::vector<std::string> paths = write_html_report(synthetic(), dir_.string(), false);
  ASSERT_EQ(paths.size(), kExpected.size());
  std::set<std::string> names;
  for (const std::string& p : paths) {
    EXPECT_TRUE(fs::is_regular_file(p)) << p;
    names.insert(fs::path(p).filename().string());
    EXPECT_NE(first_line(slurp(p)).find("Generated by loopdyn"), std::string::npos) << p;
  }
  EXPECT_EQ(names, std::set<std::string>(kExpected.begin(), kExpected.end()));
  EXPECT_EQ(fs::path(paths.back()).filename(), "index.html");
  // no temporaries left behind
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    ++n;
    EXPECT_EQ(e.path().filename().string().find("tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(n, kExpected.size());
}

TEST_F(HtmlReport, FilesAreWellFormedAndFinite) {
  write_html_report(synthetic(), dir_.string(), false);
  for (const std::string& f : kExpected) {
    const std::string doc = slurp(dir_ / f);
    const bool svg = f.size() > 4 && f.substr(f.size() - 4) == ".svg";
    std::vector<std::string> values;
    EXPECT_EQ(check_markup(doc, svg ? kSvg : kHtml, &values), "") << f;
    for (std::string v : values) {
      std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      EXPECT_EQ(v.find("nan"), std::string::npos) << f << ": " << v;
      EXPECT_EQ(v.find("inf"), std::string::npos) << f << ": " << v;
    }
    if (svg) {
      EXPECT_NE(doc.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos) << f;
    }
  }
  const std::string index = slurp(dir_ / "index.html");
  EXPECT_NE(index.find("<title>loopdyn compare: test palletizer</title>"), std::string::npos);
  for (const std::string& f : kExpected)
    if (f != "index.html") {
      EXPECT_NE(index.find("<img src=\"" + f + "\""), std::string::npos) << f;
    }
  EXPECT_EQ(index.find("<script"), std::string::npos);
  EXPECT_EQ(index.find("http"), std::string::npos);  // no external resources
  EXPECT_NE(index.find("pick -&gt; lift"), std::string::npos);
  EXPECT_NE(index.find("5 harmonics, period 10 s"), std::string::npos);
  EXPECT_NE(index.find("median of 9 runs"), std::string::npos);
  EXPECT_NE(index.find("<td>1230</td>"), std::string::npos);  // condition to 3 significant digits
  EXPECT_NE(index.find("<details>"), std::string::npos);
  const std::string t1 = slurp(dir_ / "torque_q1.svg");
  EXPECT_NE(t1.find("joint q1: palletizing cycle"), std::string::npos);
  EXPECT_NE(t1.find("torque (N m)"), std::string::npos);
  EXPECT_NE(t1.find("stroke=\"#000000\" stroke-width=\"3\""), std::string::npos);  // the full model, thick black
}

TEST_F(HtmlReport, EveryVariantNamedInIndexAndLegends) {
  const CompareResult r = synthetic();
  write_html_report(r, dir_.string(), false);
  const std::string index = slurp(dir_ / "index.html");
  for (const VariantResult& v : r.variants) {
    EXPECT_NE(index.find(v.name), std::string::npos) << v.name;
    for (const char* f : {"torque_q1.svg", "torque_q2.svg"})
      EXPECT_NE(legends(slurp(dir_ / f)).find(">" + v.name + "<"), std::string::npos) << f << " " << v.name;
    if (v.name != "full") {
      for (const char* f : {"torque_error_q1.svg", "torque_error_q2.svg"})
        EXPECT_NE(legends(slurp(dir_ / f)).find(">" + v.name + "<"), std::string::npos) << f << " " << v.name;
    }
    for (const char* f : {"sensitivity.svg", "cost_accuracy.svg"})
      EXPECT_NE(slurp(dir_ / f).find(">" + v.name + "<"), std::string::npos) << f << " " << v.name;
  }
}

TEST_F(HtmlReport, LogScaleOnlyWhenSensitivitySpansDecades) {
  write_html_report(synthetic(), dir_.string(), false);
  const std::string s = slurp(dir_ / "sensitivity.svg");
  EXPECT_NE(s.find("log scale"), std::string::npos);
  EXPECT_NE(s.find(">0.1</text>"), std::string::npos);
  EXPECT_NE(s.find(">1</text>"), std::string::npos);
  EXPECT_NE(s.find("2.5th"), std::string::npos);

  CompareResult narrow = synthetic();
  narrow.variants.pop_back();  // the wide one
  const fs::path d2 = dir_ / "narrow";
  write_html_report(narrow, d2.string(), false);
  EXPECT_EQ(slurp(d2 / "sensitivity.svg").find("log scale"), std::string::npos);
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
  // checked before writing anything: only the foreign file is there
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

  write_html_report(synthetic(), dir_.string(), true);
  EXPECT_NE(first_line(slurp(dir_ / "index.html")).find("Generated by loopdyn"), std::string::npos);
}

TEST_F(HtmlReport, ForeignSvgStopsEveryWrite) {
  fs::create_directories(dir_);
  put(dir_ / "torque_q2.svg", "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
  EXPECT_THROW(write_html_report(synthetic(), dir_.string(), false), loopdyn::InputError);
  EXPECT_FALSE(fs::exists(dir_ / "index.html"));
  EXPECT_FALSE(fs::exists(dir_ / "torque_q1.svg"));
  EXPECT_EQ(slurp(dir_ / "torque_q2.svg"), "<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
}

TEST_F(HtmlReport, RerunReplacesOwnFiles) {
  write_html_report(synthetic(), dir_.string(), false);
  const std::string before = slurp(dir_ / "index.html");
  CompareResult r = synthetic();
  r.robot = "second run";
  EXPECT_NO_THROW(write_html_report(r, dir_.string(), false));
  const std::string after = slurp(dir_ / "index.html");
  EXPECT_NE(before, after);
  EXPECT_NE(after.find("loopdyn compare: second run"), std::string::npos);
  // unrelated files are left alone
  put(dir_ / "notes.txt", "mine\n");
  EXPECT_NO_THROW(write_html_report(r, dir_.string(), false));
  EXPECT_EQ(slurp(dir_ / "notes.txt"), "mine\n");
}

TEST_F(HtmlReport, EscapesMarkupInNames) {
  CompareResult r = synthetic("rods<&>\"q\"");
  r.robot = "R&D <arm>";
  write_html_report(r, dir_.string(), false);
  const std::string escaped = "rods&lt;&amp;&gt;&quot;q&quot;";
  const std::string index = slurp(dir_ / "index.html");
  EXPECT_NE(index.find(escaped), std::string::npos);
  EXPECT_EQ(index.find("rods<"), std::string::npos);
  EXPECT_NE(index.find("loopdyn compare: R&amp;D &lt;arm&gt;"), std::string::npos);
  EXPECT_EQ(check_markup(index, kHtml), "");
  for (const char* f : {"torque_q1.svg", "torque_error_q2.svg", "sensitivity.svg", "cost_accuracy.svg"}) {
    const std::string svg = slurp(dir_ / f);
    EXPECT_NE(svg.find(escaped), std::string::npos) << f;
    EXPECT_EQ(svg.find("rods<"), std::string::npos) << f;
    EXPECT_EQ(check_markup(svg, kSvg), "") << f;
  }
}

TEST_F(HtmlReport, EmptyAndConstantDataAreGuarded) {
  CompareResult r = synthetic();
  r.variants[1].tau.clear();
  r.variants[1].sensitivity.clear();
  for (auto& row : r.tau_full) row = {5.0, 5.0};  // constant torques
  r.variants[2].tau = r.tau_full;
  r.variants[0].sensitivity.assign(60, 0.02);  // constant samples
  r.variants[2].sensitivity.assign(60, 0.02);
  r.joints.push_back("q3 / wrist");  // no torques at all for it; unsafe file-name characters
  write_html_report(r, dir_.string(), false);
  ASSERT_TRUE(fs::exists(dir_ / "torque_q3___wrist.svg"));
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string f = e.path().filename().string();
    const std::string doc = slurp(e.path());
    const bool svg = f.substr(f.size() - 4) == ".svg";
    std::vector<std::string> values;
    EXPECT_EQ(check_markup(doc, svg ? kSvg : kHtml, &values), "") << f;
    for (const std::string& v : values) {
      EXPECT_EQ(v.find("nan"), std::string::npos) << f << ": " << v;
      EXPECT_EQ(v.find("inf"), std::string::npos) << f << ": " << v;
    }
  }
  EXPECT_NE(slurp(dir_ / "torque_q1.svg").find("Not shown (no fitted torques): thin-plates"), std::string::npos);
  const std::string s = slurp(dir_ / "sensitivity.svg");
  EXPECT_NE(s.find("Not shown (no Monte Carlo samples): thin-plates"), std::string::npos);
  EXPECT_NE(s.find("no samples"), std::string::npos);
  EXPECT_NE(slurp(dir_ / "index.html").find("Not shown"), std::string::npos);

  CompareResult empty;
  empty.robot = "nothing";
  EXPECT_NO_THROW(write_html_report(empty, (dir_ / "empty").string(), false));
  EXPECT_TRUE(fs::exists(dir_ / "empty" / "index.html"));
  EXPECT_EQ(check_markup(slurp(dir_ / "empty" / "sensitivity.svg"), kSvg), "");
}

}  // namespace
