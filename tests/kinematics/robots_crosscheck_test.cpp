// Every shipped robot description (robots/*.yaml, enumerated at run time, plus the test fixtures
// in tests/data/) loads, has the expected structure, and closes at its reference.
//
// Oracles: the counts and classes of the known robots are taken from their defining tables
// (docs/domain.md, seed Tables 2.1, 3.1, 3.2); the rank of J is recomputed here by an SVD of
// the analytic Jacobian; the closure at the reference is re-evaluated from the frame poses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using namespace loopdyn::test;
namespace fs = std::filesystem;

std::string stem(const std::string& rel) { return fs::path(rel).stem().string(); }

const char* cls_name(LoopClass c) {
  switch (c) {
    case LoopClass::FourBar: return "FourBar";
    case LoopClass::Parallelogram: return "Parallelogram";
    default: return "General";
  }
}
const char* grashof_name(GrashofClass g) {
  switch (g) {
    case GrashofClass::Grashof: return "Grashof";
    case GrashofClass::ChangePoint: return "ChangePoint";
    case GrashofClass::NonGrashof: return "NonGrashof";
    default: return "NotApplicable";
  }
}

/// What the defining tables (or the fixture's own header comment) say about the known files.
struct LoopExpected {
  LoopClass cls;
  GrashofClass grashof;
  bool planar;
  ExplicitPlan::Kind plan;
};
struct Expected {
  int n_active, n_passive;
  std::vector<LoopExpected> loops;
};
const std::map<std::string, Expected>& expectations() {
  using K = ExplicitPlan::Kind;
  const LoopExpected para{LoopClass::Parallelogram, GrashofClass::ChangePoint, true, K::Parallelogram};
  static const std::map<std::string, Expected> e = {
      // Table 2.1: l = (4.5, 2, 3, 4), s + l = 6.5 < p + q = 7
      {"fourbar", {1, 3, {{LoopClass::FourBar, GrashofClass::Grashof, true, K::CircleCircle}}}},
      // seed 2.5.1: sides (0.3, 0.8, 0.3, 0.8): s + l = p + q
      {"parallelogram", {1, 3, {para}}},
      // Table 3.1 with the file's lengths (0.3, 1.0, 0.9, 0.6): 1.3 < 1.5
      {"fourbar_rotating_base", {2, 3, {{LoopClass::FourBar, GrashofClass::Grashof, true, K::CircleCircle}}}},
      // Table 3.2: 4 active, 6 passive, two parallelograms (sides 1.3/0.8 and 1.3/0.5)
      {"kr700pa", {4, 6, {para, para}}},
      // the same with a gas spring on axis 2 (the spring changes no kinematics)
      {"kr700pa_balanced", {4, 6, {para, para}}},
      // same table with the printed 4-digit angles: the side lengths are still equal
      {"kr700pa_table", {4, 6, {para, para}}},
      // MPL800 type: 4 active, 9 passive, 3 parallelograms
      {"mpl800", {4, 9, {para, para, para}}},
      // domain.md's DC: loop A-B-C-D becomes a non-Grashof four-bar (sides 0.67, 0.67, 1.1, 0.67)
      {"mpl800_dc_domain", {4, 9, {{LoopClass::FourBar, GrashofClass::NonGrashof, true, K::CircleCircle}, para, para}}},
      // one prismatic joint in the loop: no four pivots, circle-circle (active s) / circle-line
      {"prismatic_fourbar", {1, 3, {{LoopClass::General, GrashofClass::NotApplicable, true, K::CircleCircle}}}},
      {"slider_crank", {1, 3, {{LoopClass::General, GrashofClass::NotApplicable, true, K::CircleLine}}}},
      // spatial 4R: 6 equations of rank 3, no explicit form
      {"bennett", {1, 3, {{LoopClass::General, GrashofClass::NotApplicable, false, K::None}}}},
  };
  return e;
}

const char* plan_name(ExplicitPlan::Kind k) {
  switch (k) {
    case ExplicitPlan::Kind::CircleCircle: return "CircleCircle";
    case ExplicitPlan::Kind::CircleLine: return "CircleLine";
    case ExplicitPlan::Kind::Parallelogram: return "Parallelogram";
    default: return "None";
  }
}

class RobotFile : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    path_ = source_path(GetParam());
    ASSERT_TRUE(file_exists(GetParam()));
  }
  std::string path_;
};

TEST_P(RobotFile, LoadsWithoutError) {
  Model m;
  ASSERT_NO_THROW(m = load_model(path_)) << path_;
  EXPECT_GE(m.n_active, 1);
  EXPECT_EQ(m.n(), static_cast<int>(m.coord_frame.size()));
  EXPECT_EQ(m.q_ref.size(), static_cast<size_t>(m.n()));
  // every moving frame has exactly one coordinate, actives first in frame order
  int moving = 0;
  for (const Frame& f : m.frames)
    if (f.id > 0 && f.type != JointType::Fixed) {
      ++moving;
      ASSERT_GE(f.coord, 0);
      EXPECT_EQ(m.coord_frame[f.coord], f.id);
      EXPECT_EQ(f.active, f.coord < m.n_active) << "frame " << f.id;
    }
  EXPECT_EQ(moving, m.n());
  int neq = 0;
  for (const Loop& L : m.loops) neq += L.n_eq;
  EXPECT_EQ(neq, m.n_constraint_eq);
}

TEST_P(RobotFile, KnownRobotHasTheTableStructure) {
  const Model m = load_model(path_);
  const auto it = expectations().find(stem(GetParam()));
  if (it == expectations().end()) GTEST_SKIP() << "no table expectations for " << GetParam();
  const Expected& e = it->second;
  EXPECT_EQ(m.n_active, e.n_active);
  EXPECT_EQ(m.n_passive, e.n_passive);
  ASSERT_EQ(m.loops.size(), e.loops.size());
  bool all_explicit = true;
  for (size_t i = 0; i < e.loops.size(); ++i) {
    const Loop& L = m.loops[i];
    const LoopExpected& x = e.loops[i];
    const std::string where = "loop " + std::to_string(i + 1) + " (frame " + std::to_string(L.closing) +
                              " closes frame " + std::to_string(L.target) + ")";
    EXPECT_EQ(L.planar, x.planar) << where;
    EXPECT_EQ(L.n_eq, x.planar ? 3 : 6) << where;
    EXPECT_EQ(L.cls, x.cls) << where << " is " << cls_name(L.cls) << ", expected " << cls_name(x.cls);
    EXPECT_EQ(L.grashof, x.grashof) << where << " is " << grashof_name(L.grashof) << ", expected "
                                    << grashof_name(x.grashof) << " (" << L.grashof_detail << ")";
    EXPECT_EQ(L.plan.kind, x.plan) << where << " plan " << plan_name(L.plan.kind) << ", expected " << plan_name(x.plan)
                                   << " " << L.plan.reason;
    if (x.cls != LoopClass::General) {
      EXPECT_EQ(L.vertices.size(), 4u) << where;
    }
    all_explicit = all_explicit && x.plan != ExplicitPlan::Kind::None;
  }
  EXPECT_EQ(m.has_explicit, all_explicit);
}

TEST_P(RobotFile, FourBarSidesAreTheTableLengths) {
  const Model m = load_model(path_);
  const std::string s = stem(GetParam());
  std::vector<std::vector<double>> expected;  // sorted side lengths per loop
  if (s == "fourbar") expected = {{2, 3, 4, 4.5}};
  else if (s == "parallelogram") expected = {{0.3, 0.3, 0.8, 0.8}};
  else if (s == "kr700pa" || s == "kr700pa_table") expected = {{0.8, 0.8, 1.3, 1.3}, {0.5, 0.5, 1.3, 1.3}};
  else if (s == "fourbar_rotating_base") expected = {{0.3, 0.6, 0.9, 1.0}};
  else if (s == "mpl800") {
    // AB = ML = DC = 1.1 (HybrDyn's value of DC), DA = BC = AM = BL = 0.3 sqrt(5), BE = GP = 0.2 sqrt(2)
    const double r5 = 0.3 * std::sqrt(5.0), r2 = 0.2 * std::sqrt(2.0);
    expected = {{r5, r5, 1.1, 1.1}, {r5, r5, 1.1, 1.1}, {r2, r2, 1.2, 1.2}};
  } else GTEST_SKIP() << "no side lengths on record for " << GetParam();
  ASSERT_EQ(m.loops.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    std::vector<double> got = m.loops[i].sides;
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], expected[i][k], 1e-12) << "loop " << i + 1 << " side " << k;
  }
}

TEST_P(RobotFile, MobilityMatchesTheActiveCoordinates) {
  const Model m = load_model(path_);
  if (m.loops.empty()) GTEST_SKIP() << "open chain";
  const Eigen::MatrixXd J = constraint_jacobian(m, m.q_ref);
  ASSERT_EQ(J.rows(), m.n_constraint_eq);
  ASSERT_EQ(J.cols(), m.n());
  // independent rank: SVD of J and of J2 with a relative threshold far from both ends
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto sv = svd.singularValues();
  const int rank = static_cast<int>((sv.array() > 1e-8 * sv(0)).count());
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd2(J.rightCols(m.n_passive));
  const auto sv2 = svd2.singularValues();
  const int rank2 = static_cast<int>((sv2.array() > 1e-8 * sv2(0)).count());
  EXPECT_EQ(rank, m.n_passive) << "singular values of J:\n" << sv.transpose();
  EXPECT_EQ(rank2, m.n_passive) << "singular values of J2:\n" << sv2.transpose();
  EXPECT_EQ(m.constraint_rank, m.n_passive);
  EXPECT_EQ(m.passive_rank, m.n_passive);
  EXPECT_EQ(m.constraint_rank, rank);
}

TEST_P(RobotFile, ReferenceClosesAfterRefinement) {
  const Model m = load_model(path_);
  if (m.loops.empty()) GTEST_SKIP() << "open chain";
  const Eigen::VectorXd h = constraint_residual(m, m.q_ref);
  EXPECT_LT(h.cwiseAbs().maxCoeff(), 1e-12) << "h(q_ref) = " << h.transpose();
  // 6-D closure of each loop from the frame poses, independent of the planar residual form
  const auto T0 = forward_kinematics(m, m.q_ref);
  for (const Loop& L : m.loops) {
    const Pose<double>& A = T0[L.closing];
    const Pose<double>& B = T0[L.target];
    double err = 0;
    for (int i = 0; i < 3; ++i) {
      err = std::max(err, std::abs(A.p[i] - B.p[i]));
      for (int j = 0; j < 3; ++j) err = std::max(err, std::abs(A.R(i, j) - B.R(i, j)));
    }
    EXPECT_LT(err, 1e-12) << "loop " << L.index + 1 << " (frame " << L.closing << " closes frame " << L.target << ")";
  }
  // the refinement stays within the documented 0.01 of what the file says
  for (int c = m.n_active; c < m.n(); ++c) EXPECT_LE(std::abs(m.q_ref[c] - m.q_ref_given[c]), 0.01) << m.coord_name[c];
  for (int c = 0; c < m.n_active; ++c) EXPECT_EQ(m.q_ref[c], m.q_ref_given[c]) << m.coord_name[c];
}

TEST_P(RobotFile, ReferenceLiesWithinTheLimits) {
  const Model m = load_model(path_);
  ASSERT_EQ(m.limits.size(), static_cast<size_t>(m.n_active));
  for (int i = 0; i < m.n_active; ++i)
    if (m.limits[i]) {
      EXPECT_GE(m.q_ref[i], (*m.limits[i])[0]) << m.coord_name[i];
      EXPECT_LE(m.q_ref[i], (*m.limits[i])[1]) << m.coord_name[i];
    }
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotFile, testing::ValuesIn(robot_files()), param_name);

// The directory scan found the two robots that exist since the first commit (guards against an
// empty parameter list silently passing).
TEST(RobotFiles, ScanFindsTheShippedRobots) {
  const auto v = robot_files();
  EXPECT_NE(std::find(v.begin(), v.end(), "robots/fourbar.yaml"), v.end());
  EXPECT_NE(std::find(v.begin(), v.end(), "robots/kr700pa.yaml"), v.end());
}

}  // namespace
