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
    v.names.push_back(base_name(nb, pm.names, i));
    v.expressions.push_back(base_expression(nb, pm.names, i));
  }
  v.values = base_values(nb, pm.theta);
  const Eigen::MatrixXd C =
      (B_given.size() ? B_given : base_coefficients(model, symbolic_base_parameters(model, GravityCase::File))) * pm.A;
  if (C.rows() > 0 && C.cols() > 0) {  // (no base parameters: rank 0; Eigen's SVD needs both sizes)
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(C).singularValues();
    while (v.rank_symbolic < sv.size() && sv[v.rank_symbolic] > 1e-10 * sv[0]) ++v.rank_symbolic;
  }
  return v;
}

}  // namespace loopdyn::study
