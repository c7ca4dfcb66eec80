// Closed-chain dynamics: IC, TE and DE projections agree; the regressor reproduces the torques;
// M is symmetric positive definite; independent oracles: Lagrange's equations with the energy
// computed from forward-kinematics jets (not the RNEA), the power balance along a simulation,
// and the four-bar's hand-derived equation of motion (virtual power).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;
using loopdyn::test::param_name;
using loopdyn::test::robot_files;
using loopdyn::test::sample_q1;
using loopdyn::test::source_path;
using loopdyn::test::uniform;
using J2d = Jet2<double>;

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

/// A drive's joint-side speed s = qd_c + sum_j (coupling_j / gear_ratio) qd_j (docs/format.md#drives),
/// from the description's values (not Drive::speed): its rotor turns at gear_ratio s.
double drive_speed_of(const Drive& d, const std::vector<double>& v) {
  double s = v[static_cast<size_t>(d.coord)];
  for (const auto& [j, ratio] : d.coupling) s += ratio / d.gear_ratio * v[static_cast<size_t>(j)];
  return s;
}

/// Energy of the bodies (and springs) from forward-kinematics jets only (no RNEA, no tree_motion): positions
/// q(t) = q + qd t + qdd t^2/2 give the frame poses with their first and second time derivatives;
/// omega_0 = vee(Rdot R^T), v_0 = pdot. Returns (T, U, dT/dt, dU/dt).
struct EnergyJet {
  double T = 0, U = 0, Td = 0, Ud = 0;
};
EnergyJet fk_energy(const Model& m, const Eigen::VectorXd& X, const std::vector<double>& q,
                    const std::vector<double>& qd, const std::vector<double>& qdd) {
  std::vector<J2d> qj(q.size());
  for (size_t i = 0; i < q.size(); ++i) qj[i] = J2d(q[i], qd[i], qdd[i]);
  const auto T0 = forward_kinematics(m, state_from_coordinates(m, qj));
  EnergyJet e;
  const Vec3<double>& g = m.gravity;
  for (size_t b = 0; b < m.bodies.size(); ++b) {
    const int j = m.bodies[b].frame;
    Mat3<double> R, Rd, Rdd;
    Vec3<double> p, pd, pdd;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        R(r, c) = T0[j].R(r, c).v;
        Rd(r, c) = T0[j].R(r, c).d1;
        Rdd(r, c) = T0[j].R(r, c).d2;
      }
      p[r] = T0[j].p[r].v;
      pd[r] = T0[j].p[r].d1;
      pdd[r] = T0[j].p[r].d2;
    }
    auto vee_skew = [](const Mat3<double>& A) {
      return Vec3<double>{(A(2, 1) - A(1, 2)) / 2, (A(0, 2) - A(2, 0)) / 2, (A(1, 0) - A(0, 1)) / 2};
    };
    const Vec3<double> w0 = vee_skew(Rd * R.transpose());
    const Vec3<double> wd0 = vee_skew(Rdd * R.transpose());  // Rd Rd^T is symmetric
    const Mat3<double> Rt = R.transpose(), Rdt = Rd.transpose();
    const Vec3<double> w = Rt * w0, v = Rt * pd;
    const Vec3<double> wd = Rdt * w0 + Rt * wd0, vd = Rdt * pd + Rt * pdd;
    const double* x = X.data() + 10 * b;
    auto J = [&](const Vec3<double>& a) {
      return Vec3<double>{x[0] * a.x + x[1] * a.y + x[2] * a.z, x[1] * a.x + x[3] * a.y + x[4] * a.z,
                          x[2] * a.x + x[4] * a.y + x[5] * a.z};
    };
    const Vec3<double> MS{x[6], x[7], x[8]};
    const double M = x[9];
    e.T += 0.5 * dot(w, J(w)) + dot(MS, cross(v, w)) + 0.5 * M * dot(v, v);
    e.Td += dot(wd, J(w)) + dot(MS, cross(vd, w) + cross(v, wd)) + M * dot(v, vd);
    e.U += -dot(g, M * p + R * MS);
    e.Ud += -dot(g, M * pd + Rd * MS);
  }
  const auto nb = static_cast<Eigen::Index>(10 * m.bodies.size());
  for (size_t d = 0; d < m.drives.size(); ++d) {
    if (!m.drives[d].has_rotor_inertia) continue;
    const double IA = X[nb + 3 * static_cast<Eigen::Index>(d)];
    const double s = drive_speed_of(m.drives[d], qd), sd = drive_speed_of(m.drives[d], qdd);
    e.T += 0.5 * IA * s * s;
    e.Td += IA * s * sd;
  }
  // springs: the length and its rate from the FK jets of the two points, V and dV/dl by the
  // closed forms of docs/format.md (linear: 1/2 K (l - KL/K)^2; gas: -F0 times the integral of
  // (volume / (volume - area (reference_length - s)))^n from reference_length to l)
  Eigen::Index o = nb + 3 * static_cast<Eigen::Index>(m.drives.size());
  for (const Spring& sp : m.springs) {
    auto point = [&](const SpringEnd& end) {
      const auto& T = T0[static_cast<size_t>(end.frame)];
      Vec3<J2d> p;
      for (int r = 0; r < 3; ++r)
        p[r] = T.R(r, 0) * end.point.x + T.R(r, 1) * end.point.y + T.R(r, 2) * end.point.z + T.p[r];
      return p;
    };
    const Vec3<J2d> a = point(sp.from), b = point(sp.to);
    double d2 = 0, dd = 0;
    for (int r = 0; r < 3; ++r) {
      const double dr = b[r].v - a[r].v, vr = b[r].d1 - a[r].d1;
      d2 += dr * dr;
      dd += dr * vr;
    }
    const double l = std::sqrt(d2), ld = dd / l;
    double V = 0, dVdl = 0;
    if (sp.law == Spring::Law::Linear) {
      const double K = X[o], KL = X[o + 1];
      V = 0.5 * K * l * l - KL * l + (K != 0 ? KL * KL / (2 * K) : 0.0);
      dVdl = K * l - KL;
      o += 2;
    } else {
      const double F0 = X[o], u = sp.volume - sp.area * (sp.reference_length - l), n = sp.exponent;
      const double integral = n == 1 ? sp.volume / sp.area * std::log(u / sp.volume)
                                     : sp.volume / (sp.area * (1 - n)) * (std::pow(u / sp.volume, 1 - n) - 1);
      V = -F0 * integral;
      dVdl = -F0 * std::pow(sp.volume / u, n);
      o += 1;
    }
    e.U += V;
    e.Ud += dVdl * ld;
  }
  return e;
}

/// Lagrangian through the explicit constraints (TE) and the FK-jet energy.
/// The drives' friction forces per active coordinate: FV s + FC sign(s) along each drive's speed s
/// (on its own coordinate and, by the virtual power f s, coupling / gear_ratio of it on the coupled
/// ones): dissipative, so neither in the Lagrangian nor in the energy balance.
Eigen::VectorXd drive_friction(const Model& m, const Eigen::VectorXd& X, const std::vector<double>& qd1) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(m.n_active);
  const auto nb = static_cast<Eigen::Index>(10 * m.bodies.size());
  for (size_t d = 0; d < m.drives.size(); ++d) {
    const Drive& dr = m.drives[d];
    const Eigen::Index i = nb + 3 * static_cast<Eigen::Index>(d);
    const double v = drive_speed_of(dr, qd1);
    const double force = X[i + 1] * v + X[i + 2] * (v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0));
    f[dr.coord] += force;
    for (const auto& [j, ratio] : dr.coupling) f[j] += ratio / dr.gear_ratio * force;
  }
  return f;
}

double lagrangian(const Model& m, const Eigen::VectorXd& X, const std::vector<double>& q1,
                  const std::vector<double>& qd1) {
  const std::vector<double> zero(q1.size(), 0.0);
  const ExplicitSolution s = explicit_solution(m, q1, qd1, zero, ExplicitMode::TE);
  const EnergyJet e = fk_energy(m, X, s.q, s.qd, std::vector<double>(s.q.size(), 0.0));
  return e.T - e.U;
}

class ClosedChain : public loopdyn::test::RobotFileTest {};

TEST_P(ClosedChain, ImplicitAndExplicitProjectionsAgree) {
  const Model& m = model_;
  if (!m.has_explicit) GTEST_SKIP() << "no explicit form";
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(2024);
  double worst_tau = 0, worst_terms = 0;
  for (int it = 0; it < 1000; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 1.0, rng);
    const ClosedState ic = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    const Eigen::VectorXd t_ic = inverse_dynamics(m, P.values, ic, qd1, qdd1);
    const DynamicsTerms d_ic = dynamics_terms(m, P.values, ic, qd1);
    for (KinematicsMethod km : {KinematicsMethod::TE, KinematicsMethod::DE}) {
      const ClosedState ex = closed_state(m, q1, qd1, qdd1, km);
      worst_tau = std::max(worst_tau, rel(inverse_dynamics(m, P.values, ex, qd1, qdd1), t_ic));
      const DynamicsTerms d = dynamics_terms(m, P.values, ex, qd1);
      worst_terms = std::max({worst_terms, rel(d.M, d_ic.M), rel(d.c, d_ic.c), rel(d.g, d_ic.g)});
    }
  }
  EXPECT_LT(worst_tau, 1e-10);
  EXPECT_LT(worst_terms, 1e-10);
}

TEST_P(ClosedChain, RegressorAndTermsReproduceTheTorques) {
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  ASSERT_EQ(static_cast<size_t>(P.values.size()), P.names.size());
  std::mt19937_64 rng(99);
  std::normal_distribution<double> nrm(0.0, 1.0);
  double worst = 0;
  for (int it = 0; it < 300; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 1.0, rng);
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    Eigen::VectorXd X = P.values;
    for (Eigen::Index k = 0; k < X.size(); ++k) X[k] += nrm(rng);  // Y X = tau for any X
    const Eigen::VectorXd tau = inverse_dynamics(m, X, s, qd1, qdd1);
    const Eigen::MatrixXd Y = regressor(m, s, qd1, qdd1);
    ASSERT_EQ(Y.rows(), m.n_active);
    ASSERT_EQ(Y.cols(), X.size());
    worst = std::max(worst, rel(Y * X, tau));
    const DynamicsTerms d = dynamics_terms(m, X, s, qd1);
    const Eigen::VectorXd a = Eigen::Map<const Eigen::VectorXd>(qdd1.data(), m.n_active);
    worst = std::max(worst, rel(d.M * a + d.c + d.g, tau));
  }
  EXPECT_LT(worst, 1e-12);
}

TEST_P(ClosedChain, MassMatrixSymmetricPositiveDefiniteWithinLimits) {
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(3);
  double min_eig = 1e300;
  for (int it = 0; it < 300; ++it) {
    const auto q1 = sample_q1(m, rng);
    const std::vector<double> z(q1.size(), 0.0);
    const DynamicsTerms d = dynamics_terms(m, P.values, closed_state(m, q1, z, z, KinematicsMethod::IC), z);
    ASSERT_LT((d.M - d.M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.M.cwiseAbs().maxCoeff());
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d.M).eigenvalues();
    min_eig = std::min(min_eig, ev(0) / ev(ev.size() - 1));
  }
  EXPECT_GT(min_eig, 0.0);
}

TEST_P(ClosedChain, EnergyMatchesForwardKinematicsJets) {
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(17);
  for (int it = 0; it < 100; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng);
    const std::vector<double> z(q1.size(), 0.0);
    const ClosedState s = closed_state(m, q1, qd1, z, KinematicsMethod::IC);
    const Energy e = energy(m, P.values, s.q, s.qd);
    const EnergyJet f = fk_energy(m, P.values, s.q, s.qd, s.qdd);
    EXPECT_NEAR(e.kinetic, f.T, 1e-10 * (1 + std::abs(f.T)));
    EXPECT_NEAR(e.potential, f.U, 1e-10 * (1 + std::abs(f.U)));
  }
}

TEST_P(ClosedChain, LagrangeEquationsThroughExplicitConstraints) {
  // tau = d/dt dL/dqd1 - dL/dq1 by central differences of L(q1, qd1) (FK-jet energy, explicit
  // q2(q1)). L is quadratic in qd1, so differences in qd1 are exact up to rounding; differences in
  // q1 carry O(eps^2) truncation: eps = 1e-4 gives ~1e-8 relative, rounding ~1e-9, hence 1e-6.
  const Model& m = model_;
  if (!m.has_explicit) GTEST_SKIP() << "no explicit form";
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(41);
  const double h = 1e-3, eps = 1e-4;
  const size_t n1 = static_cast<size_t>(m.n_active);
  for (int it = 0; it < 20; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(n1, 1.0, rng), qdd1 = uniform(n1, 1.0, rng);
    auto L = [&](const std::vector<double>& q, const std::vector<double>& v) { return lagrangian(m, P.values, q, v); };
    auto shifted = [](std::vector<double> v, size_t k, double d) {
      v[k] += d;
      return v;
    };
    auto along = [](std::vector<double> v, const std::vector<double>& dir, double d) {
      for (size_t i = 0; i < v.size(); ++i) v[i] += d * dir[i];
      return v;
    };
    auto p = [&](const std::vector<double>& q, const std::vector<double>& v, size_t k) {  // dL/dqd1_k
      return (L(q, shifted(v, k, h)) - L(q, shifted(v, k, -h))) / (2 * h);
    };
    Eigen::VectorXd tau_l(static_cast<Eigen::Index>(n1));
    for (size_t k = 0; k < n1; ++k) {
      double dpdt = (p(along(q1, qd1, eps), qd1, k) - p(along(q1, qd1, -eps), qd1, k)) / (2 * eps);
      for (size_t i = 0; i < n1; ++i)
        dpdt += (p(q1, shifted(qd1, i, h), k) - p(q1, shifted(qd1, i, -h), k)) / (2 * h) * qdd1[i];
      const double dLdq = (L(shifted(q1, k, eps), qd1) - L(shifted(q1, k, -eps), qd1)) / (2 * eps);
      tau_l[static_cast<Eigen::Index>(k)] = dpdt - dLdq;
    }
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    const Eigen::VectorXd tau = inverse_dynamics(m, P.values, s, qd1, qdd1) - drive_friction(m, P.values, qd1);
    EXPECT_LT((tau - tau_l).cwiseAbs().maxCoeff(), 1e-6 * (1 + tau.cwiseAbs().maxCoeff()))
        << "rnea " << tau.transpose() << "\nlagrange " << tau_l.transpose();
  }
}

TEST_P(ClosedChain, PowerBalanceAlongASimulation) {
  // d(T + U)/dt = qd1' (tau - friction) at every RK4 sample, with dE/dt from FK jets
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  std::vector<double> q1(m.q_ref.begin(), m.q_ref.begin() + m.n_active);
  std::vector<double> qd1(q1.size(), 0.1);
  const KinematicsMethod km = m.has_explicit ? KinematicsMethod::TE : KinematicsMethod::IC;
  const std::vector<double> z(q1.size(), 0.0);
  const Eigen::VectorXd g0 = dynamics_terms(m, P.values, closed_state(m, q1, z, z, km), z).g;
  auto law = [&](double t, const std::vector<double>&, const std::vector<double>&) {
    Eigen::VectorXd tau = g0;  // roughly holds the robot, plus a smooth excitation
    for (Eigen::Index i = 0; i < tau.size(); ++i) tau[i] += 0.05 * (1 + std::abs(g0[i])) * std::sin(3 * t + i);
    return tau;
  };
  const auto traj = simulate(m, P.values, q1, qd1, 2e-3, 100, km, law);
  double worst = 0, E0 = 0, work = 0, Eend = 0, prev_power = 0;
  bool kink = false;
  for (size_t k = 0; k < traj.size(); ++k) {
    const SimulationSample& s = traj[k];
    const ClosedState cs = closed_state(m, s.q1, s.qd1, s.qdd1, km, s.q);
    const EnergyJet e = fk_energy(m, P.values, cs.q, cs.qd, cs.qdd);
    const Eigen::VectorXd tau = law(s.t, s.q1, s.qd1) - drive_friction(m, P.values, s.qd1);
    double power = 0;
    for (size_t i = 0; i < s.qd1.size(); ++i) power += s.qd1[i] * tau[static_cast<Eigen::Index>(i)];
    worst = std::max(worst, std::abs(e.Td + e.Ud - power) / (1 + std::abs(power) + std::abs(e.Td)));
    if (k == 0) E0 = e.T + e.U;
    else work += 0.5 * (power + prev_power) * (s.t - traj[k - 1].t);  // trapezoid
    if (k > 0)  // Coulomb friction jumps where a driven velocity changes sign
      for (const Drive& d : m.drives)
        if (d.coulomb > 0 && drive_speed_of(d, s.qd1) * drive_speed_of(d, traj[k - 1].qd1) <= 0) kink = true;
    prev_power = power;
    Eend = e.T + e.U;
  }
  EXPECT_LT(worst, 1e-8);
  // integrated: the trapezoid rule's O(dt^2) error on 0.2 s of smooth motion; a velocity
  // reversal under Coulomb friction makes the power jump (trapezoid error O(dt)), so there only
  // the pointwise balance above applies
  if (!kink) EXPECT_NEAR(Eend - E0, work, 1e-4 * (1 + std::abs(work)));
  else
    std::printf("[ %s ] a driven velocity reverses under Coulomb friction: pointwise balance only\n",
                GetParam().c_str());
}

TEST_P(ClosedChain, ForwardDynamicsInvertsInverseDynamics) {
  const Model& m = model_;
  const ParameterSet P = standard_parameters(m);
  std::mt19937_64 rng(8);
  for (int it = 0; it < 50; ++it) {
    const auto q1 = sample_q1(m, rng);
    const auto qd1 = uniform(q1.size(), 1.0, rng), qdd1 = uniform(q1.size(), 1.0, rng);
    const ClosedState s = closed_state(m, q1, qd1, qdd1, KinematicsMethod::IC);
    const Eigen::VectorXd tau = inverse_dynamics(m, P.values, s, qd1, qdd1);
    const Eigen::VectorXd a = forward_dynamics(m, P.values, s, qd1, tau);
    for (size_t i = 0; i < q1.size(); ++i) EXPECT_NEAR(a[static_cast<Eigen::Index>(i)], qdd1[i], 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ClosedChain, testing::ValuesIn(robot_files()), param_name);

TEST(ClosedChainKr700, RemovableZeroOverZeroPosesAreFinite) {
  // q2 = q3 = pi/2 (and each alone): the circle form (parallelograms solved like general
  // four-bars) and the identities agree with the implicit form there
  const Model mi = load_model(source_path("robots/kr700pa.yaml"));
  const ParameterSet P = standard_parameters(mi);
  const std::vector<double> qd1{0.3, -0.2, 0.4, 1.0}, qdd1{0.1, 0.2, -0.3, 0.5};
  for (const std::vector<double>& q1 :
       {std::vector<double>{0.2, M_PI / 2, M_PI / 2, 0.1}, std::vector<double>{0.2, M_PI / 2, 1.2, 0.1},
        std::vector<double>{0.2, 1.0, M_PI / 2, 0.1}}) {
    const Eigen::VectorXd t_ic =
        inverse_dynamics(mi, P.values, closed_state(mi, q1, qd1, qdd1, KinematicsMethod::IC), qd1, qdd1);
    for (const ExplicitOptions eo : {ExplicitOptions{true}, ExplicitOptions{false}})
      for (KinematicsMethod km : {KinematicsMethod::TE, KinematicsMethod::DE}) {
        const Eigen::VectorXd t =
            inverse_dynamics(mi, P.values, closed_state(mi, q1, qd1, qdd1, km, {}, eo), qd1, qdd1);
        ASSERT_TRUE(t.allFinite());
        EXPECT_LT(rel(t, t_ic), 1e-10) << t.transpose() << "\n" << t_ic.transpose();
      }
  }
}

TEST(ClosedChainFourBar, MatchesHandDerivedEquationOfMotion) {
  // Planar four-bar A-B-C-D (seed Table 2.1): crank a = AB (angle th2 = phi), coupler b = BC
  // (angle th3), rocker c = DC (angle th4), ground d = AD along x. Loop: a e^{i th2} + b e^{i th3}
  // - c e^{i th4} - d = 0. Velocities and accelerations from its first and second derivative
  // (2x2 linear systems), centre-of-mass accelerations by hand, torque by virtual power:
  // tau w2 = sum (m a_c . v_c + Izz_c alpha w) - sum m g . v_c.
  const Model m = load_model(source_path("robots/fourbar.yaml"));
  const double a = 2, b = 3, c = 4, d = 4.5;
  const ParameterSet P = standard_parameters(m);
  struct Link {
    double mass, cx, cy, Izz;  // com in the link frame (planar part), Izz about the com
  };
  std::vector<Link> links;
  for (const Body& body : m.bodies) {
    const auto& X = body.standard;
    const double M = X[9], cx = X[6] / M, cy = X[7] / M;
    links.push_back({M, cx, cy, X[5] - M * (cx * cx + cy * cy)});
  }
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int it = 0; it < 200; ++it) {
    const std::vector<double> q1{M_PI * u(rng)};
    const double w2 = u(rng), al2 = u(rng);
    const ClosedState s = closed_state(m, q1, std::vector<double>{w2}, std::vector<double>{al2}, KinematicsMethod::IC);
    // positions: from the loop solution (checked elsewhere), as link angles
    const double th2 = q1[0], th3 = q1[0] + M_PI + s.q[static_cast<size_t>(m.coord_index("rho"))];
    const double th4 = s.q[static_cast<size_t>(m.coord_index("eta"))];
    // velocities: i a w2 e2 + i b w3 e3 - i c w4 e4 = 0
    Eigen::Matrix2d A;
    A << -b * std::sin(th3), c * std::sin(th4), b * std::cos(th3), -c * std::cos(th4);
    const Eigen::Vector2d rv(a * w2 * std::sin(th2), -a * w2 * std::cos(th2));
    const Eigen::Vector2d w34 = A.lu().solve(rv);
    const double w3 = w34[0], w4 = w34[1];
    // accelerations: (i a al2 - a w2^2) e2 + (i b al3 - b w3^2) e3 - (i c al4 - c w4^2) e4 = 0
    const Eigen::Vector2d ra(a * al2 * std::sin(th2) + a * w2 * w2 * std::cos(th2) + b * w3 * w3 * std::cos(th3) -
                                 c * w4 * w4 * std::cos(th4),
                             -a * al2 * std::cos(th2) + a * w2 * w2 * std::sin(th2) + b * w3 * w3 * std::sin(th3) -
                                 c * w4 * w4 * std::sin(th4));
    const Eigen::Vector2d al34 = A.lu().solve(ra);
    const double al3 = al34[0], al4 = al34[1];
    // centre of mass of a link rotating with (th, w, al) about a pivot with acceleration ap, velocity vp
    auto com = [](const Link& L, double th, double w, double al, Eigen::Vector2d vp, Eigen::Vector2d ap,
                  Eigen::Vector2d& v, Eigen::Vector2d& acc) {
      const Eigen::Vector2d r(L.cx * std::cos(th) - L.cy * std::sin(th), L.cx * std::sin(th) + L.cy * std::cos(th));
      const Eigen::Vector2d perp(-r.y(), r.x());
      v = vp + w * perp;
      acc = ap + al * perp - w * w * r;
    };
    const Eigen::Vector2d zero(0, 0);
    const Eigen::Vector2d vB(-a * w2 * std::sin(th2), a * w2 * std::cos(th2));
    const Eigen::Vector2d aB(-a * al2 * std::sin(th2) - a * w2 * w2 * std::cos(th2),
                             a * al2 * std::cos(th2) - a * w2 * w2 * std::sin(th2));
    Eigen::Vector2d v1, a1, v2, a2, v3, a3;
    com(links[0], th2, w2, al2, zero, zero, v1, a1);
    com(links[1], th3, w3, al3, vB, aB, v2, a2);
    com(links[2], th4, w4, al4, zero, zero, v3, a3);
    const Eigen::Vector2d g(m.gravity.x, m.gravity.y);
    const double power = links[0].mass * (a1 - g).dot(v1) + links[0].Izz * al2 * w2 + links[1].mass * (a2 - g).dot(v2) +
                         links[1].Izz * al3 * w3 + links[2].mass * (a3 - g).dot(v3) + links[2].Izz * al4 * w4;
    if (std::abs(w2) < 0.05) continue;  // tau = power / w2
    const double tau_hand = power / w2;
    const Eigen::VectorXd tau = inverse_dynamics(m, P.values, s, std::vector<double>{w2}, std::vector<double>{al2});
    EXPECT_NEAR(tau[0], tau_hand, 1e-9 * (1 + std::abs(tau_hand))) << "phi = " << q1[0];
  }
}

TEST(ClosedChainData, InertiaFormsDrivesAndPayload) {
  // the same body given by inertia_com, inertia_origin or standard gives the same torques; a
  // drive adds IA qdd + FV qd + FC sign(qd); a payload equals adding its parameters to the body
  const std::string head =
      R"(loopdyn: 1
gravity: [0, -9.81, 0]
constants: {AB: 2, AD: 4.5, BC: 3, DC: 4}
)" + loopdyn::test::kFourBarFrames +
      R"(reference: {q: [1.5707963267948966], passive: {rho: 2.0999374560, eta: 2.0686823675, xi: 1.5395412383}}
bodies:
  - {frame: 3, mass: 70, com: [2.1, 0.04, -0.06], inertia_com: {xx: 0.7, yy: 93.8, zz: 94.1, xy: 0.2, xz: -0.1, yz: 0.03}}
)";
  // inertia about the origin by Steiner, written out by hand
  const double mm = 70, cx = 2.1, cy = 0.04, cz = -0.06;
  const double XX = 0.7 + mm * (cy * cy + cz * cz), YY = 93.8 + mm * (cx * cx + cz * cz),
               ZZ = 94.1 + mm * (cx * cx + cy * cy);
  const double XY = 0.2 - mm * cx * cy, XZ = -0.1 - mm * cx * cz, YZ = 0.03 - mm * cy * cz;
  const std::string bodies_std = fmt::format("  - {{frame: 1, standard: [{}, {}, {}, {}, {}, {}, {}, {}, {}, {}]}}\n",
                                             XX, XY, XZ, YY, YZ, ZZ, mm * cx, mm * cy, mm * cz, mm);
  const std::string bodies_org = fmt::format(
      "  - {{frame: 1, mass: {}, com: [{}, {}, {}], inertia_origin: {{xx: {}, yy: {}, zz: {}, xy: {}, xz: {}, yz: {}}}}}\n",
      mm, cx, cy, cz, XX, YY, ZZ, XY, XZ, YZ);
  const std::string bodies_com =
      "  - {frame: 1, mass: 70, com: [2.1, 0.04, -0.06], inertia_com: {xx: 0.7, yy: 93.8, zz: "
      "94.1, xy: 0.2, xz: -0.1, yz: 0.03}}\n";
  const std::vector<double> q1{1.2}, qd1{0.7}, qdd1{-0.4};
  auto tau = [&](const std::string& text) {
    const Model m = load_model_from_string(text);
    const ParameterSet P = standard_parameters(m);
    return inverse_dynamics(m, P.values, closed_state(m, q1, qd1, qdd1, KinematicsMethod::TE), qd1, qdd1);
  };
  const Eigen::VectorXd t_com = tau(head + bodies_com);
  EXPECT_LT(rel(tau(head + bodies_org), t_com), 1e-13);
  EXPECT_LT(rel(tau(head + bodies_std), t_com), 1e-13);
  // drive on phi
  const Eigen::VectorXd t_drive =
      tau(head + bodies_com + "drives: [{coord: phi, gear_ratio: 50, rotor_inertia: 0.002, viscous: 3, coulomb: 7}]\n");
  EXPECT_NEAR(t_drive[0] - t_com[0], 2500 * 0.002 * qdd1[0] + 3 * qd1[0] + 7, 1e-10);
  // payload on frame 1 == adding it to body 1 (here: twice the same body)
  const Eigen::VectorXd t_two =
      tau(head + "  - {frame: 1, mass: 140, com: [2.1, 0.04, -0.06], inertia_com: {xx: 1.4, yy: "
                 "187.6, zz: 188.2, xy: 0.4, xz: -0.2, yz: 0.06}}\n");
  const Eigen::VectorXd t_pay = tau(head + bodies_com +
                                    "payload: {frame: 1, mass: 70, com: [2.1, 0.04, -0.06], inertia_com: {xx: 0.7, yy: "
                                    "93.8, zz: 94.1, xy: 0.2, xz: -0.1, yz: 0.03}}\n");
  EXPECT_LT(rel(t_pay, t_two), 1e-12);
  // a payload on a frame without a body of its own (frame 2, the coupler) is not lost
  const Eigen::VectorXd t_pay2 = tau(head + bodies_com + "payload: {frame: 2, mass: 20, com: [1.5, 0, 0]}\n");
  const Eigen::VectorXd t_body2 = tau(head + bodies_com + "  - {frame: 2, mass: 20, com: [1.5, 0, 0]}\n");
  EXPECT_LT(rel(t_pay2, t_body2), 1e-12);
}

}  // namespace
