// Google Benchmark of the medial stage (Delaunay + labels + poles + umbrellas + selection +
// peel: voronoi() then medial()) against CGAL's bare Delaunay triangulation of the same
// samples, on ellipsoid surfaces (40 x 25 x 15 mm) of about 20k, 50k, 100k and 200k samples.
// The ratio medial / Delaunay per size is the figure to watch (BM_MedialOverDelaunay times
// the two side by side); scripts/bench-medial.sh runs each size in its own process and
// reports peak memory too.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <map>

#include "core/allocator.hpp"
#include "medial/medial.hpp"
#include "phantom/phantom.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace {

using namespace rvmedial;

// Samples per mm^-2 at 1 mm edges on this ellipsoid: 12.8k; edge = sqrt(12.8k / target).
const TriangleMesh& ellipsoid(int target_samples) {
  static std::map<int, TriangleMesh> cache;
  auto it = cache.find(target_samples);
  if (it != cache.end()) return it->second;
  PhantomParams p;
  p.semi_axes = {40, 25, 15};
  p.spacing = {0.5, 0.5, 0.5};
  SurfaceParams sp;
  sp.target_edge_mm = std::sqrt(12800.0 / target_samples);
  return cache.emplace(target_samples, surface(make_phantom(p), sp).mesh).first->second;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

// The two side by side: each iteration runs the bare Delaunay and then the medial stage on
// the same samples, so that the ratio is not skewed by the machine's speed drifting between
// two separately timed benchmarks (on a shared VM it drifts by 15-25 %). Reports both
// times and the ratio of their sums; the iteration time is the medial stage's.
void BM_MedialOverDelaunay(benchmark::State& state) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Clock = std::chrono::steady_clock;
  const TriangleMesh& s = ellipsoid(static_cast<int>(state.range(0)));
  std::vector<K::Point_3> pts;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    pts.emplace_back(s.vertices(i, 0), s.vertices(i, 1), s.vertices(i, 2));
  double bare = 0, stage = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    {
      CGAL::Delaunay_triangulation_3<K> dt(pts.begin(), pts.end());
      benchmark::DoNotOptimize(dt.number_of_cells());
    }
    const auto t1 = Clock::now();
    const InnerVoronoi v = voronoi(s);
    benchmark::DoNotOptimize(medial(v, s).face_count());
    const auto t2 = Clock::now();
    bare += std::chrono::duration<double>(t1 - t0).count();
    stage += std::chrono::duration<double>(t2 - t1).count();
    state.SetIterationTime(std::chrono::duration<double>(t2 - t1).count());
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["delaunay_ms"] = 1000 * bare / n;
  state.counters["medial_ms"] = 1000 * stage / n;
  state.counters["ratio"] = stage / bare;
  state.counters["samples"] = static_cast<double>(s.vertices.rows());
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// The scaffold stage (pruning, classes, junctions, curves, sheets) on the medial stage's
// output; its time against the medial stage's, and per medial-axis face.
void BM_Scaffold(benchmark::State& state) {
  const TriangleMesh& s = ellipsoid(static_cast<int>(state.range(0)));
  const InnerVoronoi v = voronoi(s);
  const MedialComplex m = medial(v, s);
  for (auto _ : state) benchmark::DoNotOptimize(scaffold(m, s).sheets.size());
  state.counters["faces"] = m.face_count();
  state.counters["us_per_face"] = benchmark::Counter(
      static_cast<double>(m.face_count()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_MedialOverDelaunay)
    ->Arg(20000)
    ->Arg(50000)
    ->Arg(100000)
    ->Arg(200000)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scaffold)
    ->Arg(20000)
    ->Arg(50000)
    ->Arg(100000)
    ->Arg(200000)
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  rvmedial::keep_freed_memory();  // as the CLI does (both sides of the ratio alike)
  rvmedial::huge_pages_for_heap();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
