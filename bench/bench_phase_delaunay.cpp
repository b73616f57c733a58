// CGAL's bare Delaunay triangulation of each phase's surface samples, as `rvmedial run` wrote
// them (OUTDIR/phase_NNN/surface.vtp): the floor that the per-phase time is compared with
// (scripts/bench-sequence.sh). Usage: bench_phase_delaunay OUTDIR [benchmark flags].
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <benchmark/benchmark.h>

#include <filesystem>
#include <iostream>

#include "core/allocator.hpp"
#include "io/mesh_io.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

void bare_delaunay(benchmark::State& state, const std::vector<K::Point_3>& pts) {
  for (auto _ : state) {
    CGAL::Delaunay_triangulation_3<K> dt(pts.begin(), pts.end());
    benchmark::DoNotOptimize(dt.number_of_cells());
  }
  state.counters["samples"] = static_cast<double>(pts.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') {
    std::cerr << "usage: bench_phase_delaunay OUTDIR [benchmark flags]\n";
    return 2;
  }
  // The allocator as the CLI sets it, so that both sides of the ratio run alike: with glibc's
  // defaults every iteration gave its memory back to the kernel and paid its page faults
  // again, 20 % of the triangulation's time on this VM, which the pipeline does not pay.
  rvmedial::keep_freed_memory();
  rvmedial::huge_pages_for_heap();
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(argv[1]))
    if (fs::exists(e.path() / "surface.vtp")) files.push_back(e.path() / "surface.vtp");
  std::sort(files.begin(), files.end());
  static std::vector<std::vector<K::Point_3>> samples;
  samples.reserve(files.size());
  for (const fs::path& f : files) {
    const rvmedial::TriangleMesh m = rvmedial::io::read_mesh(f);
    auto& pts = samples.emplace_back();
    for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
      pts.emplace_back(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2));
    benchmark::RegisterBenchmark(("BM_BareDelaunay/" + f.parent_path().filename().string()).c_str(),
                                 bare_delaunay, pts)
        ->Unit(benchmark::kMillisecond);
  }
  rvmedial::io::silence_vtk_output();
  int bench_argc = argc - 1;
  argv[1] = argv[0];
  benchmark::Initialize(&bench_argc, argv + 1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
