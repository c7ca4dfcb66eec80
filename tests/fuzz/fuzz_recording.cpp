// libFuzzer target: the CSV recording reader (identification/recording.hpp) for the lifting
// four-bar (one active coordinate, two columns t and phi plus tau_phi; the reader's delimiter
// detection, number parsing, gap check and resampling). Any input must end in a recording or in an
// InputError.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/model/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 65536) return 0;
  static const loopdyn::Model model = loopdyn::load_model(LOOPDYN_SOURCE_DIR "/robots/lifting_fourbar.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const bool torques : {true, false}) {
    loopdyn::RecordingOptions o;
    o.torques = torques;
    try {
      const loopdyn::Recording r = loopdyn::parse_recording_csv(model, text, "fuzz.csv", o);
      // what the reader returns is finite (the identification relies on it)
      for (double t : r.t)
        if (!std::isfinite(t)) throw std::logic_error("parse_recording_csv returned a non-finite time");
      if (!r.q.allFinite() || !r.tau.allFinite())
        throw std::logic_error("parse_recording_csv returned a non-finite position or torque");
    } catch (const loopdyn::InputError&) {
    }
  }
  return 0;
}
