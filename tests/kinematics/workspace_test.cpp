// Where the loops close within the limits (workspace.hpp): the poses of the limits box, and the
// box warning against an independent closure test (the five-bar closes where its crank tips are at
// most the two links' lengths apart).

#include "loopdyn/kinematics/workspace.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// A five-bar: two cranks of length 1 on the ground 1 apart (active th1, th2), links of 1.3 to the
/// joint C. It closes where the crank tips B and D are at most 2.6 apart. Each crank swept over its
/// limits with the other at the reference closes everywhere; the corner th1 = 2.7, th2 = 0.4 does not.
const std::string kFiveBar = R"(loopdyn: 1
name: five-bar
gravity: [0, -9.81, 0]
constants: {AB: 1, AE: 1, ED: 1, BC: 1.3, DC: 1.3}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: th1}
  - {id: 2, pred: 1, joint: revolute, active: false, var: r1, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: true, var: th2, a: AE}
  - {id: 4, pred: 3, joint: revolute, active: false, var: r2, a: ED}
  - {id: 5, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 6, pred: 4, joint: fixed, a: DC, closes: 5}
bodies:
  - {frame: 1, name: left crank, mass: 2, com: [0.5, 0, 0]}
  - {frame: 2, name: left link, mass: 1, com: [0.65, 0, 0]}
  - {frame: 3, name: right crank, mass: 2, com: [0.5, 0, 0]}
  - {frame: 4, name: right link, mass: 1, com: [0.65, 0, 0]}
reference: {q: [1.9, 1.2], passive: {r1: -1.043077741423, r2: 1.067750293985, xi: 1.410828035409}}
limits: {th1: [1.1, 2.7], th2: [0.4, 2.0]}
)";

/// The independent test: the distance of the crank tips.
bool five_bar_closes(double th1, double th2) {
  return std::hypot(1 + std::cos(th2) - std::cos(th1), std::sin(th2) - std::sin(th1)) <= 2.6;
}

TEST(LimitsBox, PosesAreTheCornersEdgesAndAGrid) {
  const Model m = load_model_from_string(kFiveBar, "fivebar.yaml");
  const std::vector<LimitsBoxPose> poses = limits_box_poses(m);
  ASSERT_EQ(poses.size(), 32u * 32u);  // 1024^(1/2) levels per coordinate
  std::set<std::pair<double, double>> seen;
  int corners = 0, edges = 0;
  for (const LimitsBoxPose& p : poses) {
    ASSERT_EQ(p.q1.size(), 2u);
    EXPECT_GE(p.q1[0], 1.1);
    EXPECT_LE(p.q1[0], 2.7);
    EXPECT_GE(p.q1[1], 0.4);
    EXPECT_LE(p.q1[1], 2.0);
    seen.insert({p.q1[0], p.q1[1]});
    corners += p.where.find("a corner of the limits box") != std::string::npos;
    edges += p.where.find("on an edge of the limits box") != std::string::npos;
  }
  EXPECT_EQ(seen.size(), poses.size());
  EXPECT_EQ(corners, 4);
  EXPECT_EQ(edges, 4 * 30);
  for (double a : {1.1, 2.7})
    for (double b : {0.4, 2.0}) EXPECT_EQ(seen.count({a, b}), 1u) << a << " " << b;
  EXPECT_EQ(poses.back().where, "th1 = 2.7 (upper limit), th2 = 2 (upper limit): a corner of the limits box");
  // one coordinate with limits: a fine sweep; others at the reference
  const Model one = load_model(source_path("robots/lifting_fourbar.yaml"));
  const std::vector<LimitsBoxPose> sweep = limits_box_poses(one);
  EXPECT_EQ(sweep.size(), 1024u);
  EXPECT_EQ(sweep.front().where, "phi = -3.14159 (lower limit)");
  EXPECT_NE(sweep[3].where.find("(between its limits)"), std::string::npos) << sweep[3].where;
  // many coordinates: at most max_poses
  const Model kr = load_model(source_path("robots/kr700pa.yaml"));
  EXPECT_EQ(limits_box_poses(kr).size(), 625u);     // 5^4
  EXPECT_EQ(limits_box_poses(kr, 16).size(), 16u);  // the corners
}

TEST(LimitsBox, TheWarningNamesTheFirstPoseThatDoesNotCloseAndCountsThem) {
  const Model m = load_model_from_string(kFiveBar, "fivebar.yaml");
  EXPECT_TRUE(workspace_warnings(m).empty());  // the sweeps with the other coordinate at the reference close
  int expected = 0;
  std::string first;
  for (const LimitsBoxPose& p : limits_box_poses(m))
    if (!five_bar_closes(p.q1[0], p.q1[1]) && expected++ == 0) first = p.where;
  ASSERT_GT(expected, 0);
  const std::vector<std::string> w = box_workspace_warnings(m);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find(fmt::format("the limits box reaches outside the workspace of loop 1 (frame 6 closes frame 5): it "
                                  "does not close at {} of 1024 sampled poses",
                                  expected)),
            std::string::npos)
      << w[0];
  EXPECT_NE(w[0].find("the first " + first), std::string::npos) << w[0];
  // within the closable region: no warning; shipped robots: none
  EXPECT_TRUE(box_workspace_warnings(load_model_from_string(with(kFiveBar, "th1: [1.1, 2.7], th2: [0.4, 2.0]",
                                                                 "th1: [1.5, 2.3], th2: [0.8, 1.6]")))
                  .empty());
  for (const char* robot : {"robots/kr700pa.yaml", "robots/mpl800.yaml", "robots/kr700pa_balanced.yaml"})
    EXPECT_TRUE(box_workspace_warnings(load_model(source_path(robot))).empty()) << robot;
}

// The five-bar's folded pose: the crank tips B and D coincide at th1 = pi/3, th2 = 2 pi/3, where C
// may turn about them (J2 singular) although every loop closes around it. Limits around that
// pose: the box sampling finds it, refined to the pose within 1e-6; limits clear of it and the
// shipped robots: no warning. Also the parallelogram's change point on a one-coordinate sweep.
TEST(SingularPoses, InsideTheLimitsAreFoundAndNamed) {
  const double pi = 3.14159265358979323846;
  const Model m =
      load_model_from_string(with(kFiveBar, "th1: [1.1, 2.7], th2: [0.4, 2.0]", "th1: [0.9, 1.3], th2: [1.9, 2.3]"));
  const std::vector<std::string> w = singular_pose_warnings(m);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("the limits include a singular pose of loop 1 (frame 6 closes frame 5)"), std::string::npos)
      << w[0];
  const size_t a = w[0].find("th1 = "), b = w[0].find("th2 = ");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_NEAR(std::stod(w[0].substr(a + 6)), pi / 3, 1e-5) << w[0];  // 6 digits printed
  EXPECT_NEAR(std::stod(w[0].substr(b + 6)), 2 * pi / 3, 1e-5) << w[0];
  EXPECT_TRUE(singular_pose_warnings(load_model_from_string(with(kFiveBar, "th1: [1.1, 2.7], th2: [0.4, 2.0]",
                                                                 "th1: [1.5, 2.3], th2: [0.8, 1.6]")))
                  .empty());
  for (const std::string& robot : robot_files())
    EXPECT_TRUE(singular_pose_warnings(load_model(source_path(robot))).empty()) << robot;
  const std::string par = slurp(source_path("robots/parallelogram.yaml"));
  const std::vector<std::string> p =
      singular_pose_warnings(load_model_from_string(with(par, "phi: [0.1745, 2.9671]", "phi: [-0.3, 2.9671]")));
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("at phi = 0 "), std::string::npos) << p[0];
}

}  // namespace
}  // namespace loopdyn::test
