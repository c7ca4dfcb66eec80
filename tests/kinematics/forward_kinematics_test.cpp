// Forward kinematics T_0_j of the MDH tree.
//
// Oracles: (1) hand-derived closed forms of frame origins for the four-bar and the KR 700 PA type;
// (2) a second, independent MDH implementation (Eigen, the six elementary transforms multiplied
// literally as T = Rz(beta) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d), seed eq. 2.3) for every robot
// file; (3) identities: orthonormal rotations, the (c, s) path equal to the angle path, jets equal
// to doubles in value and to finite differences in their derivatives.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/math/jet.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;
namespace fs = std::filesystem;

double constant(const Model& m, const std::string& name) {
  for (const Constant& c : m.constants)
    if (c.name == name) return c.value;
  ADD_FAILURE() << "no constant " << name;
  return 0;
}

/// Any q (not closed): revolute within [-pi, pi], prismatic within q_ref +- 0.2 m.
std::vector<double> random_q(const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-M_PI, M_PI), p(-0.2, 0.2);
  std::vector<double> q(static_cast<size_t>(m.n()));
  for (int i = 0; i < m.n(); ++i) q[i] = m.is_revolute(i) ? u(rng) : m.q_ref[i] + p(rng);
  return q;
}

/// The independent oracle: MDH of frame j, multiplied literally with Eigen.
Eigen::Isometry3d mdh(const Frame& f, double q) {
  using Eigen::AngleAxisd;
  using Eigen::Translation3d;
  using Eigen::Vector3d;
  double theta = f.theta.value, d = f.d.value;
  if (f.type == JointType::Revolute) theta += q + f.offset.value;
  if (f.type == JointType::Prismatic) d += q + f.offset.value;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T = T * AngleAxisd(f.beta.value, Vector3d::UnitZ()) * Translation3d(0, 0, f.b.value) *
      AngleAxisd(f.alpha.value, Vector3d::UnitX()) * Translation3d(f.a.value, 0, 0) *
      AngleAxisd(theta, Vector3d::UnitZ()) * Translation3d(0, 0, d);
  return T;
}

std::vector<Eigen::Isometry3d> oracle_fk(const Model& m, const std::vector<double>& q) {
  std::vector<Eigen::Isometry3d> T(m.frames.size(), Eigen::Isometry3d::Identity());
  for (size_t j = 1; j < m.frames.size(); ++j) {
    const Frame& f = m.frames[j];
    T[j] = T[f.pred] * mdh(f, f.coord >= 0 ? q[f.coord] : 0.0);
  }
  return T;
}

double pose_diff(const Pose<double>& A, const Eigen::Isometry3d& B) {
  double e = 0;
  for (int i = 0; i < 3; ++i) {
    e = std::max(e, std::abs(A.p[i] - B.translation()(i)));
    for (int k = 0; k < 3; ++k) e = std::max(e, std::abs(A.R(i, k) - B.linear()(i, k)));
  }
  return e;
}

std::string show(const Pose<double>& A) {
  std::string s;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) s += std::to_string(A.R(i, k)) + " ";
    s += "| " + std::to_string(A.p[i]) + "\n";
  }
  return s;
}

void expect_point(const Vec3<double>& got, double x, double y, double z, const std::string& what) {
  const double tol = 1e-12;  // a handful of products of O(1) numbers
  EXPECT_NEAR(got.x, x, tol) << what;
  EXPECT_NEAR(got.y, y, tol) << what;
  EXPECT_NEAR(got.z, z, tol) << what;
}

// ---------------------------------------------------------------------------------------------
// Hand-derived closed forms

TEST(ForwardKinematicsFourBar, FrameOriginsMatchPlaneGeometry) {
  const Model m = load_model(source_path("robots/fourbar.yaml"));
  const double AB = constant(m, "AB"), AD = constant(m, "AD"), BC = constant(m, "BC"), DC = constant(m, "DC");
  std::mt19937_64 rng(11);
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> q = random_q(m, rng);  // phi, rho, eta, xi (any, not closed)
    const double phi = q[0], rho = q[1], eta = q[2], xi = q[3];
    const auto T = forward_kinematics(m, q);
    ASSERT_EQ(T.size(), 6u);
    // frame 1 at A = origin, rotated by phi about z
    expect_point(T[1].p, 0, 0, 0, "A");
    EXPECT_NEAR(T[1].R(0, 0), std::cos(phi), 1e-15);
    EXPECT_NEAR(T[1].R(1, 0), std::sin(phi), 1e-15);
    // B = AB (cos phi, sin phi); the coupler's x axis at angle phi + rho + pi (offset pi)
    expect_point(T[2].p, AB * std::cos(phi), AB * std::sin(phi), 0, "B");
    const double th2 = phi + rho + M_PI;
    EXPECT_NEAR(T[2].R(0, 0), std::cos(th2), 1e-14);
    EXPECT_NEAR(T[2].R(1, 0), std::sin(th2), 1e-14);
    // D = (AD, 0) with the rocker at angle eta
    expect_point(T[3].p, AD, 0, 0, "D");
    // C on the coupler: B + BC (cos th2, sin th2); on the rocker: D + DC (cos eta, sin eta)
    expect_point(T[4].p, AB * std::cos(phi) + BC * std::cos(th2), AB * std::sin(phi) + BC * std::sin(th2), 0,
                 "C (coupler)");
    expect_point(T[5].p, AD + DC * std::cos(eta), DC * std::sin(eta), 0, "C (rocker)");
    // orientation of frame 4: angle th2 + xi; frame 5: eta
    EXPECT_NEAR(T[4].R(0, 0), std::cos(th2 + xi), 1e-14);
    EXPECT_NEAR(T[4].R(1, 0), std::sin(th2 + xi), 1e-14);
    EXPECT_NEAR(T[5].R(0, 1), -std::sin(eta), 1e-14);
    for (int j = 1; j <= 5; ++j) EXPECT_NEAR(T[j].R(2, 2), 1.0, 0) << "planar in x-y: frame " << j;
  }
}

TEST(ForwardKinematicsKr700, FrameOriginsMatchTable32) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const double T1A = constant(m, "T1A"), OT1 = constant(m, "OT1"), AB = constant(m, "AB"), BG = constant(m, "BG"),
               T1T2 = constant(m, "T1T2"), DT2 = constant(m, "DT2");
  std::mt19937_64 rng(12);
  for (int k = 0; k < 200; ++k) {
    const std::vector<double> q = random_q(m, rng);
    const double q1 = q[0], q2 = q[1], q3 = q[2];
    const double xi34 = q[m.coord_index("xi34")], eta16 = q[m.coord_index("eta16")];
    const auto T = forward_kinematics(m, q);
    const double c1 = std::cos(q1), s1 = std::sin(q1);
    expect_point(T[1].p, 0, 0, OT1, "frame 1 (column, T1)");
    // frame 2 (A): T1A along the column's x axis, axis z2 horizontal
    expect_point(T[2].p, T1A * c1, T1A * s1, OT1, "frame 2 (A)");
    expect_point(T[2].R.col(2), s1, -c1, 0, "z2 = R1 * (0, -1, 0)");
    // frame 3 (B): AB along x2 = (c1 cos q2, s1 cos q2, sin q2)
    const double r3 = T1A + AB * std::cos(q2);
    expect_point(T[3].p, c1 * r3, s1 * r3, OT1 + AB * std::sin(q2), "frame 3 (B)");
    // frame 4 (G): BG along x3, at angle q2 + q3 + pi in the arm plane
    const double a3 = q2 + q3 + M_PI;
    const double r4 = r3 + BG * std::cos(a3);
    expect_point(T[4].p, c1 * r4, s1 * r4, OT1 + AB * std::sin(q2) + BG * std::sin(a3), "frame 4 (G)");
    // x4 in the arm plane at angle a3 + xi34
    const double a4 = a3 + xi34;
    expect_point(T[4].R.col(0), c1 * std::cos(a4), s1 * std::cos(a4), std::sin(a4), "x4");
    // frame 6 (D): from T1: b = T1T2 along z1 (up), then x = -DT2 along x1
    expect_point(T[6].p, -DT2 * c1, -DT2 * s1, OT1 + T1T2, "frame 6 (D)");
    expect_point(T[6].R.col(0), c1 * std::cos(eta16), s1 * std::cos(eta16), std::sin(eta16), "x6");
  }
}

// ---------------------------------------------------------------------------------------------
// Per robot file

class FkRobot : public loopdyn::test::RobotFileTest {};

TEST_P(FkRobot, MatchesIndependentMdhProduct) {
  const Model& m = model_;
  std::mt19937_64 rng(21);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const std::vector<double> q = k == 0 ? m.q_ref : random_q(m, rng);
    const auto T = forward_kinematics(m, q);
    const auto O = oracle_fk(m, q);
    ASSERT_EQ(T.size(), O.size());
    for (size_t j = 0; j < T.size(); ++j) {
      const double e = pose_diff(T[j], O[j]);
      worst = std::max(worst, e);
      // up to ~16 chained transforms of O(1) size: rounding stays in the 1e-15 range
      ASSERT_LT(e, 1e-12) << "frame " << j << " sample " << k << "\nloopdyn:\n"
                          << show(T[j]) << "oracle:\n"
                          << O[j].matrix();
    }
  }
  RecordProperty("max_error", std::to_string(worst));
}

TEST_P(FkRobot, RotationsAreOrthonormal) {
  const Model& m = model_;
  std::mt19937_64 rng(22);
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const auto T = forward_kinematics(m, random_q(m, rng));
    for (size_t j = 0; j < T.size(); ++j) {
      const Mat3<double> RtR = T[j].R.transpose() * T[j].R;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) worst = std::max(worst, std::abs(RtR(a, b) - (a == b ? 1.0 : 0.0)));
      const double det = dot(T[j].R.col(0), cross(T[j].R.col(1), T[j].R.col(2)));
      ASSERT_NEAR(det, 1.0, 1e-12) << "frame " << j;
    }
  }
  EXPECT_LT(worst, 1e-12) << "max |R^T R - I|";
}

TEST_P(FkRobot, PoseInverseComposesToIdentity) {
  const Model& m = model_;
  std::mt19937_64 rng(23);
  const auto T = forward_kinematics(m, random_q(m, rng));
  for (size_t j = 0; j < T.size(); ++j) {
    const Pose<double> I = T[j] * T[j].inverse();
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(I.p[a], 0, 1e-12) << "frame " << j;
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(I.R(a, b), a == b ? 1.0 : 0.0, 1e-12) << "frame " << j;
    }
  }
}

// The state built by hand from (x, cos x, sin x) and the one from state_from_coordinates give
// bit-identical poses: the (c, s) path and the angle path are the same code.
TEST_P(FkRobot, CosSinStateEqualsCoordinateState) {
  const Model& m = model_;
  std::mt19937_64 rng(24);
  for (int k = 0; k < 50; ++k) {
    const std::vector<double> q = random_q(m, rng);
    CoordState<double> st(q.size());
    for (size_t i = 0; i < q.size(); ++i) {
      st[i].x = q[i];
      if (m.is_revolute(static_cast<int>(i))) {
        st[i].c = std::cos(q[i]);
        st[i].s = std::sin(q[i]);
      }
    }
    const auto A = forward_kinematics(m, st);
    const auto B = forward_kinematics(m, q);
    for (size_t j = 0; j < A.size(); ++j)
      for (int a = 0; a < 3; ++a) {
        ASSERT_EQ(A[j].p[a], B[j].p[a]) << "frame " << j;
        for (int b = 0; b < 3; ++b) ASSERT_EQ(A[j].R(a, b), B[j].R(a, b)) << "frame " << j;
      }
  }
}

// A TE solution carries (c, s) of the passive angles; evaluating the poses from those and from
// the DE angles must agree (the two scalar paths see the same configuration).
TEST_P(FkRobot, TeCosSinPathMatchesDeAnglePath) {
  const Model& m = model_;
  if (!m.has_explicit || m.loops.empty()) GTEST_SKIP() << "no explicit form";
  std::mt19937_64 rng(26);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    std::vector<double> q1 = active_part(m, m.q_ref);
    if (k > 0)
      for (int i = 0; i < m.n_active; ++i)
        if (m.limits[i]) q1[i] = std::uniform_real_distribution<double>((*m.limits[i])[0], (*m.limits[i])[1])(rng);
    CoordState<double> te, de;
    try {
      te = solve_explicit(m, q1, ExplicitMode::TE);
      de = solve_explicit(m, q1, ExplicitMode::DE);
    } catch (const NumericalError&) {
      continue;  // outside the workspace (covered by explicit_constraints_test)
    }
    std::vector<double> q(static_cast<size_t>(m.n()));
    for (int i = 0; i < m.n(); ++i) q[i] = de[i].x;
    const auto A = forward_kinematics(m, te);
    const auto B = forward_kinematics(m, q);
    for (size_t j = 0; j < A.size(); ++j) {
      Eigen::Isometry3d Bj = Eigen::Isometry3d::Identity();
      for (int a = 0; a < 3; ++a) {
        Bj.translation()(a) = B[j].p[a];
        for (int b = 0; b < 3; ++b) Bj.linear()(a, b) = B[j].R(a, b);
      }
      worst = std::max(worst, pose_diff(A[j], Bj));
      ASSERT_LT(pose_diff(A[j], Bj), 1e-12) << "frame " << j << "\nTE:\n" << show(A[j]) << "DE:\n" << show(B[j]);
    }
  }
  RecordProperty("max_error", std::to_string(worst));
}

// Jets: values bit-identical to the double evaluation; first and second derivatives of every
// frame position along q(t) = q + t qd + t^2/2 qdd agree with central differences.
TEST_P(FkRobot, JetDerivativesMatchFiniteDifferences) {
  const Model& m = model_;
  using J2d = Jet2<double>;
  std::mt19937_64 rng(25);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst1 = 0, worst2 = 0;
  for (int k = 0; k < 20; ++k) {
    const std::vector<double> q = random_q(m, rng);
    std::vector<double> qd(q.size()), qdd(q.size());
    for (size_t i = 0; i < q.size(); ++i) {
      qd[i] = u(rng);
      qdd[i] = u(rng);
    }
    std::vector<J2d> qj(q.size());
    for (size_t i = 0; i < q.size(); ++i) qj[i] = J2d(q[i], qd[i], qdd[i]);
    const auto TJ = forward_kinematics(m, state_from_coordinates(m, qj));
    const auto T0 = forward_kinematics(m, q);
    auto at = [&](double t) {
      std::vector<double> x(q.size());
      for (size_t i = 0; i < q.size(); ++i) x[i] = q[i] + t * qd[i] + 0.5 * t * t * qdd[i];
      return forward_kinematics(m, x);
    };
    const double h = 1e-4;
    const auto Tp = at(h), Tm = at(-h);
    for (size_t j = 0; j < T0.size(); ++j)
      for (int a = 0; a < 3; ++a) {
        ASSERT_EQ(TJ[j].p[a].v, T0[j].p[a]) << "jet value differs from double, frame " << j;
        const double d1 = (Tp[j].p[a] - Tm[j].p[a]) / (2 * h);
        const double d2 = (Tp[j].p[a] - 2 * T0[j].p[a] + Tm[j].p[a]) / (h * h);
        // central differences with h = 1e-4: truncation h^2/6 |x'''| ~ 1e-8, rounding
        // eps |x| / h^2 ~ 1e-8 for the second difference; 1e-6 leaves a margin of 100
        worst1 = std::max(worst1, std::abs(TJ[j].p[a].d1 - d1));
        worst2 = std::max(worst2, std::abs(TJ[j].p[a].d2 - d2));
        ASSERT_NEAR(TJ[j].p[a].d1, d1, 1e-6 * std::max(1.0, std::abs(d1))) << "frame " << j << " axis " << a;
        ASSERT_NEAR(TJ[j].p[a].d2, d2, 1e-5 * std::max(1.0, std::abs(d2))) << "frame " << j << " axis " << a;
      }
  }
  RecordProperty("max_d1_error", std::to_string(worst1));
  RecordProperty("max_d2_error", std::to_string(worst2));
}

INSTANTIATE_TEST_SUITE_P(Robots, FkRobot, testing::ValuesIn(robot_files()), param_name);

// Jet arithmetic against closed forms (the building block of exact rates).
TEST(Jet2, ElementaryFunctionsMatchClosedForms) {
  using J2d = Jet2<double>;
  // x(t) = 0.7 + 0.3 t + 0.5 (-0.2) t^2
  const J2d x(0.7, 0.3, -0.2);
  const J2d s = sin(x), c = cos(x), r = sqrt(x), a = atan2(x, J2d(1.3, -0.4, 0.25)), d = x / J2d(1.3, -0.4, 0.25);
  EXPECT_NEAR(s.d1, std::cos(0.7) * 0.3, 1e-15);
  EXPECT_NEAR(s.d2, std::cos(0.7) * -0.2 - std::sin(0.7) * 0.09, 1e-15);
  EXPECT_NEAR(c.d2, -std::sin(0.7) * -0.2 - std::cos(0.7) * 0.09, 1e-15);
  EXPECT_NEAR(r.d1, 0.3 / (2 * std::sqrt(0.7)), 1e-15);
  EXPECT_NEAR(r.d2, -0.2 / (2 * std::sqrt(0.7)) - 0.09 / (4 * std::pow(0.7, 1.5)), 1e-15);
  // atan2 and division against central differences of the double functions (h = 1e-4)
  auto yv = [](double t) { return 0.7 + 0.3 * t - 0.1 * t * t; };
  auto xv = [](double t) { return 1.3 - 0.4 * t + 0.125 * t * t; };
  const double h = 1e-4;
  auto f = [&](double t) { return std::atan2(yv(t), xv(t)); };
  auto g = [&](double t) { return yv(t) / xv(t); };
  EXPECT_NEAR(a.v, f(0), 1e-15);
  EXPECT_NEAR(a.d1, (f(h) - f(-h)) / (2 * h), 1e-8);
  EXPECT_NEAR(a.d2, (f(h) - 2 * f(0) + f(-h)) / (h * h), 1e-6);
  EXPECT_NEAR(d.d1, (g(h) - g(-h)) / (2 * h), 1e-8);
  EXPECT_NEAR(d.d2, (g(h) - 2 * g(0) + g(-h)) / (h * h), 1e-6);
}

}  // namespace
