// libFuzzer target: the MATLAB recording reader (identification/recording.hpp, read_recording of a
// .mat file through libmatio) for the lifting four-bar: the file checks before libmatio sees the
// file (text, truncation, sizes), the variables' classes, shapes and lengths, and the resampling
// after. Any input must end in a recording with finite, increasing times or in an InputError.
//
// libmatio reads from a file: each input is written to a file of this process's own in the
// temporary directory. Inputs with the header of a v7.3 file (an HDF5 file behind a 512-byte user
// block) are not fuzzed: their content is parsed by HDF5, a library outside loopdyn that does not
// claim to withstand corrupt files (the reader's own checks on such files are in
// tests/identification/recording_test.cpp); the v7.3 seeds still run in the corpus replay.

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/model/errors.hpp"

namespace {

/// A v7.3 header: the version 0x0200 at bytes 124-125 (either byte order; "IM" or "MI" after it).
bool is_v73(const uint8_t* data, size_t size) {
  if (size < 128) return false;
  const bool little = data[126] == 'I' && data[127] == 'M', big = data[126] == 'M' && data[127] == 'I';
  return (little && data[124] == 0x00 && data[125] == 0x02) || (big && data[124] == 0x02 && data[125] == 0x00);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 65536) return 0;
  static const loopdyn::Model model = loopdyn::load_model(LOOPDYN_SOURCE_DIR "/robots/lifting_fourbar.yaml");
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("loopdyn_fuzz_mat_" + std::to_string(::getpid()) + ".mat");
#ifdef LOOPDYN_FUZZ_REPLAY
  const bool replay = true;
#else
  const bool replay = false;
#endif
  if (!replay && is_v73(data, size)) return 0;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("fuzz_mat: cannot write " + path.string());
  }
  for (const bool torques : {true, false}) {
    loopdyn::RecordingOptions o;
    o.torques = torques;
    try {
      const loopdyn::Recording r = loopdyn::read_recording(model, path.string(), o);
      // what the reader returns is finite and increasing in time (the identification relies on it)
      for (Eigen::Index k = 0; k < r.t.size(); ++k)
        if (!std::isfinite(r.t[k]) || (k > 0 && !(r.t[k] > r.t[k - 1])))
          throw std::logic_error("read_recording returned non-finite or non-increasing times");
      if (!r.q.allFinite() || !r.tau.allFinite())
        throw std::logic_error("read_recording returned a non-finite position or torque");
    } catch (const loopdyn::InputError&) {
    }
  }
  std::filesystem::remove(path);
  return 0;
}
