// The public code-generation API and the search for the cheapest loop formulation: the programs
// are built by ProgramBuilder (programs.hpp) on the kinematics of a Tracer (tracer.hpp).

#include "loopdyn/codegen/generate.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "loopdyn/dynamics/drive_train.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "loopdyn/model/parameters.hpp"
#include "programs.hpp"
#include "tracer.hpp"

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

using detail::Context;
using detail::ProgramBuilder;
using detail::Tracer;
using Formulation = std::vector<LoopMethod>;

/// The formulations each loop can be traced in, in search order: a parallelogram's identities,
/// circle intersection, implicit (both take the positions from the circle intersection).
std::vector<std::vector<LoopMethod>> loop_options(const Model& m) {
  std::vector<std::vector<LoopMethod>> per_loop;
  for (const Loop& l : m.loops) {
    const bool circles = explicit_plan(l, ExplicitOptions{false}).kind != ExplicitPlan::Kind::None;
    std::vector<LoopMethod> options;
    if (l.plan.kind == ExplicitPlan::Kind::Parallelogram) options.push_back(LoopMethod::Identities);
    if (circles) options.push_back(LoopMethod::Circles);
    if (circles && l.planar && l.solves.size() == 3) options.push_back(LoopMethod::Implicit);
    per_loop.push_back(options);
  }
  return per_loop;
}

/// The number of combinations of the loops' options, capped at `cap` + 1.
long combination_count(const std::vector<std::vector<LoopMethod>>& options, long cap) {
  long n = 1;
  for (const auto& o : options) {
    n *= static_cast<long>(o.size());
    if (n > cap) return cap + 1;
  }
  return n;
}

/// Every combination, the last loop's option varying fastest.
std::vector<Formulation> combinations(const std::vector<std::vector<LoopMethod>>& options) {
  std::vector<Formulation> all{{}};
  for (const auto& o : options) {
    std::vector<Formulation> next;
    for (const auto& a : all)
      for (LoopMethod m : o) {
        next.push_back(a);
        next.back().push_back(m);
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

struct Cheapest {
  Program program;
  Formulation loops;
  int traced = 0;  ///< formulations traced successfully
};

/// Traces one program per formulation it is asked for (each at most once) and keeps the cheapest;
/// the first traced wins ties. A formulation that cannot be traced (NumericalError, e.g. an
/// implicit Jacobian singular at the reference) is never the cheapest.
template <class Build>
class Search {
 public:
  Search(const Context& cx, Build build) : cx_(cx), build_(std::move(build)) {}

  /// True when `f` is traced now and is cheaper than the best so far (or the first).
  bool try_formulation(const Formulation& f) {
    if (!seen_.emplace(f, true).second) return false;
    try {
      const Tracer tr(cx_.m, f);
      Program p = build_(ProgramBuilder(cx_, tr));
      const OpCount o = count_ops(p);
      if (best_.traced++ == 0 || cheaper(o, best_ops_)) {
        best_.program = std::move(p);
        best_.loops = f;
        best_ops_ = o;
        return true;
      }
    } catch (const NumericalError& e) {
      why_ = e.what();
    }
    return false;
  }

  /// The best, or throws when nothing could be traced.
  Cheapest result(size_t asked) {
    if (best_.traced == 0)
      throw NumericalError(asked == 1 ? why_
                                      : "error: no loop formulation can be generated at the reference configuration; "
                                        "the last one: " +
                                            why_);
    return std::move(best_);
  }

 private:
  const Context& cx_;
  Build build_;
  std::map<Formulation, bool> seen_;
  Cheapest best_;
  OpCount best_ops_;
  std::string why_;
};

/// The cheapest program `build(builder)` over the loops' formulations.
///  - `fixed` given: that formulation only.
///  - at most `exhaustive_limit` combinations: every one is traced (with `start_wins_ties`, `start`
///    first), the last loop varying fastest; the first traced of the cheapest wins.
///  - more: a local search from `start`, loop by loop: each other option of a loop is traced with
///    the other loops kept, and taken when it is cheaper; sweeps over the loops repeat until one
///    changes nothing. The loops' costs are nearly separable (a loop's formulation changes the
///    operations of its own passive joints and of the rates it passes on), so one or two sweeps
///    reach the exhaustive optimum on the robots tested; the number of traces grows linearly with
///    the number of loops.
template <class Build>
Cheapest cheapest(const Context& cx, const Formulation& fixed, const Formulation& start, bool start_wins_ties,
                  int exhaustive_limit, Build&& build) {
  Search<Build> s(cx, std::forward<Build>(build));
  if (!fixed.empty() || cx.m.loops.empty()) {
    s.try_formulation(fixed);
    return s.result(1);
  }
  const auto options = loop_options(cx.m);
  const long count = combination_count(options, exhaustive_limit);
  if (count <= exhaustive_limit) {
    if (start_wins_ties) s.try_formulation(start);
    for (const Formulation& f : combinations(options)) s.try_formulation(f);
    return s.result(static_cast<size_t>(count));
  }
  Formulation current = start;
  s.try_formulation(current);
  for (bool changed = true; changed;) {
    changed = false;
    for (size_t l = 0; l < options.size(); ++l)
      for (LoopMethod m : options[l]) {
        if (m == current[l]) continue;
        Formulation f = current;
        f[l] = m;
        if (s.try_formulation(f)) {
          current = f;
          changed = true;
        }
      }
  }
  return s.result(static_cast<size_t>(count));
}

/// Each loop's first option (identities for a parallelogram, else circle intersection).
Formulation first_options(const Model& m) {
  Formulation f;
  for (const auto& o : loop_options(m)) f.push_back(o.empty() ? LoopMethod::Circles : o.front());
  return f;
}

/// The generated functions need at least one base parameter: with none, the feedforward, regressor,
/// mass, coriolis and gravity are identically zero and xb is empty, which neither a C array nor an
/// IEC 61131-3 ARRAY[1..n] can declare.
[[noreturn]] void refuse_empty_base(const Model& model, int standard) {
  throw InputError(fmt::format(
      "{}: error: code generation: {}: the feedforward, regressor, mass, coriolis and gravity functions would be "
      "identically zero with an empty xb (C arrays and IEC 61131-3 ARRAY[1..n] cannot be empty); {}",
      model.file.empty() ? model.name : model.file,
      standard == 0
          ? std::string("the robot has no inertial parameters (no bodies, payload, drives or springs)")
          : fmt::format("none of its {} inertial parameters acts on the torques (0 base parameters)", standard),
      standard == 0 ? "add 'bodies:' (mass, com, inertia_com per moving frame, docs/format.md) to the description"
                    : "put the bodies on frames that move with the active coordinates"));
}

/// G^-T of the drive trains for CodegenOptions::motor_torques (empty without). Throws InputError
/// naming the coordinates without a drive.
Eigen::MatrixXd motor_inverse_transpose(const Model& model, const CodegenOptions& options) {
  if (!options.motor_torques) return {};
  if (!has_motor_side(model)) {
    std::string missing;
    for (int k = 0; k < model.n_active; ++k)
      if (std::none_of(model.drives.begin(), model.drives.end(), [&](const Drive& d) { return d.coord == k; }))
        missing += (missing.empty() ? "" : ", ") + model.coord_name[static_cast<size_t>(k)];
    throw InputError(fmt::format(
        "{}: error: motor torques need a drive on every active coordinate (the motor side tau_m = G^-T tau); no "
        "drive on {}: add one per coordinate to 'drives:' (docs/format.md#drives), or generate joint torques",
        model.file.empty() ? model.name : model.file, missing.empty() ? std::string("a coordinate") : missing));
  }
  const Eigen::MatrixXd G = motor_matrix(model);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
  if (!lu.isInvertible())
    throw InputError(fmt::format("{}: error: the drive trains' matrix G is singular: no motor torques exist",
                                 model.file.empty() ? model.name : model.file));
  return lu.inverse().transpose();
}

}  // namespace

GeneratedCode generate_code(const Model& file_model, const CodegenOptions& options) {
  if (!file_model.has_explicit) {
    std::string why;
    for (const Loop& loop : file_model.loops)
      if (loop.plan.kind == ExplicitPlan::Kind::None)
        why += fmt::format("; loop {} (frame {} closes frame {}): {}", loop.index + 1, loop.closing, loop.target,
                           loop.plan.reason);
    throw InputError("error: code generation needs an explicit solution of every loop's positions" + why);
  }
  if (!options.loops.empty() && options.loops.size() != file_model.loops.size())
    throw InputError(fmt::format("error: {} loop formulations given, the model has {} loops", options.loops.size(),
                                 file_model.loops.size()));
  for (size_t i = 0; i < options.loops.size(); ++i)
    if (options.loops[i] == LoopMethod::Identities &&
        file_model.loops[i].plan.kind != ExplicitPlan::Kind::Parallelogram)
      throw InputError(fmt::format("error: loop {} is not a parallelogram: it has no identities "
                                   "(LoopMethod::Identities); use LoopMethod::Circles or LoopMethod::Implicit",
                                   i + 1));
    else if (options.loops[i] != LoopMethod::Identities &&
             explicit_plan(file_model.loops[i], ExplicitOptions{false}).kind == ExplicitPlan::Kind::None)
      throw InputError(fmt::format("error: loop {} has no circle-intersection form ({}); use LoopMethod::Identities",
                                   i + 1, file_model.loops[i].circle_plan.reason));

  GeneratedCode out;
  // with a payload input, everything is of the robot without the file's payload
  const Model without =
      options.payload_input ? without_payload(file_model, payload_input_frame(file_model, options)) : Model{};
  const Model& model = options.payload_input ? without : file_model;
  out.base = options.base ? *options.base : symbolic_base_parameters(model, GravityCase::File);
  if (out.base.parameters.empty()) refuse_empty_base(model, out.base.standard);
  const ParameterSet standard = standard_parameters(model);
  const Eigen::VectorXd xbv = base_values(model, out.base, standard.values);
  out.base_values.assign(xbv.data(), xbv.data() + xbv.size());
  Context cx{model, out.base, out.base_values, standard, "", "", "", -1, {}, -1};
  cx.motor_inverse_transpose = motor_inverse_transpose(file_model, options);
  if (options.payload_input) {
    out.payload_frame = cx.payload_frame = payload_input_frame(file_model, options);
    for (size_t b = 0; b < model.bodies.size(); ++b)
      if (model.bodies[b].frame == cx.payload_frame) cx.payload_body = static_cast<int>(b);
    // trace values: the file's payload when it sits there, else a plausible load
    if (file_model.payload && file_model.payload->frame == cx.payload_frame)
      cx.payload_values.assign(file_model.payload->standard.begin(), file_model.payload->standard.end());
    else cx.payload_values = {40, 0.5, -0.3, 45, 0.4, 35, 5, -3, -60, 200};
  }
  for (int i = 0; i < model.n(); ++i)
    (i < model.n_active ? cx.coord_list : cx.passive_list) +=
        ((i == 0 || i == model.n_active) ? "" : ", ") + model.coord_name[static_cast<size_t>(i)];
  for (size_t j = 0; j < out.base.parameters.size(); ++j) cx.base_list += (j ? ", " : "") + out.base.parameters[j].name;

  auto ops_of = [&](const Formulation& methods) {
    const Tracer tr(model, methods);
    const ProgramBuilder b(cx, tr);
    Variant v;
    v.loops = methods;
    v.feedforward = count_ops(b.feedforward());
    v.regressor = count_ops(b.regressor());
    v.feedforward_standard = count_ops(b.feedforward(true));
    return v;
  };

  // the uniform variants (reported, and the start of the local search)
  std::vector<Variant> uniform;
  for (LoopMethod u : {LoopMethod::Identities, LoopMethod::Circles, LoopMethod::Implicit}) {
    Formulation methods;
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
      uniform.push_back(v);
    } catch (const NumericalError&) {
    }
  }
  Formulation start = first_options(model);
  const Variant* best_uniform = nullptr;
  for (const Variant& v : uniform)
    if (!best_uniform || cheaper(v.feedforward, best_uniform->feedforward)) best_uniform = &v;
  if (best_uniform) start = best_uniform->loops;

  const auto feedforward = [](const ProgramBuilder& b) { return b.feedforward(); };
  const Cheapest ff = cheapest(cx, options.loops, start, false, options.exhaustive_limit, feedforward);
  const Formulation chosen = ff.loops;
  if (options.loops.empty()) out.combinations = ff.traced;
  out.variants = uniform;
  bool is_uniform = false;
  for (const Variant& v : out.variants) is_uniform = is_uniform || v.loops == chosen;
  if (!is_uniform) {
    Variant v = ops_of(chosen);
    v.name = "mixed";
    out.variants.push_back(v);
  }
  out.loops = chosen;
  // every function in the formulation that is cheapest for it (the feedforward's unless the
  // caller fixed one; the feedforward's wins ties): e.g. the passive kinematics needs no W, so
  // its best choice can differ
  auto build = [&](const ProgramBuilder& b, int k) {
    switch (k) {
      case 1: return b.regressor();
      case 2: return b.term(ProgramBuilder::Term::Mass);
      case 3: return b.term(ProgramBuilder::Term::Coriolis);
      case 4: return b.term(ProgramBuilder::Term::Gravity);
      case 5: return b.passive();
      default: return b.base_parameters();
    }
  };
  out.programs.push_back(ff.program);
  out.program_loops.push_back(chosen);
  for (int k = 1; k < 7; ++k) {
    if (k == 5 && model.n_passive == 0) continue;        // no loops: no passive coordinates, no passive function
    const bool search = options.loops.empty() && k < 6;  // the base map has no kinematics
    Cheapest c = cheapest(cx, search ? Formulation{} : chosen, chosen, true, options.exhaustive_limit,
                          [&](const ProgramBuilder& b) { return build(b, k); });
    out.programs.push_back(std::move(c.program));
    out.program_loops.push_back(c.loops);
  }
  if (options.payload_input) {
    const Tracer tr(model, chosen);
    Context plain = cx;  // the same feedforward without the payload input: its cost
    plain.payload_body = -1;
    out.feedforward_without_payload = count_ops(ProgramBuilder(plain, tr).feedforward());
    out.programs.push_back(ProgramBuilder(cx, tr).payload_box());
    out.program_loops.push_back({});
  }
  return out;
}

Program generate_linear_feedforward(const Model& model, const Eigen::MatrixXd& A, const std::vector<double>& theta,
                                    const CodegenOptions& options) {
  if (!model.has_explicit)
    throw InputError("error: code generation needs an explicit solution of every loop's positions");
  if (A.cols() == 0) refuse_empty_base(model, static_cast<int>(A.rows()));
  const BaseParameterSet none;
  const ParameterSet standard = standard_parameters(model);
  const std::vector<double> no_values;
  Context cx{model, none, no_values, standard, "", "", "", -1, {}, -1};
  cx.motor_inverse_transpose = motor_inverse_transpose(model, options);
  for (int i = 0; i < model.n_active; ++i) cx.coord_list += (i ? ", " : "") + model.coord_name[static_cast<size_t>(i)];
  return cheapest(cx, options.loops, first_options(model), false, options.exhaustive_limit,
                  [&](const ProgramBuilder& b) { return b.feedforward_linear(A, theta); })
      .program;
}

Model without_payload(const Model& model, int frame) {
  if (frame < 1 || frame >= static_cast<int>(model.frames.size()))
    throw InputError(fmt::format("error: the payload frame {} does not exist (moving frames are 1..{})", frame,
                                 model.frames.size() - 1));
  Model m = model;
  m.payload.reset();
  const bool has = std::any_of(m.bodies.begin(), m.bodies.end(), [&](const Body& b) { return b.frame == frame; });
  if (!has) {
    Body b;
    b.frame = frame;
    b.name = "payload carrier";
    m.bodies.push_back(b);
    std::sort(m.bodies.begin(), m.bodies.end(), [](const Body& x, const Body& y) { return x.frame < y.frame; });
  }
  return m;
}

std::vector<int> payload_carriers(const Model& model) {
  std::vector<int> out;
  for (int f = 1; f < static_cast<int>(model.frames.size()); ++f) {
    int j = f;  // up to the first moving joint: a frame rigidly fixed to the base never moves
    while (j > 0 && model.frames[static_cast<size_t>(j)].type == JointType::Fixed)
      j = model.frames[static_cast<size_t>(j)].pred;
    if (j > 0) out.push_back(f);
  }
  return out;
}

std::string payload_frame_problem(const Model& model, int frame) {
  const std::vector<int> ok = payload_carriers(model);
  if (std::find(ok.begin(), ok.end(), frame) != ok.end()) return "";
  std::string list;
  for (int f : ok) {
    std::string body;
    for (const Body& b : model.bodies)
      if (b.frame == f) body = " (" + b.name + ")";
    list += (list.empty() ? "" : ", ") + std::to_string(f) + body;
  }
  const std::string why = frame == 0 ? "is the base, which does not move"
                          : frame < 0 || frame >= static_cast<int>(model.frames.size())
                              ? fmt::format("does not exist (frames are 0..{})", model.frames.size() - 1)
                              : "is fixed to the base: a payload there never moves and acts on no joint";
  return fmt::format("the payload frame {} {}; a payload sits on a frame that moves: {}", frame, why,
                     list.empty() ? "none" : list);
}

int payload_input_frame(const Model& model, const CodegenOptions& options) {
  int f = options.payload_frame;
  if (f < 0)
    f = model.payload ? model.payload->frame : (model.n_active > 0 ? model.coord_frame[model.n_active - 1] : 0);
  if (const std::string why = payload_frame_problem(model, f); !why.empty()) throw InputError("error: " + why);
  return f;
}

}  // namespace loopdyn::codegen
