// Google Benchmark of the surface stage and its steps on one phase of the example heart
// (labels at 0.39 x 0.39 x 5 mm, and the closed mesh). Peak memory: scripts/bench-surface.sh.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "core/mesh_measures.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"
#include "surface/contour.hpp"
#include "surface/distance.hpp"
#include "surface/labels.hpp"
#include "surface/relax.hpp"
#include "surface/remesh.hpp"
#include "surface/surface.hpp"

namespace {

using namespace rvmedial;

const LabelImage& heart_labels() {
  static const LabelImage img =
      io::read_label_phases(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz").front();
  return img;
}

const TriangleMesh& heart_mesh() {
  static const TriangleMesh m = io::read_mesh(RVMEDIAL_EXAMPLE_DIR "/meshes_closed/phase_000.vtk");
  return m;
}

// Peak resident memory of this process so far, MiB (run one benchmark per process to
// attribute it: scripts/bench-surface.sh does).
double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void BM_SurfaceFromLabels(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(surface(heart_labels()));
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(BM_SurfaceFromLabels)->Unit(benchmark::kMillisecond);

void BM_SurfaceFromMesh(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(surface(heart_mesh()));
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}
BENCHMARK(BM_SurfaceFromMesh)->Unit(benchmark::kMillisecond);

void BM_Step1_SelectLabel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(select_label(heart_labels()));
}
BENCHMARK(BM_Step1_SelectLabel)->Unit(benchmark::kMillisecond);

void BM_Step2_SignedDistance(benchmark::State& state) {
  const LabelSelection sel = select_label(heart_labels());
  for (auto _ : state) benchmark::DoNotOptimize(smooth_signed_distance(sel.mask));
}
BENCHMARK(BM_Step2_SignedDistance)->Unit(benchmark::kMillisecond);

void BM_Step3_Contour(benchmark::State& state) {
  const ScalarGrid phi = smooth_signed_distance(select_label(heart_labels()).mask);
  for (auto _ : state) benchmark::DoNotOptimize(contour(phi));
}
BENCHMARK(BM_Step3_Contour)->Unit(benchmark::kMillisecond);

// The default even sampling: grid values kept off the level, flips, relaxation, flips.
void BM_Step4_Relax(benchmark::State& state) {
  const ScalarGrid phi = smooth_signed_distance(select_label(heart_labels()).mask);
  for (auto _ : state) {
    TriangleMesh m = largest_component(contour(keep_off_level(phi, 0, 0.1), 0));
    if (mesh_volume_mm3(m) < 0) m.triangles.col(1).swap(m.triangles.col(2));
    benchmark::DoNotOptimize(delaunay_flips(relax_on_level(delaunay_flips(m), phi, 0)));
  }
}
BENCHMARK(BM_Step4_Relax)->Unit(benchmark::kMillisecond);

// CGAL isotropic remeshing (3 rounds), the option the relaxation replaced as the default.
void BM_Step4_Remesh(benchmark::State& state) {
  // On the 1 mm grid the stage contours with its defaults (docs/surface.md, steps 6-7).
  const TriangleMesh raw = contour(smooth_signed_distance(select_label(heart_labels()).mask));
  state.counters["input_triangles"] = static_cast<double>(raw.triangles.rows());
  for (auto _ : state) benchmark::DoNotOptimize(remesh_evenly(raw));
}
BENCHMARK(BM_Step4_Remesh)->Unit(benchmark::kMillisecond);

// The checks and figures of the final surface (closed, manifold, one component; volume, area).
void BM_Step5_Measures(benchmark::State& state) {
  static const TriangleMesh m = surface(heart_labels()).mesh;
  MeshMeasures out;
  for (auto _ : state) out = measure_mesh(m);
  state.counters["triangles"] = out.triangles;
  state.counters["edges"] = out.edges;
}
BENCHMARK(BM_Step5_Measures)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
