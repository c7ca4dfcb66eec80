// Linear least squares under linear matrix inequalities (include/loopdyn/identification/sdp.hpp):
// the checks, the QR reduction and the scaling into the SDP of sdp_backends.hpp, and the way
// back (x, the objective, the multipliers, the verdict).

#include "loopdyn/identification/sdp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "loopdyn/model/errors.hpp"
#include "sdp_backends.hpp"

namespace loopdyn {

namespace {

using sdp_detail::ConeBlock;
using sdp_detail::Entry;
using sdp_detail::ScaledSdp;
using sdp_detail::Verdict;

constexpr const char* kFunction = "solve_lmi_least_squares";

/// "blocks[3] ('pseudo-inertia 2')" for messages.
std::string block_label(const std::vector<LmiBlock>& blocks, size_t k) {
  const std::string& name = blocks[k].name;
  return name.empty() ? fmt::format("blocks[{}]", k) : fmt::format("blocks[{}] ('{}')", k, name);
}

/// Throws std::invalid_argument unless M is s x s, finite and symmetric (to rounding).
void check_matrix(const Eigen::MatrixXd& M, int s, const std::string& what) {
  if (M.rows() != s || M.cols() != s)
    throw std::invalid_argument(
        fmt::format("{}: {} is {}x{}, the block's size is {}", kFunction, what, M.rows(), M.cols(), s));
  if (!M.allFinite())
    throw std::invalid_argument(fmt::format("{}: {} has entries that are not finite", kFunction, what));
  const double asym = (M - M.transpose()).cwiseAbs().maxCoeff();
  if (asym > 1e-12 * std::max(1.0, M.cwiseAbs().maxCoeff()))
    throw std::invalid_argument(fmt::format("{}: {} is not symmetric (max |M - M^T| = {:.3g})", kFunction, what, asym));
}

void check_problem(const LmiLeastSquares& p, const SdpOptions& o) {
  const Eigen::Index n = p.R.cols();
  if (n < 1) throw std::invalid_argument(fmt::format("{}: R has no columns (no variables)", kFunction));
  if (p.r.size() != p.R.rows())
    throw std::invalid_argument(fmt::format("{}: r has {} entries, R has {} rows", kFunction, p.r.size(), p.R.rows()));
  if (p.start.size() != 0 && p.start.size() != n)
    throw std::invalid_argument(fmt::format("{}: start has {} entries, R has {} columns (variables; or give none)",
                                            kFunction, p.start.size(), n));
  if (!p.R.allFinite() || !p.r.allFinite() || !p.start.allFinite())
    throw std::invalid_argument(fmt::format("{}: R, r or start has entries that are not finite", kFunction));
  for (size_t k = 0; k < p.blocks.size(); ++k) {
    const LmiBlock& b = p.blocks[k];
    const std::string label = block_label(p.blocks, k);
    if (b.size < 1) throw std::invalid_argument(fmt::format("{}: {} has size {}", kFunction, label, b.size));
    if (b.constant.size() != 0) check_matrix(b.constant, b.size, label + " constant");
    for (size_t t = 0; t < b.terms.size(); ++t) {
      const auto& [var, A] = b.terms[t];
      if (var < 0 || var >= n)
        throw std::invalid_argument(fmt::format("{}: {} term {} names variable {}, there are {} variables (0..{})",
                                                kFunction, label, t, var, n, n - 1));
      check_matrix(A, b.size, fmt::format("{} term {} (variable {}) coefficient", label, t, var));
    }
  }
  if (!(o.tolerance > 0 && o.tolerance < 1))
    throw std::invalid_argument(
        fmt::format("{}: options.tolerance is {}, expected 0 < tolerance < 1", kFunction, o.tolerance));
  if (o.max_iterations < 1)
    throw std::invalid_argument(
        fmt::format("{}: options.max_iterations is {}, expected at least 1", kFunction, o.max_iterations));
}

/// A block with its duplicate variables summed and its constant made explicit.
struct Block {
  Eigen::MatrixXd constant;
  std::vector<std::pair<int, Eigen::MatrixXd>> terms;  // by variable, each nonzero
};

Block gather(const LmiBlock& b) {
  Block out;
  out.constant = b.constant.size() ? b.constant : Eigen::MatrixXd::Zero(b.size, b.size);
  std::vector<std::pair<int, Eigen::MatrixXd>> terms = b.terms;
  std::stable_sort(terms.begin(), terms.end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  for (const auto& [var, A] : terms) {
    if (!out.terms.empty() && out.terms.back().first == var) out.terms.back().second += A;
    else out.terms.emplace_back(var, A);
  }
  std::erase_if(out.terms, [](const auto& t) { return (t.second.array() == 0).all(); });
  return out;
}

double min_eigenvalue_of(const Eigen::MatrixXd& F) {
  if (F.rows() == 1) return F(0, 0);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(F, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

/// The upper-triangle entries of s M s (s: diagonal scaling) for variable `var`, without zeros.
void add_entries(std::vector<Entry>& out, int var, const Eigen::MatrixXd& M, const Eigen::VectorXd& s) {
  for (int col = 0; col < M.cols(); ++col)
    for (int row = 0; row <= col; ++row) {
      const double v = s(row) * M(row, col) * s(col);
      if (v != 0) out.push_back({var, row, col, v});
    }
}

}  // namespace

const char* solver_name(SdpSolver solver) { return solver == SdpSolver::SDPA ? "SDPA" : "DSDP"; }

Eigen::MatrixXd lmi_value(const LmiBlock& block, const Eigen::VectorXd& x) {
  Eigen::MatrixXd F = block.constant.size() ? block.constant : Eigen::MatrixXd::Zero(block.size, block.size);
  for (const auto& [var, A] : block.terms) {
    if (var < 0 || var >= x.size())
      throw std::invalid_argument(
          fmt::format("lmi_value: block '{}' names variable {}, x has {} entries", block.name, var, x.size()));
    if (A.rows() != F.rows() || A.cols() != F.cols())
      throw std::invalid_argument(fmt::format("lmi_value: block '{}' has a {}x{} coefficient, its size is {}",
                                              block.name, A.rows(), A.cols(), block.size));
    F += x(var) * A;
  }
  return F;
}

SdpResult solve_lmi_least_squares(const LmiLeastSquares& p, const SdpOptions& o) {
  check_problem(p, o);
  const int n = static_cast<int>(p.R.cols());
  const Eigen::Index m = p.R.rows();
  const size_t K = p.blocks.size();
  std::vector<Block> blocks;
  blocks.reserve(K);
  for (const LmiBlock& b : p.blocks) blocks.push_back(gather(b));

  // Blocks that do not depend on x: checked here, not given to the solvers (a constant block
  // that is singular would leave the SDP without an interior point).
  std::vector<bool> constant_block(K, false);
  for (size_t k = 0; k < K; ++k) {
    if (!blocks[k].terms.empty()) continue;
    constant_block[k] = true;
    const double lmin = min_eigenvalue_of(blocks[k].constant);
    const double size = std::max(1.0, blocks[k].constant.cwiseAbs().maxCoeff());
    if (lmin < -1e-12 * size)
      throw NumericalError(fmt::format("{}: infeasible: {} does not depend on x and is not positive semidefinite "
                                       "(smallest eigenvalue {:.6g})",
                                       kFunction, block_label(p.blocks, k), lmin));
  }

  // The variables given to the solvers: those in R or in a block; the others keep start (or 0).
  Eigen::VectorXd column_norm = p.R.colwise().norm().transpose();
  Eigen::VectorXd block_coefficient = Eigen::VectorXd::Zero(n);  // max |A_{k,j}| over the blocks
  for (const Block& b : blocks)
    for (const auto& [var, A] : b.terms)
      block_coefficient(var) = std::max(block_coefficient(var), A.cwiseAbs().maxCoeff());
  std::vector<int> active;        // solver variable -> x index
  std::vector<int> index(n, -1);  // x index -> solver variable
  for (int j = 0; j < n; ++j)
    if (column_norm(j) > 0 || block_coefficient(j) > 0) {
      index[j] = static_cast<int>(active.size());
      active.push_back(j);
    }
  const int na = static_cast<int>(active.size());

  // QR of the column-scaled R: R(:, active) diag(d) = Q [U; 0], b = Q_1^T r.
  Eigen::VectorXd d = Eigen::VectorXd::Ones(na);
  if (o.scale)
    for (int a = 0; a < na; ++a)
      if (column_norm(active[a]) > 0) d(a) = 1 / column_norm(active[a]);
  Eigen::MatrixXd Rs(m, na);
  for (int a = 0; a < na; ++a) Rs.col(a) = p.R.col(active[a]) * d(a);
  const int rows = static_cast<int>(std::min<Eigen::Index>(m, na));  // p in the header
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(rows, na);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(rows);
  if (m > 0 && na > 0) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(Rs);
    U = qr.matrixQR().topRows(rows).triangularView<Eigen::Upper>();
    const Eigen::VectorXd Qtr = qr.householderQ().transpose() * p.r;
    b = Qtr.head(rows);
  }
  // The numerical rank of the scaled R (unit columns): below the number of variables, the
  // least-squares minimiser is not unique; the status says so.
  std::string rank_note;
  if (rows > 0 && o.scale) {
    const Eigen::VectorXd sigma = Eigen::BDCSVD<Eigen::MatrixXd>(U).singularValues();
    const int rank = static_cast<int>((sigma.array() > 1e-10 * sigma(0)).count());
    int in_r = 0;  // variables with a nonzero column of R
    for (int a = 0; a < na; ++a) in_r += column_norm(active[a]) > 0;
    if (rank < in_r)
      rank_note = fmt::format("; R has rank {} for {} variables: ||R x - r|| alone does not fix x, the blocks "
                              "must (this is one minimiser)",
                              rank, in_r);
  }

  // Variable scaling x_j = scale_a z_a: rho makes the scaled right-hand side a unit vector.
  double rho = 1;
  if (o.scale) rho = b.norm() > 0 ? b.norm() : (p.r.norm() > 0 ? p.r.norm() : 1.0);
  Eigen::VectorXd scale(na);
  for (int a = 0; a < na; ++a) {
    const int j = active[a];
    if (!o.scale) scale(a) = 1;
    else if (column_norm(j) > 0) scale(a) = rho * d(a);
    else scale(a) = 1 / block_coefficient(j);
  }
  // R x - r = Q [rho (U z - bt); -Q_2^T r] with bt = b / rho: U's columns are unit vectors (those of
  // R(:, active) diag(d)), and || R x - r ||^2 = rho^2 || U z - bt ||^2 + || r_perp ||^2.
  const Eigen::VectorXd bt = b / rho;

  ScaledSdp sdp;
  const int u_var = na;  // the epigraph variable u
  sdp.variables = na + 1;
  sdp.tolerance = o.tolerance;
  sdp.max_iterations = o.max_iterations;

  // The objective block: the arrow matrix [[u, v^T], [v, u I]] >= 0 <=> u >= ||v||, v = U z - bt.
  ConeBlock objective{rows + 1, {}};
  objective.entries.push_back({u_var, 0, 0, 1.0});
  for (int a = 0; a < rows; ++a) {
    if (bt(a) != 0) objective.entries.push_back({-1, 0, 1 + a, -bt(a)});
    objective.entries.push_back({u_var, 1 + a, 1 + a, 1.0});
  }
  for (int j = 0; j < na; ++j)
    for (int a = 0; a <= std::min(j, rows - 1); ++a)
      if (U(a, j) != 0) objective.entries.push_back({j, 0, 1 + a, U(a, j)});
  sdp.sdp.push_back(std::move(objective));

  // The blocks G_k(z) = S_k F_k(x(z)) S_k, S_k = diag(1 / sqrt(|C_aa| + sum_j |A_{k,j,aa}| scale_j)).
  std::vector<Eigen::VectorXd> congruence(K);
  std::vector<int> place(K, -1);  // index in sdp.sdp or sdp.lp
  for (size_t k = 0; k < K; ++k) {
    const int s = p.blocks[k].size;
    congruence[k] = Eigen::VectorXd::Ones(s);
    if (constant_block[k]) continue;
    const Block& blk = blocks[k];
    if (o.scale) {
      Eigen::MatrixXd magnitude = blk.constant.cwiseAbs();
      for (const auto& [var, A] : blk.terms) magnitude += A.cwiseAbs() * scale(index[var]);
      for (int a = 0; a < s; ++a) {
        double w = magnitude(a, a);
        if (w == 0) w = magnitude.row(a).maxCoeff();
        if (w > 0) congruence[k](a) = 1 / std::sqrt(w);
      }
    }
    ConeBlock cone{s, {}};
    add_entries(cone.entries, -1, blk.constant, congruence[k]);
    for (const auto& [var, A] : blk.terms) add_entries(cone.entries, index[var], A * scale(index[var]), congruence[k]);
    if (s == 1) {
      place[k] = static_cast<int>(sdp.lp.size());
      sdp.lp.push_back(std::move(cone));
    } else {
      place[k] = static_cast<int>(sdp.sdp.size());
      sdp.sdp.push_back(std::move(cone));
    }
  }

  // DSDP's initial point from start: z0 = x0 / scale, u0 above ||v|| there.
  if (p.start.size() == n) {
    sdp.start.resize(sdp.variables);
    for (int a = 0; a < na; ++a) sdp.start(a) = p.start(active[a]) / scale(a);
    sdp.start(u_var) = (U * sdp.start.head(na) - bt).norm() + 1;
  }

  const sdp_detail::BackendResult res =
      o.solver == SdpSolver::SDPA ? sdp_detail::solve_with_sdpa(sdp) : sdp_detail::solve_with_dsdp(sdp);

  if (res.verdict == Verdict::Infeasible)
    throw NumericalError(
        fmt::format("{}: infeasible: {}: the blocks F_k(x) >= 0 have no common point", kFunction, res.status));
  SdpResult out;
  out.status = res.status + rank_note;
  out.iterations = res.iterations;
  out.x = p.start.size() == n ? p.start : Eigen::VectorXd::Zero(n);
  const bool finite = res.y.size() == sdp.variables && res.y.allFinite();
  if (finite)
    for (int a = 0; a < na; ++a) out.x(active[a]) = scale(a) * res.y(a);

  // The point's feasibility in the scaled blocks (diagonal O(1)), and the blocks as given.
  double scaled_min = std::numeric_limits<double>::infinity();
  out.min_eigenvalue = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < K; ++k) {
    const Eigen::MatrixXd F = lmi_value(p.blocks[k], out.x);
    out.min_eigenvalue = std::min(out.min_eigenvalue, min_eigenvalue_of(F));
    const Eigen::VectorXd& S = congruence[k];
    scaled_min = std::min(scaled_min, min_eigenvalue_of(S.asDiagonal() * F * S.asDiagonal()));
  }
  const double feasibility_tolerance = std::sqrt(o.tolerance);
  if (!finite || !(scaled_min >= -feasibility_tolerance)) {
    throw NumericalError(fmt::format("{}: {} failed: {}{}{}", kFunction, solver_name(o.solver), res.status, rank_note,
                                     finite ? fmt::format("; its point violates the blocks (smallest eigenvalue of "
                                                          "the scaled blocks {:.3g})",
                                                          scaled_min)
                                            : "; its point is not finite"));
  }
  out.converged = res.verdict == Verdict::Optimal;
  out.objective = (p.R * out.x - p.r).squaredNorm();

  // Multipliers of the blocks as given. The SDP minimises u = ||v|| = sqrt(f - ||r_perp||^2) / rho,
  // so grad f = 2 rho^2 u grad u and Y_k = 2 rho^2 u S_k Z_k S_k.
  const double u = (U * res.y.head(na) - bt).norm();
  const double factor = 2 * rho * rho * u;
  out.multipliers.resize(K);
  for (size_t k = 0; k < K; ++k) {
    const int s = p.blocks[k].size;
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(s, s);
    if (place[k] >= 0) {
      if (s == 1) Z(0, 0) = res.lp_dual(place[k]);
      else Z = res.sdp_dual[static_cast<size_t>(place[k])];
    }
    const Eigen::VectorXd& S = congruence[k];
    out.multipliers[k] = factor * (S.asDiagonal() * Z * S.asDiagonal());
  }
  return out;
}

}  // namespace loopdyn
