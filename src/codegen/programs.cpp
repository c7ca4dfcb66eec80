#include "programs.hpp"

#include "loopdyn/dynamics/drive_train.hpp"

#include <cmath>

#include <fmt/format.h>

#include "loopdyn/dynamics/rnea.hpp"
#include "loopdyn/kinematics/spring_geometry.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

namespace loopdyn::codegen::detail {

namespace {

std::vector<double> active_reference(const Model& m) {
  return std::vector<double>(m.q_ref.begin(), m.q_ref.begin() + m.n_active);
}

std::vector<double> ramp(int n, double a) {
  std::vector<double> v(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) v[static_cast<size_t>(i)] = a * (i + 1);
  return v;
}

Vec syms(const std::vector<int>& ids) {
  Vec v;
  for (int id : ids) v.push_back(Sym::node(id));
  return v;
}

std::vector<int> ids(const Vec& v) {
  std::vector<int> r;
  for (const Sym& s : v) r.push_back(s.id);
  return r;
}

SplitX split_x(const Context& cx, const Vec& xb) {
  const Model& m = cx.m;
  SplitX s;
  const size_t nb = 10 * m.bodies.size();
  s.bodies.assign(nb, Sym(0));
  s.ia.assign(m.drives.size(), Sym(0));
  s.fv = s.ia;
  s.fc = s.ia;
  const size_t ns = nb + 3 * m.drives.size();  // the first spring parameter
  s.springs.assign(static_cast<size_t>(standard_parameter_count(m)) - ns, Sym(0));
  for (size_t j = 0; j < cx.base.parameters.size(); ++j) {
    const auto pos = static_cast<size_t>(cx.base.parameters[j].position);
    if (pos < nb) {
      s.bodies[pos] = xb[j];
      continue;
    }
    if (pos >= ns) {
      s.springs[pos - ns] = xb[j];
      continue;
    }
    const size_t d = (pos - nb) / 3, kind = (pos - nb) % 3;
    (kind == 0 ? s.ia : kind == 1 ? s.fv : s.fc)[d] = xb[j];
  }
  return s;
}

/// All standard parameters x (10 per body, then IA FV FC per drive) in the same split.
SplitX split_standard(const Model& m, const Vec& x) {
  SplitX s;
  const size_t nb = 10 * m.bodies.size();
  s.bodies.assign(x.begin(), x.begin() + static_cast<long>(nb));
  s.ia.assign(m.drives.size(), Sym(0));
  s.fv = s.ia;
  s.fc = s.ia;
  for (size_t d = 0; d < m.drives.size(); ++d) {
    if (m.drives[d].has_rotor_inertia) s.ia[d] = x[nb + 3 * d];
    s.fv[d] = x[nb + 3 * d + 1];
    s.fc[d] = x[nb + 3 * d + 2];
  }
  s.springs.assign(x.begin() + static_cast<long>(nb + 3 * m.drives.size()), x.end());
  return s;
}

/// W^T v (v over all coordinates).
Vec project(const Kinematics& k, const Vec& v, int n1, size_t w_first) {
  Vec r(static_cast<size_t>(n1), Sym(0));
  for (int a = 0; a < n1; ++a) {
    const Channel& w = k.channels[w_first + static_cast<size_t>(a)];
    Sym s = 0;
    for (size_t i = 0; i < v.size(); ++i) s = s + w.d1[i] * v[i];
    r[static_cast<size_t>(a)] = s;
  }
  return r;
}

/// Channels: [trajectory (qd1, qdd1)], then the n1 columns of W.
std::vector<Channel> channels(const Model& m, const std::vector<Channel>& first) {
  std::vector<Channel> ch = first;
  for (int k = 0; k < m.n_active; ++k) {
    Channel e{Vec(static_cast<size_t>(m.n_active), Sym(0)), Vec(static_cast<size_t>(m.n_active), Sym(0))};
    e.d1[static_cast<size_t>(k)] = Sym(1);
    ch.push_back(e);
  }
  return ch;
}

ArraySpec arr(const std::string& name, int rows, int cols, const std::string& doc) {
  return ArraySpec{name, rows, cols, doc};
}

}  // namespace

Program ProgramBuilder::start(std::shared_ptr<Graph>& g, const std::string& fn, const std::string& doc) const {
  g = std::make_shared<Graph>();
  Program p;
  p.function = fn;
  p.doc = doc;
  return p;
}

ProgramBuilder::Trajectory ProgramBuilder::trajectory_inputs(Graph& g, Program& p) const {
  const int n1 = cx.m.n_active;
  Trajectory t{syms(g.add_input_array("q", active_reference(cx.m))), syms(g.add_input_array("qd", ramp(n1, 0.3))),
               syms(g.add_input_array("qdd", ramp(n1, 0.7)))};
  p.inputs.push_back(arr("q", n1, 1, q_doc()));
  p.inputs.push_back(arr("qd", n1, 1, "active velocities (rad/s or m/s)"));
  p.inputs.push_back(arr("qdd", n1, 1, "active accelerations (rad/s^2 or m/s^2)"));
  return t;
}

std::vector<Vec> ProgramBuilder::spring_columns(const Kinematics& k, size_t w_first) const {
  const Model& m = cx.m;
  const auto n1 = static_cast<size_t>(m.n_active);
  std::vector<Vec> cols;
  if (m.springs.empty() || n1 == 0) return cols;
  // l along each column of W: forward kinematics on jets (d1 = that column)
  std::vector<std::vector<J>> len(m.springs.size());
  for (size_t a = 0; a < n1; ++a) {
    const std::vector<Pose<J>> T0 = forward_kinematics(m, tr.jet_state(k.st, k.channels[w_first + a]));
    for (size_t s = 0; s < m.springs.size(); ++s) {
      const Vec3<J> d = spring_point(m.springs[s].to, T0) - spring_point(m.springs[s].from, T0);
      len[s].push_back(sqrt(dot(d, d)));
    }
  }
  for (size_t s = 0; s < m.springs.size(); ++s) {
    const Spring& sp = m.springs[s];
    const Sym l = len[s][0].v;
    // dV/dl per unit parameter (model/spring_law.hpp): linear {l, -1}, gas {-f(l)}
    std::vector<Sym> coef;
    if (sp.law == Spring::Law::Linear) {
      coef = {l, Sym(-1)};
    } else {
      const Sym u = Sym(sp.volume) - Sym(sp.area) * (Sym(sp.reference_length) - l);  // the gas volume
      current_graph().add_guard(Guard::GasVolume, u.id, sp.volume);
      const Sym ratio = Sym(sp.volume) / u;
      // (volume / u)^n: small integer exponents by multiplication
      const double n = sp.exponent;
      const bool integer = n == std::round(n) && n >= 0 && n <= 4;
      Sym f = integer ? Sym(1) : pow(ratio, n);
      for (int i = 0; integer && i < static_cast<int>(n); ++i) f = f * ratio;
      coef = {-f};
    }
    for (const Sym& c : coef) {
      Vec col(n1, Sym(0));
      for (size_t a = 0; a < n1; ++a) col[a] = c * len[s][a].d1;
      cols.push_back(col);
    }
  }
  return cols;
}

Vec ProgramBuilder::spring_forces(const Kinematics& k, size_t w_first, const SplitX& X) const {
  Vec f(static_cast<size_t>(cx.m.n_active), Sym(0));
  bool any = false;
  for (const Sym& x : X.springs) any = any || !x.is_zero();
  if (!any) return f;
  const std::vector<Vec> cols = spring_columns(k, w_first);
  for (size_t j = 0; j < cols.size() && j < X.springs.size(); ++j)
    for (size_t a = 0; a < f.size(); ++a) f[a] = f[a] + X.springs[j] * cols[j][a];
  return f;
}

void ProgramBuilder::add_payload(Graph& g, Program& p, SplitX& X) const {
  if (cx.payload_body < 0) return;
  const Vec pl = syms(g.add_input_array("payload", cx.payload_values));
  p.inputs.push_back(
      arr("payload", 10, 1,
          fmt::format("payload about the origin of frame {}, in its axes: XX XY XZ YY YZ ZZ (kg m^2) MX MY "
                      "MZ (kg m) M (kg)",
                      cx.payload_frame)));
  for (size_t k = 0; k < 10; ++k) {
    Sym& x = X.bodies[10 * static_cast<size_t>(cx.payload_body) + k];
    x = x + pl[k];
  }
}

Program ProgramBuilder::payload_box() const {
  std::shared_ptr<Graph> g;
  Program p = start(g, "payload_box",
                    fmt::format("The payload input (10 standard parameters about the origin of frame {}, in its "
                                "axes) of a uniform box: mass, centre of mass and side lengths along the frame's axes.",
                                cx.payload_frame));
  GraphScope scope(*g);
  const Vec mass = syms(g->add_input_array("mass", {300.0}));
  const Vec c = syms(g->add_input_array("com", {0.05, -0.02, -0.35}));
  const Vec box = syms(g->add_input_array("box", {1.2, 0.8, 0.5}));
  p.inputs.push_back(arr("mass", 1, 1, "mass of the load (kg)"));
  p.inputs.push_back(arr("com", 3, 1, "its centre of mass in the payload frame (m)"));
  p.inputs.push_back(arr("box", 3, 1, "side lengths of the box along the payload frame's x, y, z axes (m)"));
  const Sym& M = mass[0];
  const Sym twelfth(1.0 / 12.0);
  const Sym a2 = box[0] * box[0], b2 = box[1] * box[1], c2 = box[2] * box[2];
  const Sym x2 = c[0] * c[0], y2 = c[1] * c[1], z2 = c[2] * c[2];
  // Steiner: X = M (J_C / M + |c|^2 E - c c^T), products of inertia -integral(x y dm)
  const Vec out = {M * ((b2 + c2) * twelfth + y2 + z2),
                   -(M * (c[0] * c[1])),
                   -(M * (c[0] * c[2])),
                   M * ((a2 + c2) * twelfth + x2 + z2),
                   -(M * (c[1] * c[2])),
                   M * ((a2 + b2) * twelfth + x2 + y2),
                   M * c[0],
                   M * c[1],
                   M * c[2],
                   M};
  p.outputs = {arr("payload", 10, 1, "the payload input of the feedforward: XX XY XZ YY YZ ZZ MX MY MZ M")};
  p.output_nodes = {ids(out)};
  p.graph = g;
  return p;
}

Program ProgramBuilder::finish_feedforward(Program p, const std::shared_ptr<Graph>& g, const Trajectory& t,
                                           const SplitX& X) const {
  const Model& m = cx.m;
  const int n1 = m.n_active;
  const Kinematics k = tr.kinematics(t.q, channels(m, {Channel{t.qd, t.qdd}}));
  const Vec tau_o = tree_rnea(m, X.bodies, k.st, k.channels[0].d1, k.channels[0].d2, m.gravity);
  Vec tau = project(k, tau_o, n1, 1);
  for (size_t d = 0; d < m.drives.size(); ++d) {  // tau += speed (IA sdd + FV s + FC sign(s))
    const Drive& dr = m.drives[d];
    const Sym s = drive_speed<Sym>(dr, t.qd);
    add_drive_force(dr, X.ia[d] * drive_speed<Sym>(dr, t.qdd) + X.fv[d] * s + X.fc[d] * sign(s), tau);
  }
  const Vec fs = spring_forces(k, 1, X);
  for (int a = 0; a < n1; ++a) tau[a] = tau[a] + fs[static_cast<size_t>(a)];
  if (cx.motor_inverse_transpose.size() > 0) {  // tau_m = G^-T tau1 (drive_train.hpp)
    const Eigen::MatrixXd& T = cx.motor_inverse_transpose;
    Vec tau_m(static_cast<size_t>(n1), Sym(0));
    for (int r = 0; r < n1; ++r) {
      bool first = true;
      for (int c = 0; c < n1; ++c) {
        if (T(r, c) == 0) continue;
        const Sym term = T(r, c) == 1 ? tau[static_cast<size_t>(c)] : Sym(T(r, c)) * tau[static_cast<size_t>(c)];
        tau_m[static_cast<size_t>(r)] = first ? term : tau_m[static_cast<size_t>(r)] + term;
        first = false;
      }
    }
    std::string motors;
    for (int r = 0; r < n1; ++r) motors += (r ? ", " : "") + m.coord_name[static_cast<size_t>(r)];
    p.doc += " Output as motor torques tau_m = G^-T tau (G: motor angle per joint angle of the drive trains).";
    p.outputs = {arr("tau_m", n1, 1,
                     fmt::format("motor torques (N m, motor side) of the drives of {} (tau_m = G^-T tau)", motors))};
    p.output_nodes = {ids(tau_m)};
    p.graph = g;
    return p;
  }
  p.outputs = {arr("tau", n1, 1, "joint forces of the active joints (N m or N)")};
  p.output_nodes = {ids(tau)};
  p.graph = g;
  return p;
}

Program ProgramBuilder::feedforward(bool standard) const {
  const Model& m = cx.m;
  std::shared_ptr<Graph> g;
  Program p = standard ? start(g, "feedforward_standard", "Feedforward torques tau = Y(q, qd, qdd) x.")
                       : start(g, "feedforward", "Feedforward torques tau = Y_b(q, qd, qdd) xb of the active joints.");
  GraphScope scope(*g);
  const Trajectory t = trajectory_inputs(*g, p);
  SplitX X;
  if (standard) {
    const auto np = static_cast<int>(cx.standard.names.size());
    const Vec x =
        syms(g->add_input_array("x", std::vector<double>(cx.standard.values.data(), cx.standard.values.data() + np)));
    p.inputs.push_back(arr("x", np, 1, "standard parameters"));
    X = split_standard(m, x);
  } else {
    const Vec xb = syms(g->add_input_array("xb", cx.xb_values));
    p.inputs.push_back(arr("xb", static_cast<int>(cx.base.parameters.size()), 1, xb_doc()));
    X = split_x(cx, xb);
    add_payload(*g, p, X);
  }
  return finish_feedforward(std::move(p), g, t, X);
}

Program ProgramBuilder::feedforward_linear(const Eigen::MatrixXd& A, const std::vector<double>& theta_values) const {
  const Model& m = cx.m;
  std::shared_ptr<Graph> g;
  Program p = start(g, "feedforward", "Feedforward torques tau = Y(q, qd, qdd) A theta.");
  GraphScope scope(*g);
  const Trajectory t = trajectory_inputs(*g, p);
  const Vec theta = syms(g->add_input_array("theta", theta_values));
  p.inputs.push_back(arr("theta", static_cast<int>(A.cols()), 1, "parameters of the parametrization"));
  Vec x(static_cast<size_t>(A.rows()), Sym(0));
  for (Eigen::Index i = 0; i < A.rows(); ++i)
    for (Eigen::Index k = 0; k < A.cols(); ++k)
      if (A(i, k) != 0)
        x[static_cast<size_t>(i)] = x[static_cast<size_t>(i)] + Sym(A(i, k)) * theta[static_cast<size_t>(k)];
  const SplitX X = split_standard(m, x);
  return finish_feedforward(std::move(p), g, t, X);
}

Program ProgramBuilder::regressor() const {
  const Model& m = cx.m;
  const int n1 = m.n_active, nb = static_cast<int>(cx.base.parameters.size());
  std::shared_ptr<Graph> g;
  Program p = start(g, "regressor", "Minimal regressor Y_b(q, qd, qdd): tau = Y_b xb (identification).");
  GraphScope scope(*g);
  const Trajectory t = trajectory_inputs(*g, p);
  const Vec &q = t.q, &qd = t.qd, &qdd = t.qdd;
  const Kinematics k = tr.kinematics(q, channels(m, {Channel{qd, qdd}}));
  const auto Yo = tree_regressor(m, k.st, k.channels[0].d1, k.channels[0].d2, m.gravity);
  const size_t nbody = 10 * m.bodies.size(), nspring = nbody + 3 * m.drives.size();
  const std::vector<Vec> springs = spring_columns(k, 1);
  Vec Y(static_cast<size_t>(n1 * nb), Sym(0));
  for (int j = 0; j < nb; ++j) {
    const auto pos = static_cast<size_t>(cx.base.parameters[static_cast<size_t>(j)].position);
    if (pos >= nspring) {
      for (int a = 0; a < n1; ++a) Y[static_cast<size_t>(a * nb + j)] = springs[pos - nspring][static_cast<size_t>(a)];
    } else if (pos < nbody) {
      Vec col(Yo.size());
      for (size_t i = 0; i < Yo.size(); ++i) col[i] = Yo[i][pos];
      const Vec pr = project(k, col, n1, 1);
      for (int a = 0; a < n1; ++a) Y[static_cast<size_t>(a * nb + j)] = pr[static_cast<size_t>(a)];
    } else {
      const size_t d = (pos - nbody) / 3, kind = (pos - nbody) % 3;
      const Drive& dr = m.drives[d];
      const Sym s = drive_speed<Sym>(dr, qd);
      const Sym v = kind == 0 ? (dr.has_rotor_inertia ? drive_speed<Sym>(dr, qdd) : Sym(0)) : kind == 1 ? s : sign(s);
      Vec col(static_cast<size_t>(n1), Sym(0));  // speed v: the column on the coordinates the drive turns
      add_drive_force(dr, v, col);
      for (int a = 0; a < n1; ++a)
        if (a == dr.coord || dr.speed[static_cast<size_t>(a)] != 0)
          Y[static_cast<size_t>(a * nb + j)] = col[static_cast<size_t>(a)];
    }
  }
  p.outputs = {arr("Y", n1, nb, "minimal regressor, columns in the order of xb")};
  p.output_nodes = {ids(Y)};
  p.graph = g;
  return p;
}

Program ProgramBuilder::term(Term t) const {
  const Model& m = cx.m;
  const int n1 = m.n_active, nb = static_cast<int>(cx.base.parameters.size());
  std::shared_ptr<Graph> g;
  const char* fn = t == Term::Mass ? "mass" : t == Term::Coriolis ? "coriolis" : "gravity";
  const char* doc = t == Term::Mass       ? "Mass matrix M(q) of the closed chain (tau = M qdd + c + g)."
                    : t == Term::Coriolis ? "Centrifugal, Coriolis and friction forces c(q, qd)."
                                          : "Gravity forces g(q).";
  Program p = start(g, fn, doc);
  GraphScope scope(*g);
  const Vec q = syms(g->add_input_array("q", active_reference(m)));
  Vec qd(static_cast<size_t>(n1), Sym(0));
  p.inputs.push_back(arr("q", n1, 1, q_doc()));
  if (t == Term::Coriolis) {
    qd = syms(g->add_input_array("qd", ramp(n1, 0.3)));
    p.inputs.push_back(arr("qd", n1, 1, "active velocities (rad/s or m/s)"));
  }
  const Vec xb = syms(g->add_input_array("xb", cx.xb_values));
  p.inputs.push_back(arr("xb", nb, 1, xb_doc()));
  const Vec zero(static_cast<size_t>(n1), Sym(0));
  const Kinematics k = tr.kinematics(q, channels(m, {Channel{qd, zero}}));
  SplitX X = split_x(cx, xb);
  add_payload(*g, p, X);
  const Vec nz(static_cast<size_t>(m.n()), Sym(0));
  const Vec3<double> no_g{0, 0, 0};
  if (t == Term::Mass) {
    Vec M(static_cast<size_t>(n1 * n1), Sym(0));
    for (int c = 0; c < n1; ++c) {
      const Vec tau_o = tree_rnea(m, X.bodies, k.st, nz, k.channels[1 + static_cast<size_t>(c)].d1, no_g);
      const Vec col = project(k, tau_o, n1, 1);
      for (int r = 0; r < n1; ++r) M[static_cast<size_t>(r * n1 + c)] = col[static_cast<size_t>(r)];
    }
    for (size_t d = 0; d < m.drives.size(); ++d) {  // the rotor: IA speed speed^T
      const Drive& dr = m.drives[d];
      for (int r = 0; r < n1; ++r)
        for (int c = 0; c < n1; ++c) {
          const double w = dr.speed[static_cast<size_t>(r)] * dr.speed[static_cast<size_t>(c)];
          if (w != 0)
            M[static_cast<size_t>(r * n1 + c)] = M[static_cast<size_t>(r * n1 + c)] + (w == 1 ? X.ia[d] : w * X.ia[d]);
        }
    }
    p.outputs = {arr("M", n1, n1, "mass matrix (symmetric)")};
    p.output_nodes = {ids(M)};
  } else if (t == Term::Coriolis) {
    const Vec tau_o = tree_rnea(m, X.bodies, k.st, k.channels[0].d1, k.channels[0].d2, no_g);
    Vec c = project(k, tau_o, n1, 1);
    for (size_t d = 0; d < m.drives.size(); ++d) {
      const Drive& dr = m.drives[d];
      const Sym s = drive_speed<Sym>(dr, qd);
      add_drive_force(dr, X.fv[d] * s + X.fc[d] * sign(s), c);
    }
    p.outputs = {arr("c", n1, 1, "velocity-dependent forces including drive friction")};
    p.output_nodes = {ids(c)};
  } else {
    const Vec tau_o = tree_rnea(m, X.bodies, k.st, nz, nz, m.gravity);
    Vec g = project(k, tau_o, n1, 1);
    const Vec fs = spring_forces(k, 1, X);
    for (int a = 0; a < n1; ++a) g[static_cast<size_t>(a)] = g[static_cast<size_t>(a)] + fs[static_cast<size_t>(a)];
    p.outputs = {arr("g", n1, 1, m.springs.empty() ? "gravity forces" : "gravity and spring forces")};
    p.output_nodes = {ids(g)};
  }
  p.graph = g;
  return p;
}

Program ProgramBuilder::passive() const {
  const Model& m = cx.m;
  const int n1 = m.n_active, n2 = m.n_passive;
  std::shared_ptr<Graph> g;
  Program p = start(g, "passive",
                    "Passive joint coordinates, velocities and accelerations from the active ones (loop closure). "
                    "Parallelogram angles are affine in the others; the other passive angles lie within pi of "
                    "their reference values.");
  GraphScope scope(*g);
  const Trajectory t = trajectory_inputs(*g, p);
  const Vec &q = t.q, &qd = t.qd, &qdd = t.qdd;
  const Kinematics k = tr.kinematics(q, {Channel{qd, qdd}});
  Vec x, v, a;
  for (int i = n1; i < m.n(); ++i) {
    x.push_back(k.angle[static_cast<size_t>(i)]);
    v.push_back(k.channels[0].d1[static_cast<size_t>(i)]);
    a.push_back(k.channels[0].d2[static_cast<size_t>(i)]);
  }
  p.outputs = {arr("q2", n2, 1, "passive coordinates " + cx.passive_list + " (rad or m)"),
               arr("qd2", n2, 1, "passive velocities"), arr("qdd2", n2, 1, "passive accelerations")};
  p.output_nodes = {ids(x), ids(v), ids(a)};
  p.graph = g;
  return p;
}

Program ProgramBuilder::base_parameters() const {
  const Model& m = cx.m;
  const auto np = static_cast<int>(cx.standard.names.size());
  const int nb = static_cast<int>(cx.base.parameters.size());
  std::shared_ptr<Graph> g;
  Program p = start(g, "base_parameters",
                    "Base parameters xb from the standard parameters x (the regrouping of loopdyn base-params).");
  GraphScope scope(*g);
  std::vector<double> xv(cx.standard.values.data(), cx.standard.values.data() + np);
  const Vec x = syms(g->add_input_array("x", xv));
  std::string names;
  for (int i = 0; i < np; ++i) names += (i ? ", " : "") + cx.standard.names[static_cast<size_t>(i)];
  p.inputs = {
      arr("x", np, 1, "standard parameters (XX XY XZ YY YZ ZZ MX MY MZ M per body, IA FV FC per drive): " + names)};
  const Eigen::MatrixXd B = base_coefficients(m, cx.base);
  Vec xb;
  for (Eigen::Index i = 0; i < B.rows(); ++i) {
    Sym s = 0;
    for (Eigen::Index j = 0; j < B.cols(); ++j)
      if (B(i, j) != 0) s = s + Sym(B(i, j)) * x[static_cast<size_t>(j)];
    xb.push_back(s);
  }
  p.outputs = {arr("xb", nb, 1, xb_doc())};
  p.output_nodes = {ids(xb)};
  p.graph = g;
  return p;
}

}  // namespace loopdyn::codegen::detail
