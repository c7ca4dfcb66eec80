#include "loopdyn/identification/parametrization.hpp"

#include <cmath>

#include <fmt/format.h>

#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn {

namespace {

/// The drive and its kind (0 IA, 1 FV, 2 FC) of a standard column, or {-1, -1} for a body or a
/// spring column.
std::pair<int, int> drive_column(const Model& model, int position) {
  const int nb = static_cast<int>(10 * model.bodies.size());
  if (position < nb || position >= nb + 3 * static_cast<int>(model.drives.size())) return {-1, -1};  // body, spring
  return {(position - nb) / 3, (position - nb) % 3};
}

double sign(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

}  // namespace

IdentifiedParameters identified_parameters(const Model& model, const BaseParameterSet& base,
                                           const FrictionTerms& friction) {
  IdentifiedParameters p;
  p.friction = friction;
  for (size_t j = 0; j < base.parameters.size(); ++j) {
    const BaseParameter& bp = base.parameters[j];
    const auto [drive, kind] = drive_column(model, bp.position);
    if (drive >= 0 && kind != 0) continue;  // the drive's FV / FC: the friction terms take their place
    p.names.push_back(bp.name);
    p.base.push_back(static_cast<int>(j));
    p.position.push_back(bp.position);
    p.file_values.push_back(bp.value);
  }
  p.friction_begin = static_cast<int>(p.names.size());
  if (p.names.empty() && friction.count() == 0) {
    const std::string file = model.file.empty() ? model.name : model.file;
    throw InputError(
        base.standard == 0
            ? fmt::format("{}: error: nothing to identify: the robot has no inertial parameters (no bodies, payload, "
                          "drives or springs) and no friction terms are asked for; add 'bodies:' (mass, com, "
                          "inertia_com per moving frame, docs/format.md) or 'drives:' to the description, or "
                          "identify friction terms",
                          file)
            : fmt::format("{}: error: nothing to identify: none of the robot's {} inertial parameters acts on the "
                          "torques of the active joints (0 base parameters) and no friction terms are asked for; put "
                          "the bodies on moving frames in the description, or identify friction terms",
                          file, base.standard));
  }
  const double none = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < model.n_active; ++k) {
    const Drive* d = nullptr;
    for (const Drive& dr : model.drives)
      if (dr.coord == k) d = &dr;
    if (friction.viscous) {
      p.names.push_back(fmt::format("FV{}", k + 1));
      p.file_values.push_back(d ? d->viscous : none);
    }
    if (friction.coulomb) {
      p.names.push_back(fmt::format("FC{}", k + 1));
      p.file_values.push_back(d ? d->coulomb : none);
    }
    if (friction.offset) {
      p.names.push_back(fmt::format("FO{}", k + 1));
      p.file_values.push_back(d ? 0.0 : none);
    }
  }
  return p;
}

Eigen::VectorXd friction_direction(const Model& model, int k) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(model.n_active);
  for (const Drive& d : model.drives)
    if (d.coord == k) return Eigen::Map<const Eigen::VectorXd>(d.speed.data(), model.n_active);
  e[k] = 1;
  return e;
}

Eigen::MatrixXd friction_regressor(const Model& model, const FrictionTerms& friction, std::span<const double> qd1) {
  check_size("friction_regressor", "qd1", qd1.size(), static_cast<size_t>(model.n_active), "active coordinates");
  const int per = friction.count(), n1 = model.n_active;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n1, per * n1);
  const Eigen::Map<const Eigen::VectorXd> v(qd1.data(), n1);
  for (int k = 0; k < n1; ++k) {
    const Eigen::VectorXd speed = friction_direction(model, k);
    const double s = speed.dot(v);
    int c = per * k;
    if (friction.viscous) F.col(c++) = speed * s;
    if (friction.coulomb) F.col(c++) = speed * sign(s);
    if (friction.offset) F(k, c++) = 1;
  }
  return F;
}

Eigen::MatrixXd identification_regressor(const Model& model, const IdentifiedParameters& p, const ClosedState& s,
                                         std::span<const double> qd1, std::span<const double> qdd1) {
  return identification_columns(model, p, regressor(model, s, qd1, qdd1), qd1);
}

Eigen::MatrixXd identification_columns(const Model& model, const IdentifiedParameters& p, const Eigen::MatrixXd& Y,
                                       std::span<const double> qd1) {
  Eigen::MatrixXd Phi(model.n_active, p.size());
  for (int j = 0; j < p.friction_begin; ++j) {
    LOOPDYN_ASSERT(p.position[static_cast<size_t>(j)] < Y.cols(), "a base column outside the regressor");
    Phi.col(j) = Y.col(p.position[static_cast<size_t>(j)]);
  }
  Phi.rightCols(p.size() - p.friction_begin) = friction_regressor(model, p.friction, qd1);
  return Phi;
}

std::vector<double> feedforward_base_values(const Model& model, const BaseParameterSet& base,
                                            const IdentifiedParameters& p, const Eigen::VectorXd& theta) {
  check_size("feedforward_base_values", "theta", static_cast<size_t>(theta.size()), p.names.size(),
             "identified parameters");
  std::vector<double> xb(base.parameters.size(), 0.0);
  for (size_t i = 0; i < p.base.size(); ++i) xb[static_cast<size_t>(p.base[i])] = theta[static_cast<Eigen::Index>(i)];
  const int per = p.friction.count();
  for (size_t j = 0; j < base.parameters.size(); ++j) {
    const auto [drive, kind] = drive_column(model, base.parameters[j].position);
    if (drive < 0 || kind == 0) continue;
    const int k = model.drives[static_cast<size_t>(drive)].coord;
    const bool identified = kind == 1 ? p.friction.viscous : p.friction.coulomb;
    if (!identified) {
      xb[j] = base.parameters[j].value;
      continue;
    }
    const int offset = kind == 1 ? 0 : (p.friction.viscous ? 1 : 0);
    xb[j] = theta[p.friction_begin + per * k + offset];
  }
  return xb;
}

}  // namespace loopdyn
