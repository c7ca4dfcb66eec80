#pragma once
// The generated functions against the numeric library at random states, shared by the test of
// the straight-line programs (evaluated in the library) and the test of the compiled C. The
// library computes the closed chain numerically (TE kinematics, W by jets, RNEA in double, Y X
// with all standard parameters, then the base-parameter reduction); the generated functions get
// only (q, qd, qdd) and xb.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>
#include <random>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {

/// Calls generated function `fn` ("feedforward", ...) on input arrays; returns its outputs.
using Evaluate = std::function<std::vector<std::vector<double>>(const std::string& fn,
                                                                const std::vector<std::vector<double>>& inputs)>;

inline std::vector<double> vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// max |a - b| / max(|b|_inf, floor): relative to the size of the library's result.
inline double rel_err(const std::vector<double>& a, const Eigen::VectorXd& b, double floor = 1e-300) {
  EXPECT_EQ(static_cast<Eigen::Index>(a.size()), b.size());
  double e = 0, s = floor;
  for (Eigen::Index i = 0; i < b.size(); ++i) {
    e = std::max(e, std::abs(a[static_cast<size_t>(i)] - b[i]));
    s = std::max(s, std::abs(b[i]));
  }
  return e / s;
}

inline double rel_err(const std::vector<double>& a, const std::vector<double>& b, double floor = 1e-300) {
  return rel_err(a, Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size())), floor);
}

inline Eigen::VectorXd flat(const Eigen::MatrixXd& m) {  // row-major
  Eigen::VectorXd v(m.size());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) v[i * m.cols() + j] = m(i, j);
  return v;
}

/// Worst relative errors of the 7 functions over `states` random states (and random standard
/// parameters around the file's); `tol` defaults to 1e-12 for robots/ and 1e-10 for fixtures.
/// Returns the worst errors in the order feedforward, regressor, mass, coriolis, gravity,
/// passive, base_parameters.
inline std::array<double, 7> check_against_library(const Model& model, const BaseParameterSet& base,
                                                   const Evaluate& eval, const std::string& label, double tol = 0,
                                                   int states = 1000) {
  const int n1 = model.n_active, n2 = model.n_passive;
  const ParameterSet standard = standard_parameters(model);
  const auto p = static_cast<int>(standard.values.size());
  std::mt19937_64 rng(2024);
  std::array<double, 7> worst{};
  int done = 0;
  for (int k = 0; k < states; ++k) {
    const std::vector<double> q1 = sample_q1(model, rng);
    const std::vector<double> qd1 = uniform(static_cast<size_t>(n1), 1.0, rng),
                              qdd1 = uniform(static_cast<size_t>(n1), 2.0, rng);
    Eigen::VectorXd X = Eigen::Map<const Eigen::VectorXd>(uniform(static_cast<size_t>(p), 1.0, rng).data(), p);
    X += standard.values;
    ClosedState s;
    try {
      s = closed_state(model, q1, qd1, qdd1, KinematicsMethod::TE);
    } catch (const NumericalError&) {
      continue;  // outside a loop's workspace (four-bar fixtures without limits)
    }
    ++done;
    const Eigen::VectorXd xb = base_values(model, base, X);
    // (e) standard -> base
    worst[6] = std::max(worst[6], rel_err(eval("base_parameters", {vec(X)})[0], xb));
    // (b) feedforward, relative to the largest of its terms M qdd, c, g (tau itself can nearly
    // cancel, e.g. gravity against inertia)
    const DynamicsTerms t = dynamics_terms(model, X, s, qd1);
    const Eigen::VectorXd tau = inverse_dynamics(model, X, s, qd1, qdd1);
    const Eigen::VectorXd Mqdd = t.M * Eigen::Map<const Eigen::VectorXd>(qdd1.data(), n1);
    const double terms = std::max({max_abs(Mqdd), max_abs(t.c), max_abs(t.g)});
    worst[0] = std::max(worst[0], rel_err(eval("feedforward", {q1, qd1, qdd1, vec(xb)})[0], tau, terms));
    // (c) regressor
    const Eigen::MatrixXd Yb = base_regressor(base, regressor(model, s, qd1, qdd1));
    worst[1] = std::max(worst[1], rel_err(eval("regressor", {q1, qd1, qdd1})[0], flat(Yb)));
    // (d) M, c, g; c and g relative to at least 1e-3 |M| (they vanish at some states)
    worst[2] = std::max(worst[2], rel_err(eval("mass", {q1, vec(xb)})[0], flat(t.M)));
    worst[3] = std::max(worst[3], rel_err(eval("coriolis", {q1, qd1, vec(xb)})[0], t.c, max_abs(t.M) * 1e-3));
    worst[4] = std::max(worst[4], rel_err(eval("gravity", {q1, vec(xb)})[0], t.g, max_abs(t.M) * 1e-3));
    // (a) passive kinematics (angles modulo 2 pi), relative to max(1, |rates|)
    const auto pk = eval("passive", {q1, qd1, qdd1});
    const ExplicitSolution e = explicit_solution(model, q1, qd1, qdd1, ExplicitMode::DE);
    double ev = 0, sv = 1;
    for (int i = 0; i < n2; ++i) {
      const int c = n1 + i;
      ev = std::max(ev, std::abs(coord_diff(model, c, pk[0][static_cast<size_t>(i)], e.q[c])));
      ev = std::max(ev, std::abs(pk[1][static_cast<size_t>(i)] - e.qd[c]));
      ev = std::max(ev, std::abs(pk[2][static_cast<size_t>(i)] - e.qdd[c]));
      sv = std::max({sv, std::abs(e.qd[c]), std::abs(e.qdd[c])});
    }
    worst[5] = std::max(worst[5], ev / sv);
  }
  EXPECT_GT(done, states / 2) << "too few states closed the loops";
  if (tol == 0) {
    // 1e-12 relative for the shipped robots (robots/, within their limits): double-precision
    // identities between two computation orders (the library's and the generated one's), with
    // the base-parameter reduction between. The four-bar fixtures of tests/data have no limits:
    // their states come near the dead points, where W = dq/dq1 is large and both computations
    // lose digits in proportion (seen: 1.3e-12); 1e-10 there.
    tol = model.file.find("/robots/") != std::string::npos ? 1e-12 : 1e-10;
  }
  const char* names[7] = {"feedforward", "regressor", "mass", "coriolis", "gravity", "passive", "base_parameters"};
  for (int i = 0; i < 7; ++i) {
    EXPECT_LT(worst[static_cast<size_t>(i)], tol) << label << ": " << names[i] << " over " << done << " states";
    std::printf("[ %s ] %-16s worst relative error %.2e (%d states)\n", label.c_str(), names[i],
                worst[static_cast<size_t>(i)], done);
  }
  return worst;
}

}  // namespace loopdyn::test
