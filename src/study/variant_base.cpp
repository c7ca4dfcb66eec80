#include "loopdyn/study/variant_base.hpp"

#include <cmath>

#include <fmt/format.h>

#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::study {

VariantBase variant_base(const Model& model, const std::string& spec, const Eigen::MatrixXd& W_given,
                         const Eigen::MatrixXd& B_given) {
  VariantBase v;
  v.variant = parse_variant(model, spec);
  v.map = parameter_map(model, v.variant);
  const Eigen::MatrixXd W =
      W_given.size() ? W_given : stacked_regressor(model, GravityCase::File, default_samples(model), 1);
  const ParameterMap& pm = v.map;
  v.numeric = analyse_columns(model, W * pm.A, pm.preference, &pm.names);
  const NumericBase& nb = v.numeric;
  v.A_base.resize(pm.A.rows(), static_cast<Eigen::Index>(nb.base.size()));
  for (size_t i = 0; i < nb.base.size(); ++i) {
    v.A_base.col(static_cast<Eigen::Index>(i)) = pm.A.col(nb.base[i]);
    std::string name = pm.names[static_cast<size_t>(nb.base[i])];
    std::string expr = name;
    for (size_t d = 0; d < nb.dependent.size(); ++d) {
      const double k = nb.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
      if (std::abs(k) < 1e-12) continue;
      const std::string factor = std::abs(std::abs(k) - 1) < 1e-15 ? "" : fmt::format("{:.12g}*", std::abs(k));
      expr += fmt::format(" {} {}{}", k < 0 ? "-" : "+", factor, pm.names[static_cast<size_t>(nb.dependent[d])]);
    }
    if (expr != name) name.insert(name.find_first_of("0123456789"), "R");  // regrouped
    v.names.push_back(name);
    v.expressions.push_back(expr);
  }
  v.values = base_values(nb, pm.theta);
  const Eigen::MatrixXd C =
      (B_given.size() ? B_given : base_coefficients(model, symbolic_base_parameters(model, GravityCase::File))) * pm.A;
  if (C.cols() > 0) {
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
    while (v.rank_symbolic < sv.size() && sv[v.rank_symbolic] > 1e-10 * sv[0]) ++v.rank_symbolic;
  }
  return v;
}

}  // namespace loopdyn::study
