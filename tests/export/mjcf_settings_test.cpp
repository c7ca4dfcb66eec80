// The MuJoCo settings of the export compared on the palletizers' open-loop cycle (label long,
// about a minute): integrator, timestep and the loop constraints' softness (solref, solimp). What
// docs/mujoco.md reports; the default (MjcfOptions{}) is the first row.

#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "export/mujoco_support.hpp"
#include "loopdyn/export/mjcf.hpp"

namespace {

using loopdyn::MjcfOptions;

struct Setting {
  std::string label;
  MjcfOptions o;
};

std::vector<Setting> settings() {
  std::vector<Setting> v;
  v.push_back({"default: RK4, 2e-4 s, solref 4e-4 1, solimp 0.9999 0.9999", MjcfOptions{}});
  MjcfOptions half;
  half.timestep = 1e-4;
  half.solref[0] = 2e-4;
  v.push_back({"RK4, 1e-4 s, solref 2e-4 1, solimp 0.9999 0.9999", half});
  MjcfOptions euler;
  euler.integrator = "Euler";
  v.push_back({"Euler, 2e-4 s, solref 4e-4 1, solimp 0.9999 0.9999", euler});
  MjcfOptions implicit;
  implicit.integrator = "implicit";
  v.push_back({"implicit, 2e-4 s, solref 4e-4 1, solimp 0.9999 0.9999", implicit});
  MjcfOptions imp;
  imp.solimp = {0.9, 0.95, 0.001, 0.5, 2};
  v.push_back({"RK4, 2e-4 s, solref 4e-4 1, solimp 0.9 0.95 (MuJoCo's)", imp});
  MjcfOptions soft;
  soft.solref = {0.02, 1};
  soft.solimp = {0.9, 0.95, 0.001, 0.5, 2};
  v.push_back({"RK4, 2e-4 s, MuJoCo's default softness solref 0.02 1, solimp 0.9 0.95", soft});
  return v;
}

TEST(MjcfSettings, OpenLoopCycleDeviationPerSetting) {
  std::string table;
  for (const char* rel : {"robots/kr700pa.yaml", "robots/mpl800.yaml"})
    for (const Setting& s : settings()) {
      const loopdyn::test::CycleRun r = loopdyn::test::simulate_cycle(rel, s.o, 0.5, false);
      table += fmt::format("| {} | {} | {:.1e} | {:.1e} | {:.1e} |\n", rel, s.label, r.open_loop_2s, r.windowed_max,
                           r.residual_max);
      EXPECT_GT(r.duration, 10.0);
    }
  std::cout << "| robot | setting | open loop, first 2 s (rad) | restarted every 0.5 s (rad) | loop residual (m) |\n"
            << "|---|---|---|---|---|\n"
            << table;
}

}  // namespace
