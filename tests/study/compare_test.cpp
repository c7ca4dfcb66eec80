// Simplifying assumptions (model/assumptions.hpp) and the comparison study (study/compare.hpp).
// Independent checks: the shapes' parameters against numerical integration over the shape, an
// assumption that the file's data satisfies exactly gives no model error, noise-free identification
// of the full model is exact, numeric and symbolic ranks of every variant agree.
#include <gtest/gtest.h>

#include <algorithm>

#include "loopdyn/assumptions/assumptions.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/study/compare.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

using study::CompareOptions;
using study::CompareResult;

/// The lifting four-bar with `assume` added to the rocker (frame 3) and, when `rocker` is given,
/// the rocker's inertial data replaced.
std::string lifting(const std::string& assume, const std::string& rocker = "") {
  std::string y = slurp(source_path("robots/lifting_fourbar.yaml"));
  const std::string old = "  - {frame: 3, name: rocker DC, mass: 14, com: [0.22, -0.01, 0.0],\n"
                          "     inertia_com: {xx: 0.01, yy: 0.24, zz: 0.245, xy: -0.002, xz: 0.0, yz: 0.0}}";
  const std::string body = rocker.empty()
                               ? "mass: 14, com: [0.22, -0.01, 0.0],\n     inertia_com: {xx: 0.01, yy: 0.24, "
                                 "zz: 0.245, xy: -0.002, xz: 0.0, yz: 0.0}"
                               : rocker;
  return with(y, old, "  - {frame: 3, name: rocker DC, " + body + ",\n     assume: " + assume + "}");
}

/// The lifting four-bar without its payload, so that the rocker may carry an assumption.
std::string no_payload(const std::string& y) {
  return with(y, "payload: {frame: 3, name: load, mass: 20, com: [0.45, 0, 0]}\n", "");
}

/// Standard parameters of point masses m_i at r_i (about the origin; off-diagonals -sum m x y).
Eigen::Matrix<double, 10, 1> from_points(const std::vector<Eigen::Vector3d>& r, double m_each) {
  Eigen::Matrix<double, 10, 1> x = Eigen::Matrix<double, 10, 1>::Zero();
  for (const auto& p : r) {
    x[0] += m_each * (p.y() * p.y() + p.z() * p.z());
    x[1] -= m_each * p.x() * p.y();
    x[2] -= m_each * p.x() * p.z();
    x[3] += m_each * (p.x() * p.x() + p.z() * p.z());
    x[4] -= m_each * p.y() * p.z();
    x[5] += m_each * (p.x() * p.x() + p.y() * p.y());
    x.segment(6, 3) += m_each * p;
    x[9] += m_each;
  }
  return x;
}

Eigen::VectorXd body_column(const Model& m, const ParameterMap& pm, int frame, int col) {
  for (size_t b = 0; b < m.bodies.size(); ++b)
    if (m.bodies[b].frame == frame) return pm.A.col(col).segment(static_cast<Eigen::Index>(10 * b), 10);
  ADD_FAILURE() << "no body on frame " << frame;
  return Eigen::VectorXd::Zero(10);
}

int column_named(const ParameterMap& pm, const std::string& name) {
  for (size_t k = 0; k < pm.names.size(); ++k)
    if (pm.names[k] == name) return static_cast<int>(k);
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(Assumptions, ThinPlateAndSlenderRodEqualIntegrationOverTheShape) {
  // midpoint rule on an n x n grid (n points on a line): second moments are exact up to the
  // relative -1/n^2 term of the midpoint rule (n = 400: 6e-6), hence 1e-5
  const Model m = load_model_from_string(
      no_payload(lifting(
          "{thin_plate: {size: [0.45, 0.08], normal: y, centre: [0.2, 0.03, -0.01]}, slender_rod: {from: [0.05, "
          "0.0, 0.02], to: [0.4, 0.1, -0.03]}}")),
      "plate.yaml");
  const int n = 400;
  {
    const ParameterMap pm = parameter_map(m, parse_variant(m, "thin-plates"));
    const Eigen::VectorXd a = body_column(m, pm, 3, column_named(pm, "M3"));
    std::vector<Eigen::Vector3d> pts;  // normal y: side a along z, b along x
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < n; ++k)
        pts.emplace_back(0.2 + 0.08 * ((k + 0.5) / n - 0.5), 0.03, -0.01 + 0.45 * ((i + 0.5) / n - 0.5));
    const Eigen::Matrix<double, 10, 1> ref = from_points(pts, 1.0 / (n * n));
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(a[k], ref[k], 1e-5 * ref.cwiseAbs().maxCoeff()) << k;
  }
  {
    const ParameterMap pm = parameter_map(m, parse_variant(m, "slender-rods"));
    const Eigen::VectorXd a = body_column(m, pm, 3, column_named(pm, "M3"));
    std::vector<Eigen::Vector3d> pts;
    const Eigen::Vector3d p1(0.05, 0, 0.02), p2(0.4, 0.1, -0.03);
    for (int i = 0; i < n * 50; ++i) pts.push_back(p1 + (p2 - p1) * ((i + 0.5) / (n * 50)));
    const Eigen::Matrix<double, 10, 1> ref = from_points(pts, 1.0 / (n * 50));
    for (int k = 0; k < 10; ++k) EXPECT_NEAR(a[k], ref[k], 1e-6 * ref.cwiseAbs().maxCoeff()) << k;
  }
}

TEST(Assumptions, ZeroConstraintsAndMasslessRemoveColumns) {
  const Model m =
      load_model_from_string(no_payload(lifting("{symmetric: true, com_on_axis: x, massless_rod: true}")), "z.yaml");
  const ParameterSet P = standard_parameters(m);
  const ParameterMap full = parameter_map(m, parse_variant(m, "full"));
  EXPECT_EQ(full.A, Eigen::MatrixXd::Identity(P.values.size(), P.values.size()));
  EXPECT_EQ(full.names, P.names);
  const ParameterMap sym = parameter_map(m, parse_variant(m, "symmetric+com-on-axis"));
  EXPECT_EQ(sym.A.cols(), P.values.size() - 5);  // XY3 XZ3 YZ3 MY3 MZ3
  for (const char* gone : {"XY3", "XZ3", "YZ3", "MY3", "MZ3"})
    EXPECT_EQ(std::count(sym.names.begin(), sym.names.end(), gone), 0) << gone;
  const ParameterMap ml = parameter_map(m, parse_variant(m, "massless-rods"));
  EXPECT_EQ(ml.A.cols(), P.values.size() - 10);
  // the projection theta reproduces X wherever the assumption holds (here: the other bodies)
  const Eigen::VectorXd back = ml.A * ml.theta;
  for (Eigen::Index i = 0; i < 20; ++i) EXPECT_NEAR(back[i], P.values[i], 1e-12 * (1 + std::abs(P.values[i])));
}

TEST(Assumptions, PointMassAtTheCentreOfMassByDefault) {
  const Model m = load_model_from_string(no_payload(lifting("{point_mass: true}")), "pm.yaml");
  const ParameterMap pm = parameter_map(m, parse_variant(m, "point-masses"));
  const Eigen::VectorXd a = body_column(m, pm, 3, column_named(pm, "M3"));
  const Eigen::Matrix<double, 10, 1> ref = from_points({Eigen::Vector3d(0.22, -0.01, 0.0)}, 1.0);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(a[k], ref[k], 1e-15) << k;
}

TEST(Assumptions, BadDeclarationsAndVariantsAreInputErrors) {
  const std::string y = lifting("{thin_plate: {size: [0.45, 0.08], centre: [0.2, 0, 0]}}");
  EXPECT_NE(load_error(lifting("{thin_plates: {size: [1, 1], centre: [0, 0, 0]}}")).find("unknown key 'thin_plates'"),
            std::string::npos);
  EXPECT_NE(load_error(lifting("{thin_plate: {centre: [0, 0, 0]}}")).find("needs 'size"), std::string::npos);
  EXPECT_NE(load_error(lifting("{massless_rod: false}")).find("write 'true'"), std::string::npos);
  EXPECT_NE(load_error(lifting("{com_on_axis: w}")).find("x, y or z"), std::string::npos);
  EXPECT_NE(load_error(lifting("{thin_plate: {size: [-1, 1], centre: [0, 0, 0]}}")).find("negative"),
            std::string::npos);
  const Model m = load_model_from_string(y, "ok.yaml");
  auto err = [&](auto&& f) { return input_error_of(f, "the call"); };
  EXPECT_NE(err([&] { parse_variant(m, "ellipsoids"); }).find("not a variant"), std::string::npos);
  EXPECT_NE(err([&] { parse_variant(m, "massless-rods"); }).find("no body declares"), std::string::npos);
  const Model both =
      load_model_from_string(lifting("{thin_plate: {size: [1, 1], centre: [0, 0, 0]}, massless_rod: true}"));
  EXPECT_NE(err([&] { parse_variant(both, "thin-plates+massless-rods"); }).find("both"), std::string::npos);
  Model c = m;
  Assumption on_x;
  on_x.kind = Assumption::Kind::ComOnAxis;
  on_x.axis = 0;
  EXPECT_NE(err([&] { add_assumption(c, 9, on_x); }).find("no body on frame 9"), std::string::npos);
  add_assumption(c, 2, on_x);
  add_assumption(c, 2, on_x);  // a second declaration of the kind replaces the first
  EXPECT_EQ(std::count_if(c.bodies.begin(), c.bodies.end(),
                          [](const Body& b) { return b.frame == 2 && b.assumptions.size() == 1; }),
            1);
  EXPECT_EQ(parse_variant(c, "com-on-axis").description.find("frame 2"), 0u);
  // the payload's body (frame 3 of the lifting four-bar carries the load)
  EXPECT_NE(err([&] { parameter_map(m, parse_variant(m, "thin-plates")); }).find("payload"), std::string::npos);
}

CompareOptions quick(int samples = 40) {
  CompareOptions o;
  o.samples = samples;
  o.time_calls = false;
  return o;
}

TEST(Compare, ExactAssumptionHasNoModelErrorAndNoiseFreeIdentificationIsExact) {
  // the rocker IS a slender rod from 0 to DC (14 kg, centre of mass at DC/2, J_C = m L^2/12 across)
  const double L = 0.45, I = 14 * L * L / 12;
  const std::string rocker =
      fmt::format("mass: 14, com: [{}, 0, 0],\n     inertia_com: {{yy: {:.17g}, zz: {:.17g}}}", L / 2, I, I);
  const std::string y =
      no_payload(lifting("{slender_rod: {from: [0, 0, 0], to: [DC, 0, 0]}, massless_rod: true}", rocker));
  const Model m = load_model_from_string(y, "rod.yaml");
  CompareOptions o = quick();
  o.noise = 0;
  o.mass_spread = o.com_spread = o.inertia_spread = o.drive_spread = 0;
  o.variants = {"full", "slender-rods", "massless-rods"};
  const CompareResult r = study::compare_variants(m, o);
  ASSERT_EQ(r.variants.size(), 3u);
  const auto& full = r.variants[0];
  const auto& rod = r.variants[1];
  const auto& none = r.variants[2];
  EXPECT_LT(full.rms_relative, 1e-12);
  EXPECT_LT(rod.rms_relative, 1e-12) << "the data satisfy the assumption exactly";
  EXPECT_GT(none.rms_relative, 1e-4) << "a 14 kg rocker is not massless";
  // no noise, no perturbation: identification reproduces the model error exactly
  for (const auto& v : r.variants) {
    EXPECT_NEAR(v.sensitivity_median, v.rms_relative, 1e-9 + 1e-9 * v.rms_relative) << v.name;
    EXPECT_EQ(v.base, v.base_symbolic) << v.name;
  }
}

TEST(Compare, PalletizerVariantsRanksAgreeAndFullMatchesBaseParams) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  CompareOptions o = quick(30);
  o.payload_mass = 630;
  const CompareResult r = study::compare_variants(m, o);
  ASSERT_EQ(r.variants.front().name, "full");
  EXPECT_EQ(r.variants.front().base, 22);                                   // loopdyn base-params robots/kr700pa.yaml
  EXPECT_EQ(r.variants.front().ops_add + r.variants.front().ops_mul, 514);  // loopdyn codegen
  for (const auto& v : r.variants) {
    EXPECT_EQ(v.base, v.base_symbolic) << v.name;
    EXPECT_LE(v.base, r.variants.front().base) << v.name;
    EXPECT_EQ(static_cast<int>(v.base_names.size()), v.base) << v.name;
    EXPECT_EQ(v.sensitivity.size(), 30u);
    EXPECT_LE(v.sensitivity_median, v.sensitivity_p95);
    EXPECT_GT(v.condition, 1);
    EXPECT_EQ(v.tau.size(), r.cycle.t.size());
  }
  // the full model fits itself
  EXPECT_LT(r.variants.front().rms_relative, 1e-12);
}

TEST(Compare, ReproducibleWithASeed) {
  const std::string y = no_payload(lifting("{massless_rod: true, point_mass: {at: [0.2, 0, 0]}}"));
  const Model m = load_model_from_string(y, "s.yaml");
  CompareOptions o = quick(25);
  o.variants = {"full", "point-masses"};
  const CompareResult a = study::compare_variants(m, o), b = study::compare_variants(m, o);
  o.seed = 2;
  const CompareResult d = study::compare_variants(m, o);
  for (size_t v = 0; v < a.variants.size(); ++v) {
    EXPECT_EQ(a.variants[v].sensitivity, b.variants[v].sensitivity);
    EXPECT_NE(a.variants[v].sensitivity, d.variants[v].sensitivity);
  }
}

}  // namespace
}  // namespace loopdyn::test
