#include "identify_command.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "cli_common.hpp"
#include "identified_files.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/program.hpp"
#include "loopdyn/identification/identify.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

EstimationMethod parse_method(const std::string& m) {
  if (m == "ols") return EstimationMethod::OLS;
  if (m == "consistent") return EstimationMethod::Consistent;
  return EstimationMethod::WLS;
}

/// NaN and infinity as JSON null (JSON has no such numbers).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "-"; }

}  // namespace

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& a) {
  CLI::App* c = app.add_subcommand(
      "identify", "Identify the base parameters and friction from a recording (CSV or MAT: t, positions, tau_<var>): "
                  "least squares (ols, wls) or physically consistent (semidefinite program)");
  c->add_option("ROBOT", a.file, "description file (YAML, see docs/format.md)")->required();
  c->add_option("RECORDING", a.recording,
                "recording: CSV (t, <var>..., tau_<var>..., optional qd_<var>, qdd_<var>) "
                "or MATLAB .mat with variables of the same names")
      ->required();
  c->add_option("--method", a.method, "ols, wls (weighted per joint, default) or consistent (physical bodies)")
      ->check(one_of({"ols", "wls", "consistent"}, "method"));
  c->add_option("--friction", a.friction,
                "friction terms per active coordinate: viscous, coulomb, offset "
                "(comma-separated) or none (default viscous,coulomb)")
      ->check(friction_list());
  c->add_option("--cutoff", a.cutoff, "low-pass cutoff in Hz (default: derived from the positions' spectrum)")
      ->check(positive("Hz"));
  c->add_option("--validate", a.validate, "a second recording: the identified model's prediction error on it");
  c->add_option("--out", a.out,
                "directory for the identified values: JSON, C header and ST declaration of xb for "
                "the generated feedforward, and (consistent) a description file with the bodies")
      ->check(non_empty("a directory"));
  c->add_option("--report", a.report,
                "directory for an HTML report (measured and predicted torques, residuals, %sigma)")
      ->check(non_empty("a directory"));
  c->add_option("--name", a.name,
                "prefix of the files of --out and of the generated feedforward (default: the "
                "description file's base name, as loopdyn codegen)")
      ->check(non_empty("a prefix; leave the option out for the file's base name"));
  c->add_flag("--force", a.force, "let --out and --report overwrite files loopdyn did not write");
  c->add_flag("--json", a.as_json, "machine-readable output");
  return c;
}

int run_identify(const IdentifyArgs& a) {
  const std::string id = a.name.empty() ? default_id(a.file) : a.name;
  if (const std::string why = codegen::identifier_problem(id); !why.empty())
    throw InputError(fmt::format("error: --name '{}' cannot name generated code: {}", id, why));
  const Model model = load_model(a.file);
  if (!a.report.empty()) {  // what would stop the report, said before the identification
    check_owned_files("--report", a.report, {"index.html"}, a.force);
    (void)chartjs_source();
  }
  const BaseParameterSet base = symbolic_base_parameters(model, GravityCase::File);
  IdentificationOptions o;
  o.method = parse_method(a.method);
  o.friction = parse_friction(a.friction);
  o.preprocess.cutoff_hz = a.cutoff;
  RecordingOptions ro;
  ro.min_samples = 1;
  const Recording rec = read_recording(model, a.recording, ro);
  const IdentificationResult r = identify(model, base, rec, o);
  std::optional<Validation> v;
  if (!a.validate.empty()) v = validate(model, r, read_recording(model, a.validate, ro));
  const IdentifiedParameters& p = r.parameters;
  const int n1 = model.n_active;

  json j;
  j["robot"] = model.name;
  j["recording"] = a.recording;
  j["method"] = estimation_method_name(r.method);
  json ps = json::array();
  for (int c = 0; c < p.size(); ++c)
    ps.push_back({{"name", p.names[static_cast<size_t>(c)]},
                  {"value", r.theta[c]},
                  {"std_rel", number(r.std_rel[c])},
                  {"file_value", number(p.file_values[static_cast<size_t>(c)])}});
  j["parameters"] = ps;
  j["condition"] = number(r.condition);
  j["cutoff_hz"] = r.data.front().cutoff_hz;
  j["samples_used"] = r.samples_used;
  j["residual_rms"] = r.residual_rms;
  j["torque_rms"] = r.torque_rms;
  j["coordinates"] = std::vector<std::string>(model.coord_name.begin(), model.coord_name.begin() + n1);
  if (v) {
    json rel = json::array();
    for (double x : v->errors.all.rms_relative) rel.push_back(number(x));  // null: undefined (measured torque 0)
    j["validation"] = {
        {"recording", a.validate}, {"rms", v->errors.all.rms}, {"rms_relative", rel}, {"max", v->errors.all.max}};
  }
  if (r.method == EstimationMethod::Consistent) {
    json st = json::array();
    static const char* kinds[10] = {"XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"};
    for (const IdentifiedBody& b : r.bodies)
      for (int k = 0; k < 10; ++k)
        st.push_back({{"name", fmt::format("{}{}", kinds[k], b.frame)}, {"value", b.standard[static_cast<size_t>(k)]}});
    for (size_t d = 0; d < r.rotor_inertias.size(); ++d)
      st.push_back({{"name", fmt::format("IA{}", model.drives[d].coord + 1)}, {"value", r.rotor_inertias[d]}});
    {
      const std::vector<std::string> names = standard_parameters(model).names;  // springs last
      for (size_t k = 0; k < r.springs.size(); ++k)
        st.push_back({{"name", names[names.size() - r.springs.size() + k]}, {"value", r.springs[k]}});
    }
    j["standard"] = st;
    j["cost_increase"] = r.cost_increase;
  }
  std::vector<std::string> notes = r.data.front().notes, warnings = r.warnings;
  notes.insert(notes.end(), r.notes.begin(), r.notes.end());
  if (v) warnings.insert(warnings.end(), v->warnings.begin(), v->warnings.end());
  j["notes"] = notes;
  j["warnings"] = warnings;

  std::vector<std::string> written;
  if (!a.out.empty()) written = write_identified_files(model, base, r, j, a.file, id, a.out, a.force);
  if (!a.report.empty()) {
    const auto rep = write_identification_report(model, r, v ? &*v : nullptr, a.report, a.force);
    written.insert(written.end(), rep.begin(), rep.end());
    if (const std::string note = stale_report_note(a.report); !note.empty()) std::cerr << note << "\n";
  }
  j["files"] = written;

  if (a.as_json) {
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: identified from {} by {}\n", model.name, a.recording, estimation_method_name(r.method));
  std::cout << fmt::format("  {} samples used ({:.4g} Hz recording, low-pass {:.3g} Hz, decimated by {}), condition "
                           "number {:.4g}\n",
                           r.samples_used, r.data.front().sample_hz, r.data.front().cutoff_hz,
                           r.data.front().decimation, r.condition);
  for (const std::string& n : notes) std::cout << "  note: " << n << "\n";
  std::cout << fmt::format("\n  {:<10} {:>16} {:>9} {:>16}\n", "parameter", "value", "%sigma", "file");
  for (int c = 0; c < p.size(); ++c)
    std::cout << fmt::format("  {:<10} {:>16} {:>9} {:>16}\n", p.names[static_cast<size_t>(c)], fmt_num(r.theta[c]),
                             std::isfinite(r.std_rel[c]) ? fmt::format("{:.3g}", r.std_rel[c]) : "inf",
                             num(p.file_values[static_cast<size_t>(c)]));
  if (r.method == EstimationMethod::Consistent) {
    std::cout << fmt::format("\n  physical bodies (about their frame origins; weighted residual {:+.3g} % of the WLS "
                             "one):\n",
                             100 * r.cost_increase);
    for (const IdentifiedBody& b : r.bodies) {
      std::string row;
      for (double x : b.standard) row += fmt::format(" {:>11.5g}", x);
      std::cout << fmt::format("  {:>3} {:<16}{}\n", b.frame, b.name, row);
    }
  }
  std::cout << "\n  per joint:      ";
  for (int k = 0; k < n1; ++k) std::cout << fmt::format(" {:>12}", model.coord_name[static_cast<size_t>(k)]);
  std::cout << "\n  torque RMS      ";
  for (double x : r.torque_rms) std::cout << fmt::format(" {:>12.4g}", x);
  std::cout << "\n  residual RMS    ";
  for (double x : r.residual_rms) std::cout << fmt::format(" {:>12.4g}", x);
  if (v) {
    std::cout << fmt::format("\n\n  validation on {}:\n  error RMS       ", a.validate);
    for (double x : v->errors.all.rms) std::cout << fmt::format(" {:>12.4g}", x);
    std::cout << "\n  RMS / measured  ";
    for (double x : v->errors.all.rms_relative)
      std::cout << (std::isfinite(x) ? fmt::format(" {:>11.3g}%", 100 * x) : fmt::format(" {:>12}", "undefined"));
    std::cout << "\n  max |error|     ";
    for (double x : v->errors.all.max) std::cout << fmt::format(" {:>12.4g}", x);
  }
  std::cout << "\n";
  if (!written.empty()) {
    std::cout << fmt::format("\nwrote {} files:\n", written.size());
    for (const std::string& f : written) std::cout << "  " << f << "\n";
  }
  std::cout << std::flush;
  print_warnings(warnings);
  return 0;
}

}  // namespace loopdyn::cli
