#include "loopdyn/identification/recording.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <matio.h>
#include <zlib.h>

#include <Eigen/LU>

#include "loopdyn/dynamics/drive_train.hpp"
#include "loopdyn/model/errors.hpp"

namespace loopdyn {

double Recording::sample_period() const {
  const Eigen::Index n = t.size();
  return n < 2 ? 0.0 : (t[n - 1] - t[0]) / static_cast<double>(n - 1);
}

namespace {

// ---------------------------------------------------------------------------------------------
// Column names and their meaning (both formats)

enum class Role {
  Time,
  Position,
  Velocity,
  Acceleration,
  Force,
  MotorAngle,         ///< motor_<var>
  MotorVelocity,      ///< motor_qd_<var>
  MotorAcceleration,  ///< motor_qdd_<var>
  MotorTorque,        ///< motor_tau_<var>
  MotorCurrent,       ///< motor_current_<var>
  Passive,
  MotorOfPassive,  ///< a motor column named after a passive coordinate (refused)
  Ignored
};

struct ColumnRole {
  Role role = Role::Ignored;
  int coord = -1;  ///< active coordinate index (Position ... MotorCurrent), coordinate index (Passive ...)
};

/// Whether a column of this role is read into the Recording.
bool is_used(Role r) { return r != Role::Passive && r != Role::MotorOfPassive && r != Role::Ignored; }

bool is_motor(Role r) { return r >= Role::MotorAngle && r <= Role::MotorCurrent; }

/// The quantities a recording holds, each given on the joint or on the motor side.
enum Kind { kPositions, kVelocities, kAccelerations, kForces, kKinds };

/// The kind of a used role.
Kind kind_of(Role r) {
  switch (r) {
    case Role::Position:
    case Role::MotorAngle: return kPositions;
    case Role::Velocity:
    case Role::MotorVelocity: return kVelocities;
    case Role::Acceleration:
    case Role::MotorAcceleration: return kAccelerations;
    default: return kForces;
  }
}

/// Per kind: its name in messages, the joint-side and the motor-side column names of coordinate <var>.
struct KindNames {
  const char* what;
  const char* joint;
  const char* motor;
};
constexpr KindNames kKindNames[kKinds] = {{"positions", "<var>", "motor_<var>"},
                                          {"velocities", "qd_<var>", "motor_qd_<var>"},
                                          {"accelerations", "qdd_<var>", "motor_qdd_<var>"},
                                          {"forces", "tau_<var>", "motor_tau_<var> (or motor_current_<var>)"}};

/// Every name the model gives a meaning: t, <var>, qd_<var>, qdd_<var>, tau_<var> of the active
/// coordinates and the same of the passive ones (ignored with a note). Coordinate names that make
/// one column name mean two things (an active coordinate `t`, or `x` and `qd_x`) are an error of
/// the description (only between passive coordinates they are harmless: both ignored).
std::map<std::string, ColumnRole> expected_names(const Model& m) {
  std::map<std::string, ColumnRole> names;
  const auto add = [&](const std::string& name, ColumnRole role) {
    const auto [it, fresh] = names.emplace(name, role);
    const auto unused = [](Role r) { return r == Role::Passive || r == Role::MotorOfPassive; };
    if (!fresh && !(unused(role.role) && unused(it->second.role)))
      throw InputError(located_message(
          m.file, {},
          fmt::format("the coordinate names make the recording column '{}' ambiguous (it would name two "
                      "quantities); rename a coordinate so that no name is 't' or another's name with qd_, qdd_, "
                      "tau_ or motor_ before it",
                      name)));
  };
  add("t", {Role::Time, -1});
  static const char* const motor_prefixes[] = {"motor_", "motor_qd_", "motor_qdd_", "motor_tau_", "motor_current_"};
  for (int i = 0; i < m.n(); ++i) {
    const std::string& v = m.coord_name[static_cast<size_t>(i)];
    if (i < m.n_active) {
      add(v, {Role::Position, i});
      add("qd_" + v, {Role::Velocity, i});
      add("qdd_" + v, {Role::Acceleration, i});
      add("tau_" + v, {Role::Force, i});
      add("motor_" + v, {Role::MotorAngle, i});
      add("motor_qd_" + v, {Role::MotorVelocity, i});
      add("motor_qdd_" + v, {Role::MotorAcceleration, i});
      add("motor_tau_" + v, {Role::MotorTorque, i});
      add("motor_current_" + v, {Role::MotorCurrent, i});
    } else {
      for (const char* prefix : {"", "qd_", "qdd_", "tau_"}) add(prefix + v, {Role::Passive, i});
      for (const char* prefix : motor_prefixes) add(prefix + v, {Role::MotorOfPassive, i});
    }
  }
  return names;
}

/// The required names in the order of the message: t, the positions, the forces.
/// Without `torques` (a motion, RecordingOptions::torques) the forces are not required.
std::vector<std::string> required_names(const Model& m, bool torques) {
  std::vector<std::string> v{"t"};
  for (int i = 0; i < m.n_active; ++i) v.push_back(m.coord_name[static_cast<size_t>(i)]);
  if (torques)
    for (int i = 0; i < m.n_active; ++i) v.push_back("tau_" + m.coord_name[static_cast<size_t>(i)]);
  return v;
}

/// At most this many names of a list are quoted in a message ("and N more" for the rest).
constexpr size_t kListedNames = 12;

/// "'a', 'b'", bounded as plain_list.
std::string quoted_list(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < kListedNames; ++i)
    s += fmt::format("{}'{}'", s.empty() ? "" : ", ", excerpt(names[i]));
  if (names.size() > kListedNames) s += fmt::format(" and {} more", names.size() - kListedNames);
  return s;
}

/// "a, b, c" ("nothing" when empty); names past kListedNames are counted, not listed, and every
/// name is an excerpt (a header of 40 000 characters is user text, not a list to repeat).
std::string plain_list(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < kListedNames; ++i) s += (s.empty() ? "" : ", ") + excerpt(names[i]);
  if (names.size() > kListedNames) s += fmt::format(" and {} more", names.size() - kListedNames);
  return s.empty() ? "nothing" : s;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Levenshtein distance (for "did you mean").
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The one active coordinate nearest to `coord`: the same in another case, or within 1 edit (2 for
/// names of more than 3 characters); "" when none is that near or several are as near.
std::string nearest_active(const Model& m, const std::string& coord) {
  std::string best;
  size_t best_d = (coord.size() > 3 ? 2 : 1) + 1, ties = 0;
  for (int i = 0; i < m.n_active; ++i) {
    const std::string& v = m.coord_name[static_cast<size_t>(i)];
    const size_t d = lower(v) == lower(coord) ? 0 : edit_distance(coord, v);
    if (d < best_d) {
      best_d = d;
      best = v;
      ties = 0;
    } else if (d == best_d && !best.empty()) {
      ++ties;
    }
  }
  return ties > 0 ? "" : best;  // several as near: no guess
}

std::vector<std::string> active_list(const Model& m) {
  return std::vector<std::string>(m.coord_name.begin(), m.coord_name.begin() + m.n_active);
}

/// A warning for an ignored column that reads as the rate, force or motor quantity of a coordinate
/// the model does not have (`tau_psi`, `qd_x9`, `motor_tau_q7`: a typo, or a recording of another
/// robot), with the closest active coordinate's column when one is near; "" for other names. A bare
/// `motor_<x>` warns only when such a near coordinate exists (a log has other motor_ columns:
/// motor_temperature_q1).
std::string unknown_coordinate_warning(const Model& m, const std::string& name, const std::string& kind) {
  static const std::pair<const char*, const char*> prefixes[] = {{"motor_current_", "motor current"},
                                                                 {"motor_qdd_", "motor acceleration"},
                                                                 {"motor_qd_", "motor velocity"},
                                                                 {"motor_tau_", "motor torque"},
                                                                 {"motor_", "motor angle"},
                                                                 {"qdd_", "acceleration"},
                                                                 {"qd_", "velocity"},
                                                                 {"tau_", "force"}};
  for (const auto& [prefix, what] : prefixes) {
    const std::string_view p(prefix);
    if (name.size() <= p.size() || name.compare(0, p.size(), p) != 0) continue;
    const std::string coord = name.substr(p.size());
    const std::string best = nearest_active(m, coord);
    if (p == "motor_" && best.empty()) return "";
    return fmt::format("{} '{}' is ignored: it reads as the {} of a coordinate '{}', which '{}' does not have (its "
                       "active coordinates: {}){}",
                       kind, excerpt(name), what, excerpt(coord), m.name, plain_list(active_list(m)),
                       best.empty() ? "" : fmt::format("; did you mean '{}{}'?", prefix, best));
  }
  return "";
}

/// The names of `names` whose role satisfies `pred`, in file order.
template <class Pred>
std::vector<std::string> names_where(const std::vector<std::string>& names, const std::vector<ColumnRole>& roles,
                                     Pred pred) {
  std::vector<std::string> v;
  for (size_t j = 0; j < names.size(); ++j)
    if (pred(roles[j])) v.push_back(names[j]);
  return v;
}

/// "the drive of 'q2' (robot.yaml:31:13)".
std::string drive_place(const Model& m, const Drive& d) {
  return fmt::format("the drive of '{}' ({})", m.coord_name[static_cast<size_t>(d.coord)],
                     d.loc.line > 0 ? fmt::format("{}:{}:{}", m.file, d.loc.line, d.loc.col) : m.file);
}

/// The role of each of `names` (file order). Throws InputError at `where` when the columns do not
/// make a recording: a motor column of a passive coordinate; a kind (positions, velocities,
/// accelerations, forces) given partly on the joint and partly on the motor side; a motor column
/// while some active coordinate has no drive; motor velocities or accelerations of only some
/// drives; a drive's torque and current both, or a current without the drive's torque constant;
/// a missing required name (every missing one, what is needed, and what the file has). `kind`:
/// "column" or "variable". Ignored names that read as the rate or force of a coordinate the model
/// does not have are added to `warnings`.
std::vector<ColumnRole> classify(const Model& m, const std::vector<std::string>& names, const std::string& file,
                                 SourceLoc where, const std::string& kind, bool torques,
                                 std::vector<std::string>& warnings) {
  const std::map<std::string, ColumnRole> expected = expected_names(m);
  std::vector<ColumnRole> roles;
  for (const std::string& n : names) {
    const auto it = expected.find(n);
    roles.push_back(it == expected.end() ? ColumnRole{} : it->second);
  }
  const auto fail = [&](const std::string& msg) { return InputError(located_message(file, where, msg)); };
  const size_t na = static_cast<size_t>(m.n_active);
  const std::string actives = plain_list(active_list(m));
  const auto s = [](size_t n) { return n == 1 ? "" : "s"; };

  // a motor on a passive coordinate: the description and the recording disagree on what is driven
  if (const auto passive = names_where(names, roles, [](ColumnRole r) { return r.role == Role::MotorOfPassive; });
      !passive.empty()) {
    std::vector<std::string> vars;
    for (size_t j = 0; j < names.size(); ++j)
      if (roles[j].role == Role::MotorOfPassive) {
        const std::string& var = m.coord_name[static_cast<size_t>(roles[j].coord)];
        if (std::find(vars.begin(), vars.end(), var) == vars.end()) vars.push_back(var);
      }
    throw fail(fmt::format("{}{} {} {} a motor of {} {}, passive in '{}': motors drive active coordinates ({}); "
                           "remove or rename the {}{}, or make {} active in {}",
                           kind, s(passive.size()), quoted_list(passive), passive.size() == 1 ? "names" : "name",
                           vars.size() == 1 ? "the coordinate" : "the coordinates", quoted_list(vars), m.name, actives,
                           kind, s(passive.size()), quoted_list(vars), m.file));
  }

  // each kind on one side
  std::vector<std::string> joint[kKinds], motor[kKinds];
  for (size_t j = 0; j < names.size(); ++j)
    if (is_used(roles[j].role) && roles[j].role != Role::Time)
      (is_motor(roles[j].role) ? motor : joint)[kind_of(roles[j].role)].push_back(names[j]);
  for (int k = 0; k < kKinds; ++k)
    if (!joint[k].empty() && !motor[k].empty())
      throw fail(fmt::format(
          "the {} mix the joint side and the motor side: {} {} (joint side) and {} {} (motor side); give the {} of "
          "every active coordinate ({}) on one side: {} for all of them, or {} for all of them (converted by the "
          "drives, docs/recording.md)",
          kKindNames[k].what, kind + s(joint[k].size()), quoted_list(joint[k]), kind + s(motor[k].size()),
          quoted_list(motor[k]), kKindNames[k].what, actives, kKindNames[k].joint, kKindNames[k].motor));
  std::vector<std::string> all_motor;
  for (size_t j = 0; j < names.size(); ++j)
    if (is_motor(roles[j].role)) all_motor.push_back(names[j]);
  if (!all_motor.empty()) {
    // the joint side follows from all motors at once (G^-1): every active coordinate needs its drive
    if (!has_motor_side(m)) {
      std::vector<bool> driven(na, false);
      for (const Drive& d : m.drives) driven[static_cast<size_t>(d.coord)] = true;
      std::vector<std::string> undriven, undriven_columns;
      for (size_t i = 0; i < na; ++i)
        if (!driven[i]) undriven.push_back(m.coord_name[i]);
      for (size_t j = 0; j < names.size(); ++j)
        if (is_motor(roles[j].role) && !driven[static_cast<size_t>(roles[j].coord)])
          undriven_columns.push_back(names[j]);
      const std::vector<std::string>& shown = undriven_columns.empty() ? all_motor : undriven_columns;
      throw fail(fmt::format(
          "{}{} {} {} motor side, and a motor-side recording needs a drive on every active coordinate (the joint "
          "side follows from all motor angles, q1 = G^-1 theta + zero): {} {} no drive in {}; add {} under drives: "
          "(gear_ratio, coupling, zero; docs/format.md#drives), or record the joint side (<var>, tau_<var>)",
          kind, s(shown.size()), quoted_list(shown), shown.size() == 1 ? "is" : "are", quoted_list(undriven),
          undriven.size() == 1 ? "has" : "have", m.file, undriven.size() == 1 ? "its drive" : "their drives"));
    }
    // motor rates of all drives or of none
    for (const int k : {kVelocities, kAccelerations})
      if (!motor[k].empty() && motor[k].size() != na) {
        const char* prefix = k == kVelocities ? "motor_qd_" : "motor_qdd_";
        std::vector<std::string> lacking;
        for (size_t i = 0; i < na; ++i)
          if (std::find(names.begin(), names.end(), prefix + m.coord_name[i]) == names.end())
            lacking.push_back(prefix + m.coord_name[i]);
        throw fail(fmt::format("the motor {} {} are given for {} of the {} drives ({} missing): the joint {} follow "
                               "from all of them ({} = G^-1 {}); give {} for every active coordinate ({}) or for none "
                               "(then they are computed from the positions)",
                               kKindNames[k].what, quoted_list(motor[k]), motor[k].size(), na, quoted_list(lacking),
                               kKindNames[k].what, k == kVelocities ? "qd1" : "qdd1",
                               k == kVelocities ? "theta_dot" : "theta_ddot", kKindNames[k].motor, actives));
      }
    // a motor torque or a current per drive; a current needs the torque constant
    for (size_t i = 0; i < na; ++i) {
      const std::string tau = "motor_tau_" + m.coord_name[i], current = "motor_current_" + m.coord_name[i];
      const bool has_tau = std::find(names.begin(), names.end(), tau) != names.end();
      const bool has_current = std::find(names.begin(), names.end(), current) != names.end();
      if (has_tau && has_current)
        throw fail(fmt::format("{}s '{}' and '{}' both give the motor torque of '{}': keep one of them (rename the "
                               "other, so that it is ignored)",
                               kind, tau, current, m.coord_name[i]));
      const Drive& d = m.drives[i];
      if (has_current && d.torque_constant == 0)
        throw fail(fmt::format("{} '{}' is a motor current (A), and {} has no torque constant to make it a torque "
                               "(tau_m = Kt i): add 'torque_constant: Kt' (N m/A, motor side) to that entry of "
                               "drives:, or record the motor torque '{}'",
                               kind, current, drive_place(m, d), tau));
    }
  }

  // the required names: t, the positions and (torques) the forces, each on the side the file uses
  // (forces not given at all: on the side of the positions)
  const bool motor_positions = !motor[kPositions].empty();
  const bool motor_forces = !motor[kForces].empty() || (joint[kForces].empty() && motor_positions);
  // needed: as in the message; missing: the required names the file lacks (a motor torque's
  // alternative, the current, in `alternative`)
  std::vector<std::string> needed{"t"}, missing, alternative;
  for (size_t i = 0; i < na; ++i) needed.push_back((motor_positions ? "motor_" : "") + m.coord_name[i]);
  const auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  for (size_t j = 1; j < needed.size(); ++j)
    if (!has(needed[j])) {
      missing.push_back(needed[j]);
      alternative.emplace_back();
    }
  if (torques)
    for (size_t i = 0; i < na; ++i) {
      const std::string& v = m.coord_name[i];
      needed.push_back(motor_forces ? fmt::format("motor_tau_{} (or motor_current_{})", v, v) : "tau_" + v);
      const std::string name = (motor_forces ? "motor_tau_" : "tau_") + v;
      if (!has(name) && !(motor_forces && has("motor_current_" + v))) {
        missing.push_back(name);
        alternative.push_back(motor_forces ? "motor_current_" + v : "");
      }
    }
  if (!has("t")) {
    missing.insert(missing.begin(), "t");
    alternative.insert(alternative.begin(), "");
  }
  if (missing.empty()) {
    for (size_t j = 0; j < names.size(); ++j)
      if (roles[j].role == Role::Ignored)
        if (std::string w = unknown_coordinate_warning(m, names[j], kind); !w.empty()) warnings.push_back(std::move(w));
    return roles;
  }
  // names are case-sensitive: point at a name that differs only in case
  std::map<std::string, std::string> lowered;  // a name of the file in lower case -> the name
  for (const std::string& n : names) lowered.emplace(lower(n), n);
  std::string hints;
  size_t hinted = 0;
  for (const std::string& r : missing)
    if (const auto it = lowered.find(lower(r)); it != lowered.end() && it->second != r && hinted++ < 4)
      hints += fmt::format("; '{}' is not '{}' (names are case-sensitive)", excerpt(it->second), r);
  std::string listed;  // 'a', 'motor_tau_q1' (or 'motor_current_q1'), ...
  for (size_t i = 0; i < missing.size() && i < kListedNames; ++i)
    listed += fmt::format("{}'{}'{}", i ? ", " : "", excerpt(missing[i]),
                          alternative[i].empty() ? "" : fmt::format(" (or '{}')", alternative[i]));
  if (missing.size() > kListedNames) listed += fmt::format(" and {} more", missing.size() - kListedNames);
  throw fail(fmt::format("missing {}{} {}{}: a {}recording of '{}' needs {} (optional: {}, {}, for <var> in {}); "
                         "the file has {}",
                         kind, s(missing.size()), listed, hints, motor_positions ? "motor-side " : "", m.name,
                         plain_list(needed), motor_positions ? "motor_qd_<var>" : "qd_<var>",
                         motor_positions ? "motor_qdd_<var>" : "qdd_<var>", actives, plain_list(names)));
}

// ---------------------------------------------------------------------------------------------
// What a reader hands to the checks shared by both formats

/// Where sample k is, for messages: a CSV line and the column of its t field, or (a .mat file)
/// element k + 1 of the variable t.
struct SamplePlaces {
  std::string file;
  std::vector<int> line, col;  ///< CSV only: per sample, the line and the t field's column

  bool csv() const { return !line.empty(); }
  std::string name(Eigen::Index k) const {
    return csv() ? fmt::format("line {}", line[static_cast<size_t>(k)]) : fmt::format("element {}", k + 1);
  }
  /// The message `msg` located at sample k's time stamp.
  std::string error(Eigen::Index k, const std::string& msg) const {
    if (csv()) return located_message(file, {line[static_cast<size_t>(k)], col[static_cast<size_t>(k)]}, msg);
    return located_message(file, {}, "variable 't': " + msg);
  }
};

/// The columns a reader found, in file order, with one value per sample for the used ones.
struct Columns {
  std::vector<std::string> names;
  std::vector<ColumnRole> roles;
  std::vector<std::vector<double>> values;  ///< per column; empty for ignored and passive ones
  SamplePlaces places;
  std::vector<std::string> warnings;  ///< Recording::warnings
};

// ---------------------------------------------------------------------------------------------
// Resampling

/// The not-a-knot cubic spline through (x_k, Y(k, :)), every column of Y at once, evaluated at
/// the increasing points xs (within [x_0, x_last], up to rounding). With 2 samples it is the line,
/// with 3 the parabola through them.
///
/// Second derivatives M_k at the knots, h_k = x_{k+1} - x_k, d_k = (y_{k+1} - y_k) / h_k:
///   h_{k-1} M_{k-1} + 2 (h_{k-1} + h_k) M_k + h_k M_{k+1} = 6 (d_k - d_{k-1}),  k = 1 ... n-2,
/// not-a-knot: the third derivative is continuous at x_1 and x_{n-2},
///   M_0 = ((h_0 + h_1) M_1 - h_0 M_2) / h_1,  M_{n-1} = ((h_{n-3} + h_{n-2}) M_{n-2} - h_{n-2} M_{n-3}) / h_{n-3},
/// substituted into the first and last rows; the tridiagonal system (diagonally dominant) is solved
/// by elimination (Thomas). On [x_k, x_{k+1}], with a = x_{k+1} - x, b = x - x_k:
///   S(x) = (M_k a^3 + M_{k+1} b^3) / (6 h_k) + (y_k / h_k - M_k h_k / 6) a + (y_{k+1} / h_k - M_{k+1} h_k / 6) b.
Eigen::MatrixXd spline_resample(const Eigen::VectorXd& x, const Eigen::MatrixXd& Y, const Eigen::VectorXd& xs) {
  const Eigen::Index n = x.size(), c = Y.cols();
  LOOPDYN_ASSERT(n >= 2 && Y.rows() == n, "spline_resample needs at least 2 samples, one row of Y each");
  const Eigen::VectorXd h = x.tail(n - 1) - x.head(n - 1);
  Eigen::MatrixXd d(n - 1, c);
  for (Eigen::Index k = 0; k + 1 < n; ++k) d.row(k) = (Y.row(k + 1) - Y.row(k)) / h[k];
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, c);
  if (n == 3) {
    // the parabola: constant second derivative 2 f[x0, x1, x2]
    const Eigen::RowVectorXd m2 = 2 * (d.row(1) - d.row(0)) / (x[2] - x[0]);
    for (Eigen::Index k = 0; k < 3; ++k) M.row(k) = m2;
  } else if (n >= 4) {
    const Eigen::Index m = n - 2;  // unknowns M_1 ... M_{n-2}
    Eigen::VectorXd a(m), b(m), cc(m);
    Eigen::MatrixXd r(m, c);
    for (Eigen::Index k = 1; k <= m; ++k) {
      a[k - 1] = h[k - 1];
      b[k - 1] = 2 * (h[k - 1] + h[k]);
      cc[k - 1] = h[k];
      r.row(k - 1) = 6 * (d.row(k) - d.row(k - 1));
    }
    // not-a-knot at x_1 (eliminates M_0 from the first row) and at x_{n-2} (M_{n-1} from the last)
    b[0] += h[0] * (h[0] + h[1]) / h[1];
    cc[0] -= h[0] * h[0] / h[1];
    b[m - 1] += h[n - 2] * (h[n - 3] + h[n - 2]) / h[n - 3];
    a[m - 1] -= h[n - 2] * h[n - 2] / h[n - 3];
    // forward elimination, back substitution
    for (Eigen::Index k = 1; k < m; ++k) {
      const double w = a[k] / b[k - 1];
      b[k] -= w * cc[k - 1];
      r.row(k) -= w * r.row(k - 1);
    }
    M.row(m) = r.row(m - 1) / b[m - 1];
    for (Eigen::Index k = m - 2; k >= 0; --k) M.row(k + 1) = (r.row(k) - cc[k] * M.row(k + 2)) / b[k];
    M.row(0) = ((h[0] + h[1]) * M.row(1) - h[0] * M.row(2)) / h[1];
    M.row(n - 1) = ((h[n - 3] + h[n - 2]) * M.row(n - 2) - h[n - 2] * M.row(n - 3)) / h[n - 3];
  }
  Eigen::MatrixXd out(xs.size(), c);
  Eigen::Index k = 0;
  for (Eigen::Index j = 0; j < xs.size(); ++j) {
    while (k + 2 < n && xs[j] > x[k + 1]) ++k;
    const double hk = h[k], aa = x[k + 1] - xs[j], bb = xs[j] - x[k];
    out.row(j) = (M.row(k) * (aa * aa * aa) + M.row(k + 1) * (bb * bb * bb)) / (6 * hk) +
                 (Y.row(k) / hk - M.row(k) * (hk / 6)) * aa + (Y.row(k + 1) / hk - M.row(k + 1) * (hk / 6)) * bb;
  }
  return out;
}

double median(std::vector<double> v) {
  LOOPDYN_ASSERT(!v.empty(), "median of nothing");
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)) + upper);
}

/// A size in bytes for messages: "512 bytes", "3.5 MiB", "2 GiB".
std::string size_text(double bytes) {
  if (bytes >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024 * 1024));
  if (bytes >= 1024.0 * 1024) return fmt::format("{:.3g} MiB", bytes / (1024.0 * 1024));
  return fmt::format("{:.0f} bytes", bytes);
}

/// A time step for notes and messages, in ms below 1 s: "1 ms", "0.25 ms", "2 s".
std::string show_step(double dt) { return dt < 1 ? fmt::format("{:.4g} ms", dt * 1e3) : fmt::format("{:.4g} s", dt); }

// ---------------------------------------------------------------------------------------------
// The checks shared by both formats

void check_options(const RecordingOptions& o) {
  if (o.min_samples < 0)
    throw std::invalid_argument(
        fmt::format("read_recording: RecordingOptions::min_samples is {}, expected 0 or more", o.min_samples));
  if (!(o.uniform_tolerance >= 0 && o.uniform_tolerance < 0.5))
    throw std::invalid_argument(fmt::format(
        "read_recording: RecordingOptions::uniform_tolerance is {}, expected within [0, 0.5)", o.uniform_tolerance));
  if (!(o.max_step > 1 + o.uniform_tolerance) || !std::isfinite(o.max_step))
    throw std::invalid_argument(
        fmt::format("read_recording: RecordingOptions::max_step is {}, expected a finite number above 1 + "
                    "uniform_tolerance ({})",
                    o.max_step, 1 + o.uniform_tolerance));
}

/// A matrix for a note: "[80, 0, 0; 0, -50, 0; 0, 30, 30]".
std::string matrix_text(const Eigen::MatrixXd& A) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index j = 0; j < A.cols(); ++j)
      s += fmt::format("{}{:.10g}", j ? ", " : (i ? "; " : ""), A(i, j) == 0 ? 0.0 : A(i, j));
  return s + "]";
}

/// The joint side of the motor-side kinds into r (samples x n_active each): q1 = G^-1 theta + zero,
/// qd1 = G^-1 theta_dot, qdd1 = G^-1 theta_ddot, tau1 = G^T tau_m (one sample per row: q1^T = theta^T
/// G^-T + zero^T, tau1^T = tau_m^T G). Returns the note that says so.
std::string to_joint_side(const Model& m, const Eigen::MatrixXd (&motor)[kKinds], const bool (&is_motor_kind)[kKinds],
                          const std::vector<std::string>& currents, Recording& r) {
  const Eigen::MatrixXd G = motor_matrix(m);  // invertible: checked by build_model
  const Eigen::MatrixXd G_inv_T = G.partialPivLu().inverse().transpose();
  std::vector<std::string> done;
  if (is_motor_kind[kPositions]) {
    r.q.noalias() = motor[kPositions] * G_inv_T;
    r.q.rowwise() += drive_zeros(m).transpose();
    done.emplace_back("q = G^-1 theta + zero");
  }
  if (is_motor_kind[kVelocities]) {
    r.qd.noalias() = motor[kVelocities] * G_inv_T;
    r.has_qd.assign(static_cast<size_t>(m.n_active), true);
    done.emplace_back("qd = G^-1 theta_dot");
  }
  if (is_motor_kind[kAccelerations]) {
    r.qdd.noalias() = motor[kAccelerations] * G_inv_T;
    r.has_qdd.assign(static_cast<size_t>(m.n_active), true);
    done.emplace_back("qdd = G^-1 theta_ddot");
  }
  if (is_motor_kind[kForces]) {
    r.tau.noalias() = motor[kForces] * G;
    done.emplace_back("tau = G^T tau_m");
  }
  r.motor_side = true;
  std::string note = "converted from the motor side: ";
  for (size_t i = 0; i < done.size(); ++i) note += (i ? ", " : "") + done[i];
  note += fmt::format("; G = {}", matrix_text(G));
  if (is_motor_kind[kPositions]) note += fmt::format(", zero = {}", matrix_text(drive_zeros(m).transpose()));
  if (!currents.empty()) note += "; motor torques from currents, tau_m = Kt i: " + plain_list(currents);
  return note;
}

/// The Recording from the columns: t strictly increasing, the sampling policy (RecordingOptions),
/// the number of samples, the notes.
Recording assemble(const Model& m, Columns cols, const RecordingOptions& o, const std::string& kind) {
  const SamplePlaces& at = cols.places;
  Recording r;
  r.file = at.file;
  r.warnings = std::move(cols.warnings);
  const int na = m.n_active;
  Eigen::Index n = -1;
  for (size_t j = 0; j < cols.names.size(); ++j)
    if (is_used(cols.roles[j].role)) {
      LOOPDYN_ASSERT(n < 0 || static_cast<Eigen::Index>(cols.values[j].size()) == n, "columns of unequal length");
      n = static_cast<Eigen::Index>(cols.values[j].size());
    }
  LOOPDYN_ASSERT(n >= 1, "a reader hands over at least one sample");
  r.t.resize(n);
  r.q = r.qd = r.qdd = r.tau = Eigen::MatrixXd::Zero(n, na);
  r.has_qd.assign(static_cast<size_t>(na), false);
  r.has_qdd.assign(static_cast<size_t>(na), false);
  // the motor side, per kind (classify: each kind complete on one side, every coordinate driven)
  Eigen::MatrixXd motor[kKinds];
  bool motor_kind[kKinds] = {false, false, false, false};
  std::vector<std::string> currents;  // "motor_current_q6 (Kt = 0.45 N m/A)"
  std::vector<std::string> passive;
  for (size_t j = 0; j < cols.names.size(); ++j) {
    const ColumnRole cr = cols.roles[j];
    const auto values = [&] { return Eigen::Map<const Eigen::VectorXd>(cols.values[j].data(), n); };
    if (is_motor(cr.role)) {
      const Kind k = kind_of(cr.role);
      if (!motor_kind[k]) motor[k] = Eigen::MatrixXd::Zero(n, na);
      motor_kind[k] = true;
      if (cr.role == Role::MotorCurrent) {
        const double Kt = m.drives[static_cast<size_t>(cr.coord)].torque_constant;  // tau_m = Kt i
        motor[k].col(cr.coord) = Kt * values();
        currents.push_back(fmt::format("{} (Kt = {:.10g} N m/A)", cols.names[j], Kt));
      } else {
        motor[k].col(cr.coord) = values();
      }
      continue;
    }
    switch (cr.role) {
      case Role::Time: r.t = values(); break;
      case Role::Position: r.q.col(cr.coord) = values(); break;
      case Role::Velocity:
        r.qd.col(cr.coord) = values();
        r.has_qd[static_cast<size_t>(cr.coord)] = true;
        break;
      case Role::Acceleration:
        r.qdd.col(cr.coord) = values();
        r.has_qdd[static_cast<size_t>(cr.coord)] = true;
        break;
      case Role::Force: r.tau.col(cr.coord) = values(); break;
      case Role::Passive:
        passive.push_back(cols.names[j]);
        r.ignored_columns.push_back(cols.names[j]);
        break;
      case Role::Ignored: r.ignored_columns.push_back(cols.names[j]); break;
      default: LOOPDYN_ASSERT(false, "a motor column or one classify refuses"); break;
    }
  }
  if (std::find(std::begin(motor_kind), std::end(motor_kind), true) != std::end(motor_kind))
    r.notes.push_back(to_joint_side(m, motor, motor_kind, currents, r));
  if (!passive.empty())
    r.notes.push_back(fmt::format("{} {} {} ignored: the passive coordinates follow from the active ones by "
                                  "the loop closure",
                                  kind + (passive.size() == 1 ? "" : "s"), quoted_list(passive),
                                  passive.size() == 1 ? "names a passive coordinate," : "name passive coordinates,"));

  // t strictly increasing
  for (Eigen::Index k = 1; k < n; ++k)
    if (!(r.t[k] > r.t[k - 1]))
      throw InputError(at.error(k, fmt::format("t must increase strictly: t = {} at {} follows t = {} at {}", r.t[k],
                                               at.name(k), r.t[k - 1], at.name(k - 1))));
  if (n < 2)
    throw InputError(
        at.error(0, fmt::format("only one sample ({}): a recording needs at least 2 (a sample period)", at.name(0))));

  // the sampling policy on the steps and their median h
  std::vector<double> dt(static_cast<size_t>(n - 1));
  for (Eigen::Index k = 0; k + 1 < n; ++k) dt[static_cast<size_t>(k)] = r.t[k + 1] - r.t[k];
  const double h = median(dt);
  const auto [lo, hi] = std::minmax_element(dt.begin(), dt.end());
  const double jitter = std::max(h - *lo, *hi - h) / h;  // the largest relative deviation from h
  if (jitter > o.uniform_tolerance) {
    const auto gap = std::find_if(dt.begin(), dt.end(), [&](double s) { return s > o.max_step * h; });
    if (gap != dt.end()) {
      const Eigen::Index k = gap - dt.begin();
      const auto more = std::count_if(gap + 1, dt.end(), [&](double s) { return s > o.max_step * h; });
      throw InputError(at.error(
          k + 1,
          fmt::format("samples lost: from t = {} at {} to t = {} at {} the step is {}, {:.3g} times the median "
                      "step {}{} (steps up to {:g} median steps are resampled, longer ones are gaps): split "
                      "the recording at the gap",
                      r.t[k], at.name(k), r.t[k + 1], at.name(k + 1), show_step(*gap), *gap / h, show_step(h),
                      more ? fmt::format("; {} more gap{} after it", more, more == 1 ? "" : "s") : "", o.max_step)));
    }
    const Eigen::Index n_out = static_cast<Eigen::Index>(std::floor((r.t[n - 1] - r.t[0]) / h + 1e-6)) + 1;
    Eigen::VectorXd grid(n_out);
    for (Eigen::Index k = 0; k < n_out; ++k) grid[k] = r.t[0] + static_cast<double>(k) * h;
    Eigen::MatrixXd all(n, 4 * na);
    all.leftCols(na) = r.q;
    all.middleCols(na, na) = r.qd;
    all.middleCols(2 * na, na) = r.qdd;
    all.rightCols(na) = r.tau;
    // each column in units of a power of two near its largest value (exact), so that the spline's
    // differences cannot overflow for values near the double range; what still does not fit after
    // the interpolation's overshoot is named
    Eigen::VectorXd unit = Eigen::VectorXd::Ones(all.cols());
    for (Eigen::Index c = 0; c < all.cols(); ++c) {
      const double top = all.col(c).cwiseAbs().maxCoeff();
      if (top > 0) unit[c] = std::ldexp(1.0, std::ilogb(top));
      all.col(c) /= unit[c];
    }
    Eigen::MatrixXd res = spline_resample(r.t, all, grid);
    for (Eigen::Index c = 0; c < all.cols(); ++c) {
      res.col(c) *= unit[c];
      if (!res.col(c).allFinite()) {
        static const char* const kPrefix[4] = {"", "qd_", "qdd_", "tau_"};
        const std::string column = kPrefix[c / na] + m.coord_name[static_cast<size_t>(c % na)];
        throw InputError(located_message(
            at.file, {},
            fmt::format("column '{}': its values (up to {:.3g} in magnitude) overflow when resampled to a uniform "
                        "grid: a value of that size is no measurement; check the file",
                        column, unit[c] * all.col(c).cwiseAbs().maxCoeff())));
      }
    }
    r.q = res.leftCols(na);
    r.qd = res.middleCols(na, na);
    r.qdd = res.middleCols(2 * na, na);
    r.tau = res.rightCols(na);
    r.t = grid;
    r.notes.push_back(fmt::format(
        "resampled to a uniform grid of {} (the median step) by cubic spline interpolation: the steps range over "
        "{} ... {} (up to {:.3g} % off the median, above the {:g} % treated as uniform); {} samples -> {}",
        show_step(h), show_step(*lo), show_step(*hi), 100 * jitter, 100 * o.uniform_tolerance, n, n_out));
  } else if (jitter > 1e-6) {
    r.notes.push_back(fmt::format("time stamps jitter up to {:.3g} % of the median step {}: kept as measured "
                                  "(within the {:g} % treated as uniform)",
                                  100 * jitter, show_step(h), 100 * o.uniform_tolerance));
  }

  // enough samples
  const Eigen::Index have = r.t.size();
  if (have < o.min_samples)
    throw InputError(
        located_message(at.file, {},
                        fmt::format("the recording has {} samples{}, at least {} are needed{}", have,
                                    have != n ? fmt::format(" after resampling ({} in the file)", n) : "",
                                    o.min_samples, o.min_samples_reason.empty() ? "" : ": " + o.min_samples_reason)));
  return r;
}

// ---------------------------------------------------------------------------------------------
// CSV

/// One field of a line: its text (without the padding spaces and, for a quoted field, without its
/// quotes, "" read as ") and the 1-based column where it starts (for an empty field: the column
/// after its delimiter).
struct Field {
  std::string_view text;  ///< into the line, or (quoted) into `unquoted`
  int col = 0;
  bool quoted = false;
  std::string unquoted;  ///< a quoted field's text
};

std::string_view trim(std::string_view s, size_t& offset) {
  offset = 0;
  while (offset < s.size() && (s[offset] == ' ' || s[offset] == '\t')) ++offset;
  size_t end = s.size();
  while (end > offset && (s[end - 1] == ' ' || s[end - 1] == '\t')) --end;
  return s.substr(offset, end - offset);
}

struct Line {
  std::string_view text;
  int number = 0;
};

/// Splits a line at `delim`; a tab delimiter is not trimmed away as padding. A field that begins
/// with a double quote (after padding) runs to the closing quote, may hold the delimiter, and
/// writes a quote as "" (RFC 4180); it may not span lines. Throws InputError at the quote of a
/// field that is not closed or is followed by more than padding.
std::vector<Field> split(const Line& line, char delim, const std::string& file) {
  const std::string_view text = line.text;
  const auto pad = [&](char c) { return c == ' ' || (c == '\t' && delim != '\t'); };
  std::vector<Field> fields;
  size_t i = 0;
  while (true) {
    const size_t start = i;
    while (i < text.size() && pad(text[i])) ++i;
    Field f;
    if (i < text.size() && text[i] == '"') {  // RFC 4180
      const size_t open = i++;
      f.quoted = true;
      f.col = static_cast<int>(open) + 1;
      bool closed = false;
      while (i < text.size()) {
        if (text[i] == '"') {
          if (i + 1 < text.size() && text[i + 1] == '"') {
            f.unquoted += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        f.unquoted += text[i++];
      }
      if (!closed)
        throw InputError(located_message(
            file, {line.number, f.col},
            "the quoted field that begins here is not closed on this line: a quoted field ends with '\"' (a quote "
            "inside it is written \"\"; a field cannot span lines)"));
      while (i < text.size() && pad(text[i])) ++i;
      if (i < text.size() && text[i] != delim)
        throw InputError(located_message(
            file, {line.number, static_cast<int>(i) + 1},
            fmt::format("text after the closing quote of the field that begins at column {}: a quoted field is "
                        "followed by the delimiter or the end of the line",
                        f.col)));
    } else {
      const size_t end = std::min(text.find(delim, i), text.size());
      size_t stop = end;
      while (stop > i && pad(text[stop - 1])) --stop;
      f.text = text.substr(i, stop - i);
      // an empty field is placed right after its delimiter, a value at its first character
      f.col = static_cast<int>(stop > i ? i : start) + 1;
      i = end;
    }
    fields.push_back(std::move(f));
    if (i >= text.size()) break;
    ++i;  // the delimiter
  }
  for (Field& f : fields)  // the vector is complete: its elements stay where they are
    if (f.quoted) f.text = f.unquoted;
  return fields;
}

/// A field as a finite double ('.' decimal point, optional sign and exponent), or the reason it
/// is not one.
struct Number {
  double value = 0;
  std::string problem;  ///< empty when the field is a number
};

Number parse_number(std::string_view s) {
  if (s.empty()) return {0, "empty"};
  std::string_view digits = s;
  if (digits.front() == '+') digits.remove_prefix(1);
  double v = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  const bool whole = ptr == digits.data() + digits.size() && !digits.empty() && digits.front() != '+';
  if (ec == std::errc::result_out_of_range && whole)
    return {0, fmt::format("'{}' is out of the range of a double", excerpt(s))};
  if (ec != std::errc() || !whole) return {0, fmt::format("'{}' is not a number", excerpt(s))};
  if (!std::isfinite(v))
    return {0, fmt::format("'{}' is not a finite number (NaN and infinities are not measurements)", excerpt(s))};
  return {v, ""};
}

/// The place LINE:COL (1-based) of byte `at` of `text`.
SourceLoc place_of(std::string_view text, size_t at) {
  const std::string_view before = text.substr(0, at);
  const size_t nl = before.rfind('\n');
  return {1 + static_cast<int>(std::count(before.begin(), before.end(), '\n')),
          static_cast<int>(at - (nl == std::string_view::npos ? 0 : nl + 1)) + 1};
}

/// What a file that is no CSV text holds, when its first bytes tell: "" for text.
std::string binary_kind(std::string_view head) {
  if (head.substr(0, 7) == "MATLAB " && head.substr(0, 116).find("MAT-file") != std::string_view::npos) {
    std::string_view sig = head.substr(0, std::min(head.find(','), std::min<size_t>(head.size(), 116)));
    return fmt::format("a MATLAB .mat file (its header says '{}')", excerpt(sig, 40));
  }
  static constexpr std::string_view kHdf5("\x89HDF\r\n\x1a\n", 8);
  if (head.substr(0, 8) == kHdf5 || (head.size() >= 520 && head.substr(512, 8) == kHdf5))
    return "an HDF5 file (a MATLAB v7.3 .mat file is one)";
  if (head.substr(0, 4) == std::string_view("PK\x03\x04", 4)) return "a ZIP archive (an .xlsx workbook is one)";
  if (head.substr(0, 8) == std::string_view("\xD0\xCF\x11\xE0\xA1\xB1\x1A\xE1", 8))
    return "an OLE compound file (an .xls workbook is one)";
  return "";
}

/// Throws InputError when `text` is not CSV text: UTF-16 or UTF-32 (a byte-order mark, or NUL
/// bytes between ASCII characters), a MATLAB .mat or another binary file, any NUL byte (with its
/// byte offset and place).
void check_text(std::string_view text, const std::string& file) {
  const auto starts = [&](std::string_view bom) { return text.substr(0, bom.size()) == bom; };
  const char* save_as = "save it as UTF-8 (or ASCII) text, e.g. iconv -f UTF-16 -t UTF-8 IN > OUT.csv";
  if (starts(std::string_view("\xFF\xFE\0\0", 4)) || starts(std::string_view("\0\0\xFE\xFF", 4)))
    throw InputError(located_message(
        file, {},
        "the file is UTF-32 text (it begins with a UTF-32 byte-order mark): save it as UTF-8 (or ASCII) "
        "text, e.g. iconv -f UTF-32 -t UTF-8 IN > OUT.csv"));
  if (starts("\xFF\xFE") || starts("\xFE\xFF"))
    throw InputError(
        located_message(file, {},
                        fmt::format("the file is UTF-16 text (it begins with the {} byte-order mark {}): {}",
                                    starts("\xFF\xFE") ? "little-endian" : "big-endian",
                                    starts("\xFF\xFE") ? "FF FE" : "FE FF", save_as)));
  if (const std::string kind = binary_kind(text); !kind.empty())
    throw InputError(located_message(
        file, {},
        fmt::format("this is {}, not CSV text: a CSV recording is text; a MATLAB recording is read by the name "
                    "FILE.mat",
                    kind)));
  const void* nul = std::memchr(text.data(), '\0', text.size());
  if (!nul) return;
  const size_t at = static_cast<size_t>(static_cast<const char*>(nul) - text.data());
  // UTF-16 without a byte-order mark: ASCII characters with a NUL byte before or after each
  const std::string_view head = text.substr(0, 4096);
  size_t even = 0, odd = 0;
  for (size_t i = 0; i < head.size(); ++i)
    if (head[i] == '\0') ++(i % 2 ? odd : even);
  const size_t pairs = head.size() / 2;
  if (pairs >= 2 && std::max(even, odd) * 10 >= pairs * 9 && std::min(even, odd) * 10 < pairs)
    throw InputError(located_message(
        file, {},
        fmt::format("the file looks like {} UTF-16 text without a byte-order mark (every second byte is NUL): {}",
                    odd > even ? "little-endian" : "big-endian", save_as)));
  throw InputError(located_message(
      file, place_of(text, at),
      fmt::format(
          "binary content: a NUL byte at byte {} (counted from 0): a CSV recording is text (docs/recording.md); "
          "a MATLAB recording is read by the name FILE.mat",
          at)));
}

/// The lines that are neither blank nor comments, with their 1-based numbers; `comments_only` is
/// set when there are lines but all are comments or blank. The comment lines before the first
/// content line go to `leading_comments`. Throws InputError for line ends of CR alone (classic
/// Mac OS) and a CR inside a line.
std::vector<Line> content_lines(std::string_view text, const std::string& file, bool& comments_only,
                                std::vector<Line>& leading_comments) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte-order mark
  if (const size_t cr = text.find('\r');
      cr != std::string_view::npos && text.find('\n') == std::string_view::npos && cr + 1 < text.size())
    throw InputError(located_message(
        file, {1, static_cast<int>(cr) + 1},
        fmt::format("the lines end in a carriage return (CR) alone, the line end of classic Mac OS: {} CR and no line "
                    "feed (LF) in the file; convert the line ends to LF or CRLF, e.g. tr '\\r' '\\n' < IN > OUT.csv",
                    std::count(text.begin(), text.end(), '\r'))));
  std::vector<Line> lines;
  comments_only = false;
  int number = 0;
  size_t start = 0;
  while (start < text.size()) {
    const size_t nl = std::min(text.find('\n', start), text.size());
    std::string_view l = text.substr(start, nl - start);
    ++number;
    start = nl + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    if (const size_t cr = l.find('\r'); cr != std::string_view::npos)
      throw InputError(located_message(
          file, {number, static_cast<int>(cr) + 1},
          "a carriage return (CR) inside the line: the file mixes line ends (a CR alone ends a line on classic Mac "
          "OS only); convert them to LF or CRLF, e.g. tr '\\r' '\\n' < IN > OUT.csv"));
    size_t off = 0;
    const std::string_view t = trim(l, off);
    if (t.empty()) continue;
    if (t.front() == '#') {
      comments_only = true;
      if (lines.empty()) leading_comments.push_back({l, number});
      continue;
    }
    lines.push_back({l, number});
  }
  if (!lines.empty()) comments_only = false;
  return lines;
}

/// The delimiter of a header line: the most frequent of ',' ';' and tab in it, outside double quotes.
char detect_delimiter(const std::string& file, const Line& header) {
  const std::pair<char, const char*> candidates[] = {{',', "','"}, {';', "';'"}, {'\t', "tab"}};
  long counts[3] = {0, 0, 0};
  bool in_quotes = false;
  for (const char c : header.text) {
    if (c == '"') in_quotes = !in_quotes;
    if (in_quotes) continue;
    for (size_t k = 0; k < 3; ++k) counts[k] += c == candidates[k].first;
  }
  char best = 0;
  long best_count = 0;
  std::string tie;
  for (size_t k = 0; k < 3; ++k) {
    const auto& [c, name] = candidates[k];
    const long count = counts[k];
    if (count > best_count) {
      best = c;
      best_count = count;
      tie.clear();
    } else if (count == best_count && count > 0) {
      tie = name;
    }
  }
  if (best == 0) {
    size_t off = 0;
    const bool spaces = trim(header.text, off).find(' ') != std::string_view::npos;
    throw InputError(located_message(
        file, {header.number, 1},
        fmt::format("the header '{}' has no delimiter: the columns must be separated by ',', ';' or a tab{}",
                    excerpt(header.text), spaces ? " (spaces are not delimiters)" : "")));
  }
  if (!tie.empty())
    throw InputError(located_message(file, {header.number, 1},
                                     fmt::format("the header has as many {} as '{}' ({} each): which one separates the "
                                                 "columns? Use one of ',', ';' or tab",
                                                 tie, best == '\t' ? "tab" : std::string(1, best), best_count)));
  return best;
}

std::string csv_example(const Model& m, bool torques) { return plain_list(required_names(m, torques)); }

/// A warning when a comment `# loopdyn recording: NAME` (write_recording_csv) among `comments`
/// names another robot than `m`; "" otherwise.
std::string robot_name_warning(const Model& m, const std::vector<Line>& comments, const std::string& file) {
  static constexpr std::string_view kTag = "loopdyn recording:";
  for (const Line& c : comments) {
    size_t off = 0;
    std::string_view t = trim(c.text, off);
    t.remove_prefix(1);  // '#'
    t = trim(t, off);
    if (t.substr(0, kTag.size()) != kTag) continue;
    std::string_view name = t.substr(kTag.size());
    name = trim(name, off);
    if (name == m.name) return "";
    return fmt::format("{} line {} says it is a recording of '{}', the description {} is '{}': a recording of "
                       "another robot gives wrong results; check that the two belong together",
                       file, c.number, excerpt(name), m.file, m.name);
  }
  return "";
}

}  // namespace

Recording parse_recording_csv(const Model& m, const std::string& text, const std::string& file,
                              const RecordingOptions& o) {
  check_options(o);
  if (text.size() > kMaxRecordingBytes)
    throw InputError(located_message(file, {},
                                     fmt::format("the text has {} bytes, more than the {} a recording may have "
                                                 "(docs/recording.md): split it into shorter recordings",
                                                 text.size(), size_text(static_cast<double>(kMaxRecordingBytes)))));
  check_text(text, file);
  bool comments_only = false;
  std::vector<Line> comments;
  const std::vector<Line> lines = content_lines(text, file, comments_only, comments);
  if (lines.empty())
    throw InputError(
        located_message(file, {},
                        fmt::format("{}: expected a header line of column names ({}), then one line "
                                    "per sample",
                                    comments_only ? "the file has only comments and blank lines" : "the file is empty",
                                    csv_example(m, o.torques))));
  // the header
  const Line& header = lines.front();
  const char delim = detect_delimiter(file, header);
  const std::vector<Field> head = split(header, delim, file);
  Columns cols;
  cols.places.file = file;
  if (std::string w = robot_name_warning(m, comments, file); !w.empty()) cols.warnings.push_back(std::move(w));
  std::map<std::string, size_t> seen;
  for (size_t j = 0; j < head.size(); ++j) {
    const std::string name(head[j].text);
    if (name.empty())
      throw InputError(located_message(file, {header.number, head[j].col},
                                       fmt::format("field {} of the header is empty: every column needs a name{}",
                                                   j + 1, j + 1 == head.size() ? " (a delimiter at the end?)" : "")));
    const auto [it, fresh] = seen.emplace(name, j);
    if (!fresh)
      throw InputError(located_message(file, {header.number, head[j].col},
                                       fmt::format("column '{}' (field {}) appears twice: field {} has the same name",
                                                   excerpt(name), j + 1, it->second + 1)));
    cols.names.push_back(name);
  }
  cols.roles = classify(m, cols.names, file, {header.number, 1}, "column", o.torques, cols.warnings);
  if (lines.size() == 1)
    throw InputError(located_message(file, {header.number, 1},
                                     "no samples: no line after the header holds values (every line after it is blank "
                                     "or a comment)"));
  const size_t nf = head.size();
  size_t t_field = 0;
  for (size_t j = 0; j < nf; ++j)
    if (cols.roles[j].role == Role::Time) t_field = j;
  cols.values.assign(nf, {});
  for (size_t j = 0; j < nf; ++j)
    if (is_used(cols.roles[j].role)) cols.values[j].reserve(lines.size() - 1);

  // the samples
  for (size_t li = 1; li < lines.size(); ++li) {
    const Line& line = lines[li];
    const std::vector<Field> f = split(line, delim, file);
    if (f.size() < nf)
      throw InputError(located_message(
          file, {line.number, static_cast<int>(line.text.size()) + 1},
          fmt::format("the line has {} field{}, the header (line {}) has {}: no field for column '{}' (field {}){}",
                      f.size(), f.size() == 1 ? "" : "s", header.number, nf, excerpt(cols.names[f.size()]),
                      f.size() + 1, f.size() + 1 < nf ? " and the ones after it" : "")));
    if (f.size() > nf)
      throw InputError(located_message(
          file, {line.number, f[nf].col},
          fmt::format("the line has {} fields, the header (line {}) has {}: field {} has no column{}", f.size(),
                      header.number, nf, nf + 1,
                      f.size() == nf + 1 && f[nf].text.empty() ? " (a delimiter at the end of the line?)" : "")));
    for (size_t j = 0; j < nf; ++j) {
      if (!is_used(cols.roles[j].role)) continue;
      const Number num = parse_number(f[j].text);
      if (!num.problem.empty()) {
        std::string problem = num.problem == "empty" ? "is empty" : num.problem;
        if (f[j].text.find(',') != std::string_view::npos) {
          std::string dotted(f[j].text);
          std::replace(dotted.begin(), dotted.end(), ',', '.');
          if (parse_number(dotted).problem.empty())
            problem =
                fmt::format("'{}' has a decimal comma: the decimal point must be '.' ({})", excerpt(f[j].text), dotted);
        }
        throw InputError(located_message(file, {line.number, f[j].col},
                                         fmt::format("column '{}' (field {}){}{}", excerpt(cols.names[j]), j + 1,
                                                     num.problem == "empty" ? " " : ": ", problem)));
      }
      cols.values[j].push_back(num.value);
    }
    cols.places.line.push_back(line.number);
    cols.places.col.push_back(f[t_field].col);
  }
  return assemble(m, std::move(cols), o, "column");
}

// ---------------------------------------------------------------------------------------------
// MATLAB .mat (libmatio)

namespace {

struct MatCloser {
  void operator()(mat_t* f) const { Mat_Close(f); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

std::string class_name(const matvar_t& v) {
  if (v.isLogical) return "logical";
  switch (v.class_type) {
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CELL: return "a cell array";
    case MAT_C_STRUCT: return "a struct";
    case MAT_C_OBJECT: return "an object";
    case MAT_C_CHAR: return "char (text)";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return "double";
    case MAT_C_SINGLE: return "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_FUNCTION: return "a function handle";
    case MAT_C_OPAQUE: return "opaque";
  }
  return "of an unknown class";
}

std::string dims_text(const matvar_t& v) {
  std::string s;
  for (int i = 0; i < v.rank; ++i) s += fmt::format("{}{}", i ? "x" : "", v.dims[i]);
  return s;
}

/// The values of the real double vector `name` (row or column), checked: class, shape, length
/// `n` (when n >= 0), finite values.
std::vector<double> read_mat_vector(mat_t* mat, const std::string& file, const std::string& name, long n) {
  const auto fail = [&](const std::string& msg) {
    return InputError(located_message(file, {}, fmt::format("variable '{}' {}", name, msg)));
  };
  const MatVar v(Mat_VarRead(mat, name.c_str()));
  if (!v) throw fail("cannot be read (libmatio failed on it)");
  if (v->class_type != MAT_C_DOUBLE || v->isLogical || v->isComplex)
    throw fail(fmt::format("is {}{}, expected a real double vector{}", v->isComplex ? "complex " : "", class_name(*v),
                           v->class_type == MAT_C_DOUBLE || v->isComplex ? " (real part: real(" + name + "))"
                                                                         : " (convert it: double(" + name + "))"));
  size_t len = 1, longer_than_one = 0;
  for (int i = 0; i < v->rank; ++i) {
    len *= v->dims[i];
    if (v->dims[i] > 1) ++longer_than_one;
  }
  if (len == 0) throw fail(fmt::format("is empty ({})", dims_text(*v)));
  if (longer_than_one > 1)
    throw fail(fmt::format("is a {} matrix, expected a vector (1xN or Nx1) with one value per sample", dims_text(*v)));
  if (n >= 0 && static_cast<long>(len) != n)
    throw fail(fmt::format("has {} value{}, 't' has {}: every variable needs one value per sample", len,
                           len == 1 ? "" : "s", n));
  if (v->data_type != MAT_T_DOUBLE || v->data == nullptr) throw fail("holds no double data (libmatio)");
  const double* data = static_cast<const double*>(v->data);
  std::vector<double> values(data, data + len);
  for (size_t k = 0; k < len; ++k)
    if (!std::isfinite(values[k]))
      throw fail(fmt::format("element {} is {} (NaN and infinities are not measurements)", k + 1, values[k]));
  return values;
}

/// The unsigned 32-bit number at p, in the file's byte order.
std::uint32_t u32(const unsigned char* p, bool big_endian) {
  return big_endian ? (std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3])
                    : (std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[1]} << 8 | p[0]);
}

/// `n` bytes at offset `at` of `in` into `buf`; false when the file ends before.
bool read_at(std::ifstream& in, std::uint64_t at, unsigned char* buf, size_t n) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(at));
  in.read(reinterpret_cast<char*>(buf), static_cast<std::streamsize>(n));
  return static_cast<size_t>(in.gcount()) == n;
}

std::string ordinal(long k) {
  const long r100 = k % 100, r10 = k % 10;
  const char* suffix = r100 >= 11 && r100 <= 13 ? "th" : r10 == 1 ? "st" : r10 == 2 ? "nd" : r10 == 3 ? "rd" : "th";
  return fmt::format("{}{}", k, suffix);
}

/// The unsigned little-endian number of `bytes` bytes at p (HDF5 addresses).
std::uint64_t le_number(const unsigned char* p, unsigned bytes) {
  std::uint64_t v = 0;
  for (unsigned k = bytes; k-- > 0;) v = v << 8 | p[k];
  return v;
}

/// Throws InputError when a v7.3 .mat file (HDF5) is shorter than its superblock says: the
/// superblock (after the 512-byte user block) holds the end-of-file address after the base and two
/// more addresses (HDF5 file format specification, superblock versions 0 to 3). Without the check
/// HDF5 prints its error stack and libmatio says only that it cannot read the file.
void check_hdf5_end(const std::string& path, std::uint64_t size, std::string_view head) {
  static constexpr std::string_view kSignature("\x89HDF\r\n\x1a\n", 8);
  if (size < 512 + 64)
    throw InputError(located_message(
        path, {},
        fmt::format("the file is truncated: a v7.3 .mat file has a 512-byte header and then HDF5 data, this one "
                    "ends after {} bytes; copy or save the file again",
                    size)));
  if (head.size() < 512 + 64 || head.substr(512, 8) != kSignature) return;
  const auto* sb = reinterpret_cast<const unsigned char*>(head.data()) + 512;
  const unsigned version = sb[8];
  unsigned offsets = 0, base_at = 0;
  if (version == 0 || version == 1) {
    offsets = sb[13];
    base_at = version == 0 ? 24 : 28;
  } else if (version == 2 || version == 3) {
    offsets = sb[9];
    base_at = 12;
  } else {
    return;
  }
  if (offsets != 4 && offsets != 8) return;
  if (512 + base_at + 3 * offsets > head.size()) return;
  // the end-of-file address counts from the start of the file (libhdf5 writes it so with the user
  // block: the file size of a complete file)
  const double need = static_cast<double>(le_number(sb + base_at + 2 * offsets, offsets));
  if (need > static_cast<double>(size) && need < 1e18)
    throw InputError(located_message(
        path, {},
        fmt::format("the file is truncated: its HDF5 superblock (a v7.3 .mat file) says it ends at byte {:.0f}, it "
                    "has {} bytes; copy or save the file again",
                    need, size)));
}

/// Why the header of a v5 matrix element is damaged, or "" when it is sound or cannot be judged from
/// the `n` bytes at p (the element's content after its miMATRIX tag, `bytes` long): the array
/// flags, the dimensions and the name are tagged sub-elements (MAT-File Format, "miMATRIX Format":
/// a tag of type and byte count, or a small-element tag with the count in its upper 16 bits), each
/// within the element. libmatio allocates what a damaged count says (4 GB for a dimensions tag whose
/// top byte flipped) before it notices.
std::string damaged_matrix_header(const unsigned char* p, std::uint64_t n, std::uint64_t bytes, bool big) {
  std::uint64_t at = 0;
  static const char* const kParts[3] = {"array flags", "dimensions", "name"};
  static const std::uint32_t kTypes[3] = {6, 5, 1};  // miUINT32, miINT32, miINT8
  unsigned array_class = 0;
  double values = 1;  // the product of the dimensions
  for (int part = 0; part < 4; ++part) {
    if (at + 8 > n) return "";  // not read this far: nothing to say
    const std::uint32_t word = u32(p + at, big);
    const bool small = (word >> 16) != 0;
    const std::uint32_t type = small ? (word & 0xffff) : word, count = small ? (word >> 16) : u32(p + at + 4, big);
    const std::uint64_t total = small ? 8 : 8 + (std::uint64_t{count} + 7) / 8 * 8;
    if (part == 3) {
      // any class but sparse (5: its dimensions are not its storage) holds at least a byte per element
      if (array_class == 0 || array_class > 17)
        return fmt::format("its class code {} is none of MATLAB's (1 to 17)", array_class);
      if (array_class != 5 && values > static_cast<double>(bytes))
        return fmt::format("its dimensions say {:.0f} elements, more than its {} bytes hold", values, bytes);
      // the data of a char, sparse or numeric array (classes 4 ... 15; cells, structures and objects
      // hold sub-elements of their own) lies within the variable; the real part of a numeric one
      // (mxDOUBLE 6 ... mxUINT64 15) has the dimensions' product times the size of its type
      // (MATLAB may store doubles as a narrower type)
      if (array_class < 4 || array_class > 15) return "";
      if (at + total > bytes)
        return fmt::format("its data claim {} bytes, beyond the variable's {} bytes", count, bytes);
      static const unsigned kSize[14] = {0, 1, 1, 2, 2, 4, 4, 4, 0, 8, 0, 0, 8, 8};
      if (array_class < 6) return "";
      if (type >= 14 || kSize[type] == 0)
        return fmt::format("its data have the type code {}, which is no numeric type", type);
      const double expect = values * kSize[type];
      if (static_cast<double>(count) != expect)
        return fmt::format("its dimensions say {:.0f} values ({:.0f} bytes), its data holds {} bytes", values, expect,
                           count);
      return "";
    }
    if (type != kTypes[part] || (small && count > 4))
      return fmt::format("where its {} should begin, the type code {} stands (not {})", kParts[part], type,
                         kTypes[part]);
    if ((part == 0 && count != 8) || (part == 1 && (count < 8 || count % 4 != 0)))
      return fmt::format("its {} claim {} bytes", kParts[part], count);
    if (at + total > bytes)
      return fmt::format("its {} claim {} bytes, beyond the variable's {} bytes", kParts[part], count, bytes);
    if (part == 0) array_class = static_cast<unsigned>(u32(p + at + 8, big) & 0xff);
    if (part == 1 && at + 8 + count <= n)
      for (std::uint32_t d = 0; d < count / 4; ++d) values *= static_cast<double>(u32(p + at + 8 + 4 * d, big));
    at += total;
  }
  return "";
}

/// The first up to 4096 bytes that the zlib stream of `in` from offset `at` (`bytes` long) inflates
/// to; throws `damaged` with zlib's message when the stream is corrupt.
std::vector<unsigned char> inflate_head(std::ifstream& in, std::uint64_t at, std::uint64_t bytes,
                                        const std::function<InputError(const std::string&)>& damaged) {
  std::vector<unsigned char> input(static_cast<size_t>(std::min<std::uint64_t>(bytes, 65536)));
  if (!read_at(in, at, input.data(), input.size())) return {};
  std::vector<unsigned char> out(4096);
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return {};
  z.next_in = input.data();
  z.avail_in = static_cast<uInt>(input.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&z, Z_SYNC_FLUSH);
  const std::string message = z.msg != nullptr ? z.msg : "corrupt data";
  out.resize(out.size() - z.avail_out);
  inflateEnd(&z);
  if (rc != Z_OK && rc != Z_STREAM_END && rc != Z_BUF_ERROR)
    throw damaged("its compressed data is corrupt (zlib: " + message + ")");
  return out;
}

/// Throws InputError when the .mat file ends inside a variable (a truncated copy or download):
/// the layouts of versions 5 and 7 (a 128-byte header, then one tagged element of known length per
/// variable) and of version 4 (per variable a 20-byte header, the name and the data) say how long
/// each variable is. libmatio would read such a variable short without a word. A v7.3 file (HDF5)
/// is left to libmatio and HDF5, and so is a layout this check does not recognise.
void check_mat_layout(std::ifstream& in, const std::string& path, std::uint64_t size, std::string_view head) {
  const auto truncated = [&](long index, std::uint64_t begin, double need) {
    return InputError(located_message(
        path, {},
        fmt::format("the file is truncated: the {} variable (from byte {}) needs {:.0f} bytes, the file ends after {} "
                    "of them; copy or save the file again",
                    ordinal(index), begin, need, size > begin ? size - begin : 0)));
  };
  const auto* h = reinterpret_cast<const unsigned char*>(head.data());
  const bool v5_mark = head.size() >= 128 && (head.substr(126, 2) == "IM" || head.substr(126, 2) == "MI");
  const unsigned v5_version = !v5_mark                      ? 0
                              : head.substr(126, 2) == "MI" ? (unsigned{h[124]} << 8 | h[125])
                                                            : (unsigned{h[125]} << 8 | h[124]);
  // (a mark with another version: libmatio then reads the file as version 4, and so does the check)
  if (v5_mark && (v5_version == 0x0100 || v5_version == 0x0200)) {
    const bool big = head.substr(126, 2) == "MI";
    if (v5_version == 0x0200) {  // v7.3: an HDF5 file after a 512-byte user block
      check_hdf5_end(path, size, head);
      return;
    }
    std::uint64_t at = 128;
    long index = 0;
    unsigned char tag[8];
    while (at < size) {
      ++index;
      if (!read_at(in, at, tag, 8)) throw truncated(index, at, 8.0);
      const std::uint32_t type = u32(tag, big), bytes = u32(tag + 4, big);
      const auto damaged = [&](const std::string& why) {
        return InputError(
            located_message(path, {},
                            fmt::format("the {} variable (from byte {}) is damaged: {}; copy or save the file again",
                                        ordinal(index), at, why)));
      };
      // miMATRIX, miCOMPRESSED: nothing else stands at the top (libmatio reads on, and allocates what
      // the bytes there say)
      if (type != 14 && type != 15)
        throw damaged(fmt::format("its type code is {}, where a variable (14 or 15) begins", type));
      if (at + 8 + bytes > size) throw truncated(index, at, 8.0 + bytes);
      std::string why;
      if (type == 14 && bytes < 40)  // array flags (16 bytes), dimensions (16), name (8 at least)
        why = fmt::format("it claims {} bytes, less than the 40 of a variable's header", bytes);
      else if (type == 14) {
        unsigned char body[4096];
        const auto n = std::min<std::uint64_t>(bytes, sizeof body);
        if (read_at(in, at + 8, body, static_cast<size_t>(n))) why = damaged_matrix_header(body, n, bytes, big);
      } else {
        // compressed: the inflated stream begins with the miMATRIX tag of the variable
        const std::vector<unsigned char> inner = inflate_head(in, at + 8, bytes, damaged);
        if (inner.size() >= 8) {
          const std::uint32_t inner_type = u32(inner.data(), big), inner_bytes = u32(inner.data() + 4, big);
          if (inner_type != 14)
            why = fmt::format("its compressed data begin with the type code {}, not a variable's (14)", inner_type);
          else if (inner_bytes < 40)
            why = fmt::format("it claims {} bytes, less than the 40 of a variable's header", inner_bytes);
          else why = damaged_matrix_header(inner.data() + 8, inner.size() - 8, inner_bytes, big);
        }
      }
      if (!why.empty()) throw damaged(why);
      at += 8 + std::uint64_t{bytes};
    }
    return;
  }
  // version 4: MOPT = 1000 M + 100 O + 10 P + T, M the byte order (0 little, 1 big endian), O 0,
  // P the precision (double, single, int32, int16, uint16, uint8), T 0 full, 1 text, 2 sparse
  // The byte order as libmatio finds it: the first type code read as is, else byte-swapped, whichever
  // is a number a version-4 type code can be (whatever its M digit says)
  if (head.size() < 4) return;
  const bool big = u32(h, false) > 4052 && u32(h, true) <= 4052;
  static const std::uint64_t element_bytes[6] = {8, 4, 4, 2, 2, 1};
  std::uint64_t at = 0;
  long index = 0;
  unsigned char header[20];
  const auto known_type = [&](std::uint32_t mopt) {
    return mopt <= 4052 && mopt / 100 % 10 == 0 && mopt / 10 % 10 <= 5 && mopt % 10 <= 2;
  };
  // the first header's type code decides whether this is a v4 file; then a header that is none is
  // damage (libmatio would allocate and read what its name length says: 2 GB for a fuzzed one)
  const auto damaged = [&](const std::string& why) {
    return InputError(
        located_message(path, {},
                        fmt::format("the {} variable (from byte {}) is damaged: {}; copy or save the file again",
                                    ordinal(index), at, why)));
  };
  while (at < size) {
    ++index;
    if (at + 4 <= size && read_at(in, at, header, 4) && !known_type(u32(header, big))) {
      if (index == 1) return;  // not v4
      throw damaged(fmt::format("its type code {} is none of version 4", u32(header, big)));
    }
    if (!read_at(in, at, header, 20)) throw truncated(index, at, 20.0);
    const std::uint32_t mopt = u32(header, big), rows = u32(header + 4, big), cols = u32(header + 8, big),
                        imag = u32(header + 12, big), name = u32(header + 16, big);
    const unsigned prec = mopt / 10 % 10;
    if (imag > 1 || name == 0 || name > 4096) {
      // (also the first: libmatio reads a file that begins with a version-4 type code as one)
      throw damaged(imag > 1 ? fmt::format("its complex flag is {} (0 or 1)", imag)
                             : fmt::format("its name claims {} bytes (1 to 4096)", name));
    }
    // in double: rows * cols may overflow 64 bits in a damaged header
    const double bytes = 20.0 + name + static_cast<double>(rows) * cols * element_bytes[prec] * (1 + imag);
    if (static_cast<double>(at) + bytes > static_cast<double>(size)) throw truncated(index, at, bytes);
    at += static_cast<std::uint64_t>(bytes);
  }
}

/// The beginning of a file's first line, for a message ("t,q1,q2", "t,q1,q2,q3,q4,tau_q1,...").
std::string first_line(std::string_view head) {
  std::string_view line = head.substr(0, head.find('\n'));
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const std::string cut = excerpt(line, 40);
  return cut == line ? cut : cut.substr(0, cut.rfind("... (")) + "...";
}

Recording read_recording_mat(const Model& m, const std::string& path, std::uint64_t size, const RecordingOptions& o) {
  std::string head(std::min<std::uint64_t>(size, 4096), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<size_t>(in.gcount()));
    // every .mat file has NUL bytes in its first 128 (the v5 header's version, the v4 header's numbers)
    if (head.find('\0') == std::string::npos)
      throw InputError(located_message(
          path, {},
          fmt::format("this is text, not a MATLAB .mat file (it begins '{}'): a CSV recording is read by the "
                      "name FILE.csv or FILE.txt",
                      first_line(head))));
    check_mat_layout(in, path, size, head);
  }
  const MatFile mat(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat)
    throw InputError(located_message(path, {},
                                     "not a MATLAB .mat file that libmatio can read (versions 4, 5 and 7.3 are "
                                     "read; save it with save(..., '-v7') or '-v7.3')"));
  Columns cols;
  cols.places.file = path;
  std::vector<double> elements;  // per variable, from its dimensions
  while (const MatVar v{Mat_VarReadNextInfo(mat.get())})
    if (v->name != nullptr) {
      cols.names.emplace_back(v->name);
      double count = 1;
      for (int i = 0; i < v->rank; ++i) count *= static_cast<double>(v->dims[i]);
      elements.push_back(count);
    }
  cols.roles = classify(m, cols.names, path, {}, "variable", o.torques, cols.warnings);
  // what the used variables would take in memory, before any is read (a compressed file expands)
  double used = 0;
  for (size_t j = 0; j < cols.names.size(); ++j)
    if (is_used(cols.roles[j].role)) used += 8 * elements[j];
  if (used > static_cast<double>(kMaxRecordingBytes))
    throw InputError(located_message(
        path, {},
        fmt::format("the variables a recording uses hold {:.4g} values ({} as doubles), more than the {} a recording "
                    "may have (docs/recording.md): split it into shorter recordings",
                    used / 8, size_text(used), size_text(static_cast<double>(kMaxRecordingBytes)))));
  cols.values.assign(cols.names.size(), {});
  const size_t t_index = static_cast<size_t>(std::find(cols.names.begin(), cols.names.end(), "t") - cols.names.begin());
  cols.values[t_index] = read_mat_vector(mat.get(), path, "t", -1);
  const long n = static_cast<long>(cols.values[t_index].size());
  for (size_t j = 0; j < cols.names.size(); ++j)
    if (j != t_index && is_used(cols.roles[j].role))
      cols.values[j] = read_mat_vector(mat.get(), path, cols.names[j], n);
  return assemble(m, std::move(cols), o, "variable");
}

const char* file_kind(const std::filesystem::file_status& st) {
  namespace fs = std::filesystem;
  switch (st.type()) {
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::fifo: return "a FIFO (named pipe)";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

}  // namespace

Recording read_recording(const Model& m, const std::string& path, const RecordingOptions& o) {
  check_options(o);
  namespace fs = std::filesystem;
  // what the path names, before anything is opened: a device or a FIFO would be read without end
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st))
    throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  if (fs::is_directory(st))
    throw InputError(
        located_message(path, {}, "cannot read: this is a directory, not a recording (a CSV or .mat file)"));
  if (!fs::is_regular_file(st))
    throw InputError(located_message(
        path, {},
        fmt::format("this is {}, not a regular file: a recording is read from a file (a device or a pipe may "
                    "deliver data without end); save the data to a file first",
                    file_kind(st))));
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext != ".csv" && ext != ".txt" && ext != ".mat")
    throw InputError(located_message(
        path, {},
        fmt::format("cannot tell the format from the extension '{}': a recording is .csv or .txt (CSV) or .mat "
                    "(MATLAB)",
                    excerpt(ext))));
  const std::uint64_t size = fs::file_size(path, ec);
  if (ec) throw InputError(located_message(path, {}, "cannot read the file: " + ec.message()));
  const auto too_large = [&](std::uint64_t bytes) {
    return InputError(located_message(
        path, {},
        fmt::format("the file has {} bytes ({}), more than the {} a recording may have (docs/recording.md): split "
                    "it into shorter recordings",
                    bytes, size_text(static_cast<double>(bytes)), size_text(static_cast<double>(kMaxRecordingBytes)))));
  };
  if (size > kMaxRecordingBytes) throw too_large(size);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(located_message(path, {}, "cannot open the file: no such file or not readable"));
  if (ext == ".mat") {
    if (size == 0) throw InputError(located_message(path, {}, "the file is empty: expected a MATLAB .mat file"));
    in.close();
    return read_recording_mat(m, path, size, o);
  }
  // in blocks, each checked for NUL bytes (binary content is refused at its first block), at most
  // one block past the limit (the file may grow while it is read)
  std::string text;
  text.reserve(static_cast<size_t>(size));
  std::vector<char> block(1 << 16);
  while (in && text.size() <= kMaxRecordingBytes) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    const auto got = static_cast<size_t>(in.gcount());
    text.append(block.data(), got);
    if (std::memchr(block.data(), '\0', got)) check_text(text, path);
  }
  if (in.bad()) throw InputError(located_message(path, {}, "cannot read the file (read error)"));
  if (text.size() > kMaxRecordingBytes) throw too_large(text.size());
  return parse_recording_csv(m, text, path, o);
}

// ---------------------------------------------------------------------------------------------
// Writing

void write_recording_csv(const Model& m, const Recording& r, std::ostream& out, const RecordingColumns& columns) {
  const char* fn = "write_recording_csv";
  const bool with_rates = columns.rates, motor_side = columns.motor_side;
  const size_t na = static_cast<size_t>(m.n_active);
  const Eigen::Index n = r.t.size();
  for (const auto& [name, mat] : {std::pair<const char*, const Eigen::MatrixXd*>{"r.q", &r.q},
                                  {"r.qd", &r.qd},
                                  {"r.qdd", &r.qdd},
                                  {"r.tau", &r.tau}}) {
    const bool rates = mat == &r.qd || mat == &r.qdd;
    if (rates && !with_rates) continue;
    check_size(fn, fmt::format("{} (columns)", name).c_str(), static_cast<size_t>(mat->cols()), na,
               "active coordinates");
    if (mat->rows() != n)
      throw std::invalid_argument(fmt::format("{}: {} has {} rows, r.t has {} samples", fn, name, mat->rows(), n));
  }
  if (with_rates) {
    check_size(fn, "r.has_qd", r.has_qd.size(), na, "active coordinates");
    check_size(fn, "r.has_qdd", r.has_qdd.size(), na, "active coordinates");
  }
  // which rates: joint side per coordinate; motor side all or none (each motor rate is a
  // combination of the joint rates it turns with)
  std::vector<bool> write_qd(na, false), write_qdd(na, false);
  if (with_rates) {
    write_qd = r.has_qd;
    write_qdd = r.has_qdd;
  }
  Eigen::MatrixXd theta, theta_d, theta_dd, tau_m, G;
  if (motor_side) {
    if (!has_motor_side(m))
      throw std::invalid_argument(
          fmt::format("{}: the motor side needs a drive on every active coordinate; '{}' has {} "
                      "drives for {} active coordinates",
                      fn, m.name, m.drives.size(), na));
    const auto all = [](const std::vector<bool>& v) {
      return std::all_of(v.begin(), v.end(), [](bool b) { return b; });
    };
    const auto none = [](const std::vector<bool>& v) {
      return std::none_of(v.begin(), v.end(), [](bool b) { return b; });
    };
    if (with_rates && ((!all(r.has_qd) && !none(r.has_qd)) || (!all(r.has_qdd) && !none(r.has_qdd))))
      throw std::invalid_argument(
          fmt::format("{}: the motor rates need the rates of every active coordinate (theta_dot "
                      "= G qd1); r has them for some only",
                      fn));
    // theta = G (q1 - zero), theta_dot = G qd1, theta_ddot = G qdd1, tau_m = G^-T tau1 (rows: samples)
    G = motor_matrix(m);
    theta = (r.q.rowwise() - drive_zeros(m).transpose()) * G.transpose();
    if (with_rates && all(r.has_qd)) theta_d = r.qd * G.transpose();
    if (with_rates && all(r.has_qdd)) theta_dd = r.qdd * G.transpose();
    tau_m = G.transpose().partialPivLu().solve(r.tau.transpose()).transpose();
  }
  // the columns: t, q, (qd, qdd where present), tau
  std::vector<std::string> names{"t"};
  std::vector<const double*> data{r.t.data()};  // the columns' first values (column-major)
  const auto add = [&](const std::string& name, const Eigen::MatrixXd& mat, size_t i) {
    names.push_back(name);
    data.push_back(mat.col(static_cast<Eigen::Index>(i)).data());
  };
  const std::string p = motor_side ? "motor_" : "";
  for (size_t i = 0; i < na; ++i) add(p + m.coord_name[i], motor_side ? theta : r.q, i);
  for (size_t i = 0; i < na; ++i)
    if (write_qd[i] && (!motor_side || theta_d.size() > 0))
      add(p + "qd_" + m.coord_name[i], motor_side ? theta_d : r.qd, i);
  for (size_t i = 0; i < na; ++i)
    if (write_qdd[i] && (!motor_side || theta_dd.size() > 0))
      add(p + "qdd_" + m.coord_name[i], motor_side ? theta_dd : r.qdd, i);
  for (size_t i = 0; i < na; ++i) add(p + "tau_" + m.coord_name[i], motor_side ? tau_m : r.tau, i);
  for (size_t c = 0; c < names.size(); ++c)
    for (Eigen::Index k = 0; k < n; ++k)
      if (!std::isfinite(data[c][k]))
        throw std::invalid_argument(fmt::format(
            "{}: column '{}' sample {} is {}: not written (it could not be read back)", fn, names[c], k, data[c][k]));
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "# loopdyn recording: {}\n", m.name);
  if (motor_side)
    fmt::format_to(
        std::back_inserter(buf),
        "# motor side: t in s; motor_<var> motor angle theta = G (q - zero) in rad, motor_qd_ and motor_qdd_ "
        "per s and s^2, motor_tau_<var> motor torque tau_m = G^-T tau in N m; G = {}, zero = {}\n",
        matrix_text(G), matrix_text(drive_zeros(m).transpose()));
  else
    fmt::format_to(std::back_inserter(buf),
                   "# t in s; <var> in rad or m, qd_ and qdd_ per s and s^2, tau_<var> in N m or N (revolute or "
                   "prismatic)\n");
  for (size_t c = 0; c < names.size(); ++c) fmt::format_to(std::back_inserter(buf), "{}{}", c ? "," : "", names[c]);
  buf.push_back('\n');
  for (Eigen::Index k = 0; k < n; ++k) {
    for (size_t c = 0; c < names.size(); ++c)
      fmt::format_to(std::back_inserter(buf), "{}{:.17g}", c ? "," : "", data[c][k]);
    buf.push_back('\n');
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

void write_recording_csv(const Model& m, const Recording& r, std::ostream& out, bool with_rates) {
  write_recording_csv(m, r, out, RecordingColumns{with_rates, false});
}

}  // namespace loopdyn
