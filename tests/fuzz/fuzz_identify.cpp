// libFuzzer target: the identification pipeline (identification/identify.hpp: preprocess, the
// estimators, validate) on small random recordings of the lifting four-bar, decoded from the bytes:
//   byte 0: samples N = 16 + b0 (16 .. 271); byte 1: sample period 10^-(b1 % 7) s (1 s .. 1 us);
//   byte 2: torque scale 10^(b2 % 61 - 30) N m; byte 3: method (ols, wls, consistent) and friction
//   terms (bits); byte 4: cutoff (0: the default, else b4 / 8 Hz); then per sample two 16-bit
//   words, the position within 1.6 times the coordinate's limit range about its centre and the
//   torque (the bytes repeat when they run out).
// Any input must end in a result with finite parameters (or NaN-free %sigma where finite) or in an
// InputError or NumericalError: an invalid_argument or logic_error from inside is a bug.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/identify.hpp"
#include "loopdyn/model/errors.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 9 || size > 4096) return 0;
  static const loopdyn::Model model = loopdyn::load_model(LOOPDYN_SOURCE_DIR "/robots/lifting_fourbar.yaml");
  static const loopdyn::BaseParameterSet base = loopdyn::symbolic_base_parameters(model, loopdyn::GravityCase::File);
  const auto byte = [&](size_t i) { return data[i % size]; };
  const int N = 16 + byte(0);
  const double dt = std::pow(10.0, -static_cast<double>(byte(1) % 7));
  const double scale = std::pow(10.0, static_cast<double>(byte(2) % 61) - 30);
  loopdyn::IdentificationOptions o;
  o.method = static_cast<loopdyn::EstimationMethod>(byte(3) % 3);
  o.friction = {(byte(3) & 8) != 0, (byte(3) & 16) != 0, (byte(3) & 32) != 0};
  o.preprocess.cutoff_hz = byte(4) / 8.0;
  const auto& lim = *model.limits[0];
  const double centre = 0.5 * (lim[0] + lim[1]), half = 0.8 * (lim[1] - lim[0]);
  loopdyn::Recording r;
  r.file = "fuzz.csv";
  r.t.resize(N);
  r.q.resize(N, 1);
  r.qd = Eigen::MatrixXd::Zero(N, 1);
  r.qdd = Eigen::MatrixXd::Zero(N, 1);
  r.tau.resize(N, 1);
  r.has_qd.assign(1, false);
  r.has_qdd.assign(1, false);
  for (int k = 0; k < N; ++k) {
    const size_t at = 5 + 4 * static_cast<size_t>(k);
    const auto word = [&](size_t i) { return static_cast<int16_t>(byte(i) | (byte(i + 1) << 8)); };
    r.t[k] = k * dt;
    r.q(k, 0) = centre + half * word(at) / 32768.0;
    r.tau(k, 0) = scale * word(at + 2) / 32768.0;
  }
  try {
    const loopdyn::IdentificationResult id = loopdyn::identify(model, base, r, o);
    if (!id.theta.allFinite()) throw std::logic_error("identify returned non-finite parameters");
    for (double s : id.std_rel)
      if (std::isnan(s)) throw std::logic_error("identify returned a NaN relative standard deviation");
    const loopdyn::Validation v = loopdyn::validate(model, id, r);
    for (double e : v.errors.all.rms)
      if (!std::isfinite(e)) throw std::logic_error("validate returned a non-finite error");
  } catch (const loopdyn::InputError&) {
  } catch (const loopdyn::NumericalError&) {
  }
  return 0;
}
