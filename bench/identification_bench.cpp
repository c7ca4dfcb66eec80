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
///
/// Goals of issue 11 on the 2-core CI machine: wls under 1 s, consistent under 5 s, excite under
/// 60 s. The recording is simulated once, before the first timed call. Run:
/// ./build/bench/loopdyn_bench_identification (or bash scripts/bench.sh identification).

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include "loopdyn/build/load_model.hpp"
#include "loopdyn/identification/excitation.hpp"
#include "loopdyn/identification/identify.hpp"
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
BENCHMARK(Excite)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
