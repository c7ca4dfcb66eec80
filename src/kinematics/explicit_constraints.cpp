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

ExplicitSolution explicit_solution(const Model& model, const std::vector<double>& q1, ExplicitMode mode,
                                   const std::vector<double>* qd1, const std::vector<double>* qdd1,
                                   const std::vector<double>* hint, const ExplicitOptions& options) {
  using J2d = Jet2<double>;
  const int n1 = model.n_active, n = model.n();
  const std::vector<double>& h = hint ? *hint : model.q_ref;
  std::vector<J2d> q1j(static_cast<size_t>(n1));
  for (int i = 0; i < n1; ++i)
    q1j[i] = J2d(q1[i], qd1 ? (*qd1)[i] : 0.0, qdd1 ? (*qdd1)[i] : 0.0);
  const CoordState<J2d> st = solve_explicit(model, q1j, mode, &h, options);
  ExplicitSolution r;
  r.q.resize(n);
  if (qd1) r.qd.resize(n);
  if (qdd1) r.qdd.resize(n);
  for (int i = 0; i < n; ++i) {
    J2d x = st[i].x;
    if (i >= n1 && model.is_revolute(i) && mode == ExplicitMode::TE)
      x = detail::unwrap_to(atan2(st[i].s, st[i].c), h[static_cast<size_t>(i)]);  // angle of the TE (cos, sin)
    r.q[i] = x.v;
    if (qd1) r.qd[i] = x.d1;
    if (qdd1) r.qdd[i] = x.d2;
  }
  return r;
}

}  // namespace loopdyn
