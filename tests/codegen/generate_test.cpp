// The generated straight-line programs against the numeric library, for every shipped robot and
// fixture and for every loop formulation. Independent checks: the library computes the closed
// chain numerically (TE/IC kinematics, W by jets or B = -J2^-1 J1, RNEA in double, Y X with
// all standard parameters), the programs were traced once at the reference and are evaluated at
// 1000 other random states with random parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "codegen/library_check.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "loopdyn/dynamics/closed_chain.hpp"
#include "loopdyn/kinematics/explicit_constraints.hpp"
#include "support/parallelogram_stack.hpp"
#include "support/test_support.hpp"

namespace loopdyn::test {
namespace {

using codegen::GeneratedCode;
using codegen::LoopMethod;

class Codegen : public RobotFileTest {
 protected:
  void SetUp() override {
    RobotFileTest::SetUp();
    if (HasFatalFailure() || IsSkipped()) return;
    if (!model_.has_explicit) GTEST_SKIP() << "no explicit form (see NoExplicitFormIsAnInputError)";
    if (!model_.springs.empty()) GTEST_SKIP() << "springs: generate_code refuses them (springs_refusal_test.cpp)";
    base_ = symbolic_base_parameters(model_, GravityCase::File);
  }

  /// The uniform formulations this model has.
  std::vector<std::vector<LoopMethod>> formulations() const {
    std::vector<std::vector<LoopMethod>> f;
    for (LoopMethod u : {LoopMethod::Identities, LoopMethod::Circles, LoopMethod::Implicit}) {
      std::vector<LoopMethod> m;
      bool ok = true;
      for (const Loop& l : model_.loops) {
        if (u == LoopMethod::Identities && l.plan.kind != ExplicitPlan::Kind::Parallelogram)
          m.push_back(LoopMethod::Circles);
        else m.push_back(u);
        if (u == LoopMethod::Implicit && !(l.planar && l.solves.size() == 3)) ok = false;
      }
      if (ok && std::find(f.begin(), f.end(), m) == f.end()) f.push_back(m);
    }
    return f;
  }

  GeneratedCode generate(const std::vector<LoopMethod>& loops) const {
    codegen::CodegenOptions o;
    o.loops = loops;
    o.base = &base_;
    return codegen::generate_code(model_, o);
  }

  BaseParameterSet base_;
};

TEST_P(Codegen, ProgramsEqualTheLibraryAtRandomStates) {
  for (const auto& loops : formulations()) {
    std::string label;
    for (LoopMethod m : loops) label += std::string(label.empty() ? "" : ",") + codegen::loop_method_name(m);
    SCOPED_TRACE("formulation " + label);
    const GeneratedCode g = generate(loops);
    const Evaluate slp = [&](const std::string& fn, const std::vector<std::vector<double>>& in) {
      return codegen::evaluate(g.program(fn), in);
    };
    check_against_library(model_, g.base, slp, GetParam() + " " + label);
  }
}

TEST_P(Codegen, TracePointValuesReproduceTheEvaluation) {
  // The graph's own trace values (computed while tracing, operation by operation) and a fresh
  // evaluation of the program at the same inputs agree exactly: evaluation follows the graph.
  const GeneratedCode g = generate({});
  for (const codegen::Program& p : g.programs) {
    std::vector<std::vector<double>> inputs(p.inputs.size());
    for (size_t n = 0; n < p.graph->nodes().size(); ++n) {
      const codegen::Node& node = p.graph->nodes()[n];
      if (node.op != codegen::Op::Input) continue;
      const codegen::InputRef& in = p.graph->inputs()[static_cast<size_t>(node.input)];
      auto& a = inputs[static_cast<size_t>(in.array)];
      if (a.size() <= static_cast<size_t>(in.index)) a.resize(static_cast<size_t>(in.index) + 1);
      a[static_cast<size_t>(in.index)] = node.value;
    }
    const auto out = codegen::evaluate(p, inputs);
    for (size_t o = 0; o < out.size(); ++o)
      for (size_t k = 0; k < out[o].size(); ++k)
        EXPECT_EQ(out[o][k], p.graph->node(p.output_nodes[o][k]).value)
            << p.function << " output " << o << "[" << k << "]";
  }
}

TEST_P(Codegen, ChosenFormulationIsTheCheapestTraced) {
  const GeneratedCode g = generate({});
  ASSERT_FALSE(g.variants.empty());
  const codegen::OpCount used = codegen::count_ops(g.program("feedforward"));
  for (const codegen::Variant& v : g.variants) {
    EXPECT_LE(used.add_mul(), v.feedforward.add_mul()) << v.name;
    if (v.loops == g.loops) EXPECT_EQ(v.feedforward.add_mul(), used.add_mul()) << v.name;
  }
  EXPECT_GE(g.combinations, static_cast<int>(g.variants.size()) - 1);
}

/// The op counts of every generated function.
std::vector<codegen::OpCount> counts(const GeneratedCode& g) {
  std::vector<codegen::OpCount> c;
  for (const codegen::Program& p : g.programs) c.push_back(codegen::count_ops(p));
  return c;
}

void expect_same_counts(const GeneratedCode& local, const GeneratedCode& all, const std::string& what) {
  const auto a = counts(local), b = counts(all);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].add_mul(), b[k].add_mul()) << what << " " << local.programs[k].function;
    EXPECT_EQ(a[k].fcn, b[k].fcn) << what << " " << local.programs[k].function;
    EXPECT_EQ(a[k].div, b[k].div) << what << " " << local.programs[k].function;
  }
}

// The loop-by-loop search (forced with exhaustive_limit 0) reaches the optimum of tracing every
// combination, for every function, on every robot; it traces at most 4 per loop + 1.
TEST_P(Codegen, LocalSearchFindsTheExhaustiveOptimum) {
  codegen::CodegenOptions local, all;
  local.base = all.base = &base_;
  local.exhaustive_limit = 0;
  all.exhaustive_limit = 1 << 20;
  const GeneratedCode a = codegen::generate_code(model_, local), b = codegen::generate_code(model_, all);
  expect_same_counts(a, b, GetParam());
  const auto loops = static_cast<int>(model_.loops.size());
  EXPECT_LE(a.combinations, 4 * loops + 1);
  int product = 1;
  for (const Loop& l : model_.loops)
    product *= l.plan.kind == ExplicitPlan::Kind::Parallelogram ? 3 : (l.planar ? 2 : 1);
  EXPECT_LE(b.combinations, product);
}

TEST_P(Codegen, GenerationIsDeterministic) {
  const GeneratedCode a = generate({}), b = generate({});
  codegen::EmitOptions o;
  o.id = "robot";
  for (size_t i = 0; i < a.programs.size(); ++i) {
    EXPECT_EQ(codegen::emit_c_source(a.programs[i], o), codegen::emit_c_source(b.programs[i], o));
    EXPECT_EQ(codegen::emit_st(a.programs[i], o), codegen::emit_st(b.programs[i], o));
    EXPECT_EQ(codegen::emit_octave(a.programs[i], o), codegen::emit_octave(b.programs[i], o));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, Codegen, testing::ValuesIn(robot_files()), param_name);

TEST(CodegenErrors, NoExplicitFormIsAnInputError) {
  const std::string msg =
      input_error_of([] { codegen::generate_code(load_model(source_path("tests/data/bennett.yaml"))); },
                     "code generation for the Bennett linkage");
  EXPECT_NE(msg.find("explicit solution"), std::string::npos) << msg;
  EXPECT_NE(msg.find("loop 1"), std::string::npos) << msg;
}

TEST(CodegenErrors, IdentitiesOnANonParallelogramAreRefused) {
  codegen::CodegenOptions o;
  o.loops = {LoopMethod::Identities};
  const std::string msg = input_error_of(
      [&] { codegen::generate_code(load_model(source_path("robots/fourbar.yaml")), o); }, "identities on a four-bar");
  EXPECT_NE(msg.find("not a parallelogram"), std::string::npos) << msg;
}

// The stack of N parallelograms: beyond 27 combinations (N = 4: 81) the default generation searches
// loop by loop; it reaches the exhaustive optimum and traces far fewer formulations.
TEST(CodegenSearch, StackOfParallelogramsSearchedLoopByLoop) {
  for (int n = 2; n <= 4; ++n) {
    const Model m = load_model_from_string(parallelogram_stack_yaml(n), fmt::format("stack_{}.yaml", n));
    const BaseParameterSet base = symbolic_base_parameters(m, GravityCase::File);
    codegen::CodegenOptions dflt, all;
    dflt.base = all.base = &base;
    all.exhaustive_limit = 1 << 20;
    const GeneratedCode a = codegen::generate_code(m, dflt), b = codegen::generate_code(m, all);
    expect_same_counts(a, b, fmt::format("stack of {}", n));
    const int exhaustive = n == 2 ? 9 : (n == 3 ? 27 : 81);
    EXPECT_EQ(b.combinations, exhaustive);
    if (n <= 3) EXPECT_EQ(a.combinations, exhaustive) << "at most 27 combinations are all traced";
    else EXPECT_LE(a.combinations, 4 * n + 1) << "loop by loop";
    for (LoopMethod l : a.loops) EXPECT_EQ(l, LoopMethod::Identities) << "stack of " << n;
  }
}

TEST(CodegenOps, Kr700paFeedforwardWithinTheGoal) {
  // Issue goal: at most 600 additions + multiplications (public toolbox: 1210 at best).
  const GeneratedCode g = codegen::generate_code(load_model(source_path("robots/kr700pa.yaml")));
  const codegen::OpCount c = codegen::count_ops(g.program("feedforward"));
  EXPECT_LE(c.add_mul(), 600) << "add " << c.add << " mul " << c.mul;
  EXPECT_EQ(c.div, 0);
}

}  // namespace
}  // namespace loopdyn::test
