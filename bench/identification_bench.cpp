/// \file identification_bench.cpp
/// What it measures: the commissioning loop's computations on the KR 700 PA type.
///
///   Identify/wls          identify() by WLS on a simulated recording of 100 000 samples (100 s at
///                         1 kHz of a Fourier excitation; positions only, quantised to 20 bits per
///                         turn, 1 % torque noise, viscous and Coulomb friction): preprocessing
///                         (filter, derivatives, decimation, the loops and the regressor at every
///                         kept sample) and the estimate with its statistics
///   Identify/consistent   the same by the physically consistent estimate (the SDP on top)
///   Excite                design_excitation() with its defaults (4 starts of NLopt SBPLX)
///   MotorSide             tests/data/kr700pa_coupled_axis3.yaml (the axis-3 motor turns with axis 2):
///                         100 000 samples of a motor-side recording (motor angles of 20-bit encoders,
///                         motor torques with 1 % noise, as CSV text in memory), per iteration
///                         read_joint:  parse_recording_csv of the same samples on the joint side
///                         read_motor:  parse_recording_csv of the motor side (parsing and the
///                                      conversion q1 = G^-1 theta + zero, tau1 = G^T tau_m)
///                         identify:    identify() by WLS on the recording read
///                         counters: the three times (ms; the fastest of 3 interleaved reads per side
///                         and iteration, of the identifies: the machine is shared) and the ratios
///                         conversion = (read_motor - read_joint) / identify, read = read_motor / identify
///
/// Goals of issue 11 on the 2-core CI machine: wls under 1 s, consistent under 5 s, excite under
/// 60 s; of issue 21: the conversion costs under 10 % of identify. The recordings are simulated once,
/// before the first timed call. Run:
/// ./build/bench/loopdyn_bench_identification (or bash scripts/bench.sh identification).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/excitation.hpp"
#include "loopdyn/identification/identify.hpp"
#include "loopdyn/identification/recording.hpp"
#include "loopdyn/identification/simulate.hpp"
#include "loopdyn/regressor/symbolic_base.hpp"
#include "loopdyn/study/trajectories.hpp"

namespace {

using namespace loopdyn;

const std::string kRobot = std::string(LOOPDYN_SOURCE_DIR) + "/robots/kr700pa.yaml";

struct Data {
  Model model;
  BaseParameterSet base;
  Recording recording;
};

const Data& data() {
  static const Data d = [] {
    Data x{load_model(kRobot), {}, {}};
    x.base = symbolic_base_parameters(x.model, GravityCase::File);
    study::FourierOptions fo;
    fo.dt = 1e-3;
    fo.period = 100;
    const study::Trajectory tr = study::fourier_excitation(x.model, 3, fo);
    Recording motion = motion_recording(tr, 100000);
    motion.file = "fourier excitation";
    SimulationNoise n;
    n.torque_noise = 0.01;
    n.quantization = 2 * M_PI / (1 << 20);
    n.viscous = {40, 55, 70, 85};
    n.coulomb = {60, 80, 100, 120};
    x.recording = simulate_recording(x.model, standard_parameters(x.model).values, motion, n);
    return x;
  }();
  return d;
}

void Identify(benchmark::State& state, EstimationMethod method) {
  const Data& d = data();
  IdentificationOptions o;
  o.method = method;
  int used = 0;
  for (auto _ : state) {
    const IdentificationResult r = identify(d.model, d.base, d.recording, o);
    used = r.samples_used;
    benchmark::DoNotOptimize(r.theta.data());
  }
  state.counters["samples"] = static_cast<double>(d.recording.samples());
  state.counters["used"] = used;
}

/// The coupled KR 700 PA type and its recording as CSV text on both sides.
struct MotorData {
  Model model;
  BaseParameterSet base;
  std::string joint_text, motor_text;
  int samples = 0;
};

const MotorData& motor_data() {
  static const MotorData d = [] {
    MotorData x{load_model(std::string(LOOPDYN_SOURCE_DIR) + "/tests/data/kr700pa_coupled_axis3.yaml"), {}, {}, {}, 0};
    x.base = symbolic_base_parameters(x.model, GravityCase::File);
    study::FourierOptions fo;
    fo.dt = 1e-3;
    fo.period = 100;
    Recording motion = motion_recording(study::fourier_excitation(x.model, 3, fo), 100000);
    motion.file = "fourier excitation";
    SimulationNoise n;
    n.torque_noise = 0.01;
    n.quantization = 2 * M_PI / (1 << 20);  // 20-bit motor encoders
    n.motor_side = true;
    const Recording r = simulate_recording(x.model, standard_parameters(x.model).values, motion, n);
    std::ostringstream joint, motor;
    write_recording_csv(x.model, r, joint, RecordingColumns{false, false});
    write_recording_csv(x.model, r, motor, RecordingColumns{false, true});
    x.joint_text = joint.str();
    x.motor_text = motor.str();
    x.samples = r.samples();
    return x;
  }();
  return d;
}

void MotorSide(benchmark::State& state) {
  const MotorData& d = motor_data();
  using clock = std::chrono::steady_clock;
  const auto ms = [](clock::duration t) { return std::chrono::duration<double, std::milli>(t).count(); };
  // the fastest of interleaved reads of either side (the machine is shared: the minimum is the
  // cost, the rest other processes and the allocator), identify once per iteration
  double joint_ms = 1e300, motor_ms = 1e300, identify_ms = 1e300;
  IdentificationOptions o;
  o.method = EstimationMethod::WLS;
  const auto timed = [&](const std::string& text, const char* file) {
    const auto t0 = clock::now();
    const Recording r = parse_recording_csv(d.model, text, file);
    benchmark::DoNotOptimize(r.q.data());
    return ms(clock::now() - t0);
  };
  for (auto _ : state) {
    for (int k = 0; k < 3; ++k) {
      motor_ms = std::min(motor_ms, timed(d.motor_text, "motor.csv"));
      joint_ms = std::min(joint_ms, timed(d.joint_text, "joint.csv"));
    }
    const Recording motor = parse_recording_csv(d.model, d.motor_text, "motor.csv");
    const auto t0 = clock::now();
    const IdentificationResult r = identify(d.model, d.base, motor, o);
    identify_ms = std::min(identify_ms, ms(clock::now() - t0));
    benchmark::DoNotOptimize(r.theta.data());
  }
  state.counters["samples"] = d.samples;
  state.counters["read_joint_ms"] = joint_ms;
  state.counters["read_motor_ms"] = motor_ms;
  state.counters["identify_ms"] = identify_ms;
  state.counters["conversion"] = (motor_ms - joint_ms) / identify_ms;
  state.counters["read"] = motor_ms / identify_ms;
}

void Excite(benchmark::State& state) {
  const Data& d = data();
  double condition = 0;
  for (auto _ : state) {
    const Excitation ex = design_excitation(d.model);
    condition = ex.optimised.condition;
  }
  state.counters["condition"] = condition;
}

BENCHMARK_CAPTURE(Identify, wls, EstimationMethod::WLS)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(Identify, consistent, EstimationMethod::Consistent)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(MotorSide)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(Excite)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
