#include "report.hpp"

#include <cctype>
#include <cmath>
#include <iterator>

#include <fmt/format.h>

#include "loopdyn/kinematics/workspace.hpp"
#include "loopdyn/model/spring_law.hpp"

namespace loopdyn::cli {

namespace {

const char* joint_name(JointType t) {
  switch (t) {
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
    default: return "fixed";
  }
}

std::string num(double v) {
  if (std::abs(v) < 5e-16) v = 0;
  return fmt::format("{:.10g}", v);
}

std::string expr_text(const Param& p) { return p.text; }

std::string grashof_name(GrashofClass g) {
  switch (g) {
    case GrashofClass::Grashof: return "Grashof";
    case GrashofClass::ChangePoint: return "change point";
    case GrashofClass::NonGrashof: return "non-Grashof";
    default: return "";
  }
}

std::string vertex_list(const Model& model, const Loop& loop) {
  std::string s;
  for (size_t i = 0; i < loop.vertices.size(); ++i) {
    std::string fr;
    // (appended piecewise: "literal" + std::string&& trips GCC 12's -Wrestrict false positive)
    for (int f : loop.vertices[i].frames)
      fmt::format_to(std::back_inserter(fr), "{}{} {}", fr.empty() ? "" : "+", f, model.frames[f].var);
    fmt::format_to(std::back_inserter(s), "{}V{} [{}]", i ? ", " : "", i + 1, fr);
  }
  return s;
}

std::string plan_kind(const ExplicitPlan& p) {
  switch (p.kind) {
    case ExplicitPlan::Kind::CircleCircle: return "circle-circle";
    case ExplicitPlan::Kind::CircleLine: return "circle-line";
    case ExplicitPlan::Kind::Parallelogram: return "parallelogram identities";
    default: return "none";
  }
}

std::string affine_text(const Model& model, const ExplicitPlan& p, size_t u) {
  std::string s;
  for (size_t k = 0; k < p.known_coords.size(); ++k) {
    const int e = p.S[u][k];
    if (e == 0) continue;
    const std::string name = model.coord_name[p.known_coords[k]];
    if (s.empty()) s += e == 1 ? name : (e == -1 ? "-" + name : fmt::format("{}*{}", e, name));
    else
      s += e > 0 ? (e == 1 ? " + " + name : fmt::format(" + {}*{}", e, name))
                 : (e == -1 ? " - " + name : fmt::format(" - {}*{}", -e, name));
  }
  const double c = p.c[u];
  if (s.empty()) return num(c);
  if (std::abs(c) > 5e-16) s += c > 0 ? " + " + num(c) : " - " + num(-c);
  return s;
}

}  // namespace

std::string loop_title(const Loop& loop) {
  return fmt::format("loop {} (frame {} closes frame {})", loop.index + 1, loop.closing, loop.target);
}

std::string loop_joints(const Model& model, const Loop& loop) {
  std::string s;
  for (int j : loop.joint_frames) {
    const Frame& f = model.frames[j];
    s += (s.empty() ? "" : ", ") + fmt::format("{} {}{}", j, f.var, f.active ? "*" : "");
  }
  return s;
}

std::string loop_class_name(const Loop& loop) {
  switch (loop.cls) {
    case LoopClass::FourBar: return "four-bar";
    case LoopClass::Parallelogram: return "parallelogram";
    default: return "general";
  }
}

std::string explicit_description(const Model& model, const Loop& loop, const ExplicitOptions& eo) {
  const ExplicitPlan& p = explicit_plan(loop, eo);
  if (p.kind == ExplicitPlan::Kind::None) return "no explicit form: " + p.reason;
  if (p.kind == ExplicitPlan::Kind::Parallelogram) {
    std::string s = "parallelogram identities: ";
    for (size_t u = 0; u < p.unknown_coords.size(); ++u)
      s += (u ? ", " : "") + model.coord_name[p.unknown_coords[u]] + " = " + affine_text(model, p, u);
    return s;
  }
  std::string s = plan_kind(p) + " intersection, branch " + (p.branch > 0 ? "+1" : "-1") + ": ";
  for (int i = 0; i < 3; ++i) {
    const int f = loop.cycle[static_cast<size_t>(p.elem[i])].frame;
    const char* role = i == p.rotation ? "rotation closure" : (i == p.prismatic ? "slider" : "direction");
    s += (i ? ", " : "") + fmt::format("{} ({})", model.frames[f].var, role);
  }
  return s;
}

std::string wrap_expression(const std::string& text, size_t indent, size_t width) {
  std::vector<std::string> pieces;  // each starts with " + " or " - " but the first
  size_t start = 0;
  std::vector<bool> call;  // open parentheses: of a function call (never broken inside) or a group
  int calls = 0;
  for (size_t i = 0; i + 2 < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '(') {
      const bool f = i > 0 && (std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_');
      call.push_back(f);
      calls += f;
    } else if (ch == ')' && !call.empty()) {
      calls -= call.back();
      call.pop_back();
    } else if (i > 0 && calls == 0 && ch == ' ' && (text[i + 1] == '+' || text[i + 1] == '-') && text[i + 2] == ' ') {
      pieces.push_back(text.substr(start, i - start));
      start = i;
    }
  }
  pieces.push_back(text.substr(start));
  std::string out, line;
  for (const std::string& p : pieces) {  // every line starts at `indent` (the first after its label)
    if (!line.empty() && indent + line.size() + p.size() > width) {
      out += line + "\n" + std::string(indent, ' ');
      line = p.substr(1);  // the continuation starts with the sign
    } else {
      line += p;
    }
  }
  return out + line;
}

std::vector<double> row_major(const Pose<double>& T) {
  std::vector<double> v;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) v.push_back(T.R(i, j));
    v.push_back(T.p[i]);
  }
  for (double x : {0.0, 0.0, 0.0, 1.0}) v.push_back(x);
  for (double& x : v)
    if (std::abs(x) < 5e-16) x = 0;
  return v;
}

std::string check_text(const Model& m, const ExplicitOptions& eo) {
  std::string o;
  o += fmt::format("{} ({})\n", m.name, m.file);
  o += fmt::format("gravity: [{}, {}, {}] m/s^2 in frame 0\n", num(m.gravity.x), num(m.gravity.y), num(m.gravity.z));
  int nfixed = 0;
  for (size_t j = 1; j < m.frames.size(); ++j) nfixed += m.frames[j].type == JointType::Fixed;
  o += fmt::format("\nframes: {} ({}, {} fixed)\n", m.frames.size() - 1, counted(m.n(), "joint"), nfixed);
  o += fmt::format("  {:>3} {:>4}  {:<9} {:<8} {:<6}  beta, b, alpha, a, theta, d, offset\n", "id", "pred", "joint",
                   "var", "active");
  for (size_t j = 1; j < m.frames.size(); ++j) {
    const Frame& f = m.frames[j];
    std::string par;
    for (const Param* p : {&f.beta, &f.b, &f.alpha, &f.a, &f.theta, &f.d, &f.offset})
      par += (par.empty() ? "" : ", ") + expr_text(*p);
    std::string extra = f.closes >= 0 ? fmt::format("  closes {}", f.closes) : "";
    o += fmt::format("  {:>3} {:>4}  {:<9} {:<8} {:<6}  {}{}\n", f.id, f.pred, joint_name(f.type), f.var,
                     f.type == JointType::Fixed ? "" : (f.active ? "yes" : "no"), par, extra);
  }
  double mass = 0;
  for (const Body& b : m.bodies) mass += b.standard[9];
  if (m.payload) mass += m.payload->standard[9];
  o += fmt::format("\nbodies: {} (total mass {} kg{})\n", m.bodies.size(), num(mass),
                   m.payload ? ", payload included" : "");
  for (const Body& b : m.bodies) {
    const auto& X = b.standard;
    const double M = X[9];
    o += fmt::format("  frame {:>2}  {:<16} m = {:>8} kg  com = [{}, {}, {}] m\n", b.frame, b.name, num(M),
                     M > 0 ? num(X[6] / M) : "-", M > 0 ? num(X[7] / M) : "-", M > 0 ? num(X[8] / M) : "-");
  }
  if (m.payload) {
    const auto& X = m.payload->standard;
    const double M = X[9];
    o += fmt::format("  payload '{}' on frame {}: m = {} kg  com = [{}, {}, {}] m (added to that frame's body)\n",
                     m.payload->name, m.payload->frame, num(M), M > 0 ? num(X[6] / M) : "-",
                     M > 0 ? num(X[7] / M) : "-", M > 0 ? num(X[8] / M) : "-");
  }
  if (!m.drives.empty()) {
    o += fmt::format("\ndrives: {}\n", m.drives.size());
    for (const Drive& d : m.drives)
      o += fmt::format("  {:<8} gear ratio {}, rotor inertia {} kg m^2 (reflected IA = {}), viscous {}, Coulomb {}\n",
                       m.coord_name[d.coord], num(d.gear_ratio), num(d.rotor_inertia),
                       num(d.gear_ratio * d.gear_ratio * d.rotor_inertia), num(d.viscous), num(d.coulomb));
  }
  if (!m.springs.empty()) {
    o += fmt::format("\nsprings: {}\n", m.springs.size());
    for (const Spring& sp : m.springs) {
      auto end = [&](const SpringEnd& e) {
        return fmt::format("frame {} [{}, {}, {}]", e.frame, num(e.point.x), num(e.point.y), num(e.point.z));
      };
      o += fmt::format("  {:<12} from {} to {}, length {} m at the reference\n", sp.name, end(sp.from), end(sp.to),
                       num(sp.length_ref));
      if (sp.law == Spring::Law::Linear)
        o += fmt::format("               linear: stiffness {} N/m, free length {} m (force {} N at the reference, "
                         "pulling when positive)\n",
                         num(sp.stiffness), num(sp.free_length), num(sp.stiffness * (sp.length_ref - sp.free_length)));
      else
        o +=
            fmt::format("               gas: {} N at {} m, area {} m^2, volume {} m^3, exponent {} (pushes {} N at the "
                        "reference)\n",
                        num(sp.force), num(sp.reference_length), num(sp.area), num(sp.volume), num(sp.exponent),
                        num(sp.force * gas_force_shape(sp, sp.length_ref)));
    }
  }
  std::string q1, q2;
  for (int i = 0; i < m.n(); ++i)
    (i < m.n_active ? q1 : q2) += (((i < m.n_active ? q1 : q2).empty()) ? "" : ", ") + m.coord_name[i];
  o += fmt::format("\ncoordinates: {} active q1 = ({}), {} passive q2 = ({})\n", m.n_active, q1, m.n_passive, q2);
  o += fmt::format("\nloops: {}\n", m.loops.size());
  for (const Loop& L : m.loops) {
    o += fmt::format("  {}: ancestor frame {}\n", loop_title(L), L.ancestor);
    o += fmt::format("    joints: {}\n", loop_joints(m, L));
    if (L.planar)
      o += fmt::format(
          "    planar: all revolute axes parallel to n = [{}, {}, {}] (frame {}), 3 equations h_tx, h_ty, h_r\n",
          num(L.normal.x), num(L.normal.y), num(L.normal.z), L.ancestor);
    else o += "    spatial: joint axes not all parallel, 6 equations (position, orientation)\n";
    o += fmt::format("    type: {}", loop_class_name(L));
    if (!L.vertices.empty()) o += fmt::format("; pivots {}", vertex_list(m, L));
    o += "\n";
    if (!L.sides.empty()) {
      o += fmt::format("    sides: {}, {}, {}, {} m", num(L.sides[0]), num(L.sides[1]), num(L.sides[2]),
                       num(L.sides[3]));
      if (L.cls == LoopClass::Parallelogram)
        o += fmt::format(" (opposite sides equal within {:.2g} m)", L.parallelogram_mismatch);
      o += fmt::format("\n    Grashof: {}\n", L.grashof_detail);
    }
    o += fmt::format("    explicit: {}\n", explicit_description(m, L, eo));
  }
  if (!m.loops.empty()) {
    const int dof = m.n() - m.constraint_rank;
    o += fmt::format("\nmobility: {} constraint equations, {} independent (rank J), {} (rank J2 = {})"
                     " -> {} for {}: {}\n",
                     m.n_constraint_eq, m.constraint_rank, counted(m.n_passive, "passive coordinate"), m.passive_rank,
                     counted(dof, "degree of freedom", "degrees of freedom"), counted(m.n_active, "active coordinate"),
                     dof == m.n_active ? "ok" : "MISMATCH");
    o += fmt::format("explicit form (TE/DE): {}\n", explicit_form_problem(m, eo).empty()
                                                        ? "available for every loop"
                                                        : "not available (use --method ic)");
    o += "\nreference (closed by Newton):\n";
    for (int i = 0; i < m.n(); ++i) {
      const double dev = m.q_ref[i] - m.q_ref_given[i];
      o += fmt::format(
          "  {:<8} = {:>16}{}\n", m.coord_name[i], num(m.q_ref[i]),
          std::abs(dev) > 1e-7 ? fmt::format("   (file: {}, difference {:.2g})", num(m.q_ref_given[i]), dev) : "");
    }
  }
  std::string unused;
  for (const Constant& c : m.constants)
    if (!c.used) unused += (unused.empty() ? "" : ", ") + c.name;
  if (!unused.empty()) o += fmt::format("\nnote: constants not used by any frame: {}\n", unused);
  std::vector<std::string> warnings = model_warnings(m, eo);
  for (const std::string& w : workspace_warnings(m, eo)) warnings.push_back(w);
  for (const std::string& w : box_workspace_warnings(m, eo)) warnings.push_back(w);
  for (const std::string& w : singular_pose_warnings(m, eo)) warnings.push_back(w);
  if (warnings.empty()) o += "\nwarnings: none\n";
  else {
    o += fmt::format("\nwarnings: {}\n", warnings.size());
    for (const auto& w : warnings) o += "  warning: " + w + "\n";
  }
  return o;
}

nlohmann::json check_json(const Model& m, const ExplicitOptions& eo) {
  using nlohmann::json;
  json j;
  j["name"] = m.name;
  j["file"] = m.file;
  j["gravity"] = {m.gravity.x, m.gravity.y, m.gravity.z};
  json frames = json::array();
  for (size_t k = 1; k < m.frames.size(); ++k) {
    const Frame& f = m.frames[k];
    json fj = {{"id", f.id}, {"pred", f.pred}, {"joint", joint_name(f.type)}};
    if (f.type != JointType::Fixed) {
      fj["var"] = f.var;
      fj["active"] = f.active;
    }
    if (f.closes >= 0) fj["closes"] = f.closes;
    frames.push_back(fj);
  }
  j["frames"] = frames;
  json bodies = json::array();
  for (const Body& b : m.bodies) bodies.push_back({{"frame", b.frame}, {"name", b.name}, {"standard", b.standard}});
  j["bodies"] = bodies;
  if (m.payload)
    j["payload"] = {{"frame", m.payload->frame}, {"name", m.payload->name}, {"standard", m.payload->standard}};
  json drives = json::array();
  for (const Drive& d : m.drives)
    drives.push_back({{"coord", m.coord_name[d.coord]},
                      {"gear_ratio", d.gear_ratio},
                      {"rotor_inertia", d.rotor_inertia},
                      {"viscous", d.viscous},
                      {"coulomb", d.coulomb}});
  j["drives"] = drives;
  if (!m.springs.empty()) {
    json springs = json::array();
    for (const Spring& sp : m.springs) {
      json sj = {{"name", sp.name},
                 {"law", sp.law == Spring::Law::Linear ? "linear" : "gas"},
                 {"from", {{"frame", sp.from.frame}, {"point", {sp.from.point.x, sp.from.point.y, sp.from.point.z}}}},
                 {"to", {{"frame", sp.to.frame}, {"point", {sp.to.point.x, sp.to.point.y, sp.to.point.z}}}},
                 {"length_at_reference", sp.length_ref}};
      if (sp.law == Spring::Law::Linear) {
        sj["stiffness"] = sp.stiffness;
        sj["free_length"] = sp.free_length;
      } else {
        sj["force"] = sp.force;
        sj["reference_length"] = sp.reference_length;
        sj["area"] = sp.area;
        sj["volume"] = sp.volume;
        sj["exponent"] = sp.exponent;
      }
      springs.push_back(sj);
    }
    j["springs"] = springs;
  }
  json act = json::array(), pas = json::array();
  for (int i = 0; i < m.n(); ++i) (i < m.n_active ? act : pas).push_back(m.coord_name[i]);
  j["active"] = act;
  j["passive"] = pas;
  json loops = json::array();
  for (const Loop& L : m.loops) {
    json lj = {{"index", L.index + 1},
               {"closing", L.closing},
               {"target", L.target},
               {"ancestor", L.ancestor},
               {"joints", L.joint_frames},
               {"planar", L.planar},
               {"equations", L.n_eq},
               {"type", loop_class_name(L)},
               {"explicit", plan_kind(explicit_plan(L, eo))},
               {"explicit_detail", explicit_description(m, L, eo)}};
    if (L.planar) lj["normal"] = {L.normal.x, L.normal.y, L.normal.z};
    if (!L.sides.empty()) {
      lj["sides"] = L.sides;
      lj["grashof"] = grashof_name(L.grashof);
    }
    loops.push_back(lj);
  }
  j["loops"] = loops;
  j["mobility"] = {
      {"equations", m.n_constraint_eq},   {"rank", m.constraint_rank},
      {"passive", m.n_passive},           {"passive_rank", m.passive_rank},
      {"dof", m.n() - m.constraint_rank}, {"ok", m.loops.empty() || m.n() - m.constraint_rank == m.n_active}};
  j["explicit"] = explicit_form_problem(m, eo).empty();
  json ref = json::object();
  for (int i = 0; i < m.n(); ++i) ref[m.coord_name[i]] = m.q_ref[i];
  j["reference"] = ref;
  json unused = json::array();
  for (const Constant& c : m.constants)
    if (!c.used) unused.push_back(c.name);
  j["unused_constants"] = unused;
  std::vector<std::string> warnings = model_warnings(m, eo);
  for (const std::string& w : workspace_warnings(m, eo)) warnings.push_back(w);
  for (const std::string& w : box_workspace_warnings(m, eo)) warnings.push_back(w);
  for (const std::string& w : singular_pose_warnings(m, eo)) warnings.push_back(w);
  j["warnings"] = warnings;
  return j;
}

}  // namespace loopdyn::cli
