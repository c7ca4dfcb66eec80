#include "tracer.hpp"

#include <cmath>

#include <fmt/format.h>

#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/kinematics/implicit_constraints.hpp"

namespace loopdyn::codegen::detail {

Tracer::Tracer(const Model& m, std::vector<LoopMethod> methods) : m_(m), methods_(std::move(methods)) {
  // every generated function goes through a Tracer: a spring left out would silently change the
  // feedforward and gravity programs (and shift the base-parameter positions)
  if (!m.springs.empty())
    throw InputError(fmt::format("error: code generation does not handle springs yet: '{}' has {} spring(s) ({}{}); "
                                 "the library's inverse dynamics, regressor and identification include them",
                                 m.name, m.springs.size(), m.springs.front().name,
                                 m.springs.size() > 1 ? ", ..." : ""));
}

Kinematics Tracer::kinematics(const Vec& q1, std::vector<Channel> channels) const {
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
      loopdyn::detail::solve_parallelogram(plan, k.st, ExplicitMode::TE);
      for (size_t u = 0; u < plan.unknown_coords.size(); ++u) {
        const int cu = plan.unknown_coords[u];
        Sym x = Sym(plan.c[u]);
        for (size_t j = 0; j < plan.known_coords.size(); ++j)
          x = x + Sym(static_cast<double>(plan.S[u][j])) * k.angle[plan.known_coords[j]];
        k.angle[cu] = x;
      }
    } else {
      loopdyn::detail::solve_triangle(m_, loop, plan, k.st);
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

Sym Tracer::passive_angle(int coord, const JointValue<Sym>& v) const {
  if (!m_.is_revolute(coord)) return v.x;
  const double r = m_.q_ref[static_cast<size_t>(coord)];
  const Sym cr(std::cos(r)), sr(std::sin(r));
  return Sym(r) + atan2(v.s * cr - v.c * sr, v.c * cr + v.s * sr);
}

void Tracer::identity_rates(const ExplicitPlan& P, Channel& c) const {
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

CoordState<J> Tracer::jet_state(const CoordState<Sym>& st, const Channel& c, const std::vector<bool>& only) const {
  CoordState<J> js(st.size());
  for (size_t i = 0; i < st.size(); ++i) {
    if (!only.empty() && !only[i]) continue;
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

void Tracer::circle_rates(const Loop& loop, const ExplicitPlan& plan, const CoordState<Sym>& st, Channel& c) const {
  CoordState<J> js = jet_state(st, c);
  loopdyn::detail::solve_triangle(m_, loop, plan, js);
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

std::vector<J> Tracer::residual(const Loop& loop, const CoordState<Sym>& st, const Channel& c) const {
  // h depends on the poses of the loop's ancestor, closing and target frames only: the chains from
  // the base to them are traced (in frame order, as forward_kinematics does), the other frames
  // and their coordinates not (so the cost per loop does not grow with the robot)
  std::vector<bool> frame(m_.frames.size(), false), coord(st.size(), false);
  for (int end : {loop.ancestor, loop.closing, loop.target})
    for (int j = end; j > 0 && !frame[static_cast<size_t>(j)]; j = m_.frames[static_cast<size_t>(j)].pred) {
      frame[static_cast<size_t>(j)] = true;
      if (m_.frames[static_cast<size_t>(j)].coord >= 0)
        coord[static_cast<size_t>(m_.frames[static_cast<size_t>(j)].coord)] = true;
    }
  const CoordState<J> js = jet_state(st, c, coord);
  std::vector<Pose<J>> T0(m_.frames.size(), Pose<J>::identity());
  for (size_t j = 1; j < m_.frames.size(); ++j)
    if (frame[j]) T0[j] = T0[static_cast<size_t>(m_.frames[j].pred)] * frame_transform(m_.frames[j], js);
  std::vector<J> h(static_cast<size_t>(loop.n_eq));
  loop_residual(loop, T0, h.data());
  return h;
}

void Tracer::implicit_rates(const Loop& loop, const CoordState<Sym>& st, Channel& c) const {
  const int n = m_.n();
  const std::vector<int>& u = loop.solves;
  if (!loop.planar || u.size() != 3)
    throw InputError(fmt::format("error: loop {}: the implicit formulation is generated for planar loops with three "
                                 "passive joints only; use LoopMethod::Identities or LoopMethod::Circles",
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

}  // namespace loopdyn::codegen::detail
