#include "loopdyn/kinematics/solve_point.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "loopdyn/kinematics/assembly.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn {

namespace {

double max_abs(std::span<const double> v) {
  double m = 0;
  for (double x : v) m = std::isnan(x) ? HUGE_VAL : std::max(m, std::abs(x));  // a NaN counts as infinite
  return m;
}

}  // namespace

const char* method_name(KinematicsMethod m) {
  switch (m) {
    case KinematicsMethod::TE: return "te";
    case KinematicsMethod::DE: return "de";
    default: return "ic";
  }
}

KinematicsMethod default_method(const Model& model, const ExplicitOptions& options) {
  return explicit_form_problem(model, options).empty() ? KinematicsMethod::TE : KinematicsMethod::IC;
}

PointSolution solve_point(const Model& model, std::span<const double> q1, std::span<const double> qd1,
                          std::span<const double> qdd1, KinematicsMethod method, const ExplicitOptions& options,
                          std::span<const double> previous) {
  const auto n1 = static_cast<size_t>(model.n_active);
  check_size("solve_point", "q1", q1.size(), n1, "active coordinates");
  check_size("solve_point", "qd1", qd1.size(), n1, "active coordinates", true);
  check_size("solve_point", "qdd1", qdd1.size(), n1, "active coordinates", true);
  check_size("solve_point", "previous", previous.size(), static_cast<size_t>(model.n()), "coordinates", true);
  if (qd1.empty() && !qdd1.empty())
    throw std::invalid_argument("solve_point: qdd1 is given without qd1 (the passive accelerations need both)");
  PointSolution p;
  if (method == KinematicsMethod::IC) {
    p.q = assemble(model, q1, previous);
    if (!qd1.empty()) {
      const ImplicitRates r = implicit_rates(model, p.q, qd1, qdd1);
      p.qd.assign(qd1.begin(), qd1.end());
      for (int i = 0; i < model.n_passive; ++i) p.qd.push_back(r.qd2[i]);
      if (!qdd1.empty()) {
        p.qdd.assign(qdd1.begin(), qdd1.end());
        for (int i = 0; i < model.n_passive; ++i) p.qdd.push_back(r.qdd2[i]);
      }
    }
  } else {
    const ExplicitMode mode = method == KinematicsMethod::TE ? ExplicitMode::TE : ExplicitMode::DE;
    const ExplicitSolution s = qd1.empty() ? explicit_solution(model, q1, mode, options, previous)
                                           : explicit_solution(model, q1, qd1, qdd1, mode, options, previous);
    p.q = s.q;
    p.qd = s.qd;
    p.qdd = s.qdd;
  }
  for (double x : p.q)
    if (!std::isfinite(x)) throw NumericalError("error: the solution is not finite here (singular pose)");
  const Eigen::VectorXd h = constraint_residual(model, p.q);
  p.residual = h.size() ? h.cwiseAbs().maxCoeff() : 0.0;
  // one criterion for every method: TE and DE would otherwise return huge rates at a dead point
  p.singularity = singularity_measure(model, p.q);
  if (const std::string w = check_singularity(model, p.q, p.singularity); !w.empty()) p.warnings.push_back(w);
  // not singular (check_singularity throws there): rates that are not finite overflowed
  for (const auto* v : {&p.qd, &p.qdd})
    for (double x : *v)
      if (!std::isfinite(x))
        throw OverflowError(
            fmt::format("error: the passive rates overflow: they are not finite in double precision at "
                        "active rates up to {:.3g} and accelerations up to {:.3g}, while the pose is not "
                        "singular (sigma_min / sigma_max of J2 = {:.3g}); give rates and accelerations "
                        "of a physical size",
                        max_abs(qd1), max_abs(qdd1), p.singularity));
  return p;
}

}  // namespace loopdyn
