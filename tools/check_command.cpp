#include "check_command.hpp"

#include <iostream>

#include "cli_common.hpp"
#include "loopdyn/build/load_model.hpp"
#include "report.hpp"

namespace loopdyn::cli {

CLI::App* add_check_command(CLI::App& app, CheckArgs& args) {
  return add_robot_command(app, "check",
                           "Describe a robot file: frames, bodies, loops (planar/spatial, four-bar/parallelogram, "
                           "Grashof), mobility, warnings",
                           args);
}

int run_check(const CheckArgs& a) {
  const Model model = load_model(a.file);
  if (a.as_json) std::cout << json_text(check_json(model, a.explicit_options())) << "\n";
  else std::cout << check_text(model, a.explicit_options());
  return 0;
}

}  // namespace loopdyn::cli
