#include "loopdyn/codegen/generate.hpp"

#include <cmath>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>

#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/dynamics/rnea.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"
#include "loopdyn/math/jet.hpp"

namespace loopdyn::codegen {

const char* loop_method_name(LoopMethod m) {
  switch (m) {
    case LoopMethod::Identities: return "identities";
    case LoopMethod::Circles: return "circles";
    default: return "implicit";
  }
}

const Program& GeneratedCode::program(const std::string& function) const {
  for (const Program& p : programs)
    if (p.function == function) return p;
  throw std::out_of_range("no generated function '" + function + "'");
}

namespace {

using J = Jet2<Sym>;
using Vec = std::vector<Sym>;

/// A direction of differentiation through the loops: d1, d2 per coordinate (time derivatives
/// along a trajectory, or d1 = column k of W with d2 = 0).
struct Channel {
  Vec d1, d2;
};

/// The closed-chain kinematics, traced.
struct Kinematics {
  CoordState<Sym> st;  ///< positions ((c, s) of revolute coordinates)
  Vec angle;           ///< coordinate values (passive angles: see passive_angle)
  std::vector<Channel> channels;
};

class Tracer {
 public:
  Tracer(const Model& m, std::vector<LoopMethod> methods) : m_(m), methods_(std::move(methods)) {}

  /// Solves the loops for the positions and for each channel (d1, d2 of the active
  /// coordinates given; the passive ones are filled in).
  Kinematics kinematics(const Vec& q1, std::vector<Channel> channels) const {
    const int n1 = m_.n_active, n = m_.n();
    Kinematics k;
    k.st.resize(static_cast<size_t>(n));
    k.angle.resize(static_cast<size_t>(n));
    for (int i = 0; i < n1; ++i) {
      k.st[i].x = q1[i];
      k.angle[i] = q1[i];
      if (m_.is_revolute(i)) {
        k.st[i].c = cos(q1[i]);
        k.st[i].s = sin(q1[i]);
      }
    }
    for (Channel& c : channels) {
      c.d1.resize(static_cast<size_t>(n));
      c.d2.resize(static_cast<size_t>(n));
    }
    for (int li : m_.explicit_order) {
      const Loop& loop = m_.loops[static_cast<size_t>(li)];
      const LoopMethod method = methods_[static_cast<size_t>(li)];
      // a parallelogram's circle plan unless its identities are asked for
      const ExplicitPlan& plan = explicit_plan(loop, ExplicitOptions{method == LoopMethod::Identities});
      if (plan.kind == ExplicitPlan::Kind::Parallelogram) {
        detail::solve_parallelogram(plan, k.st, ExplicitMode::TE);
        for (size_t u = 0; u < plan.unknown_coords.size(); ++u) {
          const int cu = plan.unknown_coords[u];
          Sym x = Sym(plan.c[u]);
          for (size_t j = 0; j < plan.known_coords.size(); ++j)
            x = x + Sym(static_cast<double>(plan.S[u][j])) * k.angle[plan.known_coords[j]];
          k.angle[cu] = x;
        }
      } else {
        detail::solve_triangle(m_, loop, plan, k.st);
        for (int cu : loop.solves) k.angle[cu] = passive_angle(cu, k.st[cu]);
      }
      for (Channel& c : channels) {
        if (method == LoopMethod::Implicit) implicit_rates(loop, k.st, c);
        else if (plan.kind == ExplicitPlan::Kind::Parallelogram) identity_rates(plan, c);
        else circle_rates(loop, plan, k.st, c);
      }
    }
    k.channels = std::move(channels);
    return k;
  }

 private:
  /// The angle of a passive revolute joint solved by intersection, within pi of its reference
  /// value: q_ref + atan2(sin(q - q_ref), cos(q - q_ref)).
  Sym passive_angle(int coord, const JointValue<Sym>& v) const {
    if (!m_.is_revolute(coord)) return v.x;
    const double r = m_.q_ref[static_cast<size_t>(coord)];
    const Sym cr(std::cos(r)), sr(std::sin(r));
    return Sym(r) + atan2(v.s * cr - v.c * sr, v.c * cr + v.s * sr);
  }

  void identity_rates(const ExplicitPlan& P, Channel& c) const {
    for (size_t u = 0; u < P.unknown_coords.size(); ++u) {
      Sym d1 = 0, d2 = 0;
      for (size_t j = 0; j < P.known_coords.size(); ++j) {
        const Sym s(static_cast<double>(P.S[u][j]));
        d1 = d1 + s * c.d1[P.known_coords[j]];
        d2 = d2 + s * c.d2[P.known_coords[j]];
      }
      c.d1[P.unknown_coords[u]] = d1;
      c.d2[P.unknown_coords[u]] = d2;
    }
  }

  /// Jets of the known coordinates (d1, d2 of the channel) for the explicit solution.
  CoordState<J> jet_state(const CoordState<Sym>& st, const Channel& c) const {
    CoordState<J> js(st.size());
    for (size_t i = 0; i < st.size(); ++i) {
      const Sym& d1 = c.d1[i];
      const Sym& d2 = c.d2[i];
      if (m_.is_revolute(static_cast<int>(i))) {
        const Sym& co = st[i].c;
        const Sym& si = st[i].s;
        const Sym d1s = d1 * d1;
        js[i].c = J(co, -(si * d1), -(co * d1s) - si * d2);
        js[i].s = J(si, co * d1, co * d2 - si * d1s);
      } else {
        js[i].x = J(st[i].x, d1, d2);
      }
    }
    return js;
  }

  void circle_rates(const Loop& loop, const ExplicitPlan& plan, const CoordState<Sym>& st, Channel& c) const {
    CoordState<J> js = jet_state(st, c);
    detail::solve_triangle(m_, loop, plan, js);
    for (int cu : loop.solves) {
      const JointValue<J>& v = js[cu];
      if (m_.is_revolute(cu)) {
        // theta' = c s' - s c', theta'' = c s'' - s c'' on the unit circle
        c.d1[cu] = v.c.v * v.s.d1 - v.s.v * v.c.d1;
        c.d2[cu] = v.c.v * v.s.d2 - v.s.v * v.c.d2;
      } else {
        c.d1[cu] = v.x.d1;
        c.d2[cu] = v.x.d2;
      }
    }
  }

  /// h of one loop on jets of all coordinates.
  std::vector<J> residual(const Loop& loop, const CoordState<Sym>& st, const Channel& c) const {
    const CoordState<J> js = jet_state(st, c);
    const auto T0 = forward_kinematics(m_, js);
    std::vector<J> h(static_cast<size_t>(loop.n_eq));
    loop_residual(loop, T0, h.data());
    return h;
  }

  void implicit_rates(const Loop& loop, const CoordState<Sym>& st, Channel& c) const {
    const int n = m_.n();
    const std::vector<int>& u = loop.solves;
    if (!loop.planar || u.size() != 3)
      throw InputError(fmt::format("error: loop {}: the implicit formulation is generated for planar loops with three "
                                   "passive joints only; use identities or circles",
                                   loop.index + 1));
    // J_u (3 x 3) column by column: d1 = e_u
    Sym A[3][3];
    for (int k = 0; k < 3; ++k) {
      Channel e{Vec(static_cast<size_t>(n), Sym(0)), Vec(static_cast<size_t>(n), Sym(0))};
      e.d1[u[static_cast<size_t>(k)]] = Sym(1);
      const auto h = residual(loop, st, e);
      for (int r = 0; r < 3; ++r) A[r][k] = h[static_cast<size_t>(r)].d1;
    }
    // inverse by the adjugate
    Sym adj[3][3];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) {
        const int r1 = (k + 1) % 3, r2 = (k + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        adj[r][k] = A[r1][c1] * A[r2][c2] - A[r1][c2] * A[r2][c1];
      }
    const Sym det = A[0][0] * adj[0][0] + A[0][1] * adj[1][0] + A[0][2] * adj[2][0];
    if (std::abs(det.value()) < 1e-9)
      throw NumericalError(fmt::format("error: loop {}: the implicit Jacobian J2 is singular at the reference "
                                       "(det {:.3g}); the implicit formulation cannot be generated",
                                       loop.index + 1, det.value()));
    const Sym inv = Sym(1) / det;
    auto solve = [&](const std::vector<Sym>& rhs, int k) {  // -(J_u^-1 rhs)_k
      Sym s = adj[k][0] * rhs[0] + adj[k][1] * rhs[1] + adj[k][2] * rhs[2];
      return -(s * inv);
    };
    Channel known = c;
    for (int cu : u) {
      known.d1[cu] = Sym(0);
      known.d2[cu] = Sym(0);
    }
    const auto h1 = residual(loop, st, known);  // J_k qd_k
    std::vector<Sym> r1{h1[0].d1, h1[1].d1, h1[2].d1};
    for (int k = 0; k < 3; ++k) c.d1[u[static_cast<size_t>(k)]] = solve(r1, k);
    Channel full = c;  // unknown d2 = 0: h.d2 = J_k qdd_k + Jdot qd
    for (int cu : u) full.d2[cu] = Sym(0);
    const auto h2 = residual(loop, st, full);
    std::vector<Sym> r2{h2[0].d2, h2[1].d2, h2[2].d2};
    for (int k = 0; k < 3; ++k) c.d2[u[static_cast<size_t>(k)]] = solve(r2, k);
  }

  const Model& m_;
  std::vector<LoopMethod> methods_;
};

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

/// What the generator knows about the model and its base parameters.
struct Context {
  const Model& m;
  const BaseParameterSet& base;
  const std::vector<double>& xb_values;
  const ParameterSet& standard;
  std::string coord_list, passive_list, base_list;
};

/// The standard parameter vector with the base parameters at their columns, 0 elsewhere.
struct SplitX {
  Vec bodies;                 ///< 10 per body
  std::vector<Sym> ia, fv, fc;  ///< per active coordinate (0 without a drive or when regrouped)
};

SplitX split_x(const Context& cx, const Vec& xb) {
  const Model& m = cx.m;
  SplitX s;
  const size_t nb = 10 * m.bodies.size();
  s.bodies.assign(nb, Sym(0));
  s.ia.assign(static_cast<size_t>(m.n_active), Sym(0));
  s.fv = s.ia;
  s.fc = s.ia;
  for (size_t j = 0; j < cx.base.parameters.size(); ++j) {
    const auto pos = static_cast<size_t>(cx.base.parameters[j].position);
    if (pos < nb) {
      s.bodies[pos] = xb[j];
      continue;
    }
    const size_t d = (pos - nb) / 3, kind = (pos - nb) % 3;
    const auto c = static_cast<size_t>(m.drives[d].coord);
    (kind == 0 ? s.ia : kind == 1 ? s.fv : s.fc)[c] = xb[j];
  }
  return s;
}

/// All standard parameters x (10 per body, then IA FV FC per drive) in the same split.
SplitX split_standard(const Model& m, const Vec& x) {
  SplitX s;
  const size_t nb = 10 * m.bodies.size();
  s.bodies.assign(x.begin(), x.begin() + static_cast<long>(nb));
  s.ia.assign(static_cast<size_t>(m.n_active), Sym(0));
  s.fv = s.ia;
  s.fc = s.ia;
  for (size_t d = 0; d < m.drives.size(); ++d) {
    const auto c = static_cast<size_t>(m.drives[d].coord);
    s.ia[c] = x[nb + 3 * d];
    s.fv[c] = x[nb + 3 * d + 1];
    s.fc[c] = x[nb + 3 * d + 2];
  }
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

struct Builder {
  const Context& cx;
  const Tracer& tr;

  Program start(std::shared_ptr<Graph>& g, const std::string& fn, const std::string& doc) const {
    g = std::make_shared<Graph>();
    Program p;
    p.function = fn;
    p.doc = doc;
    return p;
  }

  std::string q_doc() const { return "active coordinates " + cx.coord_list + " (rad or m)"; }
  std::string xb_doc() const { return "base parameters (order of loopdyn base-params): " + cx.base_list; }

  /// q, qd, qdd as the program's first inputs (trace values: the reference, nonzero rates).
  struct Trajectory {
    Vec q, qd, qdd;
  };
  Trajectory trajectory_inputs(Graph& g, Program& p) const {
    const int n1 = cx.m.n_active;
    Trajectory t{syms(g.add_input_array("q", active_reference(cx.m))), syms(g.add_input_array("qd", ramp(n1, 0.3))),
                 syms(g.add_input_array("qdd", ramp(n1, 0.7)))};
    p.inputs.push_back(arr("q", n1, 1, q_doc()));
    p.inputs.push_back(arr("qd", n1, 1, "active velocities (rad/s or m/s)"));
    p.inputs.push_back(arr("qdd", n1, 1, "active accelerations (rad/s^2 or m/s^2)"));
    return t;
  }

  /// tau = W^T RNEA(X) + drive terms along the trajectory inputs: the feedforward's body.
  Program finish_feedforward(Program p, const std::shared_ptr<Graph>& g, const Trajectory& t, const SplitX& X) const {
    const Model& m = cx.m;
    const int n1 = m.n_active;
    const Kinematics k = tr.kinematics(t.q, channels(m, {Channel{t.qd, t.qdd}}));
    const Vec tau_o = tree_rnea(m, X.bodies, k.st, k.channels[0].d1, k.channels[0].d2, m.gravity);
    Vec tau = project(k, tau_o, n1, 1);
    for (int a = 0; a < n1; ++a)
      tau[a] = tau[a] + X.ia[a] * t.qdd[a] + X.fv[a] * t.qd[a] + X.fc[a] * sign(t.qd[a]);
    p.outputs = {arr("tau", n1, 1, "joint forces of the active joints (N m or N)")};
    p.output_nodes = {ids(tau)};
    p.graph = g;
    return p;
  }

  /// The feedforward tau = Y_b xb; with `standard`, tau = Y x in all standard parameters (for
  /// comparing op counts with tools that do not reduce to the base parameters; counted, not
  /// emitted).
  Program feedforward(bool standard = false) const {
    const Model& m = cx.m;
    std::shared_ptr<Graph> g;
    Program p = standard ? start(g, "feedforward_standard", "Feedforward torques tau = Y(q, qd, qdd) x.")
                         : start(g, "feedforward", "Feedforward torques tau = Y_b(q, qd, qdd) xb of the active joints.");
    GraphScope scope(*g);
    const Trajectory t = trajectory_inputs(*g, p);
    SplitX X;
    if (standard) {
      const auto np = static_cast<int>(cx.standard.names.size());
      const Vec x = syms(g->add_input_array(
          "x", std::vector<double>(cx.standard.values.data(), cx.standard.values.data() + np)));
      p.inputs.push_back(arr("x", np, 1, "standard parameters"));
      X = split_standard(m, x);
    } else {
      const Vec xb = syms(g->add_input_array("xb", cx.xb_values));
      p.inputs.push_back(arr("xb", static_cast<int>(cx.base.parameters.size()), 1, xb_doc()));
      X = split_x(cx, xb);
    }
    return finish_feedforward(std::move(p), g, t, X);
  }

  /// The feedforward for a linear parametrization X = A theta (inputs q, qd, qdd, theta).
  Program feedforward_linear(const Eigen::MatrixXd& A, const std::vector<double>& theta_values) const {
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
        if (A(i, k) != 0) x[static_cast<size_t>(i)] = x[static_cast<size_t>(i)] + Sym(A(i, k)) * theta[static_cast<size_t>(k)];
    const SplitX X = split_standard(m, x);
    return finish_feedforward(std::move(p), g, t, X);
  }

  Program regressor() const {
    const Model& m = cx.m;
    const int n1 = m.n_active, nb = static_cast<int>(cx.base.parameters.size());
    std::shared_ptr<Graph> g;
    Program p = start(g, "regressor", "Minimal regressor Y_b(q, qd, qdd): tau = Y_b xb (identification).");
    GraphScope scope(*g);
    const Trajectory t = trajectory_inputs(*g, p);
    const Vec &q = t.q, &qd = t.qd, &qdd = t.qdd;
    const Kinematics k = tr.kinematics(q, channels(m, {Channel{qd, qdd}}));
    const auto Yo = tree_regressor(m, k.st, k.channels[0].d1, k.channels[0].d2, m.gravity);
    const size_t nbody = 10 * m.bodies.size();
    Vec Y(static_cast<size_t>(n1 * nb), Sym(0));
    for (int j = 0; j < nb; ++j) {
      const auto pos = static_cast<size_t>(cx.base.parameters[static_cast<size_t>(j)].position);
      if (pos < nbody) {
        Vec col(Yo.size());
        for (size_t i = 0; i < Yo.size(); ++i) col[i] = Yo[i][pos];
        const Vec pr = project(k, col, n1, 1);
        for (int a = 0; a < n1; ++a) Y[static_cast<size_t>(a * nb + j)] = pr[static_cast<size_t>(a)];
      } else {
        const size_t d = (pos - nbody) / 3, kind = (pos - nbody) % 3;
        const int c = m.drives[d].coord;
        Y[static_cast<size_t>(c * nb + j)] = kind == 0 ? qdd[c] : kind == 1 ? qd[c] : sign(qd[c]);
      }
    }
    p.outputs = {arr("Y", n1, nb, "minimal regressor, columns in the order of xb")};
    p.output_nodes = {ids(Y)};
    p.graph = g;
    return p;
  }

  enum class Term { Mass, Coriolis, Gravity };

  Program term(Term t) const {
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
    const SplitX X = split_x(cx, xb);
    const Vec nz(static_cast<size_t>(m.n()), Sym(0));
    const Vec3<double> no_g{0, 0, 0};
    if (t == Term::Mass) {
      Vec M(static_cast<size_t>(n1 * n1), Sym(0));
      for (int c = 0; c < n1; ++c) {
        const Vec tau_o = tree_rnea(m, X.bodies, k.st, nz, k.channels[1 + static_cast<size_t>(c)].d1, no_g);
        const Vec col = project(k, tau_o, n1, 1);
        for (int r = 0; r < n1; ++r) M[static_cast<size_t>(r * n1 + c)] = col[static_cast<size_t>(r)];
        M[static_cast<size_t>(c * n1 + c)] = M[static_cast<size_t>(c * n1 + c)] + X.ia[c];
      }
      p.outputs = {arr("M", n1, n1, "mass matrix (symmetric)")};
      p.output_nodes = {ids(M)};
    } else if (t == Term::Coriolis) {
      const Vec tau_o = tree_rnea(m, X.bodies, k.st, k.channels[0].d1, k.channels[0].d2, no_g);
      Vec c = project(k, tau_o, n1, 1);
      for (int a = 0; a < n1; ++a) c[a] = c[a] + X.fv[a] * qd[a] + X.fc[a] * sign(qd[a]);
      p.outputs = {arr("c", n1, 1, "velocity-dependent forces including drive friction")};
      p.output_nodes = {ids(c)};
    } else {
      const Vec tau_o = tree_rnea(m, X.bodies, k.st, nz, nz, m.gravity);
      p.outputs = {arr("g", n1, 1, "gravity forces")};
      p.output_nodes = {ids(project(k, tau_o, n1, 1))};
    }
    p.graph = g;
    return p;
  }

  Program passive() const {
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

  Program base_parameters() const {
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
    p.inputs = {arr("x", np, 1, "standard parameters (XX XY XZ YY YZ ZZ MX MY MZ M per body, IA FV FC per drive): " +
                                    names)};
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
};

std::vector<std::vector<LoopMethod>> combinations(const Model& m) {
  std::vector<std::vector<LoopMethod>> all{{}};
  for (const Loop& l : m.loops) {
    // circles and implicit take their positions from the circle intersection
    const bool circles = explicit_plan(l, ExplicitOptions{false}).kind != ExplicitPlan::Kind::None;
    std::vector<LoopMethod> options;
    if (l.plan.kind == ExplicitPlan::Kind::Parallelogram) options.push_back(LoopMethod::Identities);
    if (circles) options.push_back(LoopMethod::Circles);
    if (circles && l.planar && l.solves.size() == 3) options.push_back(LoopMethod::Implicit);
    std::vector<std::vector<LoopMethod>> next;
    for (const auto& a : all)
      for (LoopMethod o : options) {
        next.push_back(a);
        next.back().push_back(o);
      }
    all = std::move(next);
  }
  return all;
}

bool cheaper(const OpCount& a, const OpCount& b) {
  if (a.add_mul() != b.add_mul()) return a.add_mul() < b.add_mul();
  if (a.fcn != b.fcn) return a.fcn < b.fcn;
  return a.div < b.div;
}

/// The cheapest of the programs `build(builder)` over the candidate formulations (the first wins
/// ties). A formulation that cannot be traced (NumericalError, e.g. an implicit Jacobian singular
/// at the reference) is skipped; `traced` counts the others. Throws when none can be traced.
struct Cheapest {
  Program program;
  std::vector<LoopMethod> loops;
  int traced = 0;
};
template <class Build>
Cheapest cheapest(const Context& cx, const std::vector<std::vector<LoopMethod>>& candidates, Build&& build) {
  Cheapest best;
  OpCount best_ops;
  std::string why;
  for (const auto& c : candidates) {
    try {
      const Tracer tr(cx.m, c);
      Program p = build(Builder{cx, tr});
      const OpCount o = count_ops(p);
      if (best.traced++ == 0 || cheaper(o, best_ops)) {
        best.program = std::move(p);
        best.loops = c;
        best_ops = o;
      }
    } catch (const NumericalError& e) {
      why = e.what();
    }
  }
  if (best.traced == 0)
    throw NumericalError(candidates.size() == 1 ? why
                                                : "error: no loop formulation can be generated at the reference "
                                                  "configuration; the last one: " + why);
  return best;
}

}  // namespace

GeneratedCode generate_code(const Model& model, const CodegenOptions& options) {
  if (!model.has_explicit) {
    std::string why;
    for (const Loop& loop : model.loops)
      if (loop.plan.kind == ExplicitPlan::Kind::None)
        why += fmt::format("; loop {} (frame {} closes frame {}): {}", loop.index + 1, loop.closing, loop.target,
                           loop.plan.reason);
    throw InputError("error: code generation needs an explicit solution of every loop's positions" + why);
  }
  if (!options.loops.empty() && options.loops.size() != model.loops.size())
    throw InputError(fmt::format("error: {} loop formulations given, the model has {} loops", options.loops.size(),
                                 model.loops.size()));
  for (size_t i = 0; i < options.loops.size(); ++i)
    if (options.loops[i] == LoopMethod::Identities && model.loops[i].plan.kind != ExplicitPlan::Kind::Parallelogram)
      throw InputError(fmt::format("error: loop {} is not a parallelogram: it has no identities; use circles or implicit",
                                   i + 1));
    else if (options.loops[i] != LoopMethod::Identities &&
             explicit_plan(model.loops[i], ExplicitOptions{false}).kind == ExplicitPlan::Kind::None)
      throw InputError(fmt::format("error: loop {} has no circle-intersection form ({}); use identities", i + 1,
                                   model.loops[i].circle_plan.reason));

  GeneratedCode out;
  out.base = options.base ? *options.base : symbolic_base_parameters(model, GravityCase::File);
  const ParameterSet standard = standard_parameters(model);
  const Eigen::VectorXd xbv = base_values(model, out.base, standard.values);
  out.base_values.assign(xbv.data(), xbv.data() + xbv.size());
  Context cx{model, out.base, out.base_values, standard, "", "", ""};
  for (int i = 0; i < model.n(); ++i)
    (i < model.n_active ? cx.coord_list : cx.passive_list) +=
        ((i == 0 || i == model.n_active) ? "" : ", ") + model.coord_name[static_cast<size_t>(i)];
  for (size_t j = 0; j < out.base.parameters.size(); ++j)
    cx.base_list += (j ? ", " : "") + out.base.parameters[j].name;

  auto ops_of = [&](const std::vector<LoopMethod>& methods) {
    const Tracer tr(model, methods);
    const Builder b{cx, tr};
    Variant v;
    v.loops = methods;
    v.feedforward = count_ops(b.feedforward());
    v.regressor = count_ops(b.regressor());
    v.feedforward_standard = count_ops(b.feedforward(true));
    return v;
  };

  const auto all = combinations(model);
  const auto feedforward = [](const Builder& b) { return b.feedforward(); };
  const Cheapest ff = cheapest(cx, options.loops.empty() ? all : std::vector<std::vector<LoopMethod>>{options.loops},
                               feedforward);
  const std::vector<LoopMethod> chosen = ff.loops;
  if (options.loops.empty()) out.combinations = ff.traced;
  // the uniform variants
  for (LoopMethod u : {LoopMethod::Identities, LoopMethod::Circles, LoopMethod::Implicit}) {
    std::vector<LoopMethod> methods;
    bool ok = true;
    for (const Loop& l : model.loops) {
      LoopMethod mth = u;
      if (u == LoopMethod::Identities && l.plan.kind != ExplicitPlan::Kind::Parallelogram) mth = LoopMethod::Circles;
      if (u == LoopMethod::Implicit && !(l.planar && l.solves.size() == 3)) ok = false;
      methods.push_back(mth);
    }
    if (!ok) continue;
    if (u == LoopMethod::Identities) {
      bool any = false;
      for (const Loop& l : model.loops) any = any || l.plan.kind == ExplicitPlan::Kind::Parallelogram;
      if (!any) continue;  // the same as circles
    }
    try {
      Variant v = ops_of(methods);
      v.name = loop_method_name(u);
      out.variants.push_back(v);
    } catch (const NumericalError&) {
    }
  }
  bool uniform = false;
  for (const Variant& v : out.variants) uniform = uniform || v.loops == chosen;
  if (!uniform) {
    Variant v = ops_of(chosen);
    v.name = "mixed";
    out.variants.push_back(v);
  }
  out.loops = chosen;
  // every function in the formulation that is cheapest for it (the feedforward's unless the
  // caller fixed one): e.g. the passive kinematics needs no W, so its best choice can differ
  auto build = [&](const Builder& b, int k) {
    switch (k) {
      case 0: return b.feedforward();
      case 1: return b.regressor();
      case 2: return b.term(Builder::Term::Mass);
      case 3: return b.term(Builder::Term::Coriolis);
      case 4: return b.term(Builder::Term::Gravity);
      case 5: return b.passive();
      default: return b.base_parameters();
    }
  };
  std::vector<std::vector<LoopMethod>> chosen_first{chosen};  // chosen wins ties
  for (const auto& c : all)
    if (c != chosen) chosen_first.push_back(c);
  for (int k = 0; k < 7; ++k) {
    if (k == 0) {
      out.programs.push_back(ff.program);
      out.program_loops.push_back(chosen);
      continue;
    }
    const bool search = options.loops.empty() && k < 6;  // the base map has no kinematics
    Cheapest c = cheapest(cx, search ? chosen_first : std::vector<std::vector<LoopMethod>>{chosen},
                          [&](const Builder& b) { return build(b, k); });
    out.programs.push_back(std::move(c.program));
    out.program_loops.push_back(c.loops);
  }
  return out;
}

Program generate_linear_feedforward(const Model& model, const Eigen::MatrixXd& A,
                                    const std::vector<double>& theta, const CodegenOptions& options) {
  if (!model.has_explicit)
    throw InputError("error: code generation needs an explicit solution of every loop's positions");
  const BaseParameterSet none;
  const ParameterSet standard = standard_parameters(model);
  const std::vector<double> no_values;
  Context cx{model, none, no_values, standard, "", "", ""};
  for (int i = 0; i < model.n_active; ++i) cx.coord_list += (i ? ", " : "") + model.coord_name[static_cast<size_t>(i)];
  return cheapest(cx, options.loops.empty() ? combinations(model) : std::vector<std::vector<LoopMethod>>{options.loops},
                  [&](const Builder& b) { return b.feedforward_linear(A, theta); })
      .program;
}

}  // namespace loopdyn::codegen
