// Google Benchmark of one whole phase as a library call (pipeline::run_phase, the call the
// Python module makes), on the example heart's first phase, file read included. The Python
// module's overhead over it: scripts/bench-python.sh.
#include <benchmark/benchmark.h>

#include "io/phases.hpp"
#include "pipeline/phase.hpp"

namespace {

using namespace rvmedial;

constexpr const char* kPhase = RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz";

void BM_RunPhaseFile(benchmark::State& state) {
  benchmark::DoNotOptimize(pipeline::run_phase(std::move(io::read_phases(kPhase).front()), {}));
  for (auto _ : state) {
    io::PhaseData phase = std::move(io::read_phases(kPhase).front());
    benchmark::DoNotOptimize(pipeline::run_phase(std::move(phase), {}));
  }
}
BENCHMARK(BM_RunPhaseFile)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
