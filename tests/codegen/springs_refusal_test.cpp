// Code generation does not handle springs yet: a model with springs is refused with an
// InputError, never generated without them (the feedforward and gravity would silently lack the
// spring forces).

#include <gtest/gtest.h>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/codegen/generate.hpp"
#include "support/test_support.hpp"

namespace {

using namespace loopdyn;

TEST(CodegenSprings, ModelsWithSpringsAreRefused) {
  for (const char* file : {"robots/kr700pa_balanced.yaml", "tests/data/lifting_fourbar_springs.yaml"}) {
    const Model m = load_model(test::source_path(file));
    try {
      codegen::generate_code(m);
      ADD_FAILURE() << file << ": generated";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("error: code generation does not handle springs yet"), std::string::npos)
          << e.what();
    }
  }
  // the same robot without its spring generates
  Model bare = load_model(test::source_path("tests/data/lifting_fourbar_springs.yaml"));
  bare.springs.clear();
  EXPECT_NO_THROW(codegen::generate_code(bare));
}

}  // namespace
