// `loopdyn compare`: simplifying assumptions compared by parameter count, cost of the generated
// feedforward, model error and sensitivity to parameter uncertainty (Monte Carlo).

#include "compare_command.hpp"

#include <algorithm>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "assume_option.hpp"
#include "chart_page.hpp"
#include "cli_common.hpp"
#include "compiled_timer.hpp"
#include "html_report.hpp"
#include "loopdyn/assumptions/assumptions.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/study/compare.hpp"
#include "owned_files.hpp"
#include "progress.hpp"

using nlohmann::json;

namespace loopdyn::cli {

namespace {

/// A comma-separated list without its empty entries ("full,,x" and "full,x" are the same).
std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  for (const std::string& s : split_list(text))
    if (!s.empty()) out.push_back(s);
  return out;
}

double max_of(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, x);
  return m;
}

json trajectory_json(const study::Trajectory& t) {
  return {{"name", t.name},
          {"description", t.description},
          {"samples", t.t.size()},
          {"duration", t.t.empty() ? 0.0 : t.t.back() - t.t.front()}};
}

/// --samples: 1 to 1000000 (the message names the option itself).
CLI::Validator sample_count() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        try {
          size_t used = 0;
          const long n = std::stol(v, &used);
          if (used != v.size()) return "";  // CLI11's conversion says what is wrong
          if (n < 1) return fmt::format("--samples {}: need at least 1", n);
          if (n > 1000000) return fmt::format("--samples {}: at most 1000000", n);
        } catch (const std::exception&) {
        }
        return "";
      },
      "", "sample count");
}

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareArgs& cmp) {
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare simplifying assumptions (assume: in the description): base parameters, cost of the generated "
                 "feedforward, model error and sensitivity to parameter uncertainty (Monte Carlo)");
  compare->add_option("ROBOT", cmp.file, "description file (YAML, see docs/format.md)")->required();
  compare->add_option("--variants", cmp.variants,
                      "comma-separated: full, thin-plates, slender-rods, point-masses, "
                      "massless-rods, symmetric, com-on-axis, or kinds joined by '+' "
                      "(default: full and every kind the file declares)");
  compare->add_option("--assume", cmp.assume,
                      "more declarations FRAME:KIND (KIND symmetric, massless_rod, point_mass, "
                      "com_on_axis=x|y|z), comma-separated or repeated");
  compare->add_option("--samples", cmp.samples, "Monte Carlo samples (default 1000)")->check(sample_count());
  compare->add_option("--seed", cmp.seed, "seed of the Fourier trajectory, perturbations and noise (default 1)")
      ->check(unsigned_integer());
  compare
      ->add_option("--payload-mass", cmp.payload_mass, "payload carried at the flange during the study, kg (default 0)")
      ->check(not_negative("--payload-mass must not be negative"));
  compare->add_option("--payload-offset", cmp.payload_offset,
                      "its centre of mass below the flange origin, m (default 0.3)");
  compare
      ->add_option("--noise", cmp.noise,
                   "torque noise, std. deviation as a fraction of each joint's RMS torque "
                   "(default 0.01)")
      ->check(not_negative("--noise must not be negative"));
  compare->add_option("--report", cmp.report, "write an HTML report (one page, interactive charts) into this directory")
      ->check(non_empty("a directory for the report"));
  compare->add_flag("--force", cmp.force, "let --report overwrite files loopdyn did not write");
  compare->add_flag("--no-timing", cmp.no_timing, "do not compile and time the generated feedforwards");
  compare->add_flag("--json", cmp.as_json, "machine-readable output");
  compare->add_flag("--quiet", cmp.quiet,
                    "no progress line on a terminal (it is never written when stderr is no terminal)");
  return compare;
}

int run_compare(const CompareArgs& a) {
  Model model = load_model(a.file);
  add_assume_options(model, a.assume);
  if (model.n_active < 1) throw InputError(located_message(a.file, {}, "the robot has no active coordinate"));
  for (int i = 0; i < model.n_active; ++i)
    if (!model.limits[static_cast<size_t>(i)])
      throw InputError(located_message(
          a.file, {},
          fmt::format("coordinate '{}' has no limits; the study's trajectories stay within the limits: add "
                      "'limits:' to the description",
                      model.coord_name[static_cast<size_t>(i)])));
  study::CompareOptions o;
  o.variants = split(a.variants);
  check_assumptions_used(a.assume, o.variants, "--variants");
  o.samples = a.samples;
  o.seed = a.seed;
  o.payload_mass = a.payload_mass;
  o.payload_offset = a.payload_offset;
  o.noise = a.noise;
  o.time_calls = !a.no_timing;
  o.time_feedforward = time_compiled;
  Progress progress("compare", a.quiet);
  if (progress.shown())
    o.progress = [&](int done, int total) {
      progress.update(fmt::format("Monte Carlo {}/{}", done, total), static_cast<double>(done) / total);
    };
  // what the study checks, in its order, with the options' names
  if (!model.has_explicit)
    throw InputError("error: compare needs an explicit solution of every loop (it generates each variant's "
                     "feedforward); this robot has a loop without one (loopdyn check shows which)");
  if (o.payload_mass > 0 && model.payload)
    throw InputError("error: --payload-mass: the description already has a payload; remove one of them");
  check_variants_declared(model, o.variants);
  // a report directory with the user's files: say so before the study, not after it
  if (!a.report.empty()) {
    check_owned_files("--report", a.report, {"index.html"}, a.force);
    (void)chartjs_source();  // the page needs Chart.js: a missing package said before the study, too
  }
  progress.update("the variants' feedforward and trajectories");
  study::CompareResult r = study::compare_variants(model, o);
  progress.done();
  if (a.no_timing) r.timing_note = "not measured (--no-timing)";
  std::vector<std::string> written;
  if (!a.report.empty()) {
    written = write_html_report(r, a.report, a.force);
    if (const std::string note = stale_report_note(a.report); !note.empty()) std::cerr << note << "\n";
  }

  if (a.as_json) {
    json j;
    j["robot"] = r.robot;
    j["joints"] = r.joints;
    j["samples"] = o.samples;
    j["seed"] = o.seed;
    j["payload_mass"] = o.payload_mass;
    j["payload_offset"] = o.payload_offset;
    j["noise"] = o.noise;
    j["spreads"] = {
        {"mass", o.mass_spread}, {"com", o.com_spread}, {"inertia", o.inertia_spread}, {"drives", o.drive_spread}};
    j["trajectories"] = {{"cycle", trajectory_json(r.cycle)}, {"exciting", trajectory_json(r.exciting)}};
    j["timing"] = r.timing_note;
    j["rms_torque"] = r.rms_torque;
    j["max_torque"] = r.max_torque;
    json vs = json::array();
    for (const study::VariantResult& v : r.variants) {
      vs.push_back({{"name", v.name},
                    {"description", v.description},
                    {"parameters", v.parameters},
                    {"base", v.base},
                    {"base_symbolic", v.base_symbolic},
                    {"base_parameters", v.base_names},
                    {"ops", v.ops_add + v.ops_mul},
                    {"ops_detail", {{"add", v.ops_add}, {"mul", v.ops_mul}, {"div", v.ops_div}, {"fcn", v.ops_fcn}}},
                    {"ops_ratio", v.ops_ratio},
                    {"time_ns", v.time_ns},
                    {"time_ratio", v.time_ratio},
                    {"rms_error", v.rms_error},
                    {"max_error", v.max_error},
                    {"rms_error_exciting", v.rms_error_exciting},
                    {"max_error_exciting", v.max_error_exciting},
                    {"rms_relative", v.rms_relative},
                    {"sensitivity_median", v.sensitivity_median},
                    {"sensitivity_p95", v.sensitivity_p95},
                    {"condition", v.condition}});
    }
    j["variants"] = vs;
    j["report"] = written;
    j["seconds"] = r.seconds;
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: simplifying assumptions compared ({} Monte Carlo samples, seed {})\n", r.robot,
                           o.samples, o.seed);
  std::cout << fmt::format("  cycle:    {}\n  exciting: {}\n", r.cycle.description, r.exciting.description);
  if (o.payload_mass > 0)
    std::cout << fmt::format("  payload:  {} kg, {} m below the flange\n", o.payload_mass, o.payload_offset);
  std::cout << fmt::format("  timing:   {}\n", r.timing_note);
  std::string tq;
  for (size_t j = 0; j < r.joints.size(); ++j)
    tq += fmt::format("{}{} {:.4g} / {:.4g}", j ? ", " : "", r.joints[j], r.rms_torque[j], r.max_torque[j]);
  std::cout << fmt::format("  torques of the full model on the cycle, RMS / max (N m): {}\n\n", tq);
  size_t w = 12;
  for (const study::VariantResult& v : r.variants) w = std::max(w, v.name.size());
  std::cout << fmt::format("  {:<{}} {:>6} {:>5} {:>5} {:>7} {:>6} {:>8} {:>6} {:>9} {:>9} {:>8} {:>8} {:>9}\n",
                           "variant", w, "params", "base", "(sym)", "ops", "ratio", "ns/call", "ratio", "model err",
                           "max err", "sens med", "sens p95", "cond");
  // three significant digits: a fixed number of decimals printed 9.5e-5 % as 0.000 % and 0.0163 N m as 0.0 N m;
  // timings not measured (--no-timing) are '-'
  auto sig = [](double x) { return fmt::format("{:.3g}", x); };
  const bool timed = !a.no_timing;
  for (const study::VariantResult& v : r.variants)
    std::cout << fmt::format("  {:<{}} {:>6} {:>5} {:>5} {:>7} {:>6} {:>8} {:>6} {:>8}% {:>7}Nm {:>7}% {:>7}% {:>9}\n",
                             v.name, w, v.parameters, v.base, v.base_symbolic, v.ops_add + v.ops_mul, sig(v.ops_ratio),
                             timed ? sig(v.time_ns) : "-", timed ? sig(v.time_ratio) : "-", sig(100 * v.rms_relative),
                             sig(max_of(v.max_error)), sig(100 * v.sensitivity_median), sig(100 * v.sensitivity_p95),
                             sig(v.condition));
  std::cout
      << "\n  model error per joint on the cycle, RMS / max (N m), after a least-squares fit to the full model:\n";
  std::cout << fmt::format("  {:<{}}", "variant", w);
  for (const std::string& jn : r.joints) std::cout << fmt::format(" {:>19}", jn);
  std::cout << "\n";
  for (const study::VariantResult& v : r.variants) {
    std::cout << fmt::format("  {:<{}}", v.name, w);
    for (size_t j = 0; j < v.rms_error.size(); ++j)
      std::cout << fmt::format(" {:>9.3g} / {:>7.3g}", v.rms_error[j], v.max_error[j]);
    std::cout << "\n";
  }
  std::cout << "\n  base parameters:\n";
  for (const study::VariantResult& v : r.variants) {
    std::string names;
    for (const std::string& n : v.base_names) names += (names.empty() ? "" : " ") + n;
    std::cout << fmt::format("  {:<{}} {}\n", v.name, w, names);
    if (!v.description.empty() && v.name != "full") std::cout << fmt::format("  {:<{}} ({})\n", "", w, v.description);
  }
  for (const study::VariantResult& v : r.variants)
    if (v.base != v.base_symbolic)
      std::cout << fmt::format("\n  warning: {}: numeric rank {} and symbolic rank {} differ\n", v.name, v.base,
                               v.base_symbolic);
  if (!written.empty()) {
    std::string index = written.back();
    for (const std::string& w : written)
      if (w.size() >= 10 && w.compare(w.size() - 10, 10, "index.html") == 0) index = w;
    std::cout << fmt::format("\n  report: {} ({} files)\n", index, written.size());
  }
  std::cout << fmt::format("\n  {:.1f} s\n", r.seconds);
  return 0;
}

}  // namespace loopdyn::cli
