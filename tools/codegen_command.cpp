// `loopdyn codegen`: generated feedforward, regressor, dynamics terms, passive kinematics and
// base-parameter map as C99, IEC 61131-3 Structured Text or Octave/MATLAB files.

#include "codegen_command.hpp"

#include "assume_option.hpp"
#include "cli_common.hpp"
#include "owned_files.hpp"
#include "parameter_set.hpp"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/study/variant_base.hpp"

using nlohmann::json;

namespace loopdyn::cli {

namespace fs = std::filesystem;
using namespace loopdyn::codegen;

namespace {

std::vector<LoopMethod> parse_loops(const std::string& text, size_t n) {
  std::vector<LoopMethod> r;
  if (text.empty()) return r;
  for (const std::string& w : split_list(text)) {
    if (w == "identities") r.push_back(LoopMethod::Identities);
    else if (w == "circles") r.push_back(LoopMethod::Circles);
    else r.push_back(LoopMethod::Implicit);  // the validator let nothing else through
  }
  if (r.size() == 1 && n > 1) r.assign(n, r[0]);
  return r;
}

/// --loops: each comma-separated entry a formulation.
CLI::Validator formulation_list() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        for (const std::string& w : split_list(v))
          if (w != "identities" && w != "circles" && w != "implicit")
            return fmt::format("'{}' is not a formulation; use identities, circles or implicit, one per loop "
                               "(comma-separated)",
                               w);
        return "";
      },
      "", "formulations");
}

json ops_json(const OpCount& c) {
  return {{"add", c.add}, {"mul", c.mul},   {"div", c.div},     {"fcn", c.fcn},   {"sin", c.sin},
          {"cos", c.cos}, {"sqrt", c.sqrt}, {"atan2", c.atan2}, {"sign", c.sign}, {"pow", c.pow}};
}

std::string methods_text(const std::vector<LoopMethod>& m) {
  std::string s;
  for (size_t i = 0; i < m.size(); ++i) s += fmt::format("{}loop {}: {}", i ? ", " : "", i + 1, loop_method_name(m[i]));
  return s.empty() ? "no loops" : s;
}

}  // namespace

CLI::App* add_codegen_command(CLI::App& app, CodegenArgs& cg) {
  CLI::App* gen = app.add_subcommand(
      "codegen", "Generate code for the minimal-parameter model: feedforward tau = Y_b xb, regressor Y_b, M, c, g, "
                 "passive kinematics and the standard-to-base map, as C99, IEC 61131-3 Structured Text or Octave");
  gen->add_option("ROBOT", cg.file, "description file (YAML, see docs/format.md)")->required();
  gen->add_option("--lang", cg.lang,
                  "c (header + source per function), st (FUNCTION_BLOCK per function), octave "
                  "(function file per function), plcopen (one PLCopen TC6-XML 2.01 project ID.xml with every "
                  "function block, for CODESYS, TwinCAT, Beremiz...) or all (default c)")
      ->check(one_of({"c", "st", "octave", "plcopen", "all"}, "target"));
  gen->add_option("--out", cg.out, "directory for the files (created when missing)")
      ->required()
      ->check(non_empty("a directory for the files"));
  gen->add_option("--name", cg.name, "prefix of the generated names (default: the file's base name)")
      ->check(non_empty("a prefix of the generated names; leave the option out for the file's base name"));
  gen->add_flag("--real32", cg.real32, "single precision (float / REAL) instead of double / LREAL");
  gen->add_option("--loops", cg.loops,
                  "formulation per loop: identities, circles or implicit, comma-separated (one "
                  "value for all loops); default: for each function the cheapest")
      ->check(formulation_list());
  gen->add_flag("--payload-input", cg.payload_input,
                "the payload as a run-time input payload[10] (XX XY XZ YY YZ ZZ MX MY MZ M about the payload frame's "
                "origin) of the feedforward, mass, coriolis and gravity functions; xb then describes the robot "
                "without the file's payload; also writes payload_box (the 10 values of a box load)");
  gen->add_option("--payload-frame", cg.payload_frame,
                  "with --payload-input: the frame that carries the payload (default: the file's payload frame, else "
                  "the frame of the last active coordinate)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            bool digits = !v.empty() && v.size() <= 9;
            for (char ch : v) digits = digits && ch >= '0' && ch <= '9';
            if (digits) return "";
            return fmt::format("'{}' is no frame id: give the id of the frame that carries the payload, an integer "
                               "(1 or more; frame 0 is the base; loopdyn check lists the frames)",
                               v);
          },
          "", "frame id"));
  gen->add_flag(
      "--motor-torques", cg.motor_torques,
      "the feedforward outputs motor torques tau_m = G^-T tau (N m, motor side, output tau_m) for drives that "
      "take a motor torque feedforward; needs a drive (drives:) on every active coordinate");
  gen->add_option("--variant", cg.variant,
                  "generate the feedforward of a simplified model instead: a variant of loopdyn compare (full, "
                  "massless-rods, thin-plates+symmetric, ...), with its own base parameters (as base-params "
                  "--variant prints them)");
  gen->add_option("--assume", cg.assume,
                  "with --variant: more declarations FRAME:KIND (as in loopdyn compare), comma-separated or repeated");
  gen->add_flag("--force", cg.force, "overwrite files that loopdyn did not generate (its own are always regenerated)");
  gen->add_flag("--json", cg.as_json, "machine-readable output (op counts under 'ops')");
  return gen;
}

namespace {

/// The PLCopen fileHeader's creationDateTime: SOURCE_DATE_EPOCH (reproducible builds) when set,
/// else now, in UTC.
std::string creation_time() {
  std::time_t t = std::time(nullptr);
  if (const char* e = std::getenv("SOURCE_DATE_EPOCH"); e != nullptr && *e != '\0') {
    char* end = nullptr;
    const long long v = std::strtoll(e, &end, 10);
    if (end != nullptr && *end == '\0' && v >= 0) t = static_cast<std::time_t>(v);
  }
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

/// Random inputs of a generated function: q uniform within the limits (near the reference
/// without), qd in [-1, 1], qdd in [-3, 3], the given xb (or x) values.
InputSampler state_sampler(const Model& model, const Program& p, const std::vector<double>& xb_values,
                           const std::vector<double>& x_values) {
  return [&model, &p, xb_values, x_values](std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
    std::vector<std::vector<double>> in;
    for (const ArraySpec& spec : p.inputs) {
      std::vector<double> v(static_cast<size_t>(spec.size()));
      if (spec.name == "xb" && xb_values.size() == v.size()) {
        v = xb_values;
      } else if (spec.name == "x" && x_values.size() == v.size()) {
        v = x_values;
      } else {
        for (size_t i = 0; i < v.size(); ++i) {
          if (spec.name == "q" && i < model.limits.size() && model.limits[i])
            v[i] = (*model.limits[i])[0] + unit(rng) * ((*model.limits[i])[1] - (*model.limits[i])[0]);
          else v[i] = (spec.name == "qdd" ? 3.0 : 1.0) * u(rng) + (spec.name == "q" ? model.q_ref[i] : 0.0);
        }
      }
      in.push_back(std::move(v));
    }
    return in;
  };
}

std::string precision_text(const PrecisionReport& r) {
  return r.samples > 0 ? fmt::format("max {:.2g}, mean {:.2g}", r.max_relative, r.mean_relative)
                       : std::string("not measured (no state closed the loops)");
}

std::string upper_id(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  return s;
}

/// The banner's base-parameter order: a line "  xb[k] ENTRY" per entry, k from `first` (0 in C,
/// 1 in ST and Octave, as each indexes).
std::string xb_lines(const std::vector<std::string>& entries, int first) {
  std::string s;
  for (size_t j = 0; j < entries.size(); ++j)
    s += fmt::format("\n  xb[{}] {}", static_cast<int>(j) + first, entries[j]);
  return s;
}

/// The files of one program in the requested languages (PLCopen: the caller); the banner of `eo`
/// ends with the base-parameter order `xb_entries`, numbered as each language indexes.
void add_program_files(std::vector<std::pair<std::string, std::string>>& files, const std::vector<std::string>& langs,
                       const Program& p, const EmitOptions& eo, const std::vector<std::string>& xb_entries,
                       const std::string& stem) {
  for (const std::string& l : langs) {
    if (l == "plcopen") continue;
    EmitOptions el = eo;
    el.banner += xb_lines(xb_entries, l == "c" ? 0 : 1);
    if (l == "c") {
      files.emplace_back(stem + ".h", emit_c_header(p, el));
      files.emplace_back(stem + ".c", emit_c_source(p, el));
    } else if (l == "st") {
      files.emplace_back(stem + ".st", emit_st(p, el));
    } else {
      el.real32 = false;
      files.emplace_back(stem + ".m", emit_octave(p, el));
    }
  }
}

/// `codegen --variant`: the feedforward of the simplified model and its base-parameter values.
int run_codegen_variant(const CodegenArgs& a, Model& model, const std::vector<std::string>& langs,
                        const std::string& id, const CodegenOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  add_assume_options(model, a.assume);
  check_assumptions_used(a.assume, {a.variant}, "--variant");
  check_variants_declared(model, {a.variant});
  const study::VariantBase vb = study::variant_base(model, a.variant);
  const std::vector<double> values(vb.values.data(), vb.values.data() + vb.values.size());
  Program ff = generate_linear_feedforward(model, vb.A_base, values, options);
  ff.doc = fmt::format("Feedforward torques tau = Y_b(q, qd, qdd) xb of the simplified model '{}' ({}).",
                       vb.variant.name, vb.variant.description);
  ff.inputs.back().name = "xb";
  ff.inputs.back().doc = fmt::format("base parameters of the variant (order of loopdyn base-params --variant {}): {}",
                                     vb.variant.name, fmt::join(vb.names, ", "));
  EmitOptions eo;
  eo.id = id;
  eo.real32 = a.real32;
  std::vector<std::string> docs;  // the base-parameter order, e.g. "MXR2 = MX2 + 1.3*M3"
  for (size_t j = 0; j < vb.names.size(); ++j) docs.push_back(vb.names[j] + " = " + vb.expressions[j]);
  const XbSet set{"variant " + vb.variant.name, vb.names};
  const PrecisionReport precision = float32_error(ff, state_sampler(model, ff, values, {}), 200, 20261217);
  const OpCount c = count_ops(ff);
  eo.banner = fmt::format(
      "Robot: {} ({}), simplified model '{}': {}.\n{}\n{} active and {} passive coordinates, {} base parameters of "
      "the variant (gravity of the file).\nThis function: {} additions, {} multiplications, {} divisions, {} function "
      "calls.\nSingle precision (--real32): relative error {} against double at {} random states within the "
      "limits.\nBase parameter order (as loopdyn base-params --variant {} prints them):",
      model.name, fs::path(a.file).filename().string(), vb.variant.name, vb.variant.description,
      parameter_set_line(set), model.n_active, model.n_passive, vb.names.size(), c.add, c.mul, c.div, c.fcn,
      precision_text(precision), precision.samples, vb.variant.name);
  std::vector<std::pair<std::string, std::string>> files;
  add_program_files(files, langs, ff, eo, docs, id + "_feedforward");
  EmitOptions ev = eo;
  ev.banner = fmt::format("Base parameters of the simplified model '{}' of {} from the file's inertial data (the "
                          "assumptions' least-squares projection); replace by identified values.\n{}",
                          vb.variant.name, model.name, parameter_set_line(set));
  for (const std::string& l : langs) {
    if (l == "c") files.emplace_back(id + "_xb.h", emit_c_constant_array("xb", values, docs, ev));
    if (l == "st") {
      files.emplace_back(id + "_xb.st", emit_st_constant_array("xb", values, docs, ev));
      EmitOptions et = ev;
      et.banner += "\nBase parameter order of T_" + upper_id(id) + "_XB:" + xb_lines(docs, 1);
      files.emplace_back(id + "_types.st", emit_st_types({ff}, et));
    }
  }
  if (std::find(langs.begin(), langs.end(), "plcopen") != langs.end())
    files.emplace_back(
        id + ".xml", emit_plcopen({ff}, {eo.banner + xb_lines(docs, 1)}, docs, eo, creation_time(), values, ev.banner));
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.first);
  const std::vector<StaleFile> stale = check_parameter_set("codegen", "--out", a.out, id, set, names);
  const std::vector<std::string> written = write_owned_files("--out", a.out, files, a.force);
  std::vector<std::string> removed;
  const std::string removal = remove_stale_files(stale, id, removed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["id"] = id;
    j["parameter_set"] = {{"model", set.model}, {"xb", set.names}};
    j["removed"] = removed;
    j["variant"] = vb.variant.name;
    j["description"] = vb.variant.description;
    j["lang"] = a.lang;
    j["real32"] = a.real32;
    j["out"] = a.out;
    j["base"] = vb.names.size();
    json ps = json::array();
    for (size_t k = 0; k < vb.names.size(); ++k)
      ps.push_back({{"name", vb.names[k]}, {"expression", vb.expressions[k]}, {"value", values[k]}});
    j["base_parameters"] = ps;
    j["ops"] = {{"feedforward", ops_json(c)}};
    j["float32_error"] = {
        {"feedforward",
         {{"max", precision.max_relative}, {"mean", precision.mean_relative}, {"samples", precision.samples}}}};
    j["files"] = written;
    j["seconds"] = seconds;
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: generated code '{}' of the simplified model '{}' ({}; {}, {} base parameters)\n",
                           model.name, id, vb.variant.name, vb.variant.description,
                           a.real32 ? "single precision" : "double precision", vb.names.size());
  std::cout << fmt::format("  feedforward: {} add, {} mul, {} div, {} fcn\n", c.add, c.mul, c.div, c.fcn);
  std::cout << fmt::format("\nwrote {} files to {} in {:.2f} s:\n", files.size(), a.out, seconds);
  for (const auto& f : files) std::cout << "  " << f.first << "\n";
  if (!removal.empty()) std::cout << "\n" << removal << "\n";
  return 0;
}

}  // namespace

int run_codegen(const CodegenArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::string> langs =
      a.lang == "all" ? std::vector<std::string>{"c", "st", "octave", "plcopen"} : std::vector<std::string>{a.lang};
  if (a.real32 && a.lang == "octave")
    throw InputError("error: --real32 applies to C and Structured Text; Octave computes in double");
  const std::string id = a.name.empty() ? default_id(a.file) : a.name;
  if (const std::string why = identifier_problem(id); !why.empty())
    throw InputError(fmt::format("error: --name '{}' cannot name generated code: {}", id, why));

  const Model model = load_model(a.file);
  CodegenOptions options;
  options.loops = parse_loops(a.loops, model.loops.size());
  if (!options.loops.empty() && options.loops.size() != model.loops.size())
    throw InputError(fmt::format("error: --loops: {} formulations given, {} has {} loops", options.loops.size(), a.file,
                                 model.loops.size()));
  for (size_t i = 0; i < options.loops.size(); ++i) {
    const Loop& l = model.loops[i];
    if (options.loops[i] == LoopMethod::Identities && model.has_explicit &&
        l.plan.kind != ExplicitPlan::Kind::Parallelogram)
      throw InputError(
          fmt::format("error: loop {} is not a parallelogram: it has no identities; use circles or implicit", i + 1));
    if (options.loops[i] == LoopMethod::Implicit && model.has_explicit && (!l.planar || l.solves.size() != 3))
      throw InputError(fmt::format("error: loop {}: the implicit formulation is generated for planar loops with three "
                                   "passive joints only; use identities or circles",
                                   i + 1));
  }
  if (a.payload_frame >= 0 && !a.payload_input) throw InputError("error: --payload-frame applies with --payload-input");
  if (a.payload_frame >= 0)
    if (const std::string why = payload_frame_problem(model, a.payload_frame); !why.empty())
      throw InputError("error: --payload-frame: " + why);
  options.payload_input = a.payload_input;
  options.motor_torques = a.motor_torques;
  options.payload_frame = a.payload_frame;
  if (!a.variant.empty()) {
    if (a.payload_input)
      throw InputError("error: --payload-input is not available with --variant: the simplified models' parametrization "
                       "does not include a run-time payload; generate the full model with --payload-input instead");
    Model variant_model = model;
    return run_codegen_variant(a, variant_model, langs, id, options);
  }
  if (!a.assume.empty()) throw InputError("error: --assume applies with --variant (the full model has no assumptions)");
  const GeneratedCode g = generate_code(model, options);

  // files to write, checked before anything is written
  EmitOptions eo;
  eo.id = id;
  eo.real32 = a.real32;
  std::vector<std::string> xb_entries;  // the base-parameter order
  const ParameterSet standard = standard_parameters(model);
  XbSet set{g.payload_frame < 0 ? std::string("full model")
                                : fmt::format("full model, payload input on frame {}", g.payload_frame),
            {}};
  for (const BaseParameter& b : g.base.parameters) set.names.push_back(b.name);
  for (const BaseParameter& b : g.base.parameters)
    xb_entries.push_back(
        fmt::format("{} (standard column {})", b.name, standard.names[static_cast<size_t>(b.position)]));
  std::vector<std::pair<std::string, std::string>> files;  // name in --out, text
  std::vector<std::string> banners;
  // the single-precision error of every function at random states within the limits
  std::vector<double> xb_values;
  for (const BaseParameter& b : g.base.parameters) xb_values.push_back(b.value);
  const std::vector<double> x_values(standard.values.data(), standard.values.data() + standard.values.size());
  std::vector<PrecisionReport> precision;
  for (const Program& p : g.programs)
    precision.push_back(float32_error(p, state_sampler(model, p, xb_values, x_values), 200, 20261217));
  for (size_t k = 0; k < g.programs.size(); ++k) {
    const Program& p = g.programs[k];
    const OpCount c = count_ops(p);
    eo.banner = fmt::format(
        "Robot: {} ({}). {} active and {} passive coordinates, {} base parameters (gravity of the file).\n{}\n"
        "Loop formulation: {}.\n"
        "This function: {} additions, {} multiplications, {} divisions, {} function calls.\n"
        "Single precision (--real32): relative error {} against double at {} random states within the limits.\n{}"
        "Base parameter order (as loopdyn base-params prints them):",
        model.name, fs::path(a.file).filename().string(), model.n_active, model.n_passive, g.base.parameters.size(),
        parameter_set_line(set),
        p.function == "base_parameters" ? "none (no kinematics)" : methods_text(g.program_loops[k]), c.add, c.mul,
        c.div, c.fcn, precision_text(precision[k]), precision[k].samples,
        g.payload_frame < 0
            ? std::string()
            : fmt::format("Payload input: payload[10] about the origin of frame {}; xb is of the robot without the "
                          "file's payload.{}\n",
                          g.payload_frame,
                          p.function == "feedforward"
                              ? fmt::format(" Without the payload input the feedforward costs {} additions, {} "
                                            "multiplications.",
                                            g.feedforward_without_payload.add, g.feedforward_without_payload.mul)
                              : ""));
    banners.push_back(eo.banner + xb_lines(xb_entries, 1));
    add_program_files(files, langs, p, eo, xb_entries, id + "_" + p.function);
  }
  if (std::find(langs.begin(), langs.end(), "st") != langs.end()) {
    EmitOptions et = eo;
    et.banner = fmt::format("Robot: {} ({}).\n{}\nBase parameter order of T_{}_XB:{}", model.name,
                            fs::path(a.file).filename().string(), parameter_set_line(set), upper_id(id),
                            xb_lines(xb_entries, 1));
    files.emplace_back(id + "_types.st", emit_st_types(g.programs, et));
  }
  if (std::find(langs.begin(), langs.end(), "plcopen") != langs.end()) {
    std::vector<std::string> xb_doc;
    for (const BaseParameter& b : g.base.parameters) xb_doc.push_back(b.name);
    files.emplace_back(id + ".xml",
                       emit_plcopen(g.programs, banners, xb_doc, eo, creation_time(), xb_values,
                                    fmt::format("Base parameters xb from the inertial data of {} ({}):",
                                                fs::path(a.file).filename().string(), parameter_set_line(set))));
  }
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.first);
  const std::vector<StaleFile> stale = check_parameter_set("codegen", "--out", a.out, id, set, names);
  const std::vector<std::string> written = write_owned_files("--out", a.out, files, a.force);
  std::vector<std::string> removed;
  const std::string removal = remove_stale_files(stale, id, removed);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (a.as_json) {
    json j;
    j["robot"] = model.name;
    j["id"] = id;
    j["parameter_set"] = {{"model", set.model}, {"xb", set.names}};
    j["removed"] = removed;
    j["lang"] = a.lang;
    j["real32"] = a.real32;
    j["motor_torques"] = a.motor_torques;  // the feedforward outputs tau_m = G^-T tau
    j["out"] = a.out;
    j["base"] = g.base.parameters.size();
    json names = json::array();
    for (const BaseParameter& b : g.base.parameters) names.push_back(b.name);
    j["base_parameters"] = names;
    json loops = json::array();
    for (size_t i = 0; i < g.loops.size(); ++i)
      loops.push_back({{"loop", i + 1}, {"method", loop_method_name(g.loops[i])}});
    j["loops"] = loops;
    json per = json::object();
    for (size_t k = 0; k < g.programs.size(); ++k) {
      json lm = json::array();
      if (g.programs[k].function != "base_parameters")
        for (LoopMethod m : g.program_loops[k]) lm.push_back(loop_method_name(m));
      per[g.programs[k].function] = lm;
    }
    j["formulations"] = per;
    json ops;
    for (const Program& p : g.programs) ops[p.function] = ops_json(count_ops(p));
    j["ops"] = ops;
    json prec = json::object();
    for (size_t k = 0; k < g.programs.size(); ++k)
      prec[g.programs[k].function] = {
          {"max", precision[k].max_relative}, {"mean", precision[k].mean_relative}, {"samples", precision[k].samples}};
    j["float32_error"] = prec;
    json vs = json::array();
    for (const Variant& v : g.variants) {
      json lm = json::array();
      for (LoopMethod m : v.loops) lm.push_back(loop_method_name(m));
      vs.push_back({{"name", v.name},
                    {"loops", lm},
                    {"feedforward", ops_json(v.feedforward)},
                    {"regressor", ops_json(v.regressor)},
                    {"feedforward_standard_parameters", ops_json(v.feedforward_standard)}});
    }
    j["variants"] = vs;
    j["combinations"] = g.combinations;
    if (g.payload_frame >= 0) {
      j["payload_frame"] = g.payload_frame;
      j["feedforward_without_payload"] = ops_json(g.feedforward_without_payload);
    }
    json fl = json::array();
    for (const std::string& f : written) fl.push_back(f);
    j["files"] = fl;
    j["seconds"] = seconds;
    std::cout << json_text(j) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: generated code '{}' ({}, {} base parameters)\n", model.name, id,
                           a.real32 ? "single precision" : "double precision", g.base.parameters.size());
  std::cout << fmt::format(
      "loop formulation of the feedforward: {}{}\n\n", methods_text(g.loops),
      options.loops.empty()
          ? fmt::format(" (the cheapest of {} traced; each function uses its cheapest)", g.combinations)
          : "");
  std::cout << fmt::format("  {:<16} {:>6} {:>6} {:>5} {:>5} {:>8}  {}\n", "function", "add", "mul", "div", "fcn",
                           "add+mul", "formulation");
  for (size_t k = 0; k < g.programs.size(); ++k) {
    const Program& p = g.programs[k];
    const OpCount c = count_ops(p);
    std::vector<std::string> names;
    for (LoopMethod m : g.program_loops[k]) names.emplace_back(loop_method_name(m));
    std::string f = fmt::format("{}", fmt::join(names, ","));
    if (p.function == "base_parameters" || f.empty()) f = "-";
    std::cout << fmt::format("  {:<16} {:>6} {:>6} {:>5} {:>5} {:>8}  {}\n", p.function, c.add, c.mul, c.div, c.fcn,
                             c.add_mul(), f);
  }
  if (g.payload_frame >= 0)
    std::cout << fmt::format("\npayload input on frame {}: the feedforward costs {} add+mul with it, {} without\n",
                             g.payload_frame, count_ops(g.programs[0]).add_mul(),
                             g.feedforward_without_payload.add_mul());
  std::cout << "\nfeedforward by formulation:\n";
  for (const Variant& v : g.variants)
    std::cout << fmt::format("  {:<11} {:>6} add {:>6} mul {:>4} div {:>4} fcn  ({})\n", v.name, v.feedforward.add,
                             v.feedforward.mul, v.feedforward.div, v.feedforward.fcn, methods_text(v.loops));
  std::cout << fmt::format("\nwrote {} files to {} in {:.2f} s:\n", files.size(), a.out, seconds);
  for (const auto& f : files) std::cout << "  " << f.first << "\n";
  if (!removal.empty()) std::cout << "\n" << removal << "\n";
  return 0;
}

}  // namespace loopdyn::cli
