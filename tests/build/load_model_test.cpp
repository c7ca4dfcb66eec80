// Reading description files: what the parser accepts, and how it rejects broken input.
//
// Every rejection is checked for its message text AND its place: "FILE:LINE:COL: error: ...",
// with LINE:COL computed here from the position of the offending token in the test's own text
// (so the expected place is independent of the parser). Positive tests compare parsed values
// with independent computations (Steiner's theorem, closed-form constants).

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/description/parse.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

/// The four-bar of robots/fourbar.yaml, written out here (bodies simplified to point masses).
const std::string kFourBar = R"(loopdyn: 1
name: test four-bar
gravity: [0, -9.81, 0]
constants:
  AB: 2
  AD: 4.5
  BC: 3
  DC: 4
)" + kFourBarFrames + R"(bodies:
  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {}}
  - {frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08], inertia_com: {}}
  - {frame: 3, name: rocker, mass: 70, com: [2.1, 0.04, -0.06], inertia_com: {}}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi: [-3.14159, 3.14159]}
)";

/// The crank's inertial data in kFourBar.
const std::string kCrank = "mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {}";

TEST(LoadModel, BaseTextLoads) {
  const Model m = load_model_from_string(kFourBar, "ok.yaml");
  EXPECT_EQ(m.name, "test four-bar");
  EXPECT_EQ(m.file, "ok.yaml");
  EXPECT_EQ(m.n_active, 1);
  EXPECT_EQ(m.n_passive, 3);
  EXPECT_EQ(m.gravity.y, -9.81);
  EXPECT_TRUE(m.warnings.empty());
}

// ---------------------------------------------------------------------------------------------
// Malformed YAML and the file name in messages

TEST(LoadModel, MalformedYamlNamesFileLineAndColumn) {
  // an illegal second ':' in a plain scalar: reported at that ':' (line 2, column 8)
  const std::string colon = "loopdyn: 1\nname: a: b\n";
  expect_error(colon, place(colon, ": b"), {"malformed YAML", "illegal map value"});
  // a tab as indentation
  const std::string tab = "loopdyn: 1\nframes:\n\t- {id: 1}\n";
  expect_error(tab, "3:2", {"malformed YAML"});
}

TEST(LoadModel, MalformedYamlFileUsesThePath) {
  const std::string path = source_path("tests/data/bad/malformed.yaml");
  const std::string msg = file_error(path);
  // yaml-cpp notices the unclosed '[' of gravity (line 4) where the flow sequence would have to
  // continue: at the ':' of the next key (line 5, column 7)
  EXPECT_EQ(msg.substr(0, path.size() + 12), path + ":5:7: error:") << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(LoadModel, MissingFileIsAnInputError) {
  const std::string path = source_path("tests/data/bad/does_not_exist.yaml");
  EXPECT_EQ(file_error(path), path + ": error: cannot open the file: no such file or not readable");
}

TEST(LoadModel, NotAMappingOrEmpty) {
  for (const std::string t : {"", "- a\n- b\n", "just a scalar\n"}) {
    const std::string msg = load_error(t);
    EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
    EXPECT_NE(msg.find("a description file is a YAML mapping starting with 'loopdyn: 1'"), std::string::npos) << msg;
  }
}

TEST(LoadModel, UnsupportedOrMissingVersion) {
  const std::string v2 = with(kFourBar, "loopdyn: 1", "loopdyn: 2");
  expect_error(v2, place(v2, "2"), {"format version '2' is not supported", "loopdyn: 1"});
  const std::string none = with(kFourBar, "loopdyn: 1\n", "");
  expect_error(none, "1:1", {"missing 'loopdyn: 1'"});
}

// ---------------------------------------------------------------------------------------------
// Unknown keys: the message lists the allowed ones

TEST(LoadModel, UnknownTopLevelKey) {
  const std::string t = with(kFourBar, "gravity:", "gravitation:");
  expect_error(t, place(t, "gravitation"),
               {"unknown key 'gravitation' in the top level",
                "allowed keys: loopdyn, name, gravity, constants, frames, bodies, reference, limits"});
}

TEST(LoadModel, CoordinateNamedLikeAConstantOrPi) {
  const std::string c = with(kFourBar, "var: phi}", "var: AB}");
  expect_error(c, place(c, "AB}"), {"frame 1.var 'AB' is also the name of a constant"});
  const std::string p = with(kFourBar, "var: phi}", "var: pi}");
  expect_error(p, place(p, "pi}"), {"frame 1.var 'pi' is the constant pi"});
}

TEST(LoadModel, UnknownFrameKey) {
  const std::string t = with(kFourBar, "var: eta, a: AD", "var: eta, alpah: 0, a: AD");
  expect_error(t, place(t, "alpah"),
               {"unknown key 'alpah' in frames[2]",
                "allowed keys: id, pred, joint, active, var, offset, beta, b, alpha, a, theta, d, closes"});
}

TEST(LoadModel, UnknownBodyKeyInBlockStyleFile) {
  const std::string path = source_path("tests/data/bad/unknown_body_key.yaml");
  const std::string msg = file_error(path);
  EXPECT_EQ(msg.substr(0, path.size() + 14), path + ":14:5: error: ") << msg;
  EXPECT_NE(msg.find("unknown key 'masss' in bodies[0]; allowed keys: frame, name, mass, com, inertia_com, "
                     "inertia_origin, standard"),
            std::string::npos)
      << msg;
}

TEST(LoadModel, UnknownKeysInNestedMappings) {
  const std::string r = with(kFourBar, "reference: {q:", "reference: {qq: [0], q:");
  expect_error(r, place(r, "qq"), {"unknown key 'qq' in reference", "allowed keys: q, passive"});
  const std::string t = with(kFourBar, "com: [1.0, 0.02, 0.05], inertia_com: {}}",
                             "com: [1.0, 0.02, 0.05], inertia_com: {xx: 1, ixy: 2}}");
  expect_error(t, place(t, "ixy"),
               {"unknown key 'ixy' in bodies[0].inertia_com", "allowed keys: xx, yy, zz, xy, xz, yz"});
}

// ---------------------------------------------------------------------------------------------
// Wrong types

TEST(LoadModel, FramesNotAList) {
  const std::string t = "loopdyn: 1\nframes: {id: 1, pred: 0}\n";
  expect_error(t, place(t, "{id"), {"frames must be a list, got a mapping"});
  const std::string e = "loopdyn: 1\nframes: []\n";
  expect_error(e, place(e, "[]"), {"'frames' is empty"});
  const std::string s = "loopdyn: 1\nframes: 3\n";
  expect_error(s, place(s, "3"), {"frames must be a list, got a scalar"});
}

TEST(LoadModel, IdNotAnInteger) {
  const std::string t = with(kFourBar, "{id: 2,", "{id: two,");
  expect_error(t, place(t, "two"), {"frames[1].id must be an integer, got 'two'"});
  const std::string f = with(kFourBar, "{id: 2,", "{id: 2.5,");
  expect_error(f, place(f, "2.5"), {"frames[1].id must be an integer, got '2.5'"});
}

TEST(LoadModel, WrongScalarTypes) {
  const std::string j = with(kFourBar, "joint: fixed", "joint: welded");
  expect_error(j, place(j, "welded"), {"frame 5.joint is 'welded'; allowed: revolute, prismatic, fixed"});
  const std::string a = with(kFourBar, "active: true", "active: maybe");
  expect_error(a, place(a, "maybe"), {"frame 1.active must be true or false, got 'maybe'"});
  const std::string p = with(kFourBar, "{id: 4, pred: 2,", "{id: 4, pred: [2],");
  expect_error(p, place(p, "[2]"), {"frame 4.pred must be a single value, got a list"});
  const std::string v = with(kFourBar, "var: xi", "var: 2xi");
  expect_error(v, place(v, "2xi"), {"frame 4.var '2xi' is not a valid coordinate name"});
  const std::string g = with(kFourBar, "gravity: [0, -9.81, 0]", "gravity: {x: 0}");
  expect_error(g, place(g, "{x"), {"gravity must be a list, got a mapping"});
}

TEST(LoadModel, IdsMustBeOneToNInOrder) {
  const std::string t = with(kFourBar, "{id: 3, pred: 0", "{id: 4, pred: 0");
  // the second "id: 4" is the offending one (entry 3)
  expect_error(t, place(t, "4", "{id: 4, pred: 0"),
               {"frame ids must be 1, 2, ... in list order: entry 3 has id 4, expected 3"});
  const std::string z = with(kFourBar, "{id: 1, pred: 0", "{id: 0, pred: 0");
  expect_error(z, place(z, "0", "{id: 0"), {"entry 1 has id 0, expected 1"});
}

TEST(LoadModel, MissingRequiredFrameKeys) {
  const std::string t = with(kFourBar, "{id: 3, pred: 0, joint: revolute,", "{id: 3, joint: revolute,");
  expect_error(t, place(t, "{id: 3"), {"frame 3 needs 'pred'"});
  const std::string j = with(kFourBar, "{id: 3, pred: 0, joint: revolute,", "{id: 3, pred: 0,");
  expect_error(j, place(j, "{id: 3"), {"frame 3 needs 'joint: revolute | prismatic | fixed'"});
}

// ---------------------------------------------------------------------------------------------
// Constants and expressions

TEST(LoadModel, UnresolvedConstantIsNamed) {
  const std::string t = with(kFourBar, "a: BC}", "a: BCC}");
  expect_error(t, place(t, "BCC"),
               {"frame 4.a", "'BCC' names no constant defined before this point", "defined: AB, AD, BC, DC"});
  // a constant may only use constants defined above it
  const std::string later = with(kFourBar, "  AB: 2\n", "  AB: 2*DC\n");
  expect_error(later, place(later, "2*DC"), {"constant AB", "'DC' names no constant defined before this point"});
}

TEST(LoadModel, ConstantDefinedTwice) {
  const std::string t = with(kFourBar, "  DC: 4\n", "  DC: 4\n  AB: 3\n");
  expect_error(t, place(t, "AB: 3"), {"constant 'AB' is defined twice"});
}

TEST(LoadModel, ConstantNameNotAllowed) {
  const std::string t = with(kFourBar, "  DC: 4\n", "  DC: 4\n  pi: 3\n");
  expect_error(t, place(t, "pi: 3"), {"constant name 'pi' is not allowed"});
}

TEST(LoadModel, SyntaxErrorInExpressionIsAOneLineMessage) {
  // GiNaC's parser message must not leak multi-line internals into the user's error
  const std::string t = with(kFourBar, "a: BC}", "a: BC*}");
  const std::string msg = load_error(t);
  EXPECT_EQ(msg.rfind("bad.yaml:" + place(t, "BC*") + ": error: frame 4.a: cannot read 'BC*'", 0), 0u) << msg;
  EXPECT_EQ(msg.find("parser.cpp"), std::string::npos)
      << "BUG (src/io/load_model.cpp, Reader::expression, catch of std::invalid_argument): the message carries "
         "GiNaC's internal trace and a misleading 'line 0, column 0':\n"
      << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(LoadModel, NonRealExpressionNamesTheProblem) {
  // docs/format.md: `sqrt(-1)` -> "... does not evaluate to a real number (got I)"; the user
  // wrote no GiNaC constant, so a message about "using a GiNaC constant" misleads
  for (const std::string bad : {"sqrt(-1)", "log(-2)"}) {
    const std::string c = with(kFourBar, "a: BC}", "a: " + bad + "}");
    expect_error(c, place(c, bad), {"frame 4.a", "'" + bad + "'", "does not evaluate to a real number"});
  }
}

TEST(LoadModel, NonFiniteOrUnreadableExpression) {
  const std::string o = with(kFourBar, "a: BC}", "a: 1e999}");
  expect_error(o, place(o, "1e999"), {"frame 4.a", "not a finite number"});
  const std::string z = with(kFourBar, "a: BC}", "a: 1/0}");
  expect_error(z, place(z, "1/0"), {"frame 4.a", "'1/0'"});
  const std::string p = with(kFourBar, "a: BC}", "a: BC**2}");
  expect_error(p, place(p, "BC**2"), {"frame 4.a", "write powers with ^"});
  // GiNaC constants are not part of the format
  const std::string e = with(kFourBar, "a: BC}", "a: Euler}");
  expect_error(e, place(e, "Euler"), {"frame 4.a", "Euler"});
}

TEST(LoadModel, ConstantsAsExpressionsEvaluate) {
  const std::string t = with(kFourBar, "  DC: 4\n",
                             "  DC: 4\n  T1A: 0.42\n  DT2: 0.22\n  T1T2: 0.48\n"
                             "  DA: sqrt((T1A + DT2)^2 + T1T2^2)\n  phi1: atan2(T1T2, T1A + DT2)\n"
                             "  half: pi/2 - phi1\n  mix: 2*sin(phi1)^2 + cos(2*phi1)\n");
  const Model m = load_model_from_string(t, "expr.yaml");
  auto value = [&](const std::string& n) {
    for (const Constant& c : m.constants)
      if (c.name == n) return c.value;
    ADD_FAILURE() << "no constant " << n;
    return std::nan("");
  };
  EXPECT_NEAR(value("DA"), 0.8, 1e-15);  // sqrt(0.64^2 + 0.48^2) = 0.8
  EXPECT_NEAR(value("phi1"), std::atan2(0.48, 0.64), 1e-15);
  EXPECT_NEAR(value("phi1"), std::asin(0.6), 1e-15);  // 3-4-5 triangle
  EXPECT_NEAR(value("half"), M_PI / 2 - std::asin(0.6), 1e-15);
  EXPECT_NEAR(value("mix"), 1.0, 1e-15);  // 2 sin^2 + cos 2x = 1
  EXPECT_EQ(value("AB"), 2.0);
  // frame parameters keep the expression and its value
  const Frame& f2 = m.frames[2];
  EXPECT_EQ(f2.a.value, 2.0);
  EXPECT_NEAR(f2.offset.value, M_PI, 1e-15);
}

TEST(LoadModel, UnusedConstantsAreAllowedAndMarked) {
  const std::string t = with(kFourBar, "  DC: 4\n", "  DC: 4\n  k: 3\n  unused: 7\n  also_unused: unused + 1\n");
  const std::string t2 = with(t, "a: BC}", "a: BC*k/3}");
  const Model m = load_model_from_string(t2, "unused.yaml");
  std::map<std::string, bool> used;
  for (const Constant& c : m.constants) used[c.name] = c.used;
  EXPECT_TRUE(used.at("AB"));
  EXPECT_TRUE(used.at("BC"));
  EXPECT_TRUE(used.at("k"));
  EXPECT_FALSE(used.at("unused"));
  EXPECT_FALSE(used.at("also_unused"));
  EXPECT_EQ(m.frames[4].a.value, 3.0);
  // a constant used only through another used constant counts as used
  const std::string chain = with(kFourBar, "  DC: 4\n", "  DC: 4\n  base: 1.5\n  twice: 2*base\n");
  const Model c = load_model_from_string(with(chain, "a: AD}", "a: twice*AD/3}"), "chain.yaml");
  for (const Constant& k : c.constants)
    if (k.name == "base" || k.name == "twice") {
      EXPECT_TRUE(k.used) << k.name;
    }
  EXPECT_DOUBLE_EQ(c.frames[3].a.value, 4.5);
}

// ---------------------------------------------------------------------------------------------
// NaN and Inf

TEST(LoadModel, NanAndInfRejectedInGravityMassReference) {
  const std::string g = with(kFourBar, "gravity: [0, -9.81, 0]", "gravity: [0, .nan, 0]");
  expect_error(g, place(g, ".nan"), {"gravity[1] is '.nan'", "NaN"});
  const std::string gi = with(kFourBar, "gravity: [0, -9.81, 0]", "gravity: [0, -9.81, -.inf]");
  expect_error(gi, place(gi, "-.inf"), {"gravity[2]", "NaN and Inf are not allowed"});
  const std::string m = with(kFourBar, "mass: 55", "mass: .inf");
  expect_error(m, place(m, ".inf"), {"bodies[1].mass is '.inf'", "NaN"});
  const std::string mi = with(kFourBar, "mass: 55", "mass: inf");
  expect_error(mi, place(mi, "inf,"), {"bodies[1].mass is 'inf'", "NaN"});
  const std::string r = with(kFourBar, "q: [1.5707963267948966]", "q: [NaN]");
  expect_error(r, place(r, "NaN"), {"reference.q[0] is 'NaN'", "NaN"});
  const std::string rp = with(kFourBar, "eta: 2.0686823675", "eta: .NaN");
  expect_error(rp, place(rp, ".NaN"), {"reference.passive.eta is '.NaN'", "NaN"});
  const std::string c = with(kFourBar, "  AB: 2\n", "  AB: .inf\n");
  expect_error(c, place(c, ".inf"), {"constant AB is '.inf'", "NaN"});
  const std::string l = with(kFourBar, "phi: [-3.14159, 3.14159]", "phi: [-.inf, 3.14159]");
  expect_error(l, place(l, "-.inf"), {"limits.phi[0]", "NaN"});
}

// ---------------------------------------------------------------------------------------------
// Vector lengths

TEST(LoadModel, VectorsOfWrongLength) {
  const std::string g = with(kFourBar, "gravity: [0, -9.81, 0]", "gravity: [0, -9.81]");
  expect_error(g, place(g, "[0, -9.81]"), {"gravity must have 3 values, got 2"});
  const std::string c = with(kFourBar, "com: [1.0, 0.02, 0.05]", "com: [1.0, 0.02, 0.05, 1]");
  expect_error(c, place(c, "[1.0, 0.02, 0.05, 1]"), {"bodies[0].com must have 3 values, got 4"});
  const std::string s = with(kFourBar, kCrank, "standard: [1, 0, 0, 1, 0, 1, 0, 0, 0]");
  expect_error(s, place(s, "[1, 0, 0, 1, 0, 1, 0, 0, 0]"), {"bodies[0].standard must have 10 values, got 9"});
  const std::string l = with(kFourBar, "phi: [-3.14159, 3.14159]", "phi: [-3.14159]");
  expect_error(l, place(l, "[-3.14159]"), {"limits.phi must have 2 values, got 1"});
  const std::string o = with(kFourBar, "phi: [-3.14159, 3.14159]", "phi: [1, -1]");
  expect_error(o, place(o, "[1, -1]"), {"limits.phi: the lower limit 1 must be below the upper limit -1"});
}

// ---------------------------------------------------------------------------------------------
// Bodies: parameters

TEST(LoadModel, NegativeMassRejected) {
  const std::string t = with(kFourBar, "mass: 70", "mass: -70");
  expect_error(t, place(t, "-70"), {"bodies[2].mass is -70; a mass must not be negative"});
  const std::string s = with(kFourBar, kCrank, "standard: [1, 0, 0, 1, 0, 1, 0, 0, 0, -2]");
  expect_error(s, place(s, "[1, 0, 0, 1, 0, 1, 0, 0, 0, -2]"), {"the mass M (10th value) must not be negative"});
}

// A drive's standard parameters (IA = gear_ratio^2 rotor_inertia, FV, FC) and the identification
// bounds of a body are bounded like its inertial data, naming the value's place (before, a
// viscous friction of 1e300 loaded, and a mass bound of 1e30 kg reached the SDP, which failed).
TEST(LoadModel, DriveValuesAndBoundsBeyondTheLimitsAreRefused) {
  const std::string drives = "drives: [{coord: phi, gear_ratio: 50, rotor_inertia: 0.002, viscous: 3, coulomb: 7}]\n";
  const std::string base = with(kFourBar, "reference:", drives + "reference:");
  ASSERT_NO_THROW(load_model_from_string(base, "ok.yaml"));
  const std::string v = with(base, "viscous: 3", "viscous: 1e300");
  expect_error(v, place(v, "1e300"), {"drives[0].viscous is 1e+300, beyond 1e+30: the joint forces would overflow"});
  const std::string c = with(base, "coulomb: 7", "coulomb: 5e30");
  expect_error(c, place(c, "5e30"), {"drives[0].coulomb is 5e+30, beyond 1e+30"});
  const std::string g = with(base, "gear_ratio: 50", "gear_ratio: 1e20");
  expect_error(
      g, place(g, "0.002"),
      {"drives[0]: gear_ratio^2 rotor_inertia (the reflected inertia IA; with coupling the largest ratio) is 2e+37"});
  const std::string m = with(kFourBar, kCrank, kCrank + ", bounds: {mass: [1e30, 1e31]}");
  expect_error(m, place(m, "[1e30"), {"bodies[0].bounds.mass: the bound 1e+30 kg is beyond 1e+06 kg (1000 t)"});
  const std::string com = with(kFourBar, kCrank, kCrank + ", bounds: {com: {y: [-5, 2e3]}}");
  expect_error(com, place(com, "[-5"), {"bodies[0].bounds.com.y: the bound 2000 m is beyond 1e+03 m (1 km)"});
  EXPECT_NO_THROW(
      load_model_from_string(with(kFourBar, kCrank, kCrank + ", bounds: {mass: [0, 1e6], com: {x: [-1e3, 1e3]}}")));
}

TEST(LoadModel, BodyNeedsMassOrStandardNotBoth) {
  const std::string both = with(kFourBar, "mass: 40,", "standard: [1, 0, 0, 1, 0, 1, 0, 0, 0, 1], mass: 40,");
  expect_error(both, place(both, "{frame: 1"), {"give either 'standard:", "not both"});
  const std::string none = with(kFourBar, "mass: 40, com: [1.0, 0.02, 0.05]", "com: [1.0, 0.02, 0.05]");
  expect_error(none, place(none, "{frame: 1"), {"bodies[0] needs 'mass'"});
  const std::string two = with(kFourBar, kCrank, "mass: 40, inertia_com: {xx: 1}, inertia_origin: {xx: 1}");
  expect_error(two, place(two, "{frame: 1"), {"give 'inertia_com'", "or 'inertia_origin'", "not both"});
  const std::string nf = with(kFourBar, "{frame: 3, name: rocker,", "{name: rocker,");
  expect_error(nf, place(nf, "{name: rocker"), {"bodies[2] needs 'frame: ID'"});
}

/// The 10 standard parameters (XX XY XZ YY YZ ZZ MX MY MZ M) by Steiner's theorem, computed
/// here with Eigen: I_O = I_C + m (|c|^2 E - c c^T), first moments m c.
std::array<double, 10> steiner(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Ic) {
  const Eigen::Matrix3d Io = Ic + m * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  return {Io(0, 0), Io(0, 1), Io(0, 2), Io(1, 1), Io(1, 2), Io(2, 2), m * c(0), m * c(1), m * c(2), m};
}

TEST(LoadModel, InertiaFormsGiveTheSameStandardParameters) {
  const double m = 55;
  const Eigen::Vector3d c(1.45, -0.03, 0.08);
  Eigen::Matrix3d Ic;  // tensor entries; off-diagonals are -integral(x y dm)
  Ic << 0.5, -0.12, 0.06, -0.12, 41.6, 0.02, 0.06, 0.02, 41.8;
  const auto X = steiner(m, c, Ic);
  const std::string body_com = "{frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08], "
                               "inertia_com: {xx: 0.5, yy: 41.6, zz: 41.8, xy: -0.12, xz: 0.06, yz: 0.02}}";
  const std::string body_origin =
      fmt::format("{{frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08], "
                  "inertia_origin: {{xx: {:.17g}, yy: {:.17g}, zz: {:.17g}, xy: {:.17g}, xz: {:.17g}, yz: {:.17g}}}}}",
                  X[0], X[3], X[5], X[1], X[2], X[4]);
  std::string body_std = "{frame: 2, name: coupler, standard: [";
  for (int i = 0; i < 10; ++i) body_std += fmt::format("{}{:.17g}", i ? ", " : "", X[i]);
  body_std += "]}";
  const std::string old = "{frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08], inertia_com: {}}";
  for (const std::string& b : {body_com, body_origin, body_std}) {
    const Model mod = load_model_from_string(with(kFourBar, old, b), "inertia.yaml");
    const Body* body = nullptr;
    for (const Body& x : mod.bodies)
      if (x.frame == 2) body = &x;
    ASSERT_NE(body, nullptr);
    EXPECT_EQ(body->name, "coupler");
    for (int i = 0; i < 10; ++i)
      EXPECT_NEAR(body->standard[i], X[i], 1e-12 * std::max(1.0, std::abs(X[i]))) << "parameter " << i << " of " << b;
  }
  // `inertia_com: {}`: a point mass at c (docs/format.md)
  const Model pm = load_model_from_string(kFourBar, "pm.yaml");
  const auto P = steiner(40, Eigen::Vector3d(1.0, 0.02, 0.05), Eigen::Matrix3d::Zero());
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(pm.bodies[0].standard[i], P[i], 1e-12) << "parameter " << i;
  // mass and com without any tensor: also a point mass at c (src/io/load_model.cpp, read_body)
  const Model z = load_model_from_string(with(kFourBar, kCrank, "mass: 40, com: [1.0, 0.02, 0.05]"), "z.yaml");
  for (int i = 0; i < 10; ++i) EXPECT_NEAR(z.bodies[0].standard[i], P[i], 1e-12) << "parameter " << i;
  EXPECT_TRUE(z.warnings.empty());
  // an impossible inertia about the centre of mass is a warning, not an error
  const Model w = load_model_from_string(
      with(kFourBar, kCrank, "mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {xx: 1, yy: 1, zz: 3}"), "w.yaml");
  ASSERT_EQ(w.warnings.size(), 1u);
  EXPECT_NE(w.warnings[0].find("body 'crank' (frame 1)"), std::string::npos) << w.warnings[0];
  EXPECT_NE(w.warnings[0].find("not physically possible"), std::string::npos) << w.warnings[0];
}

TEST(LoadModel, BodiesSortedByFrameWithDefaultNames) {
  const std::string t =
      with(kFourBar, "  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {}}\n", "");
  const std::string u = with(t, "reference:", "  - {frame: 1, mass: 40}\nreference:");
  const Model m = load_model_from_string(u, "sorted.yaml");
  ASSERT_EQ(m.bodies.size(), 3u);
  EXPECT_EQ(m.bodies[0].frame, 1);
  EXPECT_EQ(m.bodies[0].name, "body1");
  EXPECT_EQ(m.bodies[1].frame, 2);
  EXPECT_EQ(m.bodies[2].frame, 3);
}

// ---------------------------------------------------------------------------------------------
// Duplicate keys (YAML requires unique keys in a mapping)

TEST(LoadModel, DuplicateKeyInAFrameIsRejected) {
  const std::string t = with(kFourBar, "var: xi, a: BC}", "var: xi, a: BC, a: 2}");
  const std::string msg = load_error(t);
  EXPECT_NE(msg.find("bad.yaml:" + place(t, "a: 2")), std::string::npos)
      << "BUG (src/io/load_model.cpp, Reader::check_keys): a key given twice in one mapping is silently "
         "accepted (one value ignored); got: '"
      << msg << "'";
}

// ---------------------------------------------------------------------------------------------
// Drive trains (docs/format.md#drives): coupling, zero, torque constant, optional rotor inertia

/// The four-bar with a two-axis wrist on its rocker (active phi, q5, q6; as tests/data/coupled_wrist.yaml)
/// and the drives `drives` (a YAML flow list).
std::string wrist_with(const std::string& drives) {
  return R"(loopdyn: 1
name: test wrist
gravity: [0, -9.81, 0]
constants: {AB: 2, AD: 4.5, BC: 3, DC: 4}
)" + kFourBarFrames +
         R"(  - {id: 6, pred: 3, joint: revolute, active: true, var: q5, a: DC}
  - {id: 7, pred: 6, joint: revolute, active: true, var: q6, alpha: -pi/2, a: 0.1}
bodies:
  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05], inertia_com: {}}
  - {frame: 3, name: rocker, mass: 70, com: [2.1, 0.04, -0.06], inertia_com: {}}
  - {frame: 7, name: flange, mass: 2, com: [0, 0, 0.05], inertia_com: {}}
drives: )" +
         drives + R"(
reference: {q: [1.5707963267948966, 0, 0], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
)";
}

TEST(LoadDrives, CouplingZeroTorqueConstantAndOptionalRotorInertiaAreRead) {
  const Model m = load_model_from_string(
      wrist_with("[{coord: phi, gear_ratio: 80, torque_constant: 1.1, rotor_inertia: 1e-4}, {coord: q5, gear_ratio: "
                 "-50, zero: -pi/2, viscous: 0.8}, {coord: q6, gear_ratio: 30, coupling: {q5: 30}, coulomb: 2}]"),
      "w.yaml");
  ASSERT_EQ(m.n_active, 3);
  ASSERT_EQ(m.drives.size(), 3u);
  const Drive &d1 = m.drives[0], &d5 = m.drives[1], &d6 = m.drives[2];
  EXPECT_EQ(d1.torque_constant, 1.1);
  EXPECT_TRUE(d1.has_rotor_inertia);
  EXPECT_FALSE(d5.has_rotor_inertia);  // left out: no rotor inertia parameter
  EXPECT_EQ(d5.gear_ratio, -50);       // the sign is kept (motor direction)
  EXPECT_NEAR(d5.zero, -M_PI / 2, 1e-15);
  EXPECT_EQ(d6.torque_constant, 0);  // not given
  ASSERT_EQ(d6.coupling.size(), 1u);
  EXPECT_EQ(d6.coupling[0], (std::pair<int, double>{1, 30.0}));
  EXPECT_EQ(d6.speed, (std::vector<double>{0, 1, 1}));  // s = qd6 + 30/30 qd5
}

TEST(LoadDrives, CouplingErrorsNameThePlace) {
  // a passive coordinate, an unknown one, its own coordinate, one named twice
  const std::string passive = wrist_with("[{coord: q6, gear_ratio: 30, coupling: {eta: 30}}]");
  expect_error(passive, place(passive, "eta: 30"),
               {"the coupling of 'q6' names 'eta', which is no active coordinate (active: phi, q5, q6)"});
  const std::string unknown = wrist_with("[{coord: q6, gear_ratio: 30, coupling: {q7: 30}}]");
  expect_error(unknown, place(unknown, "q7: 30"), {"the coupling of 'q6' names 'q7', which is no active coordinate"});
  const std::string own = wrist_with("[{coord: q6, gear_ratio: 30, coupling: {q6: 30}}]");
  expect_error(own, place(own, "q6: 30"), {"the coupling of 'q6' names its own coordinate; its ratio is gear_ratio"});
  const std::string twice = wrist_with("[{coord: q6, gear_ratio: 30, coupling: {q5: 30, q5: 20}}]");
  const std::string msg = load_error(twice);
  EXPECT_EQ(msg.rfind("bad.yaml:" + place(twice, "q5: 20") + ": error: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("q5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
  // zero ratios
  const std::string ratio0 = wrist_with("[{coord: q6, gear_ratio: 30, coupling: {q5: 0}}]");
  expect_error(ratio0, place(ratio0, "0}", "q5: "),
               {"drives[0].coupling.q5 must not be zero (leave the coordinate out)"});
  const std::string gear0 = wrist_with("[{coord: q6, gear_ratio: 0}]");
  expect_error(gear0, place(gear0, "0}", "gear_ratio: "), {"drives[0].gear_ratio must not be zero"});
  const std::string kt0 = wrist_with("[{coord: q5, gear_ratio: 50}, {coord: q6, torque_constant: 0}]");
  expect_error(kt0, place(kt0, "0}", "torque_constant: "),
               {"drives[1].torque_constant must not be zero (leave it out when not known)"});
  const std::string coupling_list = wrist_with("[{coord: q6, coupling: [q5, 30]}]");
  expect_error(coupling_list, place(coupling_list, "[q5"), {"drives[0].coupling"});
}

TEST(LoadDrives, MotorsThatTurnAlikeAreRefused) {
  // every coordinate driven and G = [80 0 0; 0 30 30; 0 30 30]: motors 5 and 6 cannot tell q5 from q6
  const std::string t = wrist_with(
      "[{coord: phi, gear_ratio: 80}, {coord: q5, gear_ratio: 30, coupling: {q6: 30}}, {coord: q6, gear_ratio: 30, "
      "coupling: {q5: 30}}]");
  expect_error(t, place(t, "phi, gear_ratio: 80"),
               {"the couplings make two motors turn alike", "singular", "check the coupling ratios"});
  // not every coordinate driven: no motor side, so no such check (the drives' terms alone)
  EXPECT_NO_THROW(load_model_from_string(
      wrist_with("[{coord: q5, gear_ratio: 30, coupling: {q6: 30}}, {coord: q6, gear_ratio: 30, coupling: {q5: 30}}]"),
      "ok.yaml"));
}

// parse_description keeps what the user wrote, with places, before any semantic check
TEST(ParseDescription, KeepsFramesReferenceAndPlaces) {
  const Description d = parse_description(kFourBar, "d.yaml");
  EXPECT_EQ(d.file, "d.yaml");
  ASSERT_EQ(d.frames.size(), 5u);
  EXPECT_EQ(d.frames[4].frame.closes, 4);
  EXPECT_EQ(place(kFourBar, "4}", "{id: 5"),
            std::to_string(d.frames[4].closes_loc.line) + ":" + std::to_string(d.frames[4].closes_loc.col));
  EXPECT_EQ(d.frames[1].frame.offset.value, M_PI);
  EXPECT_TRUE(d.has_reference);
  ASSERT_EQ(d.reference_q.size(), 1u);
  ASSERT_EQ(d.reference_passive.size(), 3u);
  EXPECT_EQ(d.reference_passive[1].name, "eta");
  EXPECT_EQ(d.reference_passive[1].value, 2.0686823675);
  ASSERT_EQ(d.limits.size(), 1u);
  EXPECT_EQ(d.limits[0].lo, -3.14159);
  ASSERT_EQ(d.constants.size(), 4u);
  EXPECT_EQ(d.constants[3].name, "DC");
}

}  // namespace

namespace {

/// The message of the InputError that loading `path` throws ("" when it loads).
std::string load_error(const std::string& path) {
  try {
    loopdyn::load_model(path);
  } catch (const loopdyn::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LoadModelFile, DirectoriesBinaryContentAndHugeFilesAreRefused) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("loopdyn_load_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  EXPECT_NE(load_error(dir.string()).find("this is a directory, not a description file"), std::string::npos)
      << load_error(dir.string());
  // /dev/zero is read no further than its first block
  EXPECT_NE(load_error("/dev/zero").find("/dev/zero: error: binary content (a NUL byte at byte 0)"), std::string::npos)
      << load_error("/dev/zero");
  const fs::path nul = dir / "nul.yaml";
  std::ofstream(nul, std::ios::binary) << std::string("loopdyn: 1\nname: x\0y\n", 21);
  EXPECT_NE(load_error(nul.string()).find("binary content (a NUL byte at byte 18)"), std::string::npos)
      << load_error(nul.string());
  const fs::path huge = dir / "huge.yaml";
  {
    std::ofstream out(huge, std::ios::binary);
    const std::string line(1023, '#');
    for (size_t k = 0; k <= loopdyn::kMaxDescriptionBytes / 1024; ++k) out << line << '\n';
  }
  EXPECT_NE(load_error(huge.string()).find("the file is larger than 64 MiB"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
