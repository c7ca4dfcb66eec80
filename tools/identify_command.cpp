#include "identify_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chart_page.hpp"
#include "cli_common.hpp"
#include "identified_files.hpp"
#include "identify_report.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/program.hpp"
#include "loopdyn/identification/identify.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "owned_files.hpp"
#include "progress.hpp"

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

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "-"; }

/// A recording argument FILE[:LOAD]: LOAD a load file (.yaml, .yml) or `none`; without one the
/// given default load (the description's payload, or --payload).
struct RecordingArg {
  std::string file;
  std::optional<Payload> load;
  std::string load_text;  ///< as given ("" for the default)
};

RecordingArg recording_arg(const Model& model, const std::string& text, const std::optional<Payload>& default_load,
                           const std::string& option) {
  RecordingArg a;
  a.file = text;
  a.load = default_load;
  const size_t colon = text.rfind(':');
  if (colon != std::string::npos && colon > 0) {
    const std::string tail = text.substr(colon + 1);
    const auto ends = [&](const char* e) {
      const std::string s(e);
      return tail.size() >= s.size() && tail.compare(tail.size() - s.size(), s.size(), s) == 0;
    };
    if (tail == "none" || ends(".yaml") || ends(".yml")) {
      a.file = text.substr(0, colon);
      a.load_text = tail;
      if (tail == "none") a.load.reset();
      else a.load = load_payload(model, tail);
    }
  }
  if (a.file.empty())
    throw InputError(fmt::format("error: {} '{}': no recording before the ':' of its load", option, text));
  return a;
}

/// "box (630 kg on frame 5)" or "no load".
std::string load_text(const std::optional<Payload>& l) {
  if (!l) return "no load";
  return fmt::format("'{}' ({:.6g} kg on frame {})", l->name, l->standard[9], l->frame);
}

json load_json(const std::optional<Payload>& l) {
  if (!l) return nullptr;
  return {{"name", l->name},
          {"frame", l->frame},
          {"mass", l->standard[9]},
          {"standard", std::vector<double>(l->standard.begin(), l->standard.end())}};
}

json stats_json(const ErrorStats& s) {
  return {{"rms", numbers(s.rms)},
          {"rms_relative", numbers(s.rms_relative)},
          {"max", numbers(s.max)},
          {"samples", s.samples}};
}

/// The moving and resting parts of an error split (JSON `training`, `validation`).
void split_json(json& j, const ErrorSplit& e) {
  j["moving"] = stats_json(e.moving);
  j["rest"] = stats_json(e.rest);
  j["rest_fraction"] = e.rest_fraction;
}

/// One line of a per-joint table: a label and one value per joint.
void joint_row(const std::string& label, const std::vector<std::string>& cells) {
  std::cout << fmt::format("  {:<24}", label);
  for (const std::string& c : cells) std::cout << fmt::format(" {:>12}", c);
  std::cout << "\n";
}

std::vector<std::string> cells(const std::vector<double>& v, bool percent = false) {
  std::vector<std::string> c;
  for (double x : v)
    c.push_back(!std::isfinite(x) ? "undefined"
                : percent         ? fmt::format("{:.3g} %", 100 * x)
                                  : fmt::format("{:.4g}", x));
  return c;
}

/// The values of a statistic, "-" for a joint without samples.
std::vector<std::string> cells(const std::vector<double>& v, const std::vector<int>& samples, bool percent = false) {
  std::vector<std::string> c = cells(v, percent);
  for (size_t j = 0; j < c.size(); ++j)
    if (samples[j] == 0) c[j] = "-";
  return c;
}

/// The error rows of one split (training residual or validation error); the rows at rest only when
/// some joint rests.
void split_rows(const ErrorSplit& e, const char* what) {
  joint_row(fmt::format("{} RMS, moving", what), cells(e.moving.rms, e.moving.samples));
  joint_row("  / measured, moving", cells(e.moving.rms_relative, e.moving.samples, true));
  if (std::any_of(e.rest.samples.begin(), e.rest.samples.end(), [](int n) { return n > 0; })) {
    joint_row(fmt::format("{} RMS, at rest", what), cells(e.rest.rms, e.rest.samples));
    joint_row("  / measured, at rest", cells(e.rest.rms_relative, e.rest.samples, true));
  }
  joint_row("max |error|", cells(e.all.max));
  joint_row("samples at rest", cells(e.rest_fraction, true));
}

}  // namespace

CLI::App* add_identify_command(CLI::App& app, IdentifyArgs& a) {
  CLI::App* c = app.add_subcommand(
      "identify", "Identify the base parameters and friction from recordings (CSV or MAT: t, positions, tau_<var>, "
                  "or the motor side): least squares (ols, wls) or physically consistent (semidefinite program)");
  c->add_option("ROBOT", a.file, "description file (YAML, see docs/format.md)")->required();
  c->add_option("RECORDING", a.recordings,
                "one or more recordings: CSV (t, <var>..., tau_<var>..., optional qd_<var>, qdd_<var>) or MATLAB .mat "
                "with variables of the same names; FILE:LOAD.yaml names the load the robot carried while it was "
                "recorded (a payload: block, docs/format.md#payload), FILE:none no load; without it the description's "
                "payload (or --payload)")
      ->required();
  c->add_option("--payload", a.payload,
                "the load of every recording that names none (a YAML file with a payload: block, or none); default: "
                "the description's payload. The identified xb describes the robot without it")
      ->check(non_empty("a load file or none"));
  c->add_option("--method", a.method, "ols, wls (weighted per joint, default) or consistent (physical bodies)")
      ->check(one_of({"ols", "wls", "consistent"}, "method"));
  c->add_option("--friction", a.friction,
                "friction terms per active coordinate: viscous, coulomb, offset "
                "(comma-separated) or none (default viscous,coulomb)")
      ->check(friction_list());
  c->add_option("--cutoff", a.cutoff, "low-pass cutoff in Hz (default: derived from the positions' spectrum)")
      ->check(positive("Hz"));
  c->add_option("--validate", a.validate,
                "a second recording (FILE or FILE:LOAD): the identified model's prediction error on it, moving and "
                "resting samples apart");
  c->add_flag("--essential", a.essential,
              "re-estimate only the essential parameters, the others fixed at the description's values (ols, wls)");
  c->add_option("--out", a.out,
                "directory for the identified values: JSON, C header and ST declaration of xb for "
                "the generated feedforward, and a description file with the identified terms; refused when the "
                "identification is poor (the reasons are listed) unless --accept-poor")
      ->check(non_empty("a directory"));
  c->add_flag("--accept-poor", a.accept_poor, "write --out even when the quality gate finds the identification poor");
  c->add_option(
       "--report", a.report,
       "directory for an HTML report (measured and predicted torques, residuals, %sigma, the consistent estimate's bodies)")
      ->check(non_empty("a directory"));
  c->add_option("--name", a.name,
                "prefix of the files of --out and of the generated feedforward (default: the "
                "description file's base name, as loopdyn codegen)")
      ->check(non_empty("a prefix; leave the option out for the file's base name"));
  c->add_flag("--force", a.force, "let --out and --report overwrite files loopdyn did not write");
  c->add_flag("--json", a.as_json, "machine-readable output");
  c->add_flag("--quiet", a.quiet, "no progress line on a terminal (it is never written when stderr is no terminal)");
  return c;
}

int run_identify(const IdentifyArgs& a) {
  const std::string id = a.name.empty() ? default_id(a.file) : a.name;
  if (const std::string why = codegen::identifier_problem(id); !why.empty())
    throw InputError(fmt::format("error: --name '{}' cannot name generated code: {}", id, why));
  IdentificationOptions o;
  o.method = parse_method(a.method);
  o.friction = parse_friction(a.friction);
  o.preprocess.cutoff_hz = a.cutoff;
  o.essential = a.essential;
  if (a.essential && o.method == EstimationMethod::Consistent)
    throw InputError("error: --essential fixes base parameters, which the consistent estimate does not have on its "
                     "own: use it with --method wls or ols");
  if (!a.out.empty() && o.friction.offset)  // said before the identification
    throw InputError("error: --out: the friction offsets FOk (--friction offset) have no place in the generated "
                     "feedforward or in a description; identify without 'offset' for --out");
  const Model model = load_model(a.file);
  if (!a.report.empty()) {  // what would stop the report, said before the identification
    check_owned_files("--report", a.report, {"index.html"}, a.force);
    (void)chartjs_source();
  }
  std::optional<Payload> default_load = model.payload;
  if (!a.payload.empty())
    default_load = a.payload == "none" ? std::nullopt : std::optional(load_payload(model, a.payload));
  std::vector<RecordingArg> args;
  for (const std::string& r : a.recordings) args.push_back(recording_arg(model, r, default_load, "RECORDING"));
  Progress progress("identify", a.quiet);
  progress.update("base parameters");
  const BaseParameterSet base = symbolic_base_parameters(model, GravityCase::File);
  RecordingOptions ro;
  ro.min_samples = 1;
  std::vector<LoadedRecording> recs;
  for (const RecordingArg& r : args) {
    progress.update("reading " + r.file);
    recs.push_back({read_recording(model, r.file, ro), r.load});
  }
  progress.update(fmt::format("estimating ({})", estimation_method_name(o.method)));
  const IdentificationResult r = identify(model, base, recs, o);
  std::optional<Validation> v;
  std::optional<RecordingArg> varg;
  if (!a.validate.empty()) {
    varg = recording_arg(model, a.validate, default_load, "--validate");
    progress.update("validating on " + varg->file);
    v = validate(model, r, LoadedRecording{read_recording(model, varg->file, ro), varg->load});
  }
  progress.done();
  const std::vector<std::string> problems = quality_problems(model, r, v ? &*v : nullptr, o.quality);
  const IdentifiedParameters& p = r.parameters;
  const int n1 = model.n_active;

  json j;
  j["robot"] = model.name;
  j["recording"] = args.front().file;
  json loads = json::array();
  for (const RecordingArg& ra : args) loads.push_back({{"recording", ra.file}, {"load", load_json(ra.load)}});
  j["recordings"] = loads;
  j["payload_included"] = false;  // the known loads were moved to the torque side: xb describes the robot alone
  j["method"] = estimation_method_name(r.method);
  json ps = json::array();
  for (int c = 0; c < p.size(); ++c)
    ps.push_back({{"name", p.names[static_cast<size_t>(c)]},
                  {"value", r.theta[c]},
                  {"std_rel", number(r.std_rel[c])},
                  {"file_value", number(p.file_values[static_cast<size_t>(c)])},
                  {"essential", static_cast<bool>(r.essential[static_cast<size_t>(c)])}});
  j["parameters"] = ps;
  j["essential_only"] = r.essential_only;
  json groups = json::array();
  for (const auto& g : r.correlated) {
    json names = json::array();
    for (int c : g) names.push_back(p.names[static_cast<size_t>(c)]);
    groups.push_back(names);
  }
  j["correlated"] = groups;
  j["condition"] = number(r.condition);
  j["cutoff_hz"] = r.data.front().cutoff_hz;
  j["samples_used"] = r.samples_used;
  j["residual_rms"] = r.residual_rms;
  j["torque_rms"] = r.torque_rms;
  j["coordinates"] = std::vector<std::string>(model.coord_name.begin(), model.coord_name.begin() + n1);
  j["training"] = json::object();
  split_json(j["training"], r.training);
  j["training"]["rest_speed"] = r.data.front().rest_speed;
  if (v) {
    j["validation"] = {{"recording", varg->file},
                       {"load", load_json(varg->load)},
                       {"rms", numbers(v->errors.all.rms)},
                       {"rms_relative", numbers(v->errors.all.rms_relative)},  // null: undefined (measured torque 0)
                       {"max", numbers(v->errors.all.max)},
                       {"rest_speed", v->data.rest_speed}};
    split_json(j["validation"], v->errors);
  }
  if (r.method == EstimationMethod::Consistent) {
    json st = json::array();
    for (const IdentifiedBody& b : r.bodies)
      for (int k = 0; k < 10; ++k)
        st.push_back(
            {{"name", fmt::format("{}{}", kStandardKinds[k], b.frame)}, {"value", b.standard[static_cast<size_t>(k)]}});
    for (size_t d = 0; d < r.rotor_inertias.size(); ++d)
      if (model.drives[d].has_rotor_inertia)
        st.push_back({{"name", fmt::format("IA{}", model.drives[d].coord + 1)}, {"value", r.rotor_inertias[d]}});
    {
      const std::vector<std::string> names = standard_parameters(model).names;  // springs last
      for (size_t k = 0; k < r.springs.size(); ++k)
        st.push_back({{"name", names[names.size() - r.springs.size() + k]}, {"value", r.springs[k]}});
    }
    j["standard"] = st;
    j["cost_increase"] = r.cost_increase;
  }
  std::vector<std::string> notes, warnings = r.warnings;
  for (const Preprocessed& d : r.data) notes.insert(notes.end(), d.notes.begin(), d.notes.end());
  notes.insert(notes.end(), r.notes.begin(), r.notes.end());
  if (v) warnings.insert(warnings.end(), v->warnings.begin(), v->warnings.end());
  j["notes"] = notes;
  j["warnings"] = warnings;
  const bool refuse = !problems.empty() && !a.out.empty() && !a.accept_poor;
  j["quality"] = {{"ok", problems.empty()}, {"problems", problems}, {"accepted", !problems.empty() && a.accept_poor}};

  std::vector<std::string> written;
  if (!a.out.empty() && !refuse) written = write_identified_files(model, base, r, j, a.file, id, a.out, a.force);
  if (!a.report.empty()) {
    const auto rep = write_identify_report(model, r, v ? &*v : nullptr, a.report, a.force);
    written.insert(written.end(), rep.begin(), rep.end());
    if (const std::string note = stale_report_note(a.report); !note.empty()) std::cerr << note << "\n";
  }
  j["files"] = written;

  const auto refusal = [&] {
    std::string text = fmt::format("error: the identification is too poor to write {} for a PLC:", a.out);
    for (const std::string& why : problems) text += "\n  - " + why;
    text += "\n  (--accept-poor writes the files anyway)";
    return text;
  };
  if (a.as_json) {
    std::cout << json_text(j) << "\n";
    if (refuse) std::cerr << refusal() << "\n";
    return refuse ? 1 : 0;
  }
  std::string names;
  for (const RecordingArg& ra : args) names += (names.empty() ? "" : ", ") + ra.file;
  std::cout << fmt::format("{}: identified from {} by {}{}\n", model.name, names, estimation_method_name(r.method),
                           r.essential_only ? " (essential parameters)" : "");
  for (const RecordingArg& ra : args)
    std::cout << fmt::format("  load during {}: {}{}\n", ra.file, load_text(ra.load),
                             ra.load ? " (moved to the torque side: xb describes the robot alone)" : "");
  const Preprocessed& d0 = r.data.front();
  std::cout << fmt::format("  {} samples used ({:.4g} Hz recording, low-pass {:.3g} Hz, decimated by {}), condition "
                           "number {:.4g}\n",
                           r.samples_used, d0.sample_hz, d0.cutoff_hz, d0.decimation, r.condition);
  for (const std::string& n : notes) std::cout << "  note: " << n << "\n";
  std::cout << fmt::format("\n  {:<10} {:>16} {:>9} {:>16}  {}\n", "parameter", "value", "%sigma", "file", "essential");
  for (int c = 0; c < p.size(); ++c) {
    const double s = r.std_rel[c];
    std::cout << fmt::format("  {:<10} {:>16} {:>9} {:>16}  {}\n", p.names[static_cast<size_t>(c)], fmt_num(r.theta[c]),
                             std::isnan(s)      ? "fixed"
                             : std::isfinite(s) ? fmt::format("{:.3g}", s)
                                                : "inf",
                             num(p.file_values[static_cast<size_t>(c)]),
                             r.essential[static_cast<size_t>(c)] ? "yes" : "no");
  }
  int essential = 0;
  for (bool e : r.essential) essential += e ? 1 : 0;
  std::cout << fmt::format("\n  essential: {} of {} parameters (fixing any of the others at the description's value "
                           "changes the prediction by less than the noise{})\n",
                           essential, p.size(), r.essential_only ? "; they are fixed" : "; --essential fixes them");
  for (const auto& g : r.correlated) {
    std::string list;
    for (int c : g) list += (list.empty() ? "" : ", ") + p.names[static_cast<size_t>(c)];
    std::cout << fmt::format("  correlated above 0.99: {} (the motion tells only their combination)\n", list);
  }
  if (r.method == EstimationMethod::Consistent) {
    std::cout << fmt::format("\n  physical bodies (about their frame origins, kg m^2, kg m, kg; weighted residual "
                             "{:+.3g} % of the WLS one):\n",
                             100 * r.cost_increase);
    std::cout << fmt::format("  {:>3} {:<16}", "frm", "body");
    for (const char* k : kStandardKinds) std::cout << fmt::format(" {:>11}", k);
    std::cout << "\n";
    for (const IdentifiedBody& b : r.bodies) {
      std::string row;
      for (double x : b.standard) row += fmt::format(" {:>11.5g}", x);
      std::cout << fmt::format("  {:>3} {:<16}{}\n", b.frame, b.name, row);
    }
  }
  std::cout << "\n  per joint:";
  std::cout << std::string(15, ' ');
  for (int k = 0; k < n1; ++k) std::cout << fmt::format(" {:>12}", model.coord_name[static_cast<size_t>(k)]);
  std::cout << "\n";
  std::vector<std::string> units, rest_speed;
  for (int k = 0; k < n1; ++k) {
    units.push_back(unit_of(model, k));
    rest_speed.push_back(fmt::format("{:.3g}", d0.rest_speed[static_cast<size_t>(k)]));
  }
  joint_row("unit", units);
  joint_row("torque RMS", cells(r.torque_rms));
  joint_row("residual RMS", cells(r.residual_rms));
  split_rows(r.training, "residual");
  joint_row("at rest below (/s)", rest_speed);
  if (v) {
    std::cout << fmt::format("\n  validation on {} ({}):\n", varg->file, load_text(varg->load));
    joint_row("error RMS", cells(v->errors.all.rms));
    joint_row("RMS / measured", cells(v->errors.all.rms_relative, true));
    split_rows(v->errors, "error");
  }
  std::cout << "\n  A joint is at rest where its position changes by less than its noise or quantum (the speed above, "
               "rad/s or m/s); Coulomb friction at rest is anything within +-FC (stiction), which no model predicts: "
               "judge the moving samples.\n";
  if (problems.empty()) {
    std::cout << "\n  quality: good (rank, condition number"
              << (r.method == EstimationMethod::Consistent ? ", bounds" : "") << (v ? ", validation" : "")
              << " within the gate)\n";
  } else {
    std::cout << "\n  quality: poor:\n";
    for (const std::string& why : problems) std::cout << "    - " << why << "\n";
  }
  if (!written.empty()) {
    std::cout << fmt::format("\nwrote {} files:\n", written.size());
    for (const std::string& f : written) std::cout << "  " << f << "\n";
  }
  std::cout << std::flush;
  print_warnings(warnings);
  if (refuse) {
    std::cerr << refusal() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace loopdyn::cli
