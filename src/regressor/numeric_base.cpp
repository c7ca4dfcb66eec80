#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/regressor/base_parameters.hpp"

namespace loopdyn {

Model with_gravity(const Model& model, const Vec3<double>& g) {
  Model m = model;
  m.gravity = g;
  return m;
}

namespace {

/// The model's near-parallel-axes warnings, or the general explanation.
std::string near_degenerate_cause(const Model& model) {
  std::string cause;
  for (const std::string& w : model.warnings)
    if (w.find("parallel within") != std::string::npos) cause += (cause.empty() ? "" : "; ") + w;
  return cause.empty() ? "a nearly degenerate geometry (axes nearly but not exactly parallel, rounded angle constants)"
                       : cause;
}

/// Singular values, largest first: by one-sided Jacobi up to 300 columns (every shipped robot: its
/// high relative accuracy for the small values the rank gap is read from), by divide and conquer
/// (Eigen's BDCSVD, O(p^3) with a small constant) beyond, where Jacobi's sweeps take minutes.
Eigen::VectorXd singular_values(const Eigen::MatrixXd& A) {
  if (A.cols() <= 300) return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
  return Eigen::BDCSVD<Eigen::MatrixXd>(A).singularValues();
}

}  // namespace

std::vector<double> sample_active(const Model& m, std::mt19937_64& rng) {
  std::vector<double> q1(static_cast<size_t>(m.n_active));
  for (int i = 0; i < m.n_active; ++i) {
    double lo = -M_PI, hi = M_PI;
    if (m.limits[i]) {
      lo = (*m.limits[i])[0];
      hi = (*m.limits[i])[1];
    }
    q1[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q1;
}

std::vector<double> closable_active(const Model& m, std::mt19937_64& rng, KinematicsMethod method,
                                    const ExplicitOptions& options) {
  constexpr int kDraws = 1000;
  std::string last;
  const std::vector<double> z(static_cast<size_t>(m.n_active), 0.0);
  for (int draw = 0; draw < kDraws; ++draw) {
    const std::vector<double> q1 = sample_active(m, rng);
    if (m.loops.empty()) return q1;
    try {
      const ClosedState cs = closed_state(m, q1, z, z, method, {}, options);
      if (singularity_measure(m, cs.q) >= kSingularWarning) return q1;
      last = fmt::format("q1 = ({:.6g}) is (nearly) a singular pose", fmt::join(q1, ", "));
    } catch (const NumericalError& e) {
      last = e.what();
    }
  }
  throw InputError(fmt::format(
      "{}: none of {} random poses within the limits closes every loop away from a singular pose (the last: {}); "
      "narrow the limits to the loops' workspace (loopdyn check reports the reachable intervals)",
      m.file.empty() ? m.name : m.file, kDraws, last));
}

Eigen::MatrixXd stacked_regressor(const Model& model, GravityCase gravity, int samples, std::uint64_t seed,
                                  const ExplicitOptions& options) {
  const int n1 = model.n_active;
  const int p = standard_parameter_count(model);
  // gravity: the file's, or three independent directions (the regressor is linear in g)
  std::vector<Model> models;
  if (gravity == GravityCase::File) {
    models.push_back(model);
  } else {
    const double gn = std::sqrt(dot(model.gravity, model.gravity));
    const double g = gn > 0 ? gn : 9.81;
    for (Vec3<double> dir : {Vec3<double>{1, 0, 0}, Vec3<double>{0, 1, 0}, Vec3<double>{0, 0, 1}})
      models.push_back(with_gravity(model, g * dir));
  }
  const KinematicsMethod km =
      explicit_form_problem(model, options).empty() ? KinematicsMethod::TE : KinematicsMethod::IC;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  Eigen::MatrixXd W(static_cast<Eigen::Index>(samples) * n1, p);
  for (int s = 0; s < samples; ++s) {
    const Model& m = models[static_cast<size_t>(s) % models.size()];
    const std::vector<double> q1 = closable_active(m, rng, km, options);
    std::vector<double> qd1(static_cast<size_t>(n1)), qdd1(static_cast<size_t>(n1));
    for (int i = 0; i < n1; ++i) {
      qd1[i] = rate(rng);
      qdd1[i] = rate(rng);
    }
    const ClosedState cs = closed_state(m, q1, qd1, qdd1, km, {}, options);
    // (no columns: a robot without inertial parameters; an empty matrix has no rows to address)
    if (p > 0) W.middleRows(static_cast<Eigen::Index>(s) * n1, n1) = regressor(m, cs, qd1, qdd1);
  }
  return W;
}

int default_samples(const Model& model) {
  const int p = standard_parameter_count(model);
  return std::max(50, (5 * p + model.n_active - 1) / model.n_active);
}

NumericBase analyse_columns(const Model& model, const Eigen::MatrixXd& stacked, const std::vector<int>& order,
                            const std::vector<std::string>* column_names) {
  NumericBase nb;
  // no columns (a robot without bodies, drives, payload or springs): rank 0, nothing to choose
  if (stacked.cols() == 0) {
    nb.gap = std::numeric_limits<double>::infinity();
    nb.K = Eigen::MatrixXd(0, 0);
    return nb;
  }
  // A stacked regressor has many more rows than columns (5 p by default). Its triangular factor R of
  // stacked = Q R (Householder, Q with orthonormal columns) has the same column norms, singular values
  // and linear relations between columns, so the analysis runs on the p x p matrix R: five times
  // less work in the SVD and the column choice, and no accuracy lost (Householder QR is backward stable).
  Eigen::MatrixXd reduced;
  if (stacked.rows() > stacked.cols()) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(stacked);
    reduced = qr.matrixQR().topRows(stacked.cols()).triangularView<Eigen::Upper>();
  }
  const Eigen::MatrixXd& W = stacked.rows() > stacked.cols() ? reduced : stacked;
  const int p = static_cast<int>(W.cols());
  nb.standard = p;
  // zero columns and scaling
  Eigen::VectorXd norms = W.colwise().norm();
  const double nmax = norms.maxCoeff();
  Eigen::MatrixXd Wn = W;
  std::vector<int> nonzero;
  for (int k = 0; k < p; ++k) {
    if (std::find(order.begin(), order.end(), k) == order.end()) {
      Wn.col(k).setZero();  // not a candidate
    } else if (norms[k] <= 1e-12 * nmax) {
      nb.zero.push_back(k);
      Wn.col(k).setZero();
    } else {
      Wn.col(k) /= norms[k];
      nonzero.push_back(k);
    }
  }
  // columns that are not zero but orders of magnitude below the others exist only through a
  // nearly degenerate geometry (e.g. rounded angle constants): they make the count tolerance-dependent
  std::vector<int> tiny;
  for (int k : nonzero)
    if (norms[k] < 1e-4 * nmax) tiny.push_back(k);
  const Eigen::VectorXd sv = singular_values(Wn);
  nb.singular_values.assign(sv.data(), sv.data() + sv.size());
  const double tol = 1e-10 * sv(0);
  int r = 0;
  while (r < sv.size() && sv(r) > tol) ++r;
  nb.rank = r;
  // every column identically zero (e.g. bodies only on frames fixed to the base): rank 0, all zero
  if (r == 0) {
    nb.gap = std::numeric_limits<double>::infinity();
    nb.K = Eigen::MatrixXd(0, 0);
    return nb;
  }
  const double next = r < sv.size() ? sv(r) : 0.0;
  nb.gap = next > 0 ? sv(r - 1) / next : std::numeric_limits<double>::infinity();
  const double smallest = r > 0 ? sv(r - 1) / sv(0) : 1.0;
  nb.clear = nb.gap >= 1e6 && smallest >= 1e-8 && tiny.empty();
  const std::vector<std::string> names = column_names ? *column_names : standard_parameters(model).names;
  if (!tiny.empty()) {
    Eigen::MatrixXd Wt = Wn;
    std::string list;
    for (int k : tiny) {
      Wt.col(k).setZero();
      list += (list.empty() ? "" : ", ") + fmt::format("{} ({:.2g})", names[static_cast<size_t>(k)], norms[k] / nmax);
    }
    const Eigen::VectorXd st = singular_values(Wt);
    int rt = 0;
    while (rt < st.size() && st(rt) > 1e-10 * st(0)) ++rt;
    nb.warnings.push_back(fmt::format(
        "the base-parameter count is tolerance-dependent: the regressor columns of {} are not zero but 1e-4 to 1e-12 "
        "of the largest (relative norms in parentheses); counted, the rank is {}, treated as zero it is {}. Likely "
        "cause: {}",
        list, r, rt, near_degenerate_cause(model)));
  }
  if (nb.gap < 1e6 || smallest < 1e-8) {
    int r6 = 0;
    while (r6 < sv.size() && sv(r6) > 1e-6 * sv(0)) ++r6;
    nb.warnings.push_back(fmt::format(
        "the numeric rank is not clear: sigma_{} / sigma_1 = {:.3g}, gap sigma_{} / sigma_{} = {:.3g} (< 1e6); at a "
        "tolerance of 1e-6 the rank would be {} instead of {}. Likely cause: {}",
        r, smallest, r, r + 1, nb.gap, r6, r, near_degenerate_cause(model)));
  }
  // greedy choice of base columns in Khalil's preference order
  const double tau = std::sqrt(std::max(sv(r - 1), 1e-300) * std::max(next, 1e-16));
  std::vector<Eigen::VectorXd> Q;
  for (int k : order) {
    if (std::find(nonzero.begin(), nonzero.end(), k) == nonzero.end()) continue;
    Eigen::VectorXd v = Wn.col(k);
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& qv : Q) v -= qv.dot(v) * qv;
    if (v.norm() > tau && static_cast<int>(Q.size()) < r) {
      Q.push_back(v / v.norm());
      nb.base.push_back(k);
    } else {
      nb.dependent.push_back(k);
    }
  }
  if (static_cast<int>(nb.base.size()) != r)
    nb.warnings.push_back(
        fmt::format("the greedy column choice found {} independent columns for rank {}", nb.base.size(), r));
  // K from W_1 K = W_2 (least squares, exact up to rounding)
  Eigen::MatrixXd W1(W.rows(), static_cast<Eigen::Index>(nb.base.size()));
  Eigen::MatrixXd W2(W.rows(), static_cast<Eigen::Index>(nb.dependent.size()));
  for (size_t i = 0; i < nb.base.size(); ++i) W1.col(static_cast<Eigen::Index>(i)) = W.col(nb.base[i]);
  for (size_t i = 0; i < nb.dependent.size(); ++i) W2.col(static_cast<Eigen::Index>(i)) = W.col(nb.dependent[i]);
  // (no dependent column: K is r x 0; Eigen's solve of an empty right-hand side offsets a null
  // pointer, undefined behaviour that UBSan reports)
  if (W2.cols() == 0) nb.K = Eigen::MatrixXd(W1.cols(), 0);
  else nb.K = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(W1).solve(W2);
  if (W2.cols() > 0) {
    const Eigen::MatrixXd res = W1 * nb.K - W2;
    for (Eigen::Index c = 0; c < res.cols(); ++c)
      nb.fit_residual = std::max(nb.fit_residual, res.col(c).norm() / std::max(W2.col(c).norm(), 1e-300));
  }
  // round coefficients that are integers or zero within rounding (1e-12)
  for (Eigen::Index i = 0; i < nb.K.rows(); ++i)
    for (Eigen::Index j = 0; j < nb.K.cols(); ++j) {
      const double k = nb.K(i, j), rk = std::round(k);
      if (std::abs(k - rk) < 1e-12 * std::max(1.0, std::abs(k))) nb.K(i, j) = rk;
    }
  return nb;
}

void check_base_size(const Model& model) {
  const int p = standard_parameter_count(model);
  if (p <= kMaxBaseStandardParameters) return;
  const double rows = std::max(50.0 * model.n_active, 5.0 * p);
  // measured: the numeric base of a 100-joint serial chain (p = 1000) takes 2.3 s on one core; O(p^3)
  const double seconds = 2.3 * std::pow(p / 1000.0, 3);
  std::string time;
  if (seconds < 120) time = fmt::format("{:.0f} s", seconds);
  else if (seconds < 7200) time = fmt::format("{:.0f} minutes", seconds / 60);
  else if (seconds < 172800) time = fmt::format("{:.0f} hours", seconds / 3600);
  else time = fmt::format("{:.0f} days", seconds / 86400);
  throw InputError(fmt::format(
      "{}: {} standard parameters ({} bodies): the base parameters need the regressor stacked at random states "
      "({:.0f} x {} numbers, {:.1f} GB) and O(p^3) work (about {} for the numeric part alone); loopdyn computes them "
      "for up to {} standard parameters (100 bodies). Split the description, or give a smaller model",
      model.file.empty() ? model.name : model.file, p, model.bodies.size(), rows, p, rows * p * 8 / 1e9, time,
      kMaxBaseStandardParameters));
}

NumericBase numeric_base_parameters(const Model& model, const NumericBaseOptions& opt) {
  check_base_size(model);
  const int samples = opt.samples > 0 ? opt.samples : default_samples(model);
  NumericBase nb = analyse_columns(
      model, stacked_regressor(model, opt.gravity, samples, opt.seed, opt.explicit_options), preference_order(model));
  nb.samples = samples;
  return nb;
}

std::string base_expression(const NumericBase& b, const std::vector<std::string>& names, size_t i) {
  std::string s = names[static_cast<size_t>(b.base[i])];
  for (size_t d = 0; d < b.dependent.size(); ++d) {
    const double k = b.K(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
    if (std::abs(k) < 1e-12) continue;
    const std::string factor = std::abs(std::abs(k) - 1) < 1e-15 ? "" : fmt::format("{:.12g}*", std::abs(k));
    s += fmt::format(" {} {}{}", k < 0 ? "-" : "+", factor, names[static_cast<size_t>(b.dependent[d])]);
  }
  return s;
}

std::string base_name(const NumericBase& b, const std::vector<std::string>& names, size_t i) {
  const std::string& name = names[static_cast<size_t>(b.base[i])];
  const size_t digits = name.find_first_of("0123456789");
  if (digits == std::string::npos || base_expression(b, names, i) == name) return name;
  return fmt::format("{}R{}", name.substr(0, digits), name.substr(digits));  // regrouped
}

Eigen::VectorXd base_values(const NumericBase& b, const Eigen::VectorXd& X) {
  check_size("base_values", "X", static_cast<size_t>(X.size()), static_cast<size_t>(b.standard), "standard parameters");
  Eigen::VectorXd x1(static_cast<Eigen::Index>(b.base.size())), x2(static_cast<Eigen::Index>(b.dependent.size()));
  for (size_t i = 0; i < b.base.size(); ++i) x1[static_cast<Eigen::Index>(i)] = X[b.base[i]];
  for (size_t i = 0; i < b.dependent.size(); ++i) x2[static_cast<Eigen::Index>(i)] = X[b.dependent[i]];
  return x1 + b.K * x2;
}

Eigen::MatrixXd base_regressor(const NumericBase& b, const Eigen::MatrixXd& Y) {
  check_size("base_regressor", "Y (columns)", static_cast<size_t>(Y.cols()), static_cast<size_t>(b.standard),
             "standard parameters");
  Eigen::MatrixXd Yb(Y.rows(), static_cast<Eigen::Index>(b.base.size()));
  for (size_t i = 0; i < b.base.size(); ++i) Yb.col(static_cast<Eigen::Index>(i)) = Y.col(b.base[i]);
  return Yb;
}

}  // namespace loopdyn
