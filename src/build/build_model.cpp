#include "loopdyn/build/build_model.hpp"

#include <memory>

#include "build_context.hpp"
#include "loopdyn/model/symbolic_geometry.hpp"

namespace loopdyn {

namespace build_detail {

void BuildContext::fail(SourceLoc loc, const std::string& msg) const {
  if (unit_hint.empty()) throw InputError(located_message(d.file, loc, msg));
  throw InputError(located_message(d.file, loc, msg + " (note: " + unit_hint + ")"));
}

namespace {

/// The geometry's expressions, frame by frame (frame 0, the base, has none).
std::shared_ptr<const SymbolicGeometry> symbolic_of(const Description& d) {
  auto g = std::make_shared<SymbolicGeometry>();
  g->constants = d.constant_symbols;
  g->frames.resize(d.frames.size() + 1);
  for (const auto& spec : d.frames) g->frames[static_cast<size_t>(spec.frame.id)] = spec.expressions;
  return g;
}

/// A constant is used when a frame parameter or a used constant refers to it.
void mark_used_constants(Model& m) {
  const SymbolicGeometry& g = *m.symbolic;
  std::vector<GiNaC::ex> used;
  for (const FrameExpressions& f : g.frames)
    for (const GiNaC::ex* p : {&f.offset, &f.beta, &f.b, &f.alpha, &f.a, &f.theta, &f.d}) used.push_back(*p);
  for (size_t i = m.constants.size(); i-- > 0;) {
    for (const auto& e : used)
      if (e.has(g.constants[i].symbol)) {
        m.constants[i].used = true;
        break;
      }
    if (m.constants[i].used) used.push_back(g.constants[i].expr);
  }
}

}  // namespace
}  // namespace build_detail

Model build_model(const Description& d) {
  using namespace build_detail;
  BuildContext ctx{d, Model{}, ""};
  Model& m = ctx.m;
  m.name = d.name;
  m.file = d.file;
  m.gravity = d.gravity;
  m.constants = d.constants;
  m.symbolic = symbolic_of(d);
  read_frames(ctx);
  read_bodies(ctx);
  warn_units(ctx);
  read_drives(ctx);
  read_springs(ctx);
  find_loops(ctx);
  read_reference(ctx);
  read_limits(ctx);
  refine_reference(ctx);
  check_mobility(ctx);
  check_springs(ctx);
  warn_nearly_parallel_axes(ctx);
  classify_loops(ctx);
  plan_loops(ctx);
  check_springs_in_limits(ctx);
  mark_used_constants(m);
  return std::move(ctx.m);
}

}  // namespace loopdyn
