#include "loopdyn/kinematics/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn {

namespace {

double max_abs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

std::string format_vector(const std::vector<double>& v, size_t n) {
  std::string s;
  for (size_t i = 0; i < n; ++i) s += fmt::format("{}{:.6g}", i ? ", " : "", v[i]);
  return s;
}

/// The loop whose equations hold the largest residual, and that residual.
std::pair<const Loop*, double> worst_loop(const Model& model, const Eigen::VectorXd& h) {
  const Loop* worst = nullptr;
  double r = -1;
  int row = 0;
  for (const Loop& loop : model.loops) {
    const double v = h.segment(row, loop.n_eq).cwiseAbs().maxCoeff();
    if (v > r) {
      r = v;
      worst = &loop;
    }
    row += loop.n_eq;
  }
  return {worst, r};
}

}  // namespace

namespace {

/// Sign of det(P^T J2) (P = identity when J2 is square), 0 within rounding of a singular J2.
int projected_sign(const Model& model, const std::vector<double>& q, const Eigen::MatrixXd* P) {
  if (model.n_passive == 0) return 0;
  const Eigen::MatrixXd J2 = constraint_jacobian(model, q).rightCols(model.n_passive);
  const Eigen::MatrixXd A = P ? Eigen::MatrixXd(P->transpose() * J2) : J2;
  if (A.rows() != A.cols()) return 0;
  double scale = 1;
  for (Eigen::Index k = 0; k < A.cols(); ++k) scale *= std::max(A.col(k).norm(), 1e-300);
  const double det = A.determinant();
  if (std::abs(det) <= 1e-12 * scale) return 0;
  return det > 0 ? 1 : -1;
}

/// For redundant equations (spatial loops of mobile mechanisms): the left singular vectors of
/// J2 at q, a fixed basis to measure det(P^T J2) along a short path.
std::optional<Eigen::MatrixXd> range_basis(const Model& model, const std::vector<double>& q) {
  if (model.n_passive == 0 || model.n_constraint_eq == model.n_passive) return std::nullopt;
  const Eigen::MatrixXd J2 = constraint_jacobian(model, q).rightCols(model.n_passive);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J2, Eigen::ComputeThinU);
  return Eigen::MatrixXd(svd.matrixU().leftCols(model.n_passive));
}

}  // namespace

int passive_jacobian_sign(const Model& model, std::span<const double> q) {
  check_size("passive_jacobian_sign", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  return projected_sign(model, std::vector<double>(q.begin(), q.end()), nullptr);
}

std::vector<double> newton_passive(const Model& model, std::span<const double> q1, std::span<const double> q_start,
                                   NewtonReport* report) {
  const int n1 = model.n_active, n2 = model.n_passive;
  check_size("newton_passive", "q1", q1.size(), static_cast<size_t>(n1), "active coordinates");
  check_size("newton_passive", "q_start", q_start.size(), static_cast<size_t>(model.n()), "coordinates");
  std::vector<double> q(q_start.begin(), q_start.end());
  for (int i = 0; i < n1; ++i) q[i] = q1[i];
  if (n2 == 0) return q;
  const std::vector<double> start = q;
  Eigen::VectorXd h = constraint_residual(model, q);
  double norm = h.norm();
  int it = 0;
  for (; it < 60 && max_abs(h) > 1e-15; ++it) {
    const Eigen::MatrixXd J2 = constraint_jacobian(model, q).rightCols(n2);
    const Eigen::VectorXd step = -J2.colPivHouseholderQr().solve(h);
    if (!step.allFinite()) break;
    double alpha = 1.0;
    std::vector<double> trial = q;
    Eigen::VectorXd ht;
    bool improved = false;
    for (int ls = 0; ls < 30; ++ls) {
      for (int i = 0; i < n2; ++i) trial[n1 + i] = q[n1 + i] + alpha * step[i];
      ht = constraint_residual(model, trial);
      if (ht.allFinite() && ht.norm() < (1 - 1e-4 * alpha) * norm) {
        improved = true;
        break;
      }
      alpha /= 2;
    }
    if (!improved) break;
    q = trial;
    h = ht;
    norm = h.norm();
    if (step.cwiseAbs().maxCoeff() * alpha < 1e-16) break;
  }
  const double res = max_abs(h);
  if (report) *report = {it, res};
  if (!(res < 1e-10)) {
    const auto [loop, r] = worst_loop(model, h);
    throw NumericalError(fmt::format(
        "error: loop {} (frame {} closes frame {}) cannot close at q1 = ({}): residual {:.3g} after {} Newton "
        "iterations; this pose is outside the loop's workspace (or beyond a singular pose). Choose active values "
        "within the limits",
        loop->index + 1, loop->closing, loop->target,
        format_vector(std::vector<double>(q1.begin(), q1.end()), static_cast<size_t>(n1)), r, it));
  }
  // revolute passives: the representative nearest the start (Newton may step across 2 pi)
  for (int i = n1; i < n1 + n2; ++i)
    if (model.is_revolute(i)) q[i] += 2 * M_PI * std::round((start[i] - q[i]) / (2 * M_PI));
  return q;
}

std::vector<double> assemble(const Model& model, std::span<const double> q1_in, std::span<const double> q_from,
                             double max_step, NewtonReport* report) {
  const int n1 = model.n_active;
  check_size("assemble", "q1", q1_in.size(), static_cast<size_t>(n1), "active coordinates");
  check_size("assemble", "q_from", q_from.size(), static_cast<size_t>(model.n()), "coordinates", true);
  if (!(max_step > 0)) throw std::invalid_argument(fmt::format("assemble: max_step {} must be positive", max_step));
  const std::vector<double> q1(q1_in.begin(), q1_in.end());
  std::vector<double> q = q_from.empty() ? model.q_ref : std::vector<double>(q_from.begin(), q_from.end());
  double dist = 0;
  for (int i = 0; i < n1; ++i) dist = std::max(dist, std::abs(q1[i] - q[i]));
  const int steps = std::max(1, static_cast<int>(std::ceil(dist / max_step)));
  const std::vector<double> q1_start(q.begin(), q.begin() + n1);
  // redundant equations: det(P^T J2) with P the range of J2 at the previous step (re-based
  // every step, so the measure follows the rotating range of J2 along the path)
  std::optional<Eigen::MatrixXd> P = range_basis(model, q);
  int sign = projected_sign(model, q, P ? &*P : nullptr);
  NewtonReport total;
  for (int k = 1; k <= steps; ++k) {
    std::vector<double> qk(static_cast<size_t>(n1));
    const double t = static_cast<double>(k) / steps;
    for (int i = 0; i < n1; ++i) qk[i] = q1_start[i] + t * (q1[i] - q1_start[i]);
    // predictor: first-order step along qd2 = B qd1 would be better; Newton from previous is enough here
    NewtonReport rep;
    try {
      q = newton_passive(model, qk, q, &rep);
    } catch (const NumericalError& e) {
      if (steps == 1) throw;
      throw NumericalError(fmt::format("{} (on the continuation path from q1 = ({}) towards ({}))", e.what(),
                                       format_vector(q1_start, n1), format_vector(q1, n1)));
    }
    total.iterations += rep.iterations;
    total.residual = rep.residual;
    const int s = projected_sign(model, q, P ? &*P : nullptr);
    if (sign != 0 && s != 0 && s != sign)
      throw NumericalError(fmt::format(
          "error: between q1 = ({}) and q1 = ({}) the mechanism passes a singular pose (det J2 changes sign; most "
          "likely {}): the loop would switch to its other assembly mode. Stay within the limits or start from a "
          "configuration on the other side",
          format_vector(q1_start, n1), format_vector(qk, n1), most_singular_loop(model, q)));
    if (s != 0) sign = s;
    if (P) {
      P = range_basis(model, q);
      const int s2 = projected_sign(model, q, &*P);
      if (s2 != 0) sign = s2;
    }
  }
  if (report) *report = total;
  return q;
}

}  // namespace loopdyn
