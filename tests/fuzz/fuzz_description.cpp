// libFuzzer target: the description loader (YAML, the expression parser, the model build with its
// loop closure). Any input must end in a model or in loopdyn's InputError / NumericalError: an
// "internal error" (std::logic_error), another exception, a crash or a sanitizer report is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/model/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // Descriptions of a few kB cover every construct; larger inputs only make runs slower (a long
  // chain's symbolic geometry), which the size limit of load_model governs, not the fuzzer.
  if (size > 16384) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const loopdyn::Model m = loopdyn::load_model_from_string(text, "fuzz.yaml");
    (void)m;
  } catch (const loopdyn::InputError&) {
  } catch (const loopdyn::NumericalError&) {
  }
  return 0;
}
