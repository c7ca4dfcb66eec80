#include "export_command.hpp"

#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/export/mjcf.hpp"
#include "loopdyn/model/version.hpp"
#include "owned_files.hpp"

namespace loopdyn::cli {

namespace fs = std::filesystem;

CLI::App* add_export_command(CLI::App& app, ExportArgs& a) {
  CLI::App* c = app.add_subcommand(
      "export", "The robot as a model for another tool: --format mjcf writes a MuJoCo model (bodies, joints, the "
                "loops as equality constraints, actuators on the active coordinates, the reference as keyframe 0)");
  c->add_option("ROBOT", a.file, "description file (YAML, see docs/format.md)")->required();
  c->add_option("--format", a.format, "the format: mjcf (MuJoCo XML)")->required()->check(one_of({"mjcf"}, "format"));
  c->add_option("--out", a.out, "the file to write (e.g. robot.xml)")->required()->check(non_empty("a file name"));
  c->add_option("--timestep", a.timestep, "MuJoCo's timestep in s (default 2e-4; the loops' softness follows it)")
      ->check(positive("s"));
  c->add_option("--integrator", a.integrator, "MuJoCo's integrator: RK4 (default), Euler or implicit")
      ->check(one_of({"RK4", "Euler", "implicit"}, "MuJoCo integrator"));
  c->add_flag("--force", a.force, "overwrite a file loopdyn did not write");
  c->add_flag("--json", a.as_json, "machine-readable output: the file, the qpos order, the loops, warnings");
  return c;
}

int run_export(const ExportArgs& a) {
  const Model model = load_model(a.file);
  check_owned_file("--out", a.out, a.force);
  MjcfOptions o;
  o.timestep = a.timestep;
  o.solref[0] = 2 * a.timestep;  // the stiffest MuJoCo's refsafe clamp keeps
  o.integrator = a.integrator;
  o.header = {fmt::format("{} {} (loopdyn export, format mjcf) from {}: a MuJoCo model (MJCF, MuJoCo 2.2); "
                          "do not edit, export again",
                          kOwnedFileMarker, version(), fs::path(a.file).filename().string())};
  const MjcfModel mj = export_mjcf(model, o);
  const auto written = write_owned_file("--out", a.out, mj.xml, a.force);
  std::vector<std::string> qpos, folded;
  for (int c : mj.qpos_coord) qpos.push_back(model.coord_name[c]);
  for (const MjcfLoop& l : mj.loops)
    if (l.folded_coord >= 0) folded.push_back(model.coord_name[l.folded_coord]);
  if (a.as_json) {
    nlohmann::json loops = nlohmann::json::array();
    for (const MjcfLoop& l : mj.loops)
      loops.push_back({{"loop", l.loop + 1},
                       {"constraint", l.kind == MjcfLoop::Kind::Weld ? "weld" : "connect"},
                       {"folded", l.folded_coord >= 0 ? model.coord_name[l.folded_coord] : ""},
                       {"equalities", l.equality_names}});
    std::cout << json_text({{"robot", model.name},
                            {"file", written.front()},
                            {"format", a.format},
                            {"qpos", qpos},
                            {"folded", folded},
                            {"loops", loops},
                            {"warnings", mj.warnings}})
              << "\n";
  } else {
    print_warnings(mj.warnings);
    std::cout << fmt::format("{}: MuJoCo model written to {}\n  qpos: {}\n", model.name, written.front(),
                             fmt::join(qpos, " "));
    if (!folded.empty())
      std::cout << fmt::format("  cut joints folded into connect constraints (not in qpos): {}\n",
                               fmt::join(folded, " "));
  }
  return 0;
}

}  // namespace loopdyn::cli
