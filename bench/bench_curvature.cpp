// Google Benchmark of the curvature stage (smoothing within the sheets, then angle deficits)
// on the scaffold of one phase of the example heart (labels at 0.39 x 0.39 x 5 mm). The
// counter `checksum` hashes the smoothed positions, so that a faster smoothing can be seen to
// give the same result.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "curvature/curvature.hpp"
#include "io/image_io.hpp"
#include "medial/medial.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace {

using namespace rvmedial;

const Scaffold& heart_scaffold() {
  static const Scaffold s = [] {
    const LabelImage img =
        io::read_label_phases(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz")
            .front();
    const Surface surf = surface(img);
    return scaffold(medial(voronoi(surf.mesh), surf.mesh), surf.mesh);
  }();
  return s;
}

void BM_CurvatureHeartPhase(benchmark::State& state) {
  const Scaffold& s = heart_scaffold();
  CurvatureField f;
  for (auto _ : state) f = curvature(s);
  state.counters["vertices"] = static_cast<double>(f.mesh.vertices.rows());
  state.counters["rounds"] = f.rounds;
  // The smoothed positions' bits, hashed (FNV-1a), as a number under 10^6.
  std::uint64_t h = 1469598103934665603ull;
  const auto* bytes = reinterpret_cast<const unsigned char*>(f.mesh.vertices.data());
  for (std::size_t i = 0; i < sizeof(double) * static_cast<std::size_t>(f.mesh.vertices.size());
       ++i)
    h = (h ^ bytes[i]) * 1099511628211ull;
  state.counters["checksum"] = static_cast<double>(h % 1000000);
}
BENCHMARK(BM_CurvatureHeartPhase)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
