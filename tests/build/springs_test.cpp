// Reading the `springs:` of a description file: the values, the length at the reference against
// a hand computation, and one test per rejection (message and place, as in load_model_test.cpp).

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/parameters.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;

/// The four-bar of seed Table 2.1 with a coil spring on the rocker and a gas spring on the coupler.
const std::string kSprings = R"(loopdyn: 1
name: four-bar with springs
gravity: [0, -9.81, 0]
constants:
  AB: 2
  AD: 4.5
  BC: 3
  DC: 4
)" + kFourBarFrames + R"(bodies:
  - {frame: 1, name: crank, mass: 40, com: [1.0, 0.02, 0.05]}
  - {frame: 2, name: coupler, mass: 55, com: [1.45, -0.03, 0.08]}
  - {frame: 3, name: rocker, mass: 70, com: [2.1, 0.04, -0.06]}
springs:
  - {name: coil, from: {frame: 0, point: [AD, -1, 0]}, to: {frame: 3, point: [DC/2, 0, 0]}, law: linear, stiffness: 2.0e3, free_length: 0.5}
  - {name: hydro, from: {frame: 0, point: [0, -1, 0]}, to: {frame: 2, point: [1.5, 0, 0]}, law: gas, force: 300, reference_length: 2, area: 1.0e-3, volume: 5.0e-3, exponent: 1.2}
reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
limits: {phi: [-3.14159, 3.14159]}
)";

TEST(Springs, ValuesAndTheLengthAtTheReference) {
  const Model m = load_model_from_string(kSprings, "ok.yaml");
  ASSERT_EQ(m.springs.size(), 2u);
  const Spring& c = m.springs[0];
  EXPECT_EQ(c.name, "coil");
  EXPECT_EQ(c.law, Spring::Law::Linear);
  EXPECT_EQ(c.from.frame, 0);
  EXPECT_EQ(c.from.point.x, 4.5);  // the expression AD
  EXPECT_EQ(c.to.point.x, 2.0);    // DC/2
  EXPECT_EQ(c.stiffness, 2000);
  EXPECT_EQ(c.free_length, 0.5);
  const Spring& h = m.springs[1];
  EXPECT_EQ(h.law, Spring::Law::Gas);
  EXPECT_EQ(h.force, 300);
  EXPECT_EQ(h.reference_length, 2);
  EXPECT_EQ(h.area, 1e-3);
  EXPECT_EQ(h.volume, 5e-3);
  EXPECT_EQ(h.exponent, 1.2);
  // by hand: the rocker turns by eta about D = (AD, 0); its point (DC/2, 0) is at
  // D + 2 (cos eta, sin eta), the spring's other end at (AD, -1)
  const double eta = m.q_ref[static_cast<size_t>(m.coord_index("eta"))];
  EXPECT_NEAR(c.length_ref, std::hypot(2 * std::cos(eta), 2 * std::sin(eta) + 1), 1e-14);
  // parameters: K, KL of the coil, F of the gas spring, after the 30 of the bodies
  const ParameterSet P = standard_parameters(m);
  ASSERT_EQ(P.names.size(), 33u);
  EXPECT_EQ(P.names[30], "K_coil");
  EXPECT_EQ(P.names[31], "KL_coil");
  EXPECT_EQ(P.names[32], "F_hydro");
  EXPECT_EQ(P.values[30], 2000);
  EXPECT_EQ(P.values[31], 1000);
  EXPECT_EQ(P.values[32], 300);
  EXPECT_EQ(standard_parameter_count(m), 33);
  // the exponent defaults to 1 (isothermal)
  const Model d = load_model_from_string(with(kSprings, ", exponent: 1.2", ""), "ok.yaml");
  EXPECT_EQ(d.springs[1].exponent, 1.0);
}

TEST(Springs, UnknownKeysListTheLawsKeys) {
  const std::string t = with(kSprings, "free_length: 0.5}", "free_length: 0.5, force: 3}");
  expect_error(t, place(t, "force: 3"),
               {"unknown key 'force' in springs[0] (law: linear); allowed keys: name, from, to, law, stiffness, "
                "free_length"});
  const std::string g = with(kSprings, "exponent: 1.2}", "exponent: 1.2, stiffness: 3}");
  expect_error(g, place(g, "stiffness: 3"),
               {"unknown key 'stiffness' in springs[1] (law: gas); allowed keys: name, from, to, law, force, "
                "reference_length, area, volume, exponent"});
  const std::string e = with(kSprings, "point: [AD, -1, 0]}", "pt: [AD, -1, 0]}");
  expect_error(e, place(e, "pt:"), {"unknown key 'pt' in springs[0].from; allowed keys: frame, point"});
}

TEST(Springs, RequiredKeys) {
  const std::string law = with(kSprings, ", law: linear", "");
  expect_error(law, place(law, "{name: coil"), {"springs[0] needs 'law: linear'", "'law: gas'"});
  const std::string nm = with(kSprings, "name: coil, ", "");
  expect_error(nm, place(nm, "{from"), {"springs[0] needs 'name: NAME'"});
  const std::string st = with(kSprings, ", stiffness: 2.0e3", "");
  expect_error(st, place(st, "{name: coil"), {"springs[0] (law: linear) needs 'stiffness' (N/m)"});
  const std::string vol = with(kSprings, ", volume: 5.0e-3", "");
  expect_error(vol, place(vol, "{name: hydro"), {"springs[1] (law: gas) needs 'volume'"});
  const std::string to = with(kSprings, "to: {frame: 3, point: [DC/2, 0, 0]}, ", "");
  expect_error(to, place(to, "{name: coil"), {"springs[0] needs 'to: {frame: ID, point: [x, y, z]}'"});
  const std::string pt = with(kSprings, "{frame: 3, point: [DC/2, 0, 0]}", "{frame: 3}");
  expect_error(pt, place(pt, "{frame: 3}"), {"springs[0].to needs 'point: [x, y, z]'"});
}

TEST(Springs, BadValues) {
  const std::string law = with(kSprings, "law: linear", "law: spiral");
  expect_error(law, place(law, "spiral"), {"springs[0].law is 'spiral'; allowed: linear, gas"});
  const std::string nm = with(kSprings, "name: coil", "name: my coil");
  expect_error(nm, place(nm, "my coil"), {"springs[0].name 'my coil' is not an identifier"});
  const std::string twice = with(kSprings, "name: hydro", "name: coil");
  expect_error(twice, place(twice, "coil", "law: linear"), {"spring name 'coil' is used twice"});
  const std::string k = with(kSprings, "stiffness: 2.0e3", "stiffness: -5");
  expect_error(k, place(k, "-5"), {"springs[0].stiffness is -5; it must be positive"});
  const std::string l0 = with(kSprings, "free_length: 0.5", "free_length: -0.1");
  expect_error(l0, place(l0, "-0.1"), {"springs[0].free_length is -0.1; a length must not be negative"});
  for (const auto& [key, value] :
       {std::pair{"force: 300", "force"}, std::pair{"area: 1.0e-3", "area"}, std::pair{"volume: 5.0e-3", "volume"},
        std::pair{"exponent: 1.2", "exponent"}, std::pair{"reference_length: 2", "reference_length"}}) {
    const std::string t = with(kSprings, key, std::string(value) + ": 0");
    expect_error(t, place(t, "0", std::string(value) + ": 0"),
                 {fmt::format("springs[1].{} is 0; it must be positive", value)});
  }
  const std::string fr = with(kSprings, "to: {frame: 3", "to: {frame: 9");
  expect_error(fr, place(fr, "9", "to: {frame: 9"),
               {"spring 'coil': to.frame 9 does not exist (frames are 0..5, 0 the base)"});
  const std::string neg = with(kSprings, "from: {frame: 0, point: [0", "from: {frame: -1, point: [0");
  expect_error(neg, place(neg, "-1, point"), {"spring 'hydro': from.frame -1 does not exist"});
}

// Values whose forces would overflow are refused like a body's standard parameters beyond 1e30: a
// stiffness or force, stiffness times free length (the parameter KL), lengths, area and volume
// beyond 1e6, an exponent beyond 10 (before, a stiffness of 1e300 loaded, and simulate wrote -inf).
TEST(Springs, ValuesThatWouldOverflowAreRefused) {
  const std::string k = with(kSprings, "stiffness: 2.0e3", "stiffness: 1e300");
  expect_error(k, place(k, "1e300"), {"springs[0].stiffness is 1e+300 N/m, beyond 1e+30 N/m", "would overflow"});
  const std::string kl = with(kSprings, "stiffness: 2.0e3, free_length: 0.5", "stiffness: 1e28, free_length: 500");
  expect_error(kl, place(kl, "500"), {"springs[0]: stiffness times free_length is 5e+30 N, beyond 1e+30 N", "KL_coil"});
  for (const auto& [key, value, text] :
       {std::tuple{"force: 300", "force: 2e31", "springs[1].force is 2e+31 N, beyond 1e+30 N"},
        std::tuple{"free_length: 0.5", "free_length: 1e7", "springs[0].free_length is 1e+07 m, beyond 1e+06 m"},
        std::tuple{"reference_length: 2", "reference_length: 1e9", "springs[1].reference_length is 1e+09 m"},
        std::tuple{"area: 1.0e-3", "area: 1e7", "springs[1].area is 1e+07 m^2, beyond 1e+06 m^2"},
        std::tuple{"volume: 5.0e-3", "volume: 1e300", "springs[1].volume is 1e+300 m^3"},
        std::tuple{"exponent: 1.2", "exponent: 1e3", "springs[1].exponent is 1000, beyond 1e+01"}}) {
    const std::string t = with(kSprings, key, value);
    const std::string v = std::string(value).substr(std::string(value).find(' ') + 1);
    expect_error(t, place(t, v, value), {text});
  }
  // the largest accepted values load
  EXPECT_NO_THROW(load_model_from_string(with(kSprings, "stiffness: 2.0e3", "stiffness: 1e29"), "ok.yaml"));
}

TEST(Springs, TwoPointsMustBeDistinct) {
  // the rocker's own pivot D = (AD, 0) on both ends
  const std::string t = with(kSprings, "from: {frame: 0, point: [AD, -1, 0]}, to: {frame: 3, point: [DC/2, 0, 0]}",
                             "from: {frame: 0, point: [AD, 0, 0]}, to: {frame: 3, point: [0, 0, 0]}");
  expect_error(t, place(t, "{name: coil"), {"spring 'coil': its two points coincide at the reference"});
}

TEST(Springs, GasVolumeAtTheReference) {
  // the coupler's middle stays within 5 m of (0, -1): reference_length 10 with volume / area = 5
  // leaves no gas volume there
  const std::string t = with(kSprings, "reference_length: 2", "reference_length: 10");
  expect_error(t, place(t, "{name: hydro"),
               {"gas spring 'hydro' has no gas volume left at the reference", "volume - area*(reference_length - l)"});
}

TEST(Springs, GasVolumeAtTheLimitsPoses) {
  // from (-10, 0) to the crank's tip: l = sqrt(104) = 10.2 at the reference (phi = pi/2), but 8
  // at phi = -3.14159, 2.2 shorter than reference_length, beyond volume / area = 2.1
  const std::string t = with(kSprings,
                             "from: {frame: 0, point: [0, -1, 0]}, to: {frame: 2, point: [1.5, 0, 0]}, law: gas, "
                             "force: 300, reference_length: 2, area: 1.0e-3, volume: 5.0e-3",
                             "from: {frame: 0, point: [-10, 0, 0]}, to: {frame: 1, point: [AB, 0, 0]}, law: gas, "
                             "force: 300, reference_length: sqrt(104), area: 1.0e-3, volume: 2.1e-3");
  expect_error(t, place(t, "{name: hydro"),
               {"gas spring 'hydro' has no gas volume left at the lower limit phi = -3.14159 (others at the "
                "reference)"});
}

// A gas spring that runs out of stroke within the limits, not at them: the loader samples the box of
// the limits (limits_box_poses) and names the pose of least gas volume (before, the reference and
// the poses with one coordinate at a limit passed, and invdyn failed at the pose).
TEST(Springs, GasVolumeWithinTheLimits) {
  // from (0, -1) to the crank's tip: l = sqrt(5) + ... at the reference phi = pi/2 (l = 3), 1 at
  // phi = -pi/2, sqrt(5) = 2.24 at the limits +-3.14159; volume / area = 1.5: nothing left below 1.5
  const std::string t = with(kSprings,
                             "from: {frame: 0, point: [0, -1, 0]}, to: {frame: 2, point: [1.5, 0, 0]}, law: gas, "
                             "force: 300, reference_length: 2, area: 1.0e-3, volume: 5.0e-3",
                             "from: {frame: 0, point: [0, -1, 0]}, to: {frame: 1, point: [AB, 0, 0]}, law: gas, "
                             "force: 300, reference_length: 3, area: 1.0e-3, volume: 1.5e-3");
  expect_error(t, place(t, "{name: hydro"),
               {"gas spring 'hydro' has no gas volume left at phi = -1.5",
                "(between its limits), the least gas volume "
                "of the poses sampled within the limits",
                "or narrow the limits"});
  // narrowed to where it has volume: loads
  EXPECT_NO_THROW(load_model_from_string(with(t, "limits: {phi: [-3.14159, 3.14159]}", "limits: {phi: [0, 3.14159]}")));
}

// Two coordinates: a spring between the crank tips of a five-bar is shortest at a corner of the
// limits box, where neither coordinate alone at its limit reaches.
TEST(Springs, GasVolumeAtACornerOfTheLimitsBox) {
  const std::string five = R"(loopdyn: 1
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
springs:
  - {name: tips, from: {frame: 2, point: [0, 0, 0]}, to: {frame: 4, point: [0, 0, 0]}, law: gas, force: 100, reference_length: 1.685, area: 1.0e-3, volume: 1.2e-3}
reference: {q: [1.9, 1.2], passive: {r1: -1.043077741423, r2: 1.067750293985, xi: 1.410828035409}}
limits: {th1: [1.5, 2.3], th2: [0.8, 1.6]}
)";
  EXPECT_NO_THROW(load_model_from_string(five));  // tips at least 0.49 apart: volume left everywhere
  const std::string t =
      with(five, "limits: {th1: [1.5, 2.3], th2: [0.8, 1.6]}", "limits: {th1: [1.1, 2.3], th2: [0.8, 2.0]}");
  expect_error(
      t, place(t, "{name: tips"),
      {"gas spring 'tips' has no gas volume left at th1 = 1.1 (lower limit), th2 = 2 (upper limit): a corner of "
       "the limits box, the least gas volume"});
}

}  // namespace
