#include "loopdyn/kinematics/explicit_constraints.hpp"

namespace loopdyn {

namespace detail {

void throw_no_intersection(const Loop& loop, const char* what, double disc) {
  throw NumericalError(fmt::format(
      "error: loop {} (frame {} closes frame {}) cannot close here: {} of its explicit solution do not intersect "
      "(discriminant {:.3g} < 0); the active coordinates are outside the loop's workspace",
      loop.index + 1, loop.closing, loop.target, what, disc));
}

}  // namespace detail

std::string explicit_form_problem(const Model& model, const ExplicitOptions& options) {
  std::string why;
  for (const Loop& loop : model.loops) {
    const ExplicitPlan& plan = explicit_plan(loop, options);
    if (plan.kind == ExplicitPlan::Kind::None)
      why += fmt::format("{}loop {} (frame {} closes frame {}): {}", why.empty() ? "" : "; ", loop.index + 1,
                         loop.closing, loop.target, plan.reason);
  }
  return why;
}

std::vector<std::string> model_warnings(const Model& model, const ExplicitOptions& options) {
  if (options.parallelogram_identities) return model.warnings;
  // Model::warnings ends with the default plans' warnings, in explicit order: replace those
  std::vector<std::string> plan_warnings, chosen;
  for (int li : model.explicit_order) {
    const Loop& loop = model.loops[static_cast<size_t>(li)];
    if (!loop.plan.warning.empty()) plan_warnings.push_back(loop.plan.warning);
    const ExplicitPlan& p = explicit_plan(loop, options);
    if (!p.warning.empty()) chosen.push_back(p.warning);
  }
  std::vector<std::string> w(model.warnings.begin(), model.warnings.end() - static_cast<long>(plan_warnings.size()));
  w.insert(w.end(), chosen.begin(), chosen.end());
  return w;
}

namespace {

ExplicitSolution solution(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                          std::span<const double> qdd1, ExplicitMode mode, const ExplicitOptions& options,
                          std::span<const double> hint) {
  using J2d = Jet2<double>;
  const int n1 = model.n_active, n = model.n();
  const std::span<const double> h = hint.empty() ? std::span<const double>(model.q_ref) : hint;
  const bool rates = !qd1.empty(), accelerations = !qdd1.empty();
  std::vector<J2d> q1j(static_cast<size_t>(n1));
  for (int i = 0; i < n1; ++i) q1j[i] = J2d(q1[i], rates ? qd1[i] : 0.0, accelerations ? qdd1[i] : 0.0);
  const CoordState<J2d> st = solve_explicit(model, q1j, mode, h, options);
  ExplicitSolution r;
  r.q.resize(n);
  if (rates) r.qd.resize(n);
  if (accelerations) r.qdd.resize(n);
  for (int i = 0; i < n; ++i) {
    J2d x = st[i].x;
    if (i >= n1 && model.is_revolute(i) && mode == ExplicitMode::TE)
      x = detail::unwrap_to(atan2(st[i].s, st[i].c), h[static_cast<size_t>(i)]);  // angle of the TE (cos, sin)
    r.q[i] = x.v;
    if (rates) r.qd[i] = x.d1;
    if (accelerations) r.qdd[i] = x.d2;
  }
  return r;
}

}  // namespace

ExplicitSolution explicit_solution(const Model& model, std::span<const double> q1, ExplicitMode mode,
                                   const ExplicitOptions& options, std::span<const double> hint) {
  check_size("explicit_solution", "q1", q1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  check_size("explicit_solution", "hint", hint.size(), static_cast<size_t>(model.n()), "coordinates", true);
  return solution(model, q1, {}, {}, mode, options, hint);
}

ExplicitSolution explicit_solution(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                                   std::span<const double> qdd1, ExplicitMode mode, const ExplicitOptions& options,
                                   std::span<const double> hint) {
  const auto n1 = static_cast<size_t>(model.n_active);
  check_size("explicit_solution", "q1", q1.size(), n1, "active coordinates");
  check_size("explicit_solution", "qd1", qd1.size(), n1, "active coordinates");
  check_size("explicit_solution", "qdd1", qdd1.size(), n1, "active coordinates", true);
  check_size("explicit_solution", "hint", hint.size(), static_cast<size_t>(model.n()), "coordinates", true);
  return solution(model, q1, qd1, qdd1, mode, options, hint);
}

}  // namespace loopdyn
