#include "simulate_command.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/drive_train.hpp"
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/model/version.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace fs = std::filesystem;

CLI::App* add_simulate_command(CLI::App& app, SimulateArgs& a) {
  CLI::App* c = app.add_subcommand(
      "simulate", "A recording made by the model itself along a motion (CSV: t and the positions, e.g. from loopdyn "
                  "excite): joint forces with torque noise, quantised positions and friction");
  c->add_option("ROBOT", a.file, "description file (YAML, see docs/format.md)")->required();
  c->add_option("MOTION", a.motion,
                "the motion: CSV with t, <var>..., optional qd_<var>, qdd_<var> (else "
                "differentiated)")
      ->required();
  c->add_option("--out", a.out, "the recording to write (CSV)")->required()->check(non_empty("a CSV file"));
  c->add_option("--noise", a.noise,
                "torque noise, std. deviation as a fraction of each joint's RMS torque (default 0.01)")
      ->check(not_negative("--noise must not be negative"));
  c->add_option("--quantize", a.quantization,
                "position resolution, rad or m, below the range of every coordinate's motion (default 0: exact); "
                "with --motor-side the resolution of the motor encoders, rad of the motor angle (what a drive "
                "measures), below the range of every motor's angle")
      ->check(not_negative("--quantize must not be negative"));
  c->add_option("--viscous", a.viscous,
                "viscous friction per active coordinate, comma-separated, not negative (added to the drives')");
  c->add_option("--coulomb", a.coulomb, "Coulomb friction per active coordinate, comma-separated, not negative");
  c->add_option("--offset", a.offset, "constant torque offset per active coordinate, comma-separated");
  c->add_option("--seed", a.seed, "seed of the noise (default 1)")->check(unsigned_integer());
  c->add_flag("--rates", a.rates,
              "also write the exact velocities and accelerations (qd_, qdd_; with --motor-side motor_qd_, motor_qdd_)");
  c->add_flag("--motor-side", a.motor_side,
              "write what the drives measure: motor angles motor_<var> = G (q - zero) and motor torques "
              "motor_tau_<var> = G^-T tau (G: gear ratios and couplings of drives:; needs a drive on every active "
              "coordinate); --quantize then quantises the motor encoders and --noise is a fraction of each motor's "
              "RMS torque");
  c->add_flag("--force", a.force, "overwrite a file loopdyn did not write");
  return c;
}

int run_simulate(const SimulateArgs& a) {
  const Model model = load_model(a.file);
  const auto n1 = static_cast<size_t>(model.n_active);
  check_owned_file("--out", a.out, a.force);  // before the work: not the motion, not a user's file
  if (a.motor_side && !has_motor_side(model)) {
    std::vector<std::string> undriven;
    for (int i = 0; i < model.n_active; ++i)
      if (std::none_of(model.drives.begin(), model.drives.end(), [&](const Drive& d) { return d.coord == i; }))
        undriven.push_back(model.coord_name[static_cast<size_t>(i)]);
    throw InputError(located_message(
        a.file, {},
        fmt::format("--motor-side needs a drive on every active coordinate (the motor angles are G (q - zero) of "
                    "all of them); {} {} no drive: add {} under drives: (gear_ratio, coupling, zero; "
                    "docs/format.md#drives), or leave out --motor-side",
                    fmt::join(undriven, ", "), undriven.size() == 1 ? "has" : "have",
                    undriven.size() == 1 ? "its drive" : "their drives")));
  }
  RecordingOptions ro;
  ro.torques = false;
  const Recording motion = read_recording(model, a.motion, ro);
  print_warnings(motion.warnings);
  {  // the recording must stay one that identify reads (kMaxRecordingBytes): 17 digits per number
    const double columns = 1 + (a.rates ? 4 : 2) * static_cast<double>(model.n_active);
    const double bytes = 25 * columns * motion.samples();
    if (bytes > static_cast<double>(kMaxRecordingBytes))
      throw InputError(located_message(
          a.motion, {},
          fmt::format("{} samples of {:g} columns would make a recording of about {:.3g} GB, more than the 2 GiB a "
                      "recording may have (docs/recording.md): simulate a shorter motion{}",
                      motion.samples(), columns, bytes / 1e9, a.rates ? " or without --rates" : "")));
  }
  SimulationNoise noise;
  noise.torque_noise = a.noise;
  noise.quantization = a.quantization;
  noise.seed = a.seed;
  noise.with_rates = a.rates;
  noise.motor_side = a.motor_side;
  if (!a.viscous.empty()) noise.viscous = parse_vector(a.viscous, n1, "--viscous");
  if (!a.coulomb.empty()) noise.coulomb = parse_vector(a.coulomb, n1, "--coulomb");
  if (!a.offset.empty()) noise.offset = parse_vector(a.offset, n1, "--offset");
  // the description's rule for drives, named by the option
  for (const auto& [v, flag] : {std::pair{&noise.viscous, "--viscous"}, std::pair{&noise.coulomb, "--coulomb"}})
    for (size_t k = 0; k < v->size(); ++k)
      if ((*v)[k] < 0)
        throw InputError(fmt::format("error: {}: value {} ({}) is {}: friction coefficients must not be negative (as "
                                     "a drive's viscous and coulomb in the description); --offset takes either sign",
                                     flag, k + 1, model.coord_name[k], (*v)[k]));
  if (const std::string why = quantization_problem(model, motion, a.quantization, a.motor_side); !why.empty())
    throw InputError(fmt::format("error: --quantize {}: {}", a.quantization, why));
  const Recording r = simulate_recording(model, standard_parameters(model).values, with_rates(motion), noise);
  std::ostringstream out;
  out << "# " << kOwnedFileMarker << " " << version() << " (loopdyn simulate); a recording made by the model\n";
  out << fmt::format("# {} along {}: torque noise {} of the {}RMS, {} resolution {}{}\n", model.name,
                     fs::path(a.motion).filename().string(), a.noise, a.motor_side ? "motor torques' " : "",
                     a.motor_side ? "motor encoder" : "position", a.quantization,
                     noise.viscous.empty() && noise.coulomb.empty() ? "" : ", with friction");
  write_recording_csv(model, r, out, RecordingColumns{a.rates, a.motor_side});
  const auto written = write_owned_file("--out", a.out, out.str(), a.force);
  std::cout << fmt::format("{}: simulated {} samples along {} into {}\n", model.name, r.t.size(), a.motion,
                           written.front());
  return 0;
}

}  // namespace loopdyn::cli
