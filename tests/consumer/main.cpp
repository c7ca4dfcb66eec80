// Uses the installed loopdyn: loads a description, computes the closed-chain inverse dynamics by
// two methods and prints the largest difference (the caller checks it); solves a bounded least
// squares with both SDP solvers (their libraries, private to loopdyn, must reach this link).
#include <cmath>
#include <cstdio>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/identification/sdp.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer ROBOT.yaml\n");
    return 2;
  }
  const loopdyn::Model m = loopdyn::load_model(argv[1]);
  const Eigen::VectorXd X = loopdyn::standard_parameters(m).values;
  const std::vector<double> q1{0.3, 1.2, 1.3, 0.5}, qd1{0.5, 0.2, -0.3, 1}, qdd1{0, 0.1, 0.2, 0};
  const auto te = loopdyn::closed_state(m, q1, qd1, qdd1, loopdyn::KinematicsMethod::TE);
  const auto ic = loopdyn::closed_state(m, q1, qd1, qdd1, loopdyn::KinematicsMethod::IC);
  const Eigen::VectorXd a = loopdyn::inverse_dynamics(m, X, te, qd1, qdd1);
  const Eigen::VectorXd b = loopdyn::inverse_dynamics(m, X, ic, qd1, qdd1);
  std::printf("tau_te = %.6f %.6f %.6f %.6f\nmax |te - ic| / |te| = %.3g\n", a[0], a[1], a[2], a[3],
              (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff());
  // min (x - 2)^2 subject to 1 - x >= 0: x = 1
  loopdyn::LmiLeastSquares p;
  p.R = Eigen::MatrixXd::Ones(1, 1);
  p.r = Eigen::VectorXd::Constant(1, 2.0);
  p.blocks.push_back({1, Eigen::MatrixXd::Ones(1, 1), {{0, -Eigen::MatrixXd::Ones(1, 1)}}, "x <= 1"});
  bool sdp_ok = true;
  for (const auto solver : {loopdyn::SdpSolver::SDPA, loopdyn::SdpSolver::DSDP}) {
    loopdyn::SdpOptions o;
    o.solver = solver;
    const double x = loopdyn::solve_lmi_least_squares(p, o).x[0];
    std::printf("%s: x = %.9f (expected 1)\n", loopdyn::solver_name(solver), x);
    sdp_ok = sdp_ok && std::abs(x - 1) < 1e-7;
  }
  return (a - b).cwiseAbs().maxCoeff() <= 1e-10 * a.cwiseAbs().maxCoeff() && sdp_ok ? 0 : 1;
}
