// Least squares under linear matrix inequalities (identification/sdp.hpp), by SDPA and by DSDP,
// against independent oracles: Eigen's QR least squares (no active constraint), the closed form
// of an active bound, the Frobenius projection onto the PSD cone (eigenvalues clipped), a
// brute-force search along the boundary of a 2 x 2 block, the KKT conditions with the returned
// multipliers, the two solvers against each other, and a rigid body's pseudo-inertia
// constraint (Wensing, Kim & Slotine 2017) on regressor data whose Newton-Euler identity is
// checked from the mass properties.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/identification/sdp.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/model/inertia.hpp"

namespace {

using namespace loopdyn;

constexpr SdpSolver kSolvers[] = {SdpSolver::SDPA, SdpSolver::DSDP};

class BothSolvers : public ::testing::TestWithParam<SdpSolver> {
 protected:
  SdpOptions options() const {
    SdpOptions o;
    o.solver = GetParam();
    return o;
  }
};

std::string solver_param_name(const ::testing::TestParamInfo<SdpSolver>& info) { return solver_name(info.param); }

Eigen::MatrixXd random_matrix(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) M(i, j) = g(rng);
  return M;
}

Eigen::VectorXd random_vector(int n, std::mt19937_64& rng) { return random_matrix(n, 1, rng); }

Eigen::MatrixXd random_symmetric(int n, std::mt19937_64& rng) {
  const Eigen::MatrixXd A = random_matrix(n, n, rng);
  return 0.5 * (A + A.transpose());
}

double relative_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(a.norm(), b.norm());
}

/// x_i >= c as a 1 x 1 block.
LmiBlock lower_bound(int i, double c) {
  return {
      1, Eigen::MatrixXd::Constant(1, 1, -c), {{i, Eigen::MatrixXd::Ones(1, 1)}}, "x" + std::to_string(i) + " >= c"};
}

/// x_i <= c as a 1 x 1 block.
LmiBlock upper_bound(int i, double c) {
  return {
      1, Eigen::MatrixXd::Constant(1, 1, c), {{i, -Eigen::MatrixXd::Ones(1, 1)}}, "x" + std::to_string(i) + " <= c"};
}

double min_eigenvalue(const Eigen::MatrixXd& F) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

/// F(x), evaluated here (not by the library's lmi_value).
Eigen::MatrixXd block_at(const LmiBlock& b, const Eigen::VectorXd& x) {
  Eigen::MatrixXd F = b.constant.size() ? b.constant : Eigen::MatrixXd::Zero(b.size, b.size);
  for (const auto& [i, A] : b.terms) F += x(i) * A;
  return F;
}

/// The KKT conditions of min ||R x - r||^2 s.t. F_k(x) >= 0 at (x, Y_k), each relative to its
/// terms' size:
///   stationarity   max_i |2 R_i^T (R x - r) - sum_k <A_{k,i}, Y_k>| / (2 |R_i|^T (|R| |x| + |r|) + sum_k |<A_{k,i},
///   Y_k>|) complementarity  sum_k |<Y_k, F_k>| / ||r||^2 (the objective's size: its value at x = 0) dual / primal
///   feasibility  min eigenvalue of Y_k / ||Y_k||, of F_k / ||F_k||
struct Kkt {
  double stationarity = 0, complementarity = 0, dual_feasibility = 0, primal_feasibility = 0;
};

Kkt kkt_of(const LmiLeastSquares& p, const SdpResult& s) {
  Kkt k;
  const Eigen::VectorXd& x = s.x;
  const Eigen::VectorXd g = 2 * p.R.transpose() * (p.R * x - p.r);
  const Eigen::VectorXd size = 2 * p.R.cwiseAbs().transpose() * (p.R.cwiseAbs() * x.cwiseAbs() + p.r.cwiseAbs());
  Eigen::VectorXd h = Eigen::VectorXd::Zero(x.size()), hsize = Eigen::VectorXd::Zero(x.size());
  double comp = 0;
  k.dual_feasibility = k.primal_feasibility = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.multipliers.size(), p.blocks.size());
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    const Eigen::MatrixXd& Y = s.multipliers[b];
    for (const auto& [i, A] : p.blocks[b].terms) {
      h(i) += (A.cwiseProduct(Y)).sum();
      hsize(i) += std::abs((A.cwiseProduct(Y)).sum());
    }
    const Eigen::MatrixXd F = block_at(p.blocks[b], x);
    comp += std::abs((Y.cwiseProduct(F)).sum());
    if (Y.norm() > 0) k.dual_feasibility = std::min(k.dual_feasibility, min_eigenvalue(Y) / Y.norm());
    if (F.norm() > 0) k.primal_feasibility = std::min(k.primal_feasibility, min_eigenvalue(F) / F.norm());
  }
  for (Eigen::Index i = 0; i < x.size(); ++i)
    k.stationarity = std::max(k.stationarity, std::abs(g(i) - h(i)) / std::max(1e-300, size(i) + hsize(i)));
  k.complementarity = comp / p.r.squaredNorm();
  return k;
}

void expect_kkt(const LmiLeastSquares& p, const SdpResult& s, double tol) {
  const Kkt k = kkt_of(p, s);
  EXPECT_LT(k.stationarity, tol) << s.status;
  EXPECT_LT(k.complementarity, tol) << s.status;
  EXPECT_GT(k.dual_feasibility, -tol) << s.status;
  EXPECT_GT(k.primal_feasibility, -tol) << s.status;
}

/// "converged, light body to 3e-9" for the report of an unscaled run.
std::string fmt_result(const SdpResult& s, const Eigen::VectorXd& x_true) {
  char text[200];
  std::snprintf(text, sizeof text, "%s, light body to %.2g, heavy to %.2g (%s)",
                s.converged ? "converged" : "not converged", relative_difference(s.x.tail(10), x_true.tail(10)),
                relative_difference(s.x.head(10), x_true.head(10)), s.status.c_str());
  return text;
}

// ---------------------------------------------------------------------------------------------
// No active constraint: the least-squares solution

TEST_P(BothSolvers, WithoutConstraintsIsTheLeastSquaresSolution) {
  std::mt19937_64 rng(1);
  LmiLeastSquares p;
  p.R = random_matrix(40, 6, rng);
  p.r = random_vector(40, rng);
  const Eigen::VectorXd ls = p.R.colPivHouseholderQr().solve(p.r);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_LT(relative_difference(s.x, ls), 1e-8) << s.status;
  EXPECT_NEAR(s.objective, (p.R * ls - p.r).squaredNorm(), 1e-10 * p.r.squaredNorm());
  EXPECT_EQ(s.min_eigenvalue, std::numeric_limits<double>::infinity());
}

TEST_P(BothSolvers, InactiveConstraintsLeaveTheLeastSquaresSolution) {
  std::mt19937_64 rng(2);
  LmiLeastSquares p;
  p.R = random_matrix(30, 5, rng);
  p.r = random_vector(30, rng);
  const Eigen::VectorXd ls = p.R.colPivHouseholderQr().solve(p.r);
  // bounds 1 away from the solution, and a 3 x 3 block that is identity + 0.1 (x - ls) terms
  for (int i = 0; i < 5; ++i) p.blocks.push_back(lower_bound(i, ls(i) - 1));
  p.blocks.push_back(upper_bound(2, ls(2) + 1));
  LmiBlock b{3, Eigen::MatrixXd::Identity(3, 3), {}, "3x3 with margin"};
  for (int i = 0; i < 5; ++i) {
    const Eigen::MatrixXd A = 0.1 * random_symmetric(3, rng);
    b.terms.emplace_back(i, A);
    b.constant -= ls(i) * A;
  }
  p.blocks.push_back(b);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_LT(relative_difference(s.x, ls), 1e-8) << s.status;
  EXPECT_GT(s.min_eigenvalue, 0.5);  // every block stays well inside
  for (const Eigen::MatrixXd& Y : s.multipliers) EXPECT_LT(Y.norm(), 1e-6 * p.r.squaredNorm());
}

// ---------------------------------------------------------------------------------------------
// An active bound: closed form

// min ||R x - r||^2 s.t. x_0 >= c with the unconstrained x_0 < c: x_0 = c and the other
// variables solve the least squares with the first column moved to the right-hand side; the
// bound's multiplier is the gradient's first component, 2 R_0^T (R x - r) >= 0.
TEST_P(BothSolvers, ActiveBoundHasTheClosedForm) {
  std::mt19937_64 rng(3);
  LmiLeastSquares p;
  p.R = random_matrix(25, 4, rng);
  p.r = random_vector(25, rng);
  const Eigen::VectorXd ls = p.R.colPivHouseholderQr().solve(p.r);
  const double c = ls(0) + 0.7;
  p.blocks.push_back(lower_bound(0, c));
  p.blocks.push_back(lower_bound(1, ls(1) - 5));  // inactive
  Eigen::VectorXd expected(4);
  expected(0) = c;
  expected.tail(3) = p.R.rightCols(3).colPivHouseholderQr().solve(p.r - c * p.R.col(0));
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_LT(relative_difference(s.x, expected), 1e-8) << s.status;
  const double multiplier = 2 * p.R.col(0).dot(p.R * expected - p.r);
  EXPECT_GT(multiplier, 0);
  EXPECT_NEAR(s.multipliers[0](0, 0), multiplier, 1e-6 * multiplier);
  EXPECT_NEAR(s.multipliers[1](0, 0), 0, 1e-6 * multiplier);
  EXPECT_NEAR(s.min_eigenvalue, 0, 1e-8);
  expect_kkt(p, s, 1e-7);
}

// ---------------------------------------------------------------------------------------------
// PSD blocks whose unconstrained solution is indefinite

/// The 6 entries (XX-like order 00 01 02 11 12 22) of a symmetric 3 x 3 matrix as variables;
/// F(x) = X(x); with R = diag(1, s2, s2, 1, s2, 1), s2 = sqrt(2), ||R x - r||^2 = ||X - X0||_F^2.
LmiLeastSquares nearest_psd_problem(const Eigen::Matrix3d& X0) {
  const int row[6] = {0, 0, 0, 1, 1, 2}, col[6] = {0, 1, 2, 1, 2, 2};
  LmiLeastSquares p;
  p.R = Eigen::MatrixXd::Zero(6, 6);
  p.r.resize(6);
  LmiBlock b{3, Eigen::MatrixXd::Zero(3, 3), {}, "X >= 0"};
  for (int k = 0; k < 6; ++k) {
    const double w = row[k] == col[k] ? 1.0 : std::sqrt(2.0);
    p.R(k, k) = w;
    p.r(k) = w * X0(row[k], col[k]);
    Eigen::MatrixXd E = Eigen::MatrixXd::Zero(3, 3);
    E(row[k], col[k]) = E(col[k], row[k]) = 1;
    b.terms.emplace_back(k, E);
  }
  p.blocks.push_back(b);
  return p;
}

// The Frobenius-nearest PSD matrix is X0 with its negative eigenvalues set to zero.
TEST_P(BothSolvers, NearestPsdMatrixIsTheEigenvalueClipping) {
  std::mt19937_64 rng(4);
  const Eigen::Matrix3d Q =
      Eigen::HouseholderQR<Eigen::Matrix3d>(Eigen::Matrix3d(random_matrix(3, 3, rng))).householderQ();
  const Eigen::Matrix3d X0 = Q * Eigen::Vector3d(2.0, 0.5, -1.5).asDiagonal() * Q.transpose();
  const Eigen::Matrix3d expected = Q * Eigen::Vector3d(2.0, 0.5, 0.0).asDiagonal() * Q.transpose();
  const LmiLeastSquares p = nearest_psd_problem(X0);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  const Eigen::Matrix3d X = block_at(p.blocks[0], s.x);
  EXPECT_LT((X - expected).norm(), 1e-7 * expected.norm()) << s.status << "\n" << X << "\n" << expected;
  EXPECT_NEAR(s.objective, 1.5 * 1.5, 1e-7);
  EXPECT_GT(min_eigenvalue(X), -1e-9);
  EXPECT_LT(min_eigenvalue(X), 1e-7);  // on the boundary
  // the multiplier: 2 (X - X0) = 2 * 1.5 q3 q3^T
  const Eigen::Vector3d q3 = Q.col(2);
  EXPECT_LT((s.multipliers[0] - 3.0 * q3 * q3.transpose()).norm(), 1e-6);
  expect_kkt(p, s, 1e-7);
}

/// F(x) = [[x0, 1], [1, x1]] >= 0, i.e. x0, x1 > 0 and x0 x1 >= 1, with least-squares data
/// whose solution (0.3, 0.5) is indefinite.
LmiLeastSquares hyperbola_problem() {
  LmiLeastSquares p;
  p.R.resize(3, 2);
  p.R << 2.0, 0.5, -0.3, 1.5, 0.7, -0.4;
  p.r = p.R * Eigen::Vector2d(0.3, 0.5) + Eigen::Vector3d(0.01, -0.02, 0.015);
  Eigen::MatrixXd C(2, 2), A0 = Eigen::MatrixXd::Zero(2, 2), A1 = Eigen::MatrixXd::Zero(2, 2);
  C << 0, 1, 1, 0;
  A0(0, 0) = 1;
  A1(1, 1) = 1;
  p.blocks.push_back({2, C, {{0, A0}, {1, A1}}, "[[x0, 1], [1, x1]]"});
  return p;
}

// Brute force: the solution lies on the boundary x0 x1 = 1 (the objective is convex and its
// unconstrained minimiser is outside); x = (e^u, e^-u), u on a fine grid, then golden-section
// refinement.
TEST_P(BothSolvers, TwoByTwoBlockMatchesABruteForceSearchOnTheBoundary) {
  const LmiLeastSquares p = hyperbola_problem();
  const Eigen::Vector2d ls = p.R.colPivHouseholderQr().solve(p.r);
  ASSERT_LT(ls(0) * ls(1), 1);  // the unconstrained solution violates the block
  const auto f = [&](double u) { return (p.R * Eigen::Vector2d(std::exp(u), std::exp(-u)) - p.r).squaredNorm(); };
  double best = -5;
  for (double u = -5; u <= 5; u += 1e-3)
    if (f(u) < f(best)) best = u;
  double a = best - 1e-3, b = best + 1e-3;
  const double phi = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double c = b - phi * (b - a), d = a + phi * (b - a);
    (f(c) < f(d) ? b : a) = f(c) < f(d) ? d : c;
  }
  const Eigen::Vector2d expected(std::exp(0.5 * (a + b)), std::exp(-0.5 * (a + b)));
  // and no point of a grid over the feasible region does better
  double grid_best = std::numeric_limits<double>::infinity();
  for (double x0 = 0.05; x0 <= 6; x0 += 0.01)
    for (double x1 = 1 / x0; x1 <= 6; x1 += 0.01)
      grid_best = std::min(grid_best, (p.R * Eigen::Vector2d(x0, x1) - p.r).squaredNorm());

  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_LT(relative_difference(s.x, expected), 1e-7) << s.status << ": " << s.x.transpose();
  std::printf("[   info   ] %s: 2 x 2 block, relative error %.2g against the boundary search\n",
              solver_name(GetParam()), relative_difference(s.x, expected));
  EXPECT_LE(s.objective, grid_best + 1e-12);
  EXPECT_NEAR(s.x(0) * s.x(1), 1, 1e-7);
  expect_kkt(p, s, 1e-7);
}

TEST(SdpSolversAgree, OnIndefiniteLeastSquaresSolutions) {
  std::mt19937_64 rng(5);
  const Eigen::Matrix3d X0 = random_symmetric(3, rng) - 0.5 * Eigen::Matrix3d::Identity();
  ASSERT_LT(min_eigenvalue(X0), 0);
  for (const LmiLeastSquares& p : {hyperbola_problem(), nearest_psd_problem(X0)}) {
    SdpOptions o;
    o.solver = SdpSolver::SDPA;
    const SdpResult a = solve_lmi_least_squares(p, o);
    o.solver = SdpSolver::DSDP;
    const SdpResult b = solve_lmi_least_squares(p, o);
    EXPECT_TRUE(a.converged && b.converged) << a.status << "\n" << b.status;
    EXPECT_LT(relative_difference(a.x, b.x), 1e-6) << a.x.transpose() << "\n" << b.x.transpose();
    EXPECT_NEAR(a.objective, b.objective, 1e-8 * (1 + a.objective));
    std::printf("[   info   ] %s: SDPA and DSDP differ by %.2g (relative)\n", p.blocks[0].name.c_str(),
                relative_difference(a.x, b.x));
  }
}

// ---------------------------------------------------------------------------------------------
// Scaling: variables and blocks over 1e-3 .. 1e3

// The nearest-PSD problem in other units: x = D x' with D = diag(10^-3 .. 10^3) and the block
// multiplied by a congruence diag(1e-2, 1, 1e2): the solution is D^-1 times the original one.
TEST_P(BothSolvers, BadlyScaledProblemsHaveTheRescaledSolution) {
  std::mt19937_64 rng(8);
  const Eigen::Matrix3d X0 = random_symmetric(3, rng) - 0.5 * Eigen::Matrix3d::Identity();
  const LmiLeastSquares p = nearest_psd_problem(X0);
  const SdpResult reference = solve_lmi_least_squares(p, options());
  ASSERT_TRUE(reference.converged) << reference.status;
  Eigen::VectorXd D(6);
  D << 1e-3, 1e3, 10, 1e-2, 3e2, 0.5;
  const Eigen::Vector3d congruence(1e-2, 1, 1e2);
  LmiLeastSquares q = p;
  q.R = p.R * D.asDiagonal();  // R x = R D x'
  q.r = 1e3 * p.r;             // and the data in other units: x' scales along
  q.R *= 1e3;
  for (auto& [i, A] : q.blocks[0].terms) A = D(i) * congruence.asDiagonal() * A * congruence.asDiagonal();
  const SdpResult s = solve_lmi_least_squares(q, options());
  EXPECT_TRUE(s.converged) << s.status;
  const Eigen::VectorXd expected = reference.x.cwiseQuotient(D);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(s.x(i), expected(i), 1e-6 * reference.x.norm() / D(i)) << i << ": " << s.status;
  EXPECT_NEAR(s.objective, 1e6 * reference.objective, 1e-6 * 1e6 * reference.objective);
}

// ---------------------------------------------------------------------------------------------
// The application: the 10 standard parameters of a rigid body, pseudo-inertia >= 0

/// The wrench of a rigid body with standard parameters x (XX XY XZ YY YZ ZZ MX MY MZ M about the
/// frame origin O; XY = -integral(x y dm)), in the body frame: angular velocity w, angular
/// acceleration dw, acceleration of O minus gravity a. Newton-Euler about O:
///   f = M a + dw x MS + w x (w x MS),   n = I_O dw + w x (I_O w) + MS x a.
Eigen::Matrix<double, 6, 1> wrench(const Eigen::VectorXd& x, const Eigen::Vector3d& w, const Eigen::Vector3d& dw,
                                   const Eigen::Vector3d& a) {
  const Eigen::Matrix3d I = tensor_of(x.data());
  const Eigen::Vector3d MS = x.segment<3>(6);
  Eigen::Matrix<double, 6, 1> out;
  out.head<3>() = x(9) * a + dw.cross(MS) + w.cross(w.cross(MS));
  out.tail<3>() = I * dw + w.cross(I * w) + MS.cross(a);
  return out;
}

/// The same from mass, centre of mass c and inertia Jc about it (Newton-Euler about c, the moment
/// carried to O): f = m (a + dw x c + w x (w x c)), n = Jc dw + w x (Jc w) + c x f.
Eigen::Matrix<double, 6, 1> wrench_from_com(double m, const Eigen::Vector3d& c, const Eigen::Matrix3d& Jc,
                                            const Eigen::Vector3d& w, const Eigen::Vector3d& dw,
                                            const Eigen::Vector3d& a) {
  Eigen::Matrix<double, 6, 1> out;
  out.head<3>() = m * (a + dw.cross(c) + w.cross(w.cross(c)));
  out.tail<3>() = Jc * dw + w.cross(Jc * w) + c.cross(out.head<3>());
  return out;
}

/// Regressor rows of one body: 6 per random motion (the wrench is linear in x: columns at unit x).
Eigen::MatrixXd body_regressor(int samples, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd Y(6 * samples, 10);
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector3d w(g(rng), g(rng), g(rng)), dw(3 * g(rng), 3 * g(rng), 3 * g(rng)),
        a(2 * g(rng), 2 * g(rng), 9.81 + 2 * g(rng));
    for (int j = 0; j < 10; ++j) Y.block<6, 1>(6 * k, j) = wrench(Eigen::VectorXd::Unit(10, j), w, dw, a);
  }
  return Y;
}

/// The pseudo-inertia J = [[0.5 tr(I) E - I, MS], [MS^T, M]] (Wensing, Kim & Slotine 2017) of the
/// body whose 10 parameters start at variable `first`: J = integral [p; 1] [p; 1]^T dm >= 0.
LmiBlock pseudo_inertia(int first, const std::string& name) {
  LmiBlock b{4, Eigen::MatrixXd::Zero(4, 4), {}, name};
  const auto add = [&](int k, std::initializer_list<std::tuple<int, int, double>> entries) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4);
    for (const auto& [i, j, v] : entries) A(i, j) = A(j, i) = v;
    b.terms.emplace_back(first + k, A);
  };
  add(0, {{0, 0, -0.5}, {1, 1, 0.5}, {2, 2, 0.5}});  // XX
  add(1, {{0, 1, -1}});                              // XY
  add(2, {{0, 2, -1}});                              // XZ
  add(3, {{0, 0, 0.5}, {1, 1, -0.5}, {2, 2, 0.5}});  // YY
  add(4, {{1, 2, -1}});                              // YZ
  add(5, {{0, 0, 0.5}, {1, 1, 0.5}, {2, 2, -0.5}});  // ZZ
  add(6, {{0, 3, 1}});                               // MX
  add(7, {{1, 3, 1}});                               // MY
  add(8, {{2, 3, 1}});                               // MZ
  add(9, {{3, 3, 1}});                               // M
  return b;
}

/// The standard parameters whose pseudo-inertia is J (the inverse map: I = tr(Sigma) E - Sigma).
Eigen::VectorXd parameters_of_pseudo_inertia(const Eigen::Matrix4d& J) {
  const Eigen::Matrix3d S = J.topLeftCorner<3, 3>();
  const Eigen::Matrix3d I = S.trace() * Eigen::Matrix3d::Identity() - S;
  Eigen::VectorXd x(10);
  x << I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2), J(0, 3), J(1, 3), J(2, 3), J(3, 3);
  return x;
}

struct Body {
  double m;
  Eigen::Vector3d c;
  Eigen::Matrix3d Jc;
};

Body test_body(double m, const Eigen::Vector3d& c, const Eigen::Vector3d& principal, std::mt19937_64& rng) {
  const Eigen::Matrix3d Q =
      Eigen::HouseholderQR<Eigen::Matrix3d>(Eigen::Matrix3d(random_matrix(3, 3, rng))).householderQ();
  return {m, c, Q * principal.asDiagonal() * Q.transpose()};
}

Eigen::VectorXd standard_of(const Body& b) {
  const StandardParameters x = standard_from_com(b.m, b.c, b.Jc);
  return Eigen::VectorXd(x);
}

// The oracles of the application case agree with each other: the regressor with the
// Newton-Euler equations about the centre of mass, the LMI terms with the pseudo-inertia
// integral [[Sigma_c + m c c^T, m c], [m c^T, m]], Sigma_c = 0.5 tr(Jc) E - Jc.
TEST(PseudoInertia, RegressorAndBlockMatchTheMassProperties) {
  std::mt19937_64 rng(9);
  const Body b = test_body(12.5, {0.1, -0.05, 0.3}, {0.2, 0.3, 0.4}, rng);
  const Eigen::VectorXd x = standard_of(b);
  const Eigen::Vector3d w(0.3, -1.2, 0.7), dw(2.0, 0.5, -1.5), a(0.4, -0.2, 9.81);
  const Eigen::MatrixXd Y = [&] {
    Eigen::MatrixXd M(6, 10);
    for (int j = 0; j < 10; ++j) M.col(j) = wrench(Eigen::VectorXd::Unit(10, j), w, dw, a);
    return M;
  }();
  const Eigen::Matrix<double, 6, 1> expected = wrench_from_com(b.m, b.c, b.Jc, w, dw, a);
  EXPECT_LT((Y * x - expected).norm(), 1e-12 * expected.norm());
  Eigen::Matrix4d J;
  const Eigen::Matrix3d Sc = 0.5 * b.Jc.trace() * Eigen::Matrix3d::Identity() - b.Jc;
  J << Sc + b.m * b.c * b.c.transpose(), b.m * b.c, (b.m * b.c).transpose(), b.m;
  EXPECT_LT((block_at(pseudo_inertia(0, "J"), x) - J).norm(), 1e-12 * J.norm());
  EXPECT_LT((parameters_of_pseudo_inertia(J) - x).norm(), 1e-12 * x.norm());
  EXPECT_GT(min_eigenvalue(J), 0);
}

TEST_P(BothSolvers, NoiseFreeDataOfARealBodyAreRecovered) {
  std::mt19937_64 rng(10);
  const Body b = test_body(12.5, {0.1, -0.05, 0.3}, {0.2, 0.3, 0.4}, rng);
  const Eigen::VectorXd x_true = standard_of(b);
  LmiLeastSquares p;
  p.R = body_regressor(30, rng);
  p.r = p.R * x_true;
  p.blocks.push_back(pseudo_inertia(0, "pseudo-inertia"));
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_LT(relative_difference(s.x, x_true), 1e-7) << s.status;
  std::printf("[   info   ] %s: real body recovered, relative error %.2g (%d iterations)\n", solver_name(GetParam()),
              relative_difference(s.x, x_true), s.iterations);
  EXPECT_GT(s.min_eigenvalue, 0);
}

/// Data of a body whose pseudo-inertia has a negative eigenvalue (-3 % of its largest), with
/// noise: the least-squares fit is not physical.
LmiLeastSquares non_physical_body_problem(std::mt19937_64& rng, Eigen::VectorXd* x_real = nullptr) {
  const Body b = test_body(12.5, {0.1, -0.05, 0.3}, {0.2, 0.3, 0.4}, rng);
  const Eigen::VectorXd x_true = standard_of(b);
  const Eigen::Matrix4d J = block_at(pseudo_inertia(0, ""), x_true);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J);
  const double bad = -0.03 * eig.eigenvalues()(3);
  const Eigen::Matrix4d J_bad =
      J + (bad - eig.eigenvalues()(0)) * eig.eigenvectors().col(0) * eig.eigenvectors().col(0).transpose();
  LmiLeastSquares p;
  p.R = body_regressor(30, rng);
  p.r = p.R * parameters_of_pseudo_inertia(J_bad) + 1e-3 * random_vector(180, rng);
  p.blocks.push_back(pseudo_inertia(0, "pseudo-inertia"));
  if (x_real) *x_real = x_true;
  return p;
}

TEST_P(BothSolvers, NonPhysicalFitsBecomePhysicalOnTheBoundary) {
  std::mt19937_64 rng(11);
  Eigen::VectorXd x_real;
  const LmiLeastSquares p = non_physical_body_problem(rng, &x_real);
  const Eigen::VectorXd ls = p.R.colPivHouseholderQr().solve(p.r);
  const Eigen::Matrix4d J_ls = block_at(p.blocks[0], ls);
  ASSERT_LT(min_eigenvalue(J_ls), -0.01 * J_ls.norm());  // the fit is not physical
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  const Eigen::Matrix4d J = block_at(p.blocks[0], s.x);
  const Eigen::Vector4d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(J).eigenvalues();
  EXPECT_GT(lambda(0), -1e-9 * lambda(3)) << lambda.transpose();  // physical ...
  EXPECT_LT(lambda(0), 1e-6 * lambda(3)) << lambda.transpose();   // ... and on the boundary: J singular
  EXPECT_GE(s.objective, (p.R * ls - p.r).squaredNorm());
  EXPECT_LE(s.objective, (p.R * x_real - p.r).squaredNorm());  // no worse than the real body
  expect_kkt(p, s, 1e-6);
  std::printf("[   info   ] %s: non-physical fit: lambda(J) = %.3g %.3g %.3g %.3g, %d iterations\n",
              solver_name(GetParam()), lambda(0), lambda(1), lambda(2), lambda(3), s.iterations);
}

TEST(SdpSolversAgree, OnTheNonPhysicalBody) {
  std::mt19937_64 rng(11);
  const LmiLeastSquares p = non_physical_body_problem(rng);
  SdpOptions o;
  const SdpResult a = solve_lmi_least_squares(p, o);
  o.solver = SdpSolver::DSDP;
  const SdpResult b = solve_lmi_least_squares(p, o);
  EXPECT_TRUE(a.converged && b.converged) << a.status << "\n" << b.status;
  EXPECT_LT(relative_difference(a.x, b.x), 1e-6) << a.x.transpose() << "\n" << b.x.transpose();
  EXPECT_NEAR(a.objective, b.objective, 1e-8 * a.objective);
  std::printf("[   info   ] non-physical body: SDPA and DSDP differ by %.2g (relative), objectives by %.2g\n",
              relative_difference(a.x, b.x), std::abs(a.objective - b.objective) / a.objective);
}

/// Two bodies of very different size (800 kg, inertia ~50 kg m^2; 0.2 kg, inertia ~1e-4 kg m^2,
/// first moments ~2e-3 kg m): 20 parameters over 1e-4 .. 1e3, rows of each body and rows where
/// both act (a joint carrying both).
LmiLeastSquares two_body_problem(std::mt19937_64& rng, bool physical, Eigen::VectorXd* x_true) {
  const Body heavy = test_body(800, {0.2, -0.1, 0.3}, {40, 55, 70}, rng);
  const Body light = test_body(0.2, {0.01, 0.015, -0.008}, {1e-4, 1.5e-4, 2e-4}, rng);
  Eigen::VectorXd x(20);
  x << standard_of(heavy), standard_of(light);
  if (!physical) {  // the light body's J with a negative eigenvalue
    const Eigen::Matrix4d J = block_at(pseudo_inertia(0, ""), x.tail(10));
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(J);
    const Eigen::Vector4d v = eig.eigenvectors().col(0);
    x.tail(10) =
        parameters_of_pseudo_inertia(J - (eig.eigenvalues()(0) + 0.05 * eig.eigenvalues()(3)) * v * v.transpose());
  }
  const Eigen::MatrixXd Y1 = body_regressor(20, rng), Y2 = body_regressor(20, rng), Y3 = body_regressor(20, rng);
  LmiLeastSquares p;
  p.R = Eigen::MatrixXd::Zero(360, 20);
  p.R.block(0, 0, 120, 10) = Y1;
  p.R.block(120, 10, 120, 10) = Y2;
  p.R.block(240, 0, 120, 10) = Y3;
  p.R.block(240, 10, 120, 10) = Y3;
  p.r = p.R * x;
  p.blocks = {pseudo_inertia(0, "heavy body"), pseudo_inertia(10, "light body")};
  *x_true = x;
  return p;
}

TEST_P(BothSolvers, BodiesOfVeryDifferentSizesAreIdentified) {
  std::mt19937_64 rng(12);
  Eigen::VectorXd x_true;
  const LmiLeastSquares p = two_body_problem(rng, true, &x_true);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  // each body to 1e-7 of its own size
  EXPECT_LT(relative_difference(s.x.head(10), x_true.head(10)), 1e-7) << s.status;
  EXPECT_LT(relative_difference(s.x.tail(10), x_true.tail(10)), 1e-7) << s.status;
  SdpOptions raw = options();
  raw.scale = false;
  std::string raw_result;
  try {
    const SdpResult r = solve_lmi_least_squares(p, raw);
    raw_result = fmt_result(r, x_true);
  } catch (const NumericalError& e) {
    raw_result = e.what();
  }
  std::printf("[   info   ] %s, 1e-4 .. 1e3: scaled: light body to %.2g, %d iterations; unscaled: %s\n",
              solver_name(GetParam()), relative_difference(s.x.tail(10), x_true.tail(10)), s.iterations,
              raw_result.c_str());
}

TEST_P(BothSolvers, ANonPhysicalLightBodyNextToAHeavyOneEndsOnItsBoundary) {
  std::mt19937_64 rng(13);
  Eigen::VectorXd x_bad;
  const LmiLeastSquares p = two_body_problem(rng, false, &x_bad);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  const Eigen::Vector4d heavy =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(block_at(p.blocks[0], s.x)).eigenvalues();
  const Eigen::Vector4d light =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(block_at(p.blocks[1], s.x)).eigenvalues();
  EXPECT_GT(heavy(0), 1e-3 * heavy(3)) << heavy.transpose();   // inside
  EXPECT_GT(light(0), -1e-9 * light(3)) << light.transpose();  // on the boundary, in its own scale
  EXPECT_LT(light(0), 1e-6 * light(3)) << light.transpose();
  expect_kkt(p, s, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// A palletizer's size: 100 variables, 20 blocks of size 4

TEST(SdpSize, HundredVariablesAndTwentyBlocksOfFour) {
  std::mt19937_64 rng(14);
  const int n = 100, m = 1000;
  // feasible at x0 (every block the identity there), columns scaled over 1e-3 .. 1e3
  std::uniform_real_distribution<double> exponent(-3, 3);
  Eigen::VectorXd D(n);
  for (int i = 0; i < n; ++i) D(i) = std::pow(10.0, exponent(rng));
  const Eigen::VectorXd x0 = random_vector(n, rng).cwiseProduct(D);
  LmiLeastSquares p;
  p.R = random_matrix(m, n, rng) * D.cwiseInverse().asDiagonal();
  p.r = p.R * (x0 + 0.5 * random_vector(n, rng).cwiseProduct(D)) + 0.01 * random_vector(m, rng);
  std::uniform_int_distribution<int> pick(0, n - 1);
  for (int k = 0; k < 20; ++k) {
    LmiBlock b{4, Eigen::MatrixXd::Identity(4, 4), {}, "block " + std::to_string(k)};
    for (int t = 0; t < 10; ++t) {
      const int i = (5 * k + t) % n;  // every variable in two blocks
      const Eigen::MatrixXd A = 0.5 * random_symmetric(4, rng) / D(i);
      b.terms.emplace_back(i, A);
      b.constant -= x0(i) * A;
    }
    (void)pick;
    p.blocks.push_back(b);
  }
  SdpResult result[2];
  for (int k = 0; k < 2; ++k) {
    SdpOptions o;
    o.solver = kSolvers[k];
    const auto start = std::chrono::steady_clock::now();
    result[k] = solve_lmi_least_squares(p, o);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const SdpResult& s = result[k];
    int active = 0;
    for (const LmiBlock& b : p.blocks) active += min_eigenvalue(block_at(b, s.x)) < 1e-6;
    std::printf("[   info   ] %s: n = %d, m = %d, 20 blocks 4x4 (%d active): %.3f s, %d iterations, %s\n",
                solver_name(o.solver), n, m, active, seconds, s.iterations, s.status.c_str());
    EXPECT_TRUE(s.converged) << s.status;
    EXPECT_GT(active, 0);
    expect_kkt(p, s, 1e-6);
  }
  EXPECT_LT((result[0].x - result[1].x).cwiseQuotient(D).norm() / result[0].x.cwiseQuotient(D).norm(), 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Degenerate problems

TEST_P(BothSolvers, AVariableThatNothingInvolvesKeepsItsStart) {
  std::mt19937_64 rng(15);
  LmiLeastSquares p;
  p.R = random_matrix(12, 4, rng);
  p.R.col(2).setZero();
  p.r = random_vector(12, rng);
  p.start = Eigen::Vector4d(0.1, 0.2, 7.5, 0.3);
  p.blocks.push_back(lower_bound(0, 10));
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_EQ(s.x(2), 7.5);
  EXPECT_NEAR(s.x(0), 10, 1e-7);
}

TEST_P(BothSolvers, WithoutDataAFeasiblePointIsFound) {
  LmiLeastSquares p = hyperbola_problem();
  p.R = Eigen::MatrixXd::Zero(0, 2);
  p.r.resize(0);
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_TRUE(s.converged) << s.status;
  EXPECT_EQ(s.objective, 0);
  EXPECT_GT(s.min_eigenvalue, -1e-9);
}

// Fewer rows than variables: many minimisers (R x = r has a 2-dimensional solution set inside the
// box); one of them is returned, and the status says that the minimiser is not unique. (SDPA
// may not certify its point here: the optimal face makes its Schur matrix singular.)
TEST_P(BothSolvers, FewerRowsThanVariablesGiveOneOfTheMinimisers) {
  std::mt19937_64 rng(16);
  LmiLeastSquares p;
  p.R = random_matrix(2, 4, rng);
  const Eigen::Vector4d inside(0.2, -0.3, 0.1, 0.4);
  p.r = p.R * inside;
  for (int i = 0; i < 4; ++i) {
    p.blocks.push_back(lower_bound(i, -1));
    p.blocks.push_back(upper_bound(i, 1));
  }
  const SdpResult s = solve_lmi_least_squares(p, options());
  EXPECT_GT(s.min_eigenvalue, -1e-9) << s.status;
  EXPECT_LT(s.objective, 1e-12 * p.r.squaredNorm()) << s.status;
  EXPECT_NE(s.status.find("R has rank 2 for 4 variables"), std::string::npos) << s.status;
  std::printf("[   info   ] %s, 2 rows, 4 variables: %s\n", solver_name(GetParam()), s.status.c_str());
}

// ---------------------------------------------------------------------------------------------
// Errors

std::string invalid_argument_of(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::invalid_argument& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected std::invalid_argument, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected std::invalid_argument, nothing thrown";
  return "";
}

TEST(SdpErrors, WrongSizesAreInvalidArguments) {
  LmiLeastSquares good;
  good.R = Eigen::MatrixXd::Identity(3, 3);
  good.r = Eigen::VectorXd::Ones(3);
  good.blocks.push_back(lower_bound(0, 0));
  const auto with = [&](const std::function<void(LmiLeastSquares&)>& edit) {
    LmiLeastSquares p = good;
    edit(p);
    return [p] { solve_lmi_least_squares(p); };
  };
  const struct {
    std::function<void()> call;
    std::string message;
  } cases[] = {
      {with([](LmiLeastSquares& p) { p.r = Eigen::VectorXd::Ones(4); }), "r has 4 entries, R has 3 rows"},
      {with([](LmiLeastSquares& p) { p.R.resize(0, 0), p.r.resize(0); }), "R has no columns"},
      {with([](LmiLeastSquares& p) { p.start = Eigen::VectorXd::Zero(2); }), "start has 2 entries, R has 3 columns"},
      {with([](LmiLeastSquares& p) { p.blocks[0].terms[0].first = 3; }),
       "blocks[0] ('x0 >= c') term 0 names variable 3, there are 3 variables (0..2)"},
      {with([](LmiLeastSquares& p) { p.blocks[0].constant = Eigen::MatrixXd::Zero(2, 2); }),
       "blocks[0] ('x0 >= c') constant is 2x2, the block's size is 1"},
      {with([](LmiLeastSquares& p) {
         p.blocks.push_back({2, Eigen::MatrixXd::Zero(2, 2), {{1, Eigen::MatrixXd::Zero(1, 1)}}, ""});
       }),
       "blocks[1] term 0 (variable 1) coefficient is 1x1, the block's size is 2"},
      {with([](LmiLeastSquares& p) {
         Eigen::MatrixXd A(2, 2);
         A << 1, 2, 3, 4;
         p.blocks.push_back({2, {}, {{1, A}}, "lopsided"});
       }),
       "blocks[1] ('lopsided') term 0 (variable 1) coefficient is not symmetric"},
      {with([](LmiLeastSquares& p) { p.blocks[0].size = 0; }), "blocks[0] ('x0 >= c') has size 0"},
      {with([](LmiLeastSquares& p) { p.R(1, 1) = std::nan(""); }), "not finite"},
  };
  for (const auto& c : cases) {
    const std::string msg = invalid_argument_of(c.call);
    EXPECT_NE(msg.find("solve_lmi_least_squares: "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << msg;
  }
  SdpOptions o;
  o.tolerance = 0;
  EXPECT_NE(invalid_argument_of([&] { solve_lmi_least_squares(good, o); }).find("options.tolerance is 0"),
            std::string::npos);
  o = {};
  o.max_iterations = 0;
  EXPECT_NE(invalid_argument_of([&] { solve_lmi_least_squares(good, o); }).find("options.max_iterations is 0"),
            std::string::npos);
}

std::string numerical_error_of(const LmiLeastSquares& p, const SdpOptions& o) {
  try {
    solve_lmi_least_squares(p, o);
  } catch (const NumericalError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected NumericalError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected NumericalError, nothing thrown";
  return "";
}

TEST_P(BothSolvers, InfeasibleProblemsAreNumericalErrors) {
  std::mt19937_64 rng(6);
  LmiLeastSquares p;
  p.R = random_matrix(10, 3, rng);
  p.r = random_vector(10, rng);
  // x1 >= 1 and x1 <= -1
  LmiLeastSquares bounds = p;
  bounds.blocks = {lower_bound(1, 1), upper_bound(1, -1)};
  std::string msg = numerical_error_of(bounds, options());
  EXPECT_NE(msg.find("infeasible"), std::string::npos) << msg;
  EXPECT_NE(msg.find(solver_name(GetParam())), std::string::npos) << msg;
  // the solver's phase is said once (SDPA's own "pdINF criteria" line repeated it)
  for (const char* phase : {"pdINF", "pINF", "dINF", "pUNBD", "dUNBD"}) {
    const size_t first = msg.find(phase);
    if (first != std::string::npos) EXPECT_EQ(msg.find(phase, first + 1), std::string::npos) << msg;
  }
  // [[x0, x2 + 1], [x2 + 1, -x0 - 1]] >= 0 needs x0 >= 0 and -x0 - 1 >= 0
  LmiLeastSquares block = p;
  Eigen::MatrixXd C(2, 2), A0(2, 2), A2(2, 2);
  C << 0, 1, 1, -1;
  A0 << 1, 0, 0, -1;
  A2 << 0, 1, 1, 0;
  block.blocks = {{2, C, {{0, A0}, {2, A2}}, "contradiction"}};
  msg = numerical_error_of(block, options());
  EXPECT_NE(msg.find("infeasible"), std::string::npos) << msg;
  // a block that does not depend on x and is not PSD
  LmiLeastSquares constant = p;
  constant.blocks = {{2, Eigen::Matrix2d(Eigen::Vector2d(1, -1).asDiagonal()), {}, "constant"}};
  msg = numerical_error_of(constant, options());
  EXPECT_NE(msg.find("blocks[0] ('constant') does not depend on x and is not positive semidefinite"), std::string::npos)
      << msg;
}

// An iteration limit: the point is returned when it is feasible (converged = false, the status
// says why), a NumericalError otherwise; never a point outside the blocks as a solution.
TEST_P(BothSolvers, AnIterationLimitIsReportedNotHidden) {
  const LmiLeastSquares p = nearest_psd_problem(Eigen::Vector3d(2.0, 0.5, -1.5).asDiagonal());
  for (int limit : {1, 2, 4, 6}) {
    SdpOptions o = options();
    o.max_iterations = limit;
    try {
      const SdpResult s = solve_lmi_least_squares(p, o);
      EXPECT_FALSE(s.converged) << limit << ": " << s.status;
      EXPECT_LE(s.iterations, limit) << s.status;
      EXPECT_GT(s.min_eigenvalue, -std::sqrt(o.tolerance)) << s.status;
      std::printf("[   info   ] %s, %d iterations: %s\n", solver_name(GetParam()), limit, s.status.c_str());
    } catch (const NumericalError& e) {
      std::printf("[   info   ] %s, %d iterations: NumericalError: %s\n", solver_name(GetParam()), limit, e.what());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The solvers stay silent

TEST(SdpSideEffects, NothingIsPrinted) {
  std::mt19937_64 rng(7);
  LmiLeastSquares p = hyperbola_problem();
  LmiLeastSquares infeasible;
  infeasible.R = random_matrix(10, 3, rng);
  infeasible.r = random_vector(10, rng);
  infeasible.blocks = {lower_bound(1, 1), upper_bound(1, -1)};
  for (SdpSolver solver : kSolvers) {
    SdpOptions o;
    o.solver = solver;
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    solve_lmi_least_squares(p, o);
    try {
      solve_lmi_least_squares(infeasible, o);
    } catch (const NumericalError&) {
    }
    o.max_iterations = 3;  // stopped early
    try {
      solve_lmi_least_squares(p, o);
    } catch (const NumericalError&) {
    }
    const std::string out = ::testing::internal::GetCapturedStdout();
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(out, "") << solver_name(solver);
    EXPECT_EQ(err, "") << solver_name(solver);
  }
}

INSTANTIATE_TEST_SUITE_P(Sdp, BothSolvers, ::testing::ValuesIn(kSolvers), solver_param_name);

}  // namespace
