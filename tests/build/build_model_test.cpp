// Semantic checks of build_model: the tree, the loops, the reference, limits and bodies.
//
// Rejections are checked for message text and place ("FILE:LINE:COL: error: ..."; LINE:COL
// computed from the offending token's position in the test's own text). Positive tests compare a
// differently numbered description of the four-bar with robots/fourbar.yaml (same mechanism, so
// the same poses and passive values), and loop detection with hand-derived loop paths.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

const std::string kFourBar = R"(loopdyn: 1
name: test four-bar
constants: {AB: 2, AD: 4.5, BC: 3, DC: 4}
)" + kFourBarFrames + R"(bodies:
  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {}}
  - {frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08], inertia_com: {}}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi: [-3.14159, 3.14159]}
)";

TEST(BuildModel, BaseTextBuilds) {
  const Model m = load_model_from_string(kFourBar, "ok.yaml");
  EXPECT_EQ(m.n_active, 1);
  EXPECT_EQ(m.n_passive, 3);
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_TRUE(m.warnings.empty());
}

// ---------------------------------------------------------------------------------------------
// The tree

TEST(BuildModel, PredNamingNoEarlierFrame) {
  const std::string t = with(kFourBar, "{id: 4, pred: 2,", "{id: 4, pred: 7,");
  expect_error(t, place(t, "7"), {"frame 4 'pred: 7' names no earlier frame", "0..3"});
  const std::string self = with(kFourBar, "{id: 4, pred: 2,", "{id: 4, pred: 4,");
  expect_error(self, place(self, "4", "pred: 4"), {"frame 4 'pred: 4' names no earlier frame"});
  const std::string neg = with(kFourBar, "{id: 4, pred: 2,", "{id: 4, pred: -1,");
  expect_error(neg, place(neg, "-1"), {"frame 4 'pred: -1' names no earlier frame"});
}

TEST(BuildModel, FixedFrameWithCoordinateOrActive) {
  const std::string v = with(kFourBar, "joint: fixed, a: DC", "joint: fixed, var: c5, a: DC");
  expect_error(v, place(v, "c5"), {"frame 5 is fixed and has no coordinate; remove 'var: c5'"});
  const std::string a = with(kFourBar, "joint: fixed, a: DC", "joint: fixed, active: true, a: DC");
  expect_error(a, place(a, "true", "joint: fixed"), {"frame 5 is fixed and cannot be active"});
}

TEST(BuildModel, MovingJointNeedsUniqueVar) {
  const std::string n = with(kFourBar, "active: false, var: eta, a: AD", "active: false, a: AD");
  expect_error(n, place(n, "{id: 3"), {"frame 3 is a revolute joint and needs 'var: NAME'"});
  const std::string d = with(kFourBar, "var: eta, a: AD", "var: rho, a: AD");
  expect_error(d, place(d, "rho", "{id: 3"), {"coordinate 'rho' of frame 3 is already the coordinate of frame 2"});
}

TEST(BuildModel, NoActiveCoordinate) {
  const std::string t = with(kFourBar, "active: true, var: phi", "var: phi");
  expect_error(t, place(t, "{id: 1"), {"no frame is 'active: true'"});
}

// ---------------------------------------------------------------------------------------------
// Loops

TEST(BuildModel, ClosesNamingNoFrame) {
  const std::string t = with(kFourBar, "closes: 4}", "closes: 9}");
  expect_error(t, place(t, "9}"), {"frame 5 'closes: 9' names no other frame (frames are 0..5)"});
  const std::string self = with(kFourBar, "closes: 4}", "closes: 5}");
  expect_error(self, place(self, "5}", "closes"),
               {"frame 5 'closes: 5' names no other frame", "a frame cannot close onto itself"});
}

TEST(BuildModel, ClosesNegativeIsRejected) {
  // on a robot without passive coordinates no later check would catch it
  const std::string t = R"(loopdyn: 1
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1, a: 1}
  - {id: 2, pred: 1, joint: fixed, a: 1, closes: -1}
)";
  expect_error(t, place(t, "-1"), {"frame 2 'closes: -1' names no frame"});
}

TEST(BuildModel, ClosesOnAMovingJoint) {
  const std::string t = with(kFourBar, "var: xi, a: BC}", "var: xi, a: BC, closes: 3}");
  expect_error(t, place(t, "3}", "var: xi"), {"frame 4 closes a loop and must be 'joint: fixed'"});
}

TEST(BuildModel, ClosesWithoutAJointBetween) {
  const std::string t = with(kFourBar, "closes: 4}\n", "closes: 4}\n  - {id: 6, pred: 5, joint: fixed, closes: 5}\n");
  expect_error(t, place(t, "{id: 6"), {"frame 6 'closes: 5': no joint moves between the two frames"});
}

TEST(BuildModel, LoopThatCanNeverClose) {
  const std::string t = with(kFourBar, "joint: fixed, a: DC", "joint: fixed, b: 0.1, a: DC");
  expect_error(t, place(t, "{id: 5"), {"loop 1 (frame 5 closes frame 4) can never close", "0.1 m apart"});
  const std::string tilt = with(kFourBar, "joint: fixed, a: DC", "joint: fixed, alpha: 0.2, a: DC");
  expect_error(tilt, place(tilt, "{id: 5"), {"loop 1 (frame 5 closes frame 4) can never close", "tilted by 0.2"});
}

TEST(BuildModel, LoopThatCanNeverCloseFromFile) {
  const std::string path = source_path("tests/data/bad/loop_never_closes.yaml");
  const std::string msg = file_error(path);
  EXPECT_EQ(msg.substr(0, path.size() + 14), path + ":12:5: error: ") << msg;
  EXPECT_NE(msg.find("can never close"), std::string::npos) << msg;
}

TEST(BuildModel, PassiveCoordinateInNoLoop) {
  const std::string t =
      with(kFourBar, "closes: 4}\n", "closes: 4}\n  - {id: 6, pred: 1, joint: revolute, var: zeta, a: 1}\n");
  expect_error(t, place(t, "{id: 6"), {"passive coordinate 'zeta' (frame 6) lies in no closed loop"});
}

TEST(BuildModel, MobilityCheck) {
  // a five-bar with one active joint has two degrees of freedom
  const std::string t = R"(loopdyn: 1
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: q1}
  - {id: 2, pred: 1, joint: revolute, var: q2, a: 1}
  - {id: 3, pred: 0, joint: revolute, var: q3, a: 2}
  - {id: 4, pred: 3, joint: revolute, var: q4, a: 1}
  - {id: 5, pred: 2, joint: revolute, var: q5, a: 1}
  - {id: 6, pred: 4, joint: fixed, a: 1, closes: 5}
reference: {q: [1.5707963267948966], passive: {q2: -1.5707963267948966, q3: 1.5707963267948966, q4: 1.5707963267948966, q5: 3.141592653589793}}
)";
  expect_error(t, place(t, "{q: [1.57"),
               {"mobility check failed", "determine only 3 of the 4 passive coordinates", "rank J2 = 3"});
}

// ---------------------------------------------------------------------------------------------
// Reference

TEST(BuildModel, MissingReferenceWithLoops) {
  const std::string t = with(kFourBar,
                             "reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: "
                             "1.5395412383}}\n",
                             "");
  // no single position: "FILE: error: ..." (docs/format.md)
  expect_error(t, "", {"missing 'reference:", "a robot with closed loops needs one consistent configuration"});
}

TEST(BuildModel, MissingPassiveInReference) {
  const std::string t = with(kFourBar, ", xi: 1.5395412383}", "}");
  expect_error(t, place(t, "{q: [1.57"), {"reference.passive misses xi: give every passive coordinate"});
}

TEST(BuildModel, ReferencePassiveNamingActiveOrUnknown) {
  const std::string a = with(kFourBar, "passive: {rho:", "passive: {phi: 1, rho:");
  expect_error(a, place(a, "phi: 1"), {"reference.passive: 'phi' is an active coordinate; give it in reference.q"});
  const std::string u = with(kFourBar, "passive: {rho:", "passive: {foo: 1, rho:");
  expect_error(u, place(u, "foo"), {"reference.passive: 'foo' is no coordinate of this robot"});
}

TEST(BuildModel, ReferenceNotConsistent) {
  // eta 0.5 rad off: Newton converges elsewhere or not at all; either way "not consistent"
  const std::string t = with(kFourBar, "eta: 2.0686823675", "eta: 2.5686823675");
  expect_error(t, place(t, "{q: [1.57"), {"the reference is not consistent"});
  // 0.02 off: the loops close with the right values, which differ by more than 0.01
  const std::string s = with(kFourBar, "xi: 1.5395412383", "xi: 1.5595412383");
  expect_error(
      s, place(s, "{q: [1.57"),
      {"the reference is not consistent: the loops close with xi = 1.53954 (given 1.55954), more than 0.01 "
       "from the given value (",
       "all passive values at once, to paste over the reference: reference: {q: [1.5707963267948966], passive: "
       "{rho: 2.09993745604, "
       "eta: 2.06868236754, xi: 1.5395412383}}"});
}

TEST(BuildModel, ReferenceWithinToleranceIsRefined) {
  const std::string t = with(kFourBar, "xi: 1.5395412383", "xi: 1.5445412383");  // 0.005 off
  const Model m = load_model_from_string(t, "ok.yaml");
  EXPECT_NEAR(m.q_ref[3], 1.5395412383, 1e-9);
  EXPECT_NEAR(m.q_ref_given[3], 1.5445412383, 0);
  EXPECT_LT(max_abs(constraint_residual(m, m.q_ref)), 1e-12);
}

TEST(BuildModel, ReferenceQOfWrongLength) {
  const std::string kr = slurp(source_path("robots/kr700pa.yaml"));
  ASSERT_FALSE(kr.empty());
  const std::string t = with(kr, "q: [0, pi/2, pi/2, 0]", "q: [0, pi/2, pi/2]");
  expect_error(t, place(t, "[0, pi/2, pi/2]"), {"reference.q: expected 4 values (q1, q2, q3, q4), got 3"});
}

// ---------------------------------------------------------------------------------------------
// Limits and bodies

TEST(BuildModel, LimitsNamingPassiveOrUnknownCoordinate) {
  const std::string p = with(kFourBar, "limits: {phi: [-3.14159, 3.14159]}", "limits: {rho: [0, 1]}");
  expect_error(p, place(p, "rho", "limits"), {"limits: 'rho' is no active coordinate", "it is passive"});
  const std::string u = with(kFourBar, "limits: {phi: [-3.14159, 3.14159]}", "limits: {phi: [-3, 3], foo: [0, 1]}");
  expect_error(u, place(u, "foo"), {"limits: 'foo' is no active coordinate"});
  EXPECT_EQ(load_error(u).find("it is passive"), std::string::npos);
}

TEST(BuildModel, ReferenceOutsideLimitsIsAWarning) {
  const std::string t = with(kFourBar, "limits: {phi: [-3.14159, 3.14159]}", "limits: {phi: [0, 1]}");
  const Model m = load_model_from_string(t, "warn.yaml");
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_NE(m.warnings[0].find("reference phi = 1.5708 lies outside its limits [0, 1]"), std::string::npos)
      << m.warnings[0];
}

TEST(BuildModel, TwoBodiesOnOneFrame) {
  const std::string t = with(kFourBar, "{frame: 2, name: coupler,", "{frame: 1, name: coupler,");
  expect_error(t, place(t, "{frame: 1, name: coupler"), {"frame 1 already carries body 'crank'", "one body per frame"});
}

TEST(BuildModel, BodyOnNonexistentFrame) {
  const std::string t = with(kFourBar, "{frame: 2, name: coupler,", "{frame: 9, name: coupler,");
  expect_error(t, place(t, "9, name"),
               {"body 'coupler' sits on frame 9, which does not exist (moving frames are 1..5)"});
  const std::string z = with(kFourBar, "{frame: 2, name: coupler,", "{frame: 0, name: coupler,");
  expect_error(z, place(z, "0, name"), {"body 'coupler' sits on frame 0"});
}

// ---------------------------------------------------------------------------------------------
// Positive: numbering and loop detection

/// The same four-bar with the virtual frame numbered third, before the tree frames it closes on,
/// and `closes` naming a later frame. Coordinates keep their names (q order: phi, rho, eta, xi).
const std::string kFourBarVirtualFirst = R"(loopdyn: 1
name: four-bar, virtual frame numbered early
gravity: [0, -9.81, 0]
constants: {AB: 2, AD: 4.5, BC: 3, DC: 4}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 3, pred: 2, joint: fixed, a: DC, closes: 5}
  - {id: 4, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 5, pred: 4, joint: revolute, active: false, var: xi, a: BC}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi: [-3.14159, 3.14159]}
)";

TEST(BuildModel, VirtualFrameNumberedEarlyGivesTheSameMechanism) {
  const Model ref = load_model(source_path("robots/fourbar.yaml"));
  const Model m = load_model_from_string(kFourBarVirtualFirst, "early.yaml");
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].closing, 3);
  EXPECT_EQ(m.loops[0].target, 5);
  EXPECT_EQ(m.loops[0].ancestor, 0);
  EXPECT_EQ(m.loops[0].path_a, (std::vector<int>{2, 3}));
  EXPECT_EQ(m.loops[0].path_b, (std::vector<int>{1, 4, 5}));
  EXPECT_EQ(m.loops[0].cls, LoopClass::FourBar);
  EXPECT_EQ(m.loops[0].grashof, GrashofClass::Grashof);
  ASSERT_TRUE(m.has_explicit);
  // passive coordinates in frame order: eta (frame 2), rho (4), xi (5); map by name
  ASSERT_EQ(m.n(), ref.n());
  std::vector<int> map(static_cast<size_t>(ref.n()));
  for (int i = 0; i < ref.n(); ++i) {
    map[i] = m.coord_index(ref.coord_name[i]);
    ASSERT_GE(map[i], 0) << ref.coord_name[i];
  }
  // frame correspondence: ref frame -> m frame
  const int fmap[6] = {0, 1, 4, 2, 5, 3};
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  for (int k = 0; k < 200; ++k) {
    const double phi = k == 0 ? ref.q_ref[0] : u(rng);
    const ExplicitSolution a = explicit_solution(ref, std::vector<double>{phi}, ExplicitMode::TE);
    const ExplicitSolution b = explicit_solution(m, std::vector<double>{phi}, ExplicitMode::TE);
    const std::vector<double> bic = newton_passive(m, std::vector<double>{phi}, b.q);
    for (int i = 0; i < ref.n(); ++i) {
      ASSERT_NEAR(std::remainder(a.q[i] - b.q[map[i]], 2 * M_PI), 0, 1e-12) << ref.coord_name[i] << " at " << phi;
      ASSERT_NEAR(std::remainder(a.q[i] - bic[map[i]], 2 * M_PI), 0, 1e-12) << ref.coord_name[i] << " at " << phi;
    }
    const auto Ta = forward_kinematics(ref, a.q);
    const auto Tb = forward_kinematics(m, b.q);
    for (int j = 1; j <= 5; ++j)
      for (int r = 0; r < 3; ++r) {
        ASSERT_NEAR(Ta[j].p[r], Tb[fmap[j]].p[r], 1e-12) << "frame " << j;
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(Ta[j].R(r, c), Tb[fmap[j]].R(r, c), 1e-12) << "frame " << j;
      }
  }
  // and the implicit form agrees at the reference (same mechanism, same Jacobian up to row
  // orientation: compare B, which is independent of how h is written)
  const ImplicitRates ra = implicit_rates(ref, ref.q_ref);
  const ImplicitRates rb = implicit_rates(m, m.q_ref);
  for (int i = 0; i < ref.n_passive; ++i)
    EXPECT_NEAR(ra.B(i, 0), rb.B(map[ref.n_active + i] - m.n_active, 0), 1e-12) << ref.coord_name[ref.n_active + i];
}

}  // namespace
