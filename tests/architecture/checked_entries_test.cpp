// The library's checked public entries: a state vector of the wrong size is a
// std::invalid_argument naming the function, the argument and the sizes; a failed internal
// invariant (LOOPDYN_ASSERT) is a std::logic_error naming the place.

#include <gtest/gtest.h>

#include <functional>
#include <string>
#include <vector>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/rnea.hpp"
#include "loopdyn/dynamics/springs.hpp"
#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/kinematics/solve_point.hpp"
#include "loopdyn/kinematics/spring_geometry.hpp"
#include "loopdyn/regressor/base_parameters.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

/// The std::invalid_argument message of `call` (a test failure when it throws nothing else).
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

// Every public entry that takes state vectors checks their sizes and says which function, which
// argument, and what it expected (the KR 700 PA type: 4 active, 10 coordinates).
TEST(CheckedEntries, WrongSizesAreInvalidArguments) {
  const Model m = load_model(source_path("robots/kr700pa.yaml"));
  const std::vector<double> q1{0.3, 1.2, 1.3, 0.5}, three{0.1, 0.2, 0.3}, q = m.q_ref, q9(9, 0.0), none;
  const ClosedState s = closed_state(m, q1, q1, q1, KinematicsMethod::TE);
  const Eigen::VectorXd X = standard_parameters(m).values;
  const struct {
    std::function<void()> call;
    std::string message;
  } cases[] = {
      {[&] { closed_state(m, q1, three, q1, KinematicsMethod::TE); },
       "closed_state: qd1 has 3 entries, the model has 4 active coordinates"},
      {[&] { closed_state(m, three, q1, q1, KinematicsMethod::IC); }, "closed_state: q1 has 3 entries"},
      {[&] { closed_state(m, q1, q1, q1, KinematicsMethod::IC, q9); },
       "closed_state: previous has 9 entries, the model has 10 coordinates (or give none)"},
      {[&] { inverse_dynamics(m, X, s, q1, three); }, "inverse_dynamics: qdd1 has 3 entries"},
      {[&] { inverse_dynamics(m, Eigen::VectorXd::Zero(3), s, q1, q1); },
       "inverse_dynamics: X has 3 entries, the model has 80 standard parameters"},
      {[&] { dynamics_terms(m, X, s, three); }, "dynamics_terms: qd1 has 3 entries"},
      {[&] { regressor(m, s, q1, three); }, "regressor: qdd1 has 3 entries"},
      {[&] { forward_dynamics(m, X, s, q1, Eigen::VectorXd::Zero(2)); }, "forward_dynamics: tau1 has 2 entries"},
      {[&] { tree_terms(m, X, q, q9); }, "tree_terms: qd has 9 entries, the model has 10 coordinates"},
      {[&] { energy(m, X, q9, q); }, "energy_regressor: q has 9 entries"},
      {[&] { energy_regressor(m, q, q9); }, "energy_regressor: qd has 9 entries"},
      {[&] { forward_kinematics(m, q9); }, "forward_kinematics: q has 9 entries, the model has 10 coordinates"},
      {[&] { constraint_residual(m, q9); }, "constraint_residual: q has 9 entries"},
      {[&] { constraint_jacobian(m, q9); }, "constraint_jacobian: q has 9 entries"},
      {[&] { constraint_bias(m, q, q9); }, "constraint_bias: qd has 9 entries"},
      {[&] { most_singular_loop(m, q9); }, "most_singular_loop: q has 9 entries"},
      {[&] { passive_jacobian_sign(m, q9); }, "passive_jacobian_sign: q has 9 entries"},
      {[&] { implicit_rates(m, q, three); }, "implicit_rates: qd1 has 3 entries"},
      {[&] { implicit_rates(m, q, none, q1); }, "implicit_rates: qdd1 is given without qd1"},
      {[&] { newton_passive(m, q1, q9); }, "newton_passive: q_start has 9 entries"},
      {[&] { assemble(m, three); }, "assemble: q1 has 3 entries, the model has 4 active coordinates"},
      {[&] { assemble(m, q1, q9); }, "assemble: q_from has 9 entries"},
      {[&] { explicit_solution(m, three, ExplicitMode::TE); }, "explicit_solution: q1 has 3 entries"},
      {[&] { explicit_solution(m, q1, q1, three, ExplicitMode::TE); }, "explicit_solution: qdd1 has 3 entries"},
      {[&] { explicit_solution(m, q1, ExplicitMode::DE, {}, q9); }, "explicit_solution: hint has 9 entries"},
      {[&] { solve_explicit(m, three, ExplicitMode::TE); }, "solve_explicit: q1 has 3 entries"},
      {[&] { solve_point(m, q1, q1, three, KinematicsMethod::TE); }, "solve_point: qdd1 has 3 entries"},
      {[&] { solve_point(m, q1, none, q1, KinematicsMethod::TE); }, "solve_point: qdd1 is given without qd1"},
      {[&] { state_from_coordinates(m, std::span<const double>(q9)); }, "state_from_coordinates: q has 9 entries"},
      {[&] {
         const std::vector<double> X8(8, 0.0), zero(static_cast<size_t>(m.n()), 0.0);
         tree_rnea(m, X8, state_from_coordinates(m, std::span<const double>(q)), zero, zero, m.gravity);
       },
       "tree_rnea: X has 8 entries, the model has 80 body parameters"},
      {[&] {
         const std::vector<double> zero(static_cast<size_t>(m.n()), 0.0), short_qd(3, 0.0);
         tree_motion(m, state_from_coordinates(m, std::span<const double>(q)), short_qd, zero, m.gravity);
       },
       "tree_motion: qd has 3 entries"},
      {[&] { base_values(numeric_base_parameters(m), Eigen::VectorXd::Zero(79)); },
       "base_values: X has 79 entries, the model has 80 standard parameters"},
      {[&] { base_regressor(numeric_base_parameters(m), Eigen::MatrixXd::Zero(4, 81)); },
       "base_regressor: Y (columns) has 81 entries"},
      {[&] {
         simulate(m, X, three, q1, 1e-3, 1, KinematicsMethod::TE,
                  [](double, const std::vector<double>&, const std::vector<double>&) { return Eigen::VectorXd(); });
       },
       "simulate: q1 has 3 entries"},
  };
  for (const auto& c : cases) {
    const std::string msg = invalid_argument_of(c.call);
    EXPECT_NE(msg.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << msg;
  }
}

// The springs' entries (robots/kr700pa_balanced.yaml: 81 standard parameters, the last F_balancer).
TEST(CheckedEntries, SpringEntriesCheckTheirSizes) {
  const Model m = load_model(source_path("robots/kr700pa_balanced.yaml"));
  const std::vector<double> q9(9, 0.0);
  const Eigen::VectorXd X80 = Eigen::VectorXd::Zero(80);
  const struct {
    std::function<void()> call;
    std::string message;
  } cases[] = {
      {[&] { spring_tree_regressor(m, q9); }, "spring_tree_regressor: q has 9 entries, the model has 10 coordinates"},
      {[&] { spring_potential_regressor(m, q9); }, "spring_potential_regressor: q has 9 entries"},
      {[&] { spring_potential(m, X80, m.q_ref); }, "spring_potential: X has 80 entries, the model has 81 standard"},
      {[&] { spring_geometry(m, m.springs[0], std::span<const double>(q9)); }, "spring_geometry: q has 9 entries"},
      {[&] { energy(m, X80, m.q_ref, m.q_ref); }, "energy: X has 80 entries, the model has 81 standard parameters"},
  };
  for (const auto& c : cases) {
    const std::string msg = invalid_argument_of(c.call);
    EXPECT_NE(msg.find(c.message), std::string::npos) << "expected '" << c.message << "' in: " << msg;
  }
}

// An internal invariant that fails is a std::logic_error naming the place, the condition and why.
TEST(CheckedEntries, AssertionNamesThePlace) {
  try {
    LOOPDYN_ASSERT(1 + 1 == 3, "arithmetic is broken");
    FAIL() << "no exception";
  } catch (const std::logic_error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("internal error: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("checked_entries_test.cpp:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("arithmetic is broken (1 + 1 == 3)"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(LOOPDYN_ASSERT(2 > 1, std::string("not thrown")));
}

}  // namespace
}  // namespace loopdyn::test
