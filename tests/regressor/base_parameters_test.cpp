// Base parameters: the numeric rank (Gautier) and the symbolic regrouping (Khalil & Bennis)
// agree for every robot and gravity case; Y_b X_b(X) == Y X at fresh states and random X; the
// base set does not depend on the sampling; the four-bar's expressions equal a hand derivation.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using loopdyn::test::param_name;
using loopdyn::test::robot_files;
using loopdyn::test::sample_q1;
using loopdyn::test::source_path;

class BaseParams : public loopdyn::test::RobotFileTest {};

TEST_P(BaseParams, SymbolicEqualsNumericAndReproducesTheTorques) {
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  for (GravityCase g : {GravityCase::File, GravityCase::General}) {
    const BaseParameterSet b = symbolic_base_parameters(m, g);
    EXPECT_EQ(b.base, b.numeric.rank);
    EXPECT_TRUE(b.agree);
    EXPECT_LT(b.torque_check, 1e-10);
    // independent check here: fresh states (other seed than the library's), random X
    std::mt19937_64 rng(12345);
    std::normal_distribution<double> nrm(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Model mg = g == GravityCase::File ? m : with_gravity(m, {3.0, -4.0, 7.5});  // any gravity vector
    for (int it = 0; it < 20; ++it) {
      const auto q1 = sample_q1(mg, rng);
      std::vector<double> qd1(q1.size()), qdd1(q1.size());
      for (size_t i = 0; i < q1.size(); ++i) {
        qd1[i] = u(rng);
        qdd1[i] = u(rng);
      }
      const ClosedState s = closed_state(mg, q1, qd1, qdd1, KinematicsMethod::IC);
      const Eigen::MatrixXd Y = regressor(mg, s, qd1, qdd1);
      Eigen::VectorXd X = P.values;
      for (Eigen::Index k = 0; k < X.size(); ++k) X[k] += nrm(rng) * (1 + std::abs(X[k]));
      const Eigen::VectorXd full = Y * X;
      const Eigen::VectorXd sym = base_regressor(b, Y) * base_values(m, b, X);
      const Eigen::VectorXd num = base_regressor(b.numeric, Y) * base_values(b.numeric, X);
      EXPECT_LT((sym - full).cwiseAbs().maxCoeff(), 1e-10 * (1 + full.cwiseAbs().maxCoeff()));
      EXPECT_LT((num - full).cwiseAbs().maxCoeff(), 1e-10 * (1 + full.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_P(BaseParams, BaseSetDoesNotDependOnTheSampling) {
  const Model& m = model_;
  for (GravityCase g : {GravityCase::File, GravityCase::General}) {
    NumericBaseOptions a, b;
    a.gravity = b.gravity = g;
    a.seed = 1;
    b.seed = 987654321;
    b.samples = 2 * default_samples(m);
    const NumericBase na = numeric_base_parameters(m, a), nb = numeric_base_parameters(m, b);
    EXPECT_EQ(na.rank, nb.rank);
    EXPECT_EQ(na.base, nb.base);
    // K is exact only when the rank is clear; a nearly degenerate geometry (flagged, see
    // RoundedTableAnglesMakeTheCountToleranceDependent) leaves it ill-conditioned
    if (na.clear) EXPECT_LT((na.K - nb.K).cwiseAbs().maxCoeff(), 1e-9 * (1 + na.K.cwiseAbs().maxCoeff()));
  }
}

TEST_P(BaseParams, GeneralGravityNeedsAtLeastAsManyParameters) {
  NumericBaseOptions f, g;
  g.gravity = GravityCase::General;
  EXPECT_LE(numeric_base_parameters(model_, f).rank, numeric_base_parameters(model_, g).rank);
}

INSTANTIATE_TEST_SUITE_P(Robots, BaseParams, testing::ValuesIn(robot_files()), param_name);

TEST(BaseParamsCounts, ShippedRobots) {
  // counts per robot and gravity case (the numeric rank decides; seed tables 4.3, 4.6, 4.8 agree,
  // seed table 4.10 claims 46 for the KR 700 PA)
  struct Expect {
    const char* file;
    int file_g, general_g;
  };
  for (const Expect& e : {Expect{"robots/fourbar.yaml", 8, 8}, Expect{"robots/parallelogram.yaml", 3, 3},
                          Expect{"robots/fourbar_rotating_base.yaml", 11, 11}, Expect{"robots/kr700pa.yaml", 22, 24},
                          Expect{"robots/mpl800.yaml", 25, 27}}) {
    const Model m = load_model(source_path(e.file));
    NumericBaseOptions f, g;
    g.gravity = GravityCase::General;
    EXPECT_EQ(numeric_base_parameters(m, f).rank, e.file_g) << e.file;
    EXPECT_EQ(numeric_base_parameters(m, g).rank, e.general_g) << e.file;
  }
}

TEST(BaseParamsCounts, ShippedRobotsAreFullySymbolic) {
  // every base parameter symbolic in the geometry (no numeric loop coefficients), both gravity
  // cases; the rounded-angle KR 700 variant is the documented exception (near-degenerate)
  for (const char* f : {"robots/fourbar.yaml", "robots/parallelogram.yaml", "robots/fourbar_rotating_base.yaml",
                        "robots/kr700pa.yaml", "robots/mpl800.yaml"}) {
    const Model m = load_model(source_path(f));
    for (GravityCase g : {GravityCase::File, GravityCase::General}) {
      const BaseParameterSet b = symbolic_base_parameters(m, g);
      EXPECT_TRUE(b.agree) << f;
      for (const BaseParameter& p : b.parameters) EXPECT_FALSE(p.numeric) << f << ": " << p.name;
    }
  }
}

TEST(BaseParamsFourBar, HandDerivedRegrouping) {
  // Tree rules: M2 moves to link 1 (ZZ1 += AB^2 M2, MX1 += AB M2). Cut joint C: a point mass m at
  // C belongs to the rocker (at DC on its x axis) and to the coupler (at BC): with m = MX3 / DC,
  // ZZ3 -= DC MX3, ZZ2 += BC^2 m, MX2 += BC m, and m joins M2 -> ZZ1 += AB^2 m, MX1 += AB m.
  const Model m = load_model(source_path("robots/fourbar.yaml"));
  const BaseParameterSet b = symbolic_base_parameters(m);
  ASSERT_EQ(b.base, 8);
  const double AB = 2, BC = 3, DC = 4;
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> nrm(0.0, 1.0);
  Eigen::VectorXd X(P.values.size());
  for (Eigen::Index k = 0; k < X.size(); ++k) X[k] = nrm(rng);
  auto x = [&](const std::string& n) { return X[std::find(P.names.begin(), P.names.end(), n) - P.names.begin()]; };
  const double mC = x("MX3") / DC;
  const std::map<std::string, double> expected = {{"ZZR1", x("ZZ1") + AB * AB * (x("M2") + mC)},
                                                  {"MXR1", x("MX1") + AB * (x("M2") + mC)},
                                                  {"MY1", x("MY1")},
                                                  {"ZZR2", x("ZZ2") + BC * BC * mC},
                                                  {"MXR2", x("MX2") + BC * mC},
                                                  {"MY2", x("MY2")},
                                                  {"ZZR3", x("ZZ3") - DC * x("MX3")},
                                                  {"MY3", x("MY3")}};
  const Eigen::VectorXd xb = base_values(m, b, X);
  for (size_t i = 0; i < b.parameters.size(); ++i) {
    const auto it = expected.find(b.parameters[i].name);
    ASSERT_NE(it, expected.end()) << b.parameters[i].name;
    EXPECT_NEAR(xb[static_cast<Eigen::Index>(i)], it->second, 1e-12)
        << it->first << " = " << b.parameters[i].expression;
    EXPECT_FALSE(b.parameters[i].numeric) << it->first;  // fully symbolic in the geometry
  }
}

TEST(BaseParamsKr700, RoundedTableAnglesMakeTheCountToleranceDependent) {
  const Model exact = load_model(source_path("robots/kr700pa.yaml"));
  const Model table = load_model(source_path("robots/kr700pa_table.yaml"));
  const NumericBase e = numeric_base_parameters(exact), t = numeric_base_parameters(table);
  EXPECT_TRUE(e.clear);
  EXPECT_TRUE(e.warnings.empty());
  EXPECT_FALSE(t.clear);
  ASSERT_FALSE(t.warnings.empty());
  EXPECT_NE(t.warnings[0].find("tolerance-dependent"), std::string::npos) << t.warnings[0];
  EXPECT_NE(t.warnings[0].find("treated as zero it is 22"), std::string::npos) << t.warnings[0];
  EXPECT_NE(t.warnings[0].find("parallel within"), std::string::npos) << t.warnings[0];
}

// Springs add their parameters to the base set where their columns are independent of the
// inertial ones. The fixture (tests/data/lifting_fourbar_springs.yaml): the gas spring's F and the
// linear spring's KL stand for themselves; that spring's K has the column of a combination of the
// rocker's first moments (its 1/2 K l^2 is linear in the rocker's cos and sin, like the rocker's
// weight), so K is dependent and regrouped, flagged as a numeric loop coefficient; the spring
// whose line passes through the crank's axis has constant length and zero columns (K_axial,
// KL_axial): unidentifiable, like any other zero column. The set is the one of the same robot
// without springs plus 2. The balanced KR 700 PA: 22 + F_balancer.
TEST(BaseParamsSprings, SpringParametersJoinTheBaseSetUnlessTheirColumnIsZeroOrDependent) {
  struct Case {
    const char* file;
    int added;
    std::vector<std::string> own, dependent, zero;
  };
  for (const Case& c : {Case{"tests/data/lifting_fourbar_springs.yaml",
                             2,
                             {"KL_balancer", "F_hydro"},
                             {"K_balancer"},
                             {"K_axial", "KL_axial"}},
                        Case{"robots/kr700pa_balanced.yaml", 1, {"F_balancer"}, {}, {}}}) {
    const Model m = load_model(source_path(c.file));
    Model bare = m;
    bare.springs.clear();
    const ParameterSet P = standard_parameters(m);
    const BaseParameterSet b = symbolic_base_parameters(m, GravityCase::File);
    const BaseParameterSet bb = symbolic_base_parameters(bare, GravityCase::File);
    EXPECT_TRUE(b.agree) << c.file;
    EXPECT_LT(b.torque_check, 1e-10) << c.file;
    EXPECT_EQ(b.base, bb.base + c.added) << c.file;
    std::vector<std::string> own;
    for (const BaseParameter& p : b.parameters) {
      const std::string& nm = P.names[static_cast<size_t>(p.position)];
      if (p.position < standard_parameter_count(bare)) continue;
      own.push_back(nm);
      EXPECT_EQ(p.name, nm);  // not regrouped
      EXPECT_TRUE((p.expression - b.symbols[static_cast<size_t>(p.position)]).is_zero()) << nm;
      EXPECT_EQ(p.value, P.values[p.position]) << nm;
    }
    EXPECT_EQ(own, c.own) << c.file;
    auto names = [&](const std::vector<int>& v) {
      std::vector<std::string> r;
      for (int k : v)
        if (k >= standard_parameter_count(bare)) r.push_back(P.names[static_cast<size_t>(k)]);
      return r;
    };
    EXPECT_EQ(names(b.numeric.dependent), c.dependent) << c.file;
    EXPECT_EQ(names(b.numeric.zero), c.zero) << c.file;
    // a dependent spring parameter appears in the expression of a regrouped base parameter
    for (const std::string& d : c.dependent) {
      const auto k = static_cast<size_t>(std::find(P.names.begin(), P.names.end(), d) - P.names.begin());
      int in = 0;
      for (const BaseParameter& p : b.parameters) in += p.expression.has(b.symbols[k]) ? 1 : 0;
      EXPECT_GE(in, 1) << d;
    }
  }
}

// Degenerate sizes: a model without standard parameters (no bodies, drives, payload or springs)
// and one whose only body sits on a frame fixed to the base (10 parameters, none acting) have 0
// base parameters, numerically and symbolically, and agree; nothing crashes on the empty matrices.
TEST(BaseParamsDegenerate, NoParametersAndNoActingParameterGiveAnEmptyBase) {
  const std::string geometry = R"(loopdyn: 1
name: four-bar without inertia
gravity: [0, -9.81, 0]
constants: {AB: 0.25, AD: 0.6, BC: 0.5, DC: 0.45}
frames:
  - {id: 1, pred: 0, joint: revolute, active: true, var: phi}
  - {id: 2, pred: 1, joint: revolute, active: false, var: rho, offset: pi, a: AB}
  - {id: 3, pred: 0, joint: revolute, active: false, var: eta, a: AD}
  - {id: 4, pred: 2, joint: revolute, active: false, var: xi, a: BC}
  - {id: 5, pred: 3, joint: fixed, a: DC, closes: 4}
)";
  const std::string tail =
      R"(reference: {q: [1.5707963267948966], passive: {rho: 1.9385552, eta: 1.8718390, xi: 1.5040802}}
limits: {phi: [-3.14159, 3.14159]}
)";
  const Model none = load_model_from_string(geometry + tail, "none.yaml");
  const Model idle = load_model_from_string(
      geometry + "  - {id: 6, pred: 0, joint: fixed, a: 0.1}\nbodies:\n  - {frame: 6, mass: 6, com: [0.1, 0, 0]}\n" +
          tail,
      "idle.yaml");
  for (const Model* m : {&none, &idle}) {
    const int p = standard_parameter_count(*m);
    EXPECT_EQ(p, m == &none ? 0 : 10);
    for (GravityCase g : {GravityCase::File, GravityCase::General}) {
      NumericBaseOptions o;
      o.gravity = g;
      const NumericBase nb = numeric_base_parameters(*m, o);
      EXPECT_EQ(nb.standard, p);
      EXPECT_EQ(nb.rank, 0);
      EXPECT_TRUE(nb.base.empty());
      EXPECT_TRUE(nb.dependent.empty());
      EXPECT_EQ(static_cast<int>(nb.zero.size()), p);
      EXPECT_EQ(base_values(nb, Eigen::VectorXd::Ones(p)).size(), 0);
      const BaseParameterSet b = symbolic_base_parameters(*m, g);
      EXPECT_EQ(b.base, 0);
      EXPECT_TRUE(b.parameters.empty());
      EXPECT_TRUE(b.agree);
      EXPECT_EQ(b.torque_check, 0.0);
      EXPECT_EQ(base_coefficients(*m, b).rows(), 0);
    }
  }
}

}  // namespace
