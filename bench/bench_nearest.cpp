// Google Benchmark of the nearest-sample searches between the surface samples of two
// consecutive phases of the example heart (labels at 0.39 x 0.39 x 5 mm), both directions, as
// tracking and the cycle partition's carry search them: on the bucket grid
// (sequence/nearest_grid), and walked along the Delaunay graph of the samples
// (sequence/nearest_walk, which the pipeline uses: it has the graph); and the grid's
// construction alone; and the region image's nearest-sample labels (regions/volumes) of a
// heart phase's voxels. The counter `checksum` sums the indices (labels) found, so that a faster
// search can be seen to find the same samples; `same` is 1 when the walk found what the grid did.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>

#include "io/image_io.hpp"
#include "regions/volumes.hpp"
#include "sequence/nearest_grid.hpp"
#include "sequence/nearest_walk.hpp"
#include "surface/labels.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace {

using namespace rvmedial;

const TriangleMesh& heart_surface(int phase) {
  static const std::vector<TriangleMesh> s = [] {
    std::vector<TriangleMesh> out;
    for (const char* f : {"phase_000.nii.gz", "phase_001.nii.gz"})
      out.push_back(surface(io::read_label_phases(
                                std::string(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/") + f)
                                .front())
                        .mesh);
    return out;
  }();
  return s[static_cast<std::size_t>(phase)];
}

void BM_NearestBetweenTwoHeartPhases(benchmark::State& state) {
  const RowMatrix3d &a = heart_surface(0).vertices, &b = heart_surface(1).vertices;
  double checksum = 0;
  for (auto _ : state) {
    const std::vector<int> ab = nearest_points(a, b), ba = nearest_points(b, a);
    checksum =
        std::accumulate(ab.begin(), ab.end(), 0.0) + std::accumulate(ba.begin(), ba.end(), 0.0);
  }
  state.counters["queries"] = static_cast<double>(a.rows() + b.rows());
  state.counters["checksum"] = checksum;
}
BENCHMARK(BM_NearestBetweenTwoHeartPhases)->Unit(benchmark::kMillisecond);

const DelaunayGraph& heart_graph(int phase) {
  static const std::vector<DelaunayGraph> g = {delaunay_graph(heart_surface(0).vertices),
                                               delaunay_graph(heart_surface(1).vertices)};
  return g[static_cast<std::size_t>(phase)];
}

void BM_NearestWalkBetweenTwoHeartPhases(benchmark::State& state) {
  const RowMatrix3d &a = heart_surface(0).vertices, &b = heart_surface(1).vertices;
  const DelaunayGraph &ga = heart_graph(0), &gb = heart_graph(1);
  double checksum = 0;
  for (auto _ : state) {
    const std::vector<int> ab = nearest_points(a, b, gb), ba = nearest_points(b, a, ga);
    checksum =
        std::accumulate(ab.begin(), ab.end(), 0.0) + std::accumulate(ba.begin(), ba.end(), 0.0);
  }
  state.counters["same"] = nearest_points(a, b) == nearest_points(a, b, gb) &&
                           nearest_points(b, a) == nearest_points(b, a, ga);
  state.counters["checksum"] = checksum;
}
BENCHMARK(BM_NearestWalkBetweenTwoHeartPhases)->Unit(benchmark::kMillisecond);

// The region image's labels: each voxel of a heart phase's RV (as read, 0.39 x 0.39 x 5 mm)
// takes the label of its nearest surface sample (here the sample's index mod 7).
void BM_NearestSampleLabelsHeartPhase(benchmark::State& state) {
  static const LabelImage rv =
      select_label(
          io::read_label_phases(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz")
              .front())
          .mask;
  std::vector<std::uint8_t> mask(rv.voxels.size());
  for (std::size_t v = 0; v < mask.size(); ++v) mask[v] = rv.voxels[v] != 0;
  const TriangleMesh& surface = heart_surface(0);
  std::vector<int> label(static_cast<std::size_t>(surface.vertices.rows()));
  for (std::size_t i = 0; i < label.size(); ++i) label[i] = static_cast<int>(i % 7);
  double checksum = 0;
  for (auto _ : state) {
    const std::vector<int> out =
        nearest_sample_labels(rv, mask, surface.vertices, heart_graph(0), label);
    checksum = std::accumulate(out.begin(), out.end(), 0.0);
  }
  state.counters["voxels"] = static_cast<double>(std::count(mask.begin(), mask.end(), 1));
  state.counters["checksum"] = checksum;
}
BENCHMARK(BM_NearestSampleLabelsHeartPhase)->Unit(benchmark::kMillisecond);

void BM_NearestGridBuild(benchmark::State& state) {
  const RowMatrix3d& a = heart_surface(0).vertices;
  for (auto _ : state) {
    const NearestGrid g(a);
    benchmark::DoNotOptimize(g.cube_mm());
  }
}
BENCHMARK(BM_NearestGridBuild)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
