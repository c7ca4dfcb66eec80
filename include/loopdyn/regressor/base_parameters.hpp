#pragma once
/// \file base_parameters.hpp
/// Numeric base (minimal) inertial parameters (Gautier 1990; seed 2.6.4 and chapter 4).
///
/// The closed-chain regressor Y (n1 x p) is stacked at many random states within the limits
/// (deterministic seed). Its columns are scaled to unit norm; the rank r is read from the
/// singular values, and the gap sigma_r / sigma_{r+1} is reported. The base columns are chosen
/// greedily in Khalil's preference order (per body in frame order: XX XY XZ YZ ZZ MX MY, then
/// YY MZ M), so that the parameters that Khalil & Bennis regroup into a predecessor (YY, MZ, M
/// of revolute joints) become the dependent ones. With W = [W_1 W_2] (base, dependent columns),
/// W_2 = W_1 K and the base parameters are X_b = X_1 + K X_2; the minimal regressor is
/// Y_b = Y(:, base) and Y_b X_b == Y X.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/model.hpp"
#include "loopdyn/model/parameters.hpp"

namespace loopdyn {

enum class GravityCase {
  File,    ///< the description's gravity vector
  General  ///< any gravity vector (base set valid for every mounting)
};

struct NumericBaseOptions {
  GravityCase gravity = GravityCase::File;
  int samples = 0;                   ///< random states; 0: enough for 5 rows per parameter
  std::uint64_t seed = 1;            ///< sampling seed (the result must not depend on it)
  ExplicitOptions explicit_options;  ///< the parallelogram plans of the explicit solution (TE)
};

struct NumericBase {
  int standard = 0;                     ///< number of standard parameters p
  int rank = 0;                         ///< numeric rank r = number of base parameters
  std::vector<double> singular_values;  ///< of the column-scaled stacked regressor, descending
  double gap = 0;                       ///< sigma_r / sigma_{r+1} (infinity when r = p)
  bool clear = true;                    ///< gap >= 1e6 and sigma_r / sigma_1 >= 1e-8
  std::vector<int> base;                ///< indices of the base columns (order of X_b)
  std::vector<int> dependent;           ///< the other nonzero columns
  std::vector<int> zero;                ///< columns that are identically zero (no effect)
  Eigen::MatrixXd K;                    ///< r x |dependent|: X_b = X(base) + K X(dependent)
  double fit_residual = 0;              ///< max |W_1 K - W_2| relative to the column norms
  std::vector<std::string> warnings;
  int samples = 0;
};

/// Numeric base parameters of the model's closed-chain regressor (bodies and drives).
/// Complexity: the regressor stacked at max(50, 5 p / n1) random states (5 p rows for p standard
/// parameters), one Householder QR of it (O(p^3): 10 p^3 flops), the SVD and the column choice on
/// the p x p factor (O(p^3)). Memory 5 p^2 doubles. Refused (check_base_size) beyond
/// kMaxBaseStandardParameters.
NumericBase numeric_base_parameters(const Model& model, const NumericBaseOptions& options = {});

/// The largest number of standard parameters the base-parameter computations accept: 1000, i.e. 100
/// bodies (the numeric base of a 100-joint serial chain takes about 2 s on one core; every shipped
/// robot has at most 100 parameters). Beyond, the O(p^3) work grows to minutes and the memory to gigabytes.
inline constexpr int kMaxBaseStandardParameters = 1000;

/// Throws InputError naming the size, the cost and the limit when `model` has more than
/// kMaxBaseStandardParameters standard parameters (numeric_base_parameters and
/// symbolic_base_parameters call it first).
void check_base_size(const Model& model);

/// Random active coordinates, uniform within the limits (in [-pi, pi] without limits).
std::vector<double> sample_active(const Model& model, std::mt19937_64& rng);

/// Random active values within the limits (sample_active) where every loop closes (by `method`) away
/// from a singular pose (singularity measure >= kSingularWarning): other draws are drawn again. Throws
/// InputError when 1000 draws in a row give none (the limits reach past the loops' workspace
/// everywhere), naming the last reason.
std::vector<double> closable_active(const Model& model, std::mt19937_64& rng, KinematicsMethod method,
                                    const ExplicitOptions& options = {});

/// The regressor stacked at `samples` random states within the limits (rows: n1 per state, the
/// positions drawn by closable_active); for
/// GravityCase::General the states cycle through three orthogonal gravity directions. The loops
/// are solved by TE (with the parallelogram plans of `options`) where every loop has an explicit
/// form, else by IC.
Eigen::MatrixXd stacked_regressor(const Model& model, GravityCase gravity, int samples, std::uint64_t seed,
                                  const ExplicitOptions& options = {});

/// The default number of states: enough for 5 rows per standard parameter, at least 50.
int default_samples(const Model& model);

/// Rank, gap, greedy base choice among the candidate columns `order` (in preference order; the
/// other columns are ignored) and K, for a stacked regressor W.
/// `names` names W's columns in messages (default: the standard parameters).
NumericBase analyse_columns(const Model& model, const Eigen::MatrixXd& W, const std::vector<int>& order,
                            const std::vector<std::string>* names = nullptr);

/// X_b = X(base) + K X(dependent).
Eigen::VectorXd base_values(const NumericBase& b, const Eigen::VectorXd& X);

/// X_b[i] as text in the names of W's columns, e.g. "MX2 + 0.5*MX3" (K entries below 1e-12 left
/// out, factors of magnitude 1 not written).
std::string base_expression(const NumericBase& b, const std::vector<std::string>& names, size_t i);
/// The name of X_b[i]: its base column's, with an R before the first digit when other columns are
/// regrouped into it ("MXR2").
std::string base_name(const NumericBase& b, const std::vector<std::string>& names, size_t i);
/// Y_b = Y(:, base).
Eigen::MatrixXd base_regressor(const NumericBase& b, const Eigen::MatrixXd& Y);

/// The model with gravity replaced (the general-gravity case samples several directions).
Model with_gravity(const Model& model, const Vec3<double>& g);

}  // namespace loopdyn
