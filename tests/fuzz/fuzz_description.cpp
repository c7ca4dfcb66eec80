// libFuzzer target: the description loader (YAML, the expression parser, the model build with its
// loop closure). Any input must end in a model or in loopdyn's InputError / NumericalError: an
// "internal error" (std::logic_error), another exception, a crash or a sanitizer report is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // 4 kB cover every construct of the format; larger inputs only make runs slower (a long chain's
  // symbolic geometry: some 50 frames fit), which is the business of the loader's size limit and of
  // the base-parameter size check, not of the fuzzer (libFuzzer's -timeout would report it).
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const loopdyn::Model m = loopdyn::load_model_from_string(text, "fuzz.yaml");
    (void)m;
  } catch (const loopdyn::InputError&) {
  } catch (const loopdyn::NumericalError&) {
  }
  return 0;
}
