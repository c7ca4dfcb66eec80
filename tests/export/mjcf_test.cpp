// The MuJoCo export (export/mjcf.hpp) checked by MuJoCo itself (libmujoco 2.2): every shipped
// robot loads; MuJoCo's forward kinematics at the reference and at random closed poses equals
// loopdyn's, and its loop constraints are satisfied there; its inertias are the standard
// parameters; its inverse dynamics projected by loopdyn's W = dq/dq1 is loopdyn's tau1; and
// driving the palletizers open loop with loopdyn's feedforward reproduces their palletizing cycle
// (docs/mujoco.md).

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <fmt/format.h>

#include "export/mujoco_support.hpp"
#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/export/mjcf.hpp"
#include "loopdyn/kinematics/forward_kinematics.hpp"
#include "loopdyn/model/inertia.hpp"
#include "loopdyn/model/parameters.hpp"
#include "loopdyn/study/trajectories.hpp"
#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace loopdyn;
using loopdyn::test::equality_residual;
using loopdyn::test::load_mujoco;
using loopdyn::test::Mj;
using loopdyn::test::set_state;
using loopdyn::test::source_path;

constexpr double kPoseTolerance = 1e-9;  // m and (rotation matrix entries) 1
constexpr int kRandomPoses = 20;

Model load_robot(const std::string& param) {
  if (param == "generated:spatial7r") return load_model_from_string(test::spatial_7r_yaml(), "spatial7r.yaml");
  return load_model(source_path(param));
}

KinematicsMethod method_of(const Model& m) { return m.has_explicit ? KinematicsMethod::TE : KinematicsMethod::IC; }

/// A closed state with the active values it was solved for.
struct Sample {
  std::vector<double> q1, qd1, qdd1;
  ClosedState s;
};

/// The reference at rest, then `count` random closed states (q1 within the limits, qd1 in [-1, 1],
/// qdd1 in [-2, 2]); draws whose loops do not close are skipped.
std::vector<Sample> closed_samples(const Model& m, int count, std::uint64_t seed) {
  std::vector<Sample> v;
  const auto n1 = static_cast<size_t>(m.n_active);
  Sample ref;
  ref.q1 = test::active_part(m, m.q_ref);
  ref.qd1.assign(n1, 0.0);
  ref.qdd1.assign(n1, 0.0);
  ref.s = closed_state(m, ref.q1, ref.qd1, ref.qdd1, KinematicsMethod::IC);
  v.push_back(ref);
  std::mt19937_64 rng(seed);
  for (int tries = 0; static_cast<int>(v.size()) <= count && tries < 50 * count; ++tries) {
    Sample s;
    s.q1 = test::sample_q1(m, rng);
    s.qd1 = test::uniform(n1, 1.0, rng);
    s.qdd1 = test::uniform(n1, 2.0, rng);
    try {
      s.s = closed_state(m, s.q1, s.qd1, s.qdd1, method_of(m));
    } catch (const NumericalError&) {
      continue;
    }
    v.push_back(std::move(s));
  }
  EXPECT_EQ(static_cast<int>(v.size()), count + 1) << m.name << ": too few random poses close";
  return v;
}

/// W restricted to MuJoCo's coordinates (nv x n1): the rows of the joints MuJoCo has.
Eigen::MatrixXd mujoco_W(const MjcfModel& e, const ClosedState& s) {
  Eigen::MatrixXd W(static_cast<Eigen::Index>(e.qpos_coord.size()), s.W.cols());
  for (size_t k = 0; k < e.qpos_coord.size(); ++k) W.row(static_cast<Eigen::Index>(k)) = s.W.row(e.qpos_coord[k]);
  return W;
}

int id_of(const Mj& mj, mjtObj type, const std::string& name) {
  const int id = mj_name2id(mj.m, type, name.c_str());
  EXPECT_GE(id, 0) << "no MuJoCo object '" << name << "'";
  return id;
}

/// max over all frames of the differences of position and rotation entries between MuJoCo's
/// sites (and bodies) and loopdyn's T_0_j at MuJoCo's current kinematics.
double pose_error(const Model& model, const MjcfModel& e, const Mj& mj, const std::vector<double>& q) {
  const auto T = forward_kinematics(model, std::span<const double>(q));
  double err = 0;
  const auto compare = [&](const Pose<double>& P, const mjtNum* pos, const mjtNum* mat) {
    for (int r = 0; r < 3; ++r) {
      err = std::max(err, std::abs(P.p[r] - pos[r]));
      for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(P.R(r, c) - mat[3 * r + c]));
    }
  };
  for (size_t j = 1; j < model.frames.size(); ++j) {
    const int site = id_of(mj, mjOBJ_SITE, e.frame_site[j]);
    if (site >= 0) compare(T[j], mj.d->site_xpos + 3 * site, mj.d->site_xmat + 9 * site);
    if (!e.frame_body[j].empty()) {
      const int body = id_of(mj, mjOBJ_BODY, e.frame_body[j]);
      if (body >= 0) compare(T[j], mj.d->xpos + 3 * body, mj.d->xmat + 9 * body);
    }
  }
  return err;
}

/// X without what MuJoCo's model has in another form or not at all: Coulomb friction (MuJoCo's
/// frictionloss is a soft constraint, disabled for the comparison) and gas springs (left out).
Eigen::VectorXd comparable_parameters(const Model& m) {
  ParameterSet ps = standard_parameters(m);
  for (size_t k = 0; k < ps.names.size(); ++k)
    if (ps.names[k].rfind("FC", 0) == 0 || ps.names[k].rfind("F_", 0) == 0) ps.values[static_cast<Eigen::Index>(k)] = 0;
  return ps.values;
}

struct Deviation {
  double pose = 0, residual = 0, tau_free = 0, tau_constrained = 0;
  bool massless_bodies = false;  ///< bodies without mass got MjcfOptions::massless_mass (an approximation)
};

/// The checks of one exported model at the reference and at random closed states: poses and
/// loop residual after mj_forward, and mj_inverse projected by W (relative to 1 + max |tau1|),
/// without (tau_free) and with (tau_constrained) the equality constraints.
Deviation check_against_loopdyn(const Model& model, const std::string& label) {
  const MjcfModel e = export_mjcf(model);
  const auto mj = load_mujoco(e.xml, label);
  Deviation dev;
  if (!mj) return dev;
  for (const std::string& w : e.warnings)
    dev.massless_bodies = dev.massless_bodies || w.find("carries no mass") != std::string::npos;
  const Eigen::VectorXd X = comparable_parameters(model);
  for (const Sample& s : closed_samples(model, kRandomPoses, 20260601)) {
    set_state(e, mj->d, s.s);
    mj_forward(mj->m, mj->d);
    dev.pose = std::max(dev.pose, pose_error(model, e, *mj, s.s.q));
    dev.residual = std::max(dev.residual, equality_residual(mj->d));
    // tau1 = W^T (M qacc + bias - passive [- J^T f]): the constraint forces do no work along W
    Eigen::VectorXd tau = inverse_dynamics(model, X, s.s, s.qd1, s.qdd1);
    // a coupled drive's rotor inertia IA speed speed^T reaches MuJoCo 2.2.2 on the diagonal only
    // (export_mjcf's documented approximation): its cross terms are taken out of loopdyn's forces
    for (const Drive& d : model.drives) {
      const double ia = d.gear_ratio * d.gear_ratio * d.rotor_inertia;
      const Eigen::Map<const Eigen::VectorXd> speed(d.speed.data(), model.n_active);
      const Eigen::Map<const Eigen::VectorXd> qdd1(s.qdd1.data(), model.n_active);
      Eigen::MatrixXd cross = ia * speed * speed.transpose();
      cross.diagonal().setZero();
      tau -= cross * qdd1;
    }
    const Eigen::MatrixXd W = mujoco_W(e, s.s);
    for (const bool with_constraints : {false, true}) {
      mj->m->opt.disableflags = mjDSBL_FRICTIONLOSS | (with_constraints ? 0 : mjDSBL_EQUALITY);
      set_state(e, mj->d, s.s);
      mj_inverse(mj->m, mj->d);
      const Eigen::VectorXd f = Eigen::Map<const Eigen::VectorXd>(mj->d->qfrc_inverse, mj->m->nv);
      const double rel = (W.transpose() * f - tau).cwiseAbs().maxCoeff() / (1 + tau.cwiseAbs().maxCoeff());
      (with_constraints ? dev.tau_constrained : dev.tau_free) =
          std::max(with_constraints ? dev.tau_constrained : dev.tau_free, rel);
    }
    mj->m->opt.disableflags = 0;
  }
  return dev;
}

// ---------------------------------------------------------------------------------------------
// Every robot

std::vector<std::string> export_robots() {
  std::vector<std::string> v = test::robot_files();
  v.push_back("generated:spatial7r");
  return v;
}

class MjcfRobotTest : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam().rfind("generated:", 0) != 0) ASSERT_TRUE(test::file_exists(GetParam()));
    model_ = load_robot(GetParam());
  }
  Model model_;
};

TEST_P(MjcfRobotTest, LoadsWithItsMapsAndTheReferenceAsKeyframe) {
  const MjcfModel e = export_mjcf(model_);
  const auto mj = load_mujoco(e.xml, test::param_name({GetParam(), 0}));
  ASSERT_TRUE(mj);
  int folded = 0;
  for (const MjcfLoop& l : e.loops) folded += l.folded_coord >= 0;
  EXPECT_EQ(mj->m->nq, model_.n() - folded);
  EXPECT_EQ(mj->m->nv, mj->m->nq);
  EXPECT_EQ(mj->m->nu, model_.n_active);
  ASSERT_EQ(static_cast<int>(e.qpos_coord.size()), mj->m->nq);
  ASSERT_GE(mj->m->nkey, 1);
  for (int k = 0; k < mj->m->nq; ++k) {
    const int c = e.qpos_coord[static_cast<size_t>(k)];
    EXPECT_EQ(e.coord_qpos[static_cast<size_t>(c)], k);
    EXPECT_EQ(id_of(*mj, mjOBJ_JOINT, model_.coord_name[static_cast<size_t>(c)]), k);  // one dof per joint
    EXPECT_DOUBLE_EQ(mj->m->key_qpos[k], model_.q_ref[static_cast<size_t>(c)]);
    EXPECT_DOUBLE_EQ(mj->m->qpos0[k], model_.q_ref[static_cast<size_t>(c)]);
  }
  for (int i = 0; i < model_.n_active; ++i) {
    EXPECT_EQ(mj->m->actuator_trnid[2 * i], id_of(*mj, mjOBJ_JOINT, model_.coord_name[static_cast<size_t>(i)]));
    EXPECT_EQ(mj->m->actuator_gear[6 * i], 1.0);
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(mj->m->opt.gravity[k], model_.gravity[k]);
  // every folded coordinate is a passive cut joint
  for (const MjcfLoop& l : e.loops)
    if (l.folded_coord >= 0) EXPECT_GE(l.folded_coord, model_.n_active);
}

TEST_P(MjcfRobotTest, InertiaIsTheStandardParameters) {
  const MjcfModel e = export_mjcf(model_);
  const auto mj = load_mujoco(e.xml, test::param_name({GetParam(), 0}) + "_inertia");
  ASSERT_TRUE(mj);
  const ParameterSet ps = standard_parameters(model_);
  for (size_t b = 0; b < model_.bodies.size(); ++b) {
    const int f = model_.bodies[b].frame;
    const Eigen::Matrix<double, 10, 1> x = ps.values.segment<10>(static_cast<Eigen::Index>(10 * b));
    if (x.isZero()) continue;
    ASSERT_FALSE(e.frame_body[static_cast<size_t>(f)].empty()) << "frame " << f << " has mass but no body";
    const int id = id_of(*mj, mjOBJ_BODY, e.frame_body[static_cast<size_t>(f)]);
    ASSERT_GE(id, 0);
    // back from MuJoCo's principal form to the standard parameters about the frame origin
    const double m = mj->m->body_mass[id];
    const Eigen::Vector3d c(mj->m->body_ipos + 3 * id);
    const mjtNum* q = mj->m->body_iquat + 4 * id;
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
    const Eigen::Matrix3d Jc = R * Eigen::Vector3d(mj->m->body_inertia + 3 * id).asDiagonal() * R.transpose();
    const StandardParameters back = standard_from_com(m, c, Jc);
    const double tol = 1e-12 * (1 + x.cwiseAbs().maxCoeff()) + 3e-10;  // + MjcfOptions::inertia_floor
    EXPECT_LT((back - x).cwiseAbs().maxCoeff(), tol) << model_.bodies[b].name << ":\n"
                                                     << back.transpose() << "\n"
                                                     << x.transpose();
  }
}

TEST_P(MjcfRobotTest, KinematicsAndInverseDynamicsAgreeWithLoopdyn) {
  const Deviation dev = check_against_loopdyn(model_, test::param_name({GetParam(), 0}) + "_check");
  std::cout << fmt::format("{}: max pose error {:.2e}, loop residual {:.2e}, W^T qfrc_inverse - tau1 {:.2e} "
                           "(constraints off), {:.2e} (on), relative\n",
                           GetParam(), dev.pose, dev.residual, dev.tau_free, dev.tau_constrained);
  EXPECT_LT(dev.pose, kPoseTolerance);
  EXPECT_LT(dev.residual, kPoseTolerance);
  // the 7R chain has no bodies at all: MuJoCo's needs 1e-9 kg each, whose weight is the difference
  const double tau_tolerance = dev.massless_bodies ? 1e-7 : 1e-9;
  EXPECT_LT(dev.tau_free, tau_tolerance);
  EXPECT_LT(dev.tau_constrained, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Robots, MjcfRobotTest, testing::ValuesIn(export_robots()), test::param_name);

// ---------------------------------------------------------------------------------------------
// The other ways to export

TEST(MjcfExport, ACutJointWithMassIsAWeld) {
  // the four-bar with a body on the cut joint's frame 4: nothing to fold, the loop is welded
  std::string text = test::slurp(source_path("robots/fourbar.yaml"));
  text = test::with(text, "reference:",
                    "  - {frame: 4, name: pin, mass: 2, com: [0.05, 0.01, 0], inertia_com: {xx: 0.01, yy: 0.02, "
                    "zz: 0.025, xy: 0.001}}\nreference:");
  const Model m = load_model_from_string(text, "fourbar_pin.yaml");
  const MjcfModel e = export_mjcf(m);
  ASSERT_EQ(e.loops.size(), 1u);
  EXPECT_EQ(e.loops[0].kind, MjcfLoop::Kind::Weld);
  EXPECT_EQ(e.loops[0].folded_coord, -1);
  const Deviation dev = check_against_loopdyn(m, "fourbar_pin");
  std::cout << fmt::format("weld: pose {:.2e}, residual {:.2e}, tau {:.2e} / {:.2e}\n", dev.pose, dev.residual,
                           dev.tau_free, dev.tau_constrained);
  EXPECT_LT(dev.pose, kPoseTolerance);
  EXPECT_LT(dev.residual, kPoseTolerance);
  EXPECT_LT(dev.tau_free, 1e-9);
  EXPECT_LT(dev.tau_constrained, 1e-7);
}

TEST(MjcfExport, FoldsTheCutJointsOfTheShippedRobots) {
  // planar loops: one connect; the spatial Bennett loop (cut before its closing frame) and the 7R: two
  const Model kr = load_model(source_path("robots/kr700pa.yaml"));
  const MjcfModel e = export_mjcf(kr);
  ASSERT_EQ(e.loops.size(), 2u);
  for (const MjcfLoop& l : e.loops) {
    EXPECT_EQ(l.kind, MjcfLoop::Kind::ConnectAtTarget);
    EXPECT_EQ(l.connects, 1);
  }
  EXPECT_EQ(kr.coord_name[static_cast<size_t>(e.loops[0].folded_coord)], "eta79");
  EXPECT_EQ(kr.coord_name[static_cast<size_t>(e.loops[1].folded_coord)], "xi410");
  const MjcfModel b = export_mjcf(load_model(source_path("tests/data/bennett.yaml")));
  ASSERT_EQ(b.loops.size(), 1u);
  EXPECT_EQ(b.loops[0].kind, MjcfLoop::Kind::ConnectAtClosing);
  EXPECT_EQ(b.loops[0].connects, 2);
  EXPECT_TRUE(b.warnings.empty());
}

TEST(MjcfExport, GasSpringsAreLeftOutWithAWarningLinearOnesAreTendons) {
  const MjcfModel e = export_mjcf(load_model(source_path("robots/kr700pa_balanced.yaml")));
  ASSERT_EQ(e.warnings.size(), 1u);
  EXPECT_NE(e.warnings[0].find("gas spring 'balancer' is left out"), std::string::npos) << e.warnings[0];
  EXPECT_NE(e.xml.find("<!-- warning: gas spring 'balancer'"), std::string::npos);
  EXPECT_EQ(e.xml.find("<tendon>"), std::string::npos);
  const MjcfModel s = export_mjcf(load_model(source_path("tests/data/lifting_fourbar_springs.yaml")));
  EXPECT_NE(s.xml.find("<spatial name=\"balancer\" stiffness=\"2000\" springlength=\"0.3\""), std::string::npos)
      << s.xml;
  EXPECT_NE(s.xml.find("<spatial name=\"axial\""), std::string::npos);
  EXPECT_EQ(s.xml.find("<spatial name=\"hydro\""), std::string::npos);
}

// A coupled drive (motor 6 turns with joints 5 and 6: s = q6 + q5): its friction acts along s, as a
// fixed tendon's damping and frictionloss with the coefficients of its speed; its rotor inertia
// reaches the joint armatures as IA speed_a^2, the cross term is left out with a warning (MuJoCo
// 2.2.2 has no tendon armature). The inverse dynamics then agree with loopdyn's without that cross
// term to rounding (KinematicsAndInverseDynamicsAgreeWithLoopdyn); before, the export put the whole
// drive on joint 6 (8 % off on the coupled KR 700 PA).
TEST(MjcfExport, ACoupledDriveIsAFixedTendonWithItsArmatureOnTheDiagonal) {
  const Model m = load_model(source_path("tests/data/coupled_wrist.yaml"));
  const MjcfModel e = export_mjcf(m);
  const auto mj = load_mujoco(e.xml, "coupled_wrist_tendon");
  ASSERT_TRUE(mj);
  const Drive* d6 = nullptr;
  for (const Drive& d : m.drives)
    if (m.coord_name[static_cast<size_t>(d.coord)] == "q6") d6 = &d;
  ASSERT_NE(d6, nullptr);
  const int t = id_of(*mj, mjOBJ_TENDON, "drive q6");
  ASSERT_GE(t, 0) << e.xml;
  EXPECT_EQ(mj->m->tendon_damping[t], d6->viscous);
  EXPECT_EQ(mj->m->tendon_frictionloss[t], d6->coulomb);
  EXPECT_EQ(mj->m->tendon_num[t], 2);
  for (int k = 0; k < mj->m->tendon_num[t]; ++k) {
    const int adr = mj->m->tendon_adr[t] + k, joint = mj->m->wrap_objid[adr];
    const std::string name = mj_id2name(mj->m, mjOBJ_JOINT, joint);
    const int coord =
        static_cast<int>(std::find(m.coord_name.begin(), m.coord_name.end(), name) - m.coord_name.begin());
    EXPECT_EQ(mj->m->wrap_prm[adr], d6->speed[static_cast<size_t>(coord)]) << name;
  }
  const int q6 = id_of(*mj, mjOBJ_JOINT, "q6");
  EXPECT_EQ(mj->m->dof_frictionloss[q6], 0.0);  // the coupled drive's friction is the tendon's only
  EXPECT_EQ(mj->m->dof_damping[q6], 0.0);
  const double ia = d6->gear_ratio * d6->gear_ratio * d6->rotor_inertia;
  EXPECT_NEAR(mj->m->dof_armature[q6], ia, 1e-15 * ia);
  bool warned = false;
  for (const std::string& w : e.warnings)
    warned = warned || w.find("the drive of 'q6' is coupled") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(MjcfExport, NamesAreEscapedAndUniqueAndTheHeaderIsAComment) {
  std::string text = test::slurp(source_path("robots/fourbar.yaml"));
  text = test::with(text, "name: crank AB", "name: \"link <A&B>\"");
  text = test::with(text, "name: coupler BC", "name: \"link <A&B>\"");
  text = test::with(text, "name: rocker DC", "name: world");
  const Model m = load_model_from_string(text, "names.yaml");
  MjcfOptions o;
  o.header = {"Generated by loopdyn -- a test"};
  const MjcfModel e = export_mjcf(m, o);
  EXPECT_EQ(e.xml.rfind("<!-- Generated by loopdyn - - a test -->\n", 0), 0u) << e.xml.substr(0, 80);
  const auto mj = load_mujoco(e.xml, "names");
  ASSERT_TRUE(mj);
  EXPECT_EQ(e.frame_body[1], "link <A&B>");
  EXPECT_EQ(e.frame_body[2], "link <A&B> (frame 2)");
  EXPECT_EQ(e.frame_body[3], "world (frame 3)");
  for (int j = 1; j <= 3; ++j) EXPECT_EQ(id_of(*mj, mjOBJ_BODY, e.frame_body[static_cast<size_t>(j)]), j);
}

TEST(MjcfExport, AnImpossibleInertiaIsRefusedNamingTheBody) {
  std::string text = test::slurp(source_path("robots/fourbar.yaml"));
  text = test::with(text, "{xx: 0.35, yy: 13.5, zz: 13.6,", "{xx: 0.35, yy: 13.5, zz: 15.6,");
  const Model m = load_model_from_string(text, "bad_inertia.yaml");
  try {
    export_mjcf(m);
    ADD_FAILURE() << "exported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 'crank AB' (frame 1)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not physically possible"), std::string::npos) << e.what();
  }
  MjcfOptions o;
  o.integrator = "Verlet";
  EXPECT_THROW(export_mjcf(load_model(source_path("robots/fourbar.yaml")), o), InputError);
}

/// A serial chain of `n` revolute frames with a body each (a description text).
std::string chain_yaml(int n) {
  std::string y = "loopdyn: 1\nname: chain\nframes:\n";
  for (int j = 1; j <= n; ++j)
    y += fmt::format("  - {{id: {}, pred: {}, joint: revolute, active: true, var: q{}, a: 0.1}}\n", j, j - 1, j);
  y += "bodies:\n";
  for (int j = 1; j <= n; ++j)
    y += fmt::format("  - {{frame: {}, mass: 1, com: [0.05, 0, 0], inertia_com: {{xx: 0.01, yy: 0.02, zz: 0.02}}}}\n",
                     j);
  return y;
}

// MuJoCo 2.2's XML reader refuses elements nested 100 deep: a chain of kMjcfMaxBodyDepth (96)
// bodies loads in MuJoCo, one more is refused by the export with the limit stated (before, a
// 10 000-frame chain wrote 607 MB that MuJoCo refused, with exit code 0).
TEST(MjcfExport, BodiesNestedDeeperThanMujocoReadsAreRefused) {
  const MjcfModel e = export_mjcf(load_model_from_string(chain_yaml(kMjcfMaxBodyDepth), "chain96.yaml"));
  const auto mj = load_mujoco(e.xml, "chain96");
  ASSERT_TRUE(mj);
  EXPECT_EQ(mj->m->nbody, kMjcfMaxBodyDepth + 1);
  for (const int n : {kMjcfMaxBodyDepth + 1, 400}) {
    const Model m = load_model_from_string(chain_yaml(n), "chain.yaml");
    try {
      export_mjcf(m);
      ADD_FAILURE() << n << " nested bodies exported";
    } catch (const InputError& x) {
      const std::string msg = x.what();
      EXPECT_EQ(msg.rfind("chain.yaml: error: the MuJoCo model would nest " + std::to_string(n) + " bodies", 0), 0u)
          << msg;
      EXPECT_NE(msg.find("more than the 96 MuJoCo 2.2 reads"), std::string::npos) << msg;
    }
  }
}

// The principal moments about the centre of mass come from the standard parameters without an
// avoidable cancellation; where the shift m |c|^2 leaves them uncertain (a body of 1e15 kg with
// moments of 0.004 kg m^2) or lost (1e25 kg: the standard parameters cannot hold them) a warning
// says so with the uncertainty, and the moments written are within it of the file's. Before, they
// came out as 0.00402 (silently) and 0, 0, 0.
TEST(MjcfExport, PrincipalMomentsOfHeavyBodiesAreWithinTheirRoundingOrWarned) {
  const std::string text = test::slurp(source_path("robots/lifting_fourbar.yaml"));
  // crank AB: inertia_com xx 0.004, yy 0.035, zz 0.036, xz -0.0005 at com (0.12, 0, 0.02)
  Eigen::Matrix3d Jc;
  Jc << 0.004, 0, -0.0005, 0, 0.035, 0, -0.0005, 0, 0.036;
  const Eigen::Vector3d exact = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(Jc).eigenvalues();
  for (const double mass : {6.0, 1e6, 1e12, 1e15, 1e25}) {
    SCOPED_TRACE(mass);
    const Model m = load_model_from_string(
        test::with(text, "mass: 6, com: [0.12, 0.0, 0.02]", fmt::format("mass: {:g}, com: [0.12, 0.0, 0.02]", mass)),
        "heavy.yaml");
    const MjcfModel e = export_mjcf(m);
    // the uncertainty the export states: 16 ulps of the larger of |J_O| and m |c|^2
    const double shift = mass * (0.12 * 0.12 + 0.02 * 0.02);
    const double rounding = 16 * std::numeric_limits<double>::epsilon() * shift * 1.01;
    const size_t at = e.xml.find("diaginertia=\"");
    ASSERT_NE(at, std::string::npos);
    std::istringstream in(e.xml.substr(at + 13));
    double moments[3];
    in >> moments[0] >> moments[1] >> moments[2];
    bool warned = false;
    for (const std::string& w : e.warnings)
      warned = warned || (w.find("body 'crank AB' (frame 1): its inertia about the centre of mass is") == 0);
    if (rounding <= 1e-3 * exact[0]) {
      EXPECT_FALSE(warned) << e.warnings.front();
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(moments[k], exact[k], std::max(rounding, 1e-12 * exact[k])) << k;
    } else {
      EXPECT_TRUE(warned) << "no warning for moments known to +-" << rounding;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(moments[k], std::max(exact[k], 1e-10), rounding) << k;
    }
    const auto mj = load_mujoco(e.xml, "heavy");
    EXPECT_TRUE(mj);
  }
}

// Every message of the export has the FILE[:LINE:COL]: error: form.
TEST(MjcfExport, ErrorsNameTheFile) {
  std::string text = test::slurp(source_path("robots/fourbar.yaml"));
  text = test::with(text, "{xx: 0.35, yy: 13.5, zz: 13.6,", "{xx: 0.35, yy: 13.5, zz: 15.6,");
  try {
    export_mjcf(load_model_from_string(text, "bad_inertia.yaml"));
    ADD_FAILURE() << "exported";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad_inertia.yaml:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(": error: body 'crank AB' (frame 1)"), std::string::npos) << e.what();
  }
  MjcfOptions o;
  o.integrator = "Verlet";
  try {
    export_mjcf(load_model(source_path("robots/fourbar.yaml")), o);
    ADD_FAILURE() << "exported";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("error: MuJoCo integrator 'Verlet'", 0), 0u) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Open-loop simulation of the palletizers

TEST(MjcfSimulation, PalletizersFollowTheirFeedforwardOpenLoop) {
  // Open loop, a palletizer's arm is unstable (it falls like an inverted pendulum, e-folding time
  // about 0.4 s): the deviation of one open-loop run grows from 1e-8 rad about as e^(2.4 t) and is only
  // bounded over the first seconds. Restarted from loopdyn's state every 0.5 s, every window of the
  // whole cycle stays within 1e-6 rad (docs/mujoco.md).
  for (const char* rel : {"robots/kr700pa.yaml", "robots/mpl800.yaml"}) {
    const test::CycleRun r = test::simulate_cycle(rel, MjcfOptions{}, 0.5);
    EXPECT_GT(r.duration, 10.0) << rel;
    EXPECT_LT(r.open_loop_2s, 1e-6) << rel;
    EXPECT_LT(r.windowed_max, 1e-6) << rel;
    EXPECT_LT(r.residual_max, 1e-8) << rel;
  }
}

}  // namespace
