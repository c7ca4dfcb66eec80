#include "loopdyn/kinematics/implicit_constraints.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "loopdyn/math/jet.hpp"

namespace loopdyn {

CoordState<double> state_from_coordinates(const Model& model, std::span<const double> q) {
  check_size("state_from_coordinates", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  return state_from_coordinates(model, std::vector<double>(q.begin(), q.end()));
}

std::vector<Pose<double>> forward_kinematics(const Model& model, std::span<const double> q) {
  check_size("forward_kinematics", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  return forward_kinematics(model, state_from_coordinates(model, std::vector<double>(q.begin(), q.end())));
}

Eigen::VectorXd constraint_residual(const Model& model, std::span<const double> q) {
  check_size("constraint_residual", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  const auto h = constraint_residual(model, state_from_coordinates(model, std::vector<double>(q.begin(), q.end())));
  return Eigen::Map<const Eigen::VectorXd>(h.data(), static_cast<Eigen::Index>(h.size()));
}

double loop_closure_error(const Model& model, const Loop& loop, const std::vector<Pose<double>>& T0) {
  check_size("loop_closure_error", "T0", T0.size(), model.frames.size(), "frames");
  const Pose<double> Ta = T0[loop.closing], Tb = T0[loop.target];
  const Vec3<double> dp = Ta.p - Tb.p;
  const Mat3<double> Re = Tb.R.transpose() * Ta.R;
  const double c = std::clamp((Re(0, 0) + Re(1, 1) + Re(2, 2) - 1) / 2, -1.0, 1.0);
  const Vec3<double> w{(Re(2, 1) - Re(1, 2)) / 2, (Re(0, 2) - Re(2, 0)) / 2, (Re(1, 0) - Re(0, 1)) / 2};
  const double angle = std::atan2(std::sqrt(dot(w, w)), c);
  return std::max(std::sqrt(dot(dp, dp)), angle);
}

namespace {

Vec3<double> to_anc(const Mat3<double>& Rt, const Vec3<double>& v) { return Rt * v; }

}  // namespace

Eigen::MatrixXd constraint_jacobian(const Model& model, std::span<const double> q) {
  check_size("constraint_jacobian", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  const auto T0 = forward_kinematics(model, q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(model.n_constraint_eq, model.n());
  int row = 0;
  for (const Loop& loop : model.loops) {
    const Pose<double> Tinv = T0[loop.ancestor].inverse();
    const Pose<double> Ta = Tinv * T0[loop.closing];
    const Pose<double> Tb = Tinv * T0[loop.target];
    const Mat3<double> Re = Tb.R.transpose() * Ta.R;
    const double tr = Re(0, 0) + Re(1, 1) + Re(2, 2);
    auto add = [&](const std::vector<int>& path, const Vec3<double>& p_end, double sign) {
      for (int j : path) {
        const Frame& f = model.frames[j];
        if (f.type == JointType::Fixed) continue;
        const Pose<double> Tj = Tinv * T0[j];
        const Vec3<double> z = Tj.R.col(2);
        Vec3<double> dp, dw{0, 0, 0};
        if (f.type == JointType::Revolute) {
          dp = cross(z, p_end - Tj.p);
          dw = z;
        } else {
          dp = z;
        }
        dp = sign * dp;
        dw = sign * dw;
        const int c = f.coord;
        if (loop.planar) {
          J(row + 0, c) += dot(loop.e1, dp);
          J(row + 1, c) += dot(loop.e2, dp);
          J(row + 2, c) += dot(loop.normal, dw);
        } else {
          J(row + 0, c) += dp.x;
          J(row + 1, c) += dp.y;
          J(row + 2, c) += dp.z;
          // d/dt vee(Re - Re^T)/2 = (tr(Re) E - Re) u / 2, u = R_b^T dw
          const Vec3<double> u = to_anc(Tb.R.transpose(), dw);
          const Vec3<double> Reu = Re * u;
          J(row + 3, c) += (tr * u.x - Reu.x) / 2;
          J(row + 4, c) += (tr * u.y - Reu.y) / 2;
          J(row + 5, c) += (tr * u.z - Reu.z) / 2;
        }
      }
    };
    add(loop.path_a, Ta.p, 1.0);
    add(loop.path_b, Tb.p, -1.0);
    row += loop.n_eq;
  }
  return J;
}

Eigen::VectorXd constraint_bias(const Model& model, std::span<const double> q, std::span<const double> qd) {
  check_size("constraint_bias", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  check_size("constraint_bias", "qd", qd.size(), static_cast<size_t>(model.n()), "coordinates");
  using J2d = Jet2<double>;
  std::vector<J2d> qj(q.size());
  for (size_t i = 0; i < q.size(); ++i) qj[i] = J2d(q[i], qd[i], 0.0);
  const auto h = constraint_residual(model, state_from_coordinates(model, qj));
  Eigen::VectorXd b(static_cast<Eigen::Index>(h.size()));
  for (size_t i = 0; i < h.size(); ++i) b[static_cast<Eigen::Index>(i)] = h[i].d2;
  return b;
}

std::string most_singular_loop(const Model& model, std::span<const double> q) {
  check_size("most_singular_loop", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  const Eigen::MatrixXd J2 = constraint_jacobian(model, q).rightCols(model.n_passive);
  const int n1 = model.n_active;
  std::string where;
  double worst = 1e300;
  int row = 0;
  for (const Loop& loop : model.loops) {
    std::vector<int> cols;
    for (int f : loop.joint_frames)
      if (!model.frames[f].active) cols.push_back(model.frames[f].coord - n1);
    Eigen::MatrixXd blk(loop.n_eq, static_cast<Eigen::Index>(cols.size()));
    for (size_t k = 0; k < cols.size(); ++k)
      blk.col(static_cast<Eigen::Index>(k)) = J2.block(row, cols[k], loop.n_eq, 1);
    const auto bs = Eigen::JacobiSVD<Eigen::MatrixXd>(blk).singularValues();
    // a loop block has rank min(n_eq, passives); its smallest nonzero-expected singular value
    const Eigen::Index r = std::min<Eigen::Index>(bs.size(), loop.planar ? 3 : bs.size());
    const double rel = r > 0 ? bs(r - 1) / std::max(1e-300, bs(0)) : 1.0;
    if (rel < worst) {
      worst = rel;
      where = fmt::format("loop {} (frame {} closes frame {})", loop.index + 1, loop.closing, loop.target);
    }
    row += loop.n_eq;
  }
  return where;
}

double singularity_measure(const Model& model, std::span<const double> q) {
  check_size("singularity_measure", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  if (model.n_passive == 0 || model.n_constraint_eq == 0) return 1.0;
  const Eigen::MatrixXd J2 = constraint_jacobian(model, q).rightCols(model.n_passive);
  // the singular values of J2 itself (Jacobi; J2 is at most a few dozen rows): accurate to about 1e-16
  // of sigma_max, where the eigenvalues of J2^T J2 would put a floor of 1e-8 under s, above kSingularError
  if (J2.rows() < J2.cols()) return 0.0;  // fewer equations than passive coordinates: never determined
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(J2).singularValues();
  const double top = sv(0);
  return top > 0 ? sv(sv.size() - 1) / top : 0.0;
}

namespace {

[[noreturn]] void throw_singular(const Model& model, std::span<const double> q, double s) {
  throw NumericalError(fmt::format(
      "error: singular pose: the passive Jacobian J2 has sigma_min / sigma_max = {:.3g} < {:g}, most likely in {} (links "
      "collinear: a dead point or a parallelogram's change point), where qd2 = B qd1 is not defined; choose active "
      "values away from it",
      s, kSingularError, most_singular_loop(model, q)));
}

std::string singular_warning(const Model& model, std::span<const double> q, double s) {
  return fmt::format("near a singular pose: sigma_min / sigma_max of J2 = {:.3g} < {:g}, most likely in {}; the "
                     "passive rates are amplified by up to {:.3g}, and generated code returns status 3 (singular) here",
                     s, kSingularWarning, most_singular_loop(model, q), 1 / s);
}

}  // namespace

std::string check_singularity(const Model& model, std::span<const double> q) {
  return check_singularity(model, q, singularity_measure(model, q));
}

std::string check_singularity(const Model& model, std::span<const double> q, double s) {
  if (!(s >= kSingularError)) throw_singular(model, q, s);
  return s < kSingularWarning ? singular_warning(model, q, s) : "";
}

ImplicitRates implicit_rates(const Model& model, std::span<const double> q, std::span<const double> qd1_in,
                             std::span<const double> qdd1_in) {
  const int n1 = model.n_active, n2 = model.n_passive;
  check_size("implicit_rates", "q", q.size(), static_cast<size_t>(model.n()), "coordinates");
  check_size("implicit_rates", "qd1", qd1_in.size(), static_cast<size_t>(n1), "active coordinates", true);
  check_size("implicit_rates", "qdd1", qdd1_in.size(), static_cast<size_t>(n1), "active coordinates", true);
  if (qd1_in.empty() && !qdd1_in.empty())
    throw std::invalid_argument("implicit_rates: qdd1 is given without qd1 (the passive accelerations need both)");
  const Eigen::Map<const Eigen::VectorXd> qd1v(qd1_in.data(), static_cast<Eigen::Index>(qd1_in.size()));
  const Eigen::Map<const Eigen::VectorXd> qdd1v(qdd1_in.data(), static_cast<Eigen::Index>(qdd1_in.size()));
  const auto* qd1 = qd1_in.empty() ? nullptr : &qd1v;
  const auto* qdd1 = qdd1_in.empty() ? nullptr : &qdd1v;
  ImplicitRates r;
  const Eigen::MatrixXd J = constraint_jacobian(model, q);
  r.J1 = J.leftCols(n1);
  r.J2 = J.rightCols(n2);
  if (n2 == 0) {
    r.B = Eigen::MatrixXd::Zero(0, n1);
    if (qd1) r.qd2 = Eigen::VectorXd::Zero(0);
    if (qdd1) r.qdd2 = Eigen::VectorXd::Zero(0);
    return r;
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(r.J2);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(r.J2);
  const auto& sv = svd.singularValues();
  const double smax = sv(0), smin = sv(sv.size() - 1);
  if (!(smin >= kSingularError * smax) || !(smax > 0)) throw_singular(model, q, smax > 0 ? smin / smax : 0.0);
  r.B = -qr.solve(r.J1);
  if (qd1) {
    r.qd2 = r.B * (*qd1);
    std::vector<double> qd(q.size());
    for (int i = 0; i < n1; ++i) qd[i] = (*qd1)[i];
    for (int i = 0; i < n2; ++i) qd[n1 + i] = r.qd2[i];
    r.bias = -qr.solve(constraint_bias(model, q, qd));
    if (qdd1) r.qdd2 = r.B * (*qdd1) + r.bias;
  }
  return r;
}

}  // namespace loopdyn
