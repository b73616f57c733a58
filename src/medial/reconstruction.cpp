#include "medial/reconstruction.hpp"

#include <CGAL/Fuzzy_sphere.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>
#include <memory>
#include <numeric>

#include "core/error.hpp"
#include "core/kd_tree.hpp"
#include "core/mesh_measures.hpp"
#include "core/mesh_vertices.hpp"

namespace rvmedial {

namespace {

using detail::KdTraits;
using detail::Kernel;
using detail::KnnSearch;
using detail::Point3;
using Sphere = CGAL::Fuzzy_sphere<KdTraits>;

// Lowers `best` to a found ball's signed distance d - r from q (an assignable functor, as
// CGAL's search copies its output iterator).
struct Improve {
  const Point3* q;
  const Point3* centres;
  const double* radius;
  double* best;
  void operator()(std::size_t i) const {
    *best = std::min(*best, std::sqrt(CGAL::squared_distance(*q, centres[i])) - radius[i]);
  }
};

}  // namespace

ReconstructionError reconstruction_error(const MedialComplex& c, const TriangleMesh& surface) {
  ReconstructionError out;
  const int nv = c.vertex_count();
  if (nv == 0) {
    out.hausdorff_mm = out.surface_to_balls_mm = bbox_diagonal_mm(surface.vertices);
    out.relative = 1;
    return out;
  }
  std::vector<Point3> centres = detail::to_points(c.vertices);  // non-const: the kd-tree's map
  const auto pmap = CGAL::make_property_map(centres);
  // Radius bands, each with its own tree: a band of small balls is searched only within
  // its own largest radius, so the many small balls near rims cost little.
  constexpr int kBands = 32;
  std::vector<std::size_t> by_radius(centres.size());
  std::iota(by_radius.begin(), by_radius.end(), std::size_t{0});
  std::sort(by_radius.begin(), by_radius.end(),
            [&](std::size_t a, std::size_t b) { return c.radius[a] > c.radius[b]; });
  std::vector<std::unique_ptr<KnnSearch::Tree>> band_tree;
  std::vector<double> band_max;
  for (int b = 0; b < kBands; ++b) {
    const std::size_t lo = by_radius.size() * static_cast<std::size_t>(b) / kBands;
    const std::size_t hi = by_radius.size() * static_cast<std::size_t>(b + 1) / kBands;
    if (lo == hi) continue;
    band_tree.push_back(
        std::make_unique<KnnSearch::Tree>(by_radius.begin() + static_cast<std::ptrdiff_t>(lo),
                                          by_radius.begin() + static_cast<std::ptrdiff_t>(hi),
                                          KnnSearch::Tree::Splitter(), KdTraits(pmap)));
    band_max.push_back(c.radius[by_radius[lo]]);
  }
  // The balls through each sample (on whose sphere it lies).
  std::vector<int> ball_offsets(static_cast<std::size_t>(surface.vertices.rows()) + 1, 0), balls;
  for (const auto& on : c.vertex_samples)
    for (int k : on) ++ball_offsets[static_cast<std::size_t>(k) + 1];
  std::partial_sum(ball_offsets.begin(), ball_offsets.end(), ball_offsets.begin());
  balls.resize(static_cast<std::size_t>(ball_offsets.back()));
  {
    std::vector<int> fill(ball_offsets.begin(), ball_offsets.end() - 1);
    for (std::size_t i = 0; i < c.vertex_samples.size(); ++i)
      for (int k : c.vertex_samples[i])
        balls[static_cast<std::size_t>(fill[static_cast<std::size_t>(k)]++)] = static_cast<int>(i);
  }
  // The samples on a ball's sphere (its Delaunay tetrahedron) touch the union exactly. Only
  // the others need a search, seeded by the balls through their nearest touched neighbours
  // on the surface (a ball through a sample n is at most |s - n| from s).
  std::vector<Eigen::Index> untouched;
  for (Eigen::Index s = 0; s < surface.vertices.rows(); ++s)
    if (ball_offsets[static_cast<std::size_t>(s)] == ball_offsets[static_cast<std::size_t>(s) + 1])
      untouched.push_back(s);
  out.untouched_samples = static_cast<int>(untouched.size());
  std::vector<int> ring_offsets, ring;
  vertex_neighbours(surface, {}, ring_offsets, ring);
  for (auto& b : band_tree) b->build();  // the trees build lazily, which is not thread-safe
  out.surface_to_balls_mm = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, untouched.size()), 0.0,
      [&](const tbb::blocked_range<std::size_t>& range, double worst) {
        std::vector<int> seen, front, next;
        for (std::size_t u = range.begin(); u != range.end(); ++u) {
          const Eigen::Index s = untouched[u];
          const Point3 q(surface.vertices(s, 0), surface.vertices(s, 1), surface.vertices(s, 2));
          // Exact: within a band no ball with d - band_max >= best can do better. Seeded ring
          // by ring from s until a ring has a touched sample.
          double best = 1e300;
          seen.assign(1, static_cast<int>(s));
          front.assign(1, static_cast<int>(s));
          while (best >= 1e300 && !front.empty()) {
            next.clear();
            for (int v : front)
              for (int k = ring_offsets[static_cast<std::size_t>(v)];
                   k < ring_offsets[static_cast<std::size_t>(v) + 1]; ++k) {
                const int w = ring[static_cast<std::size_t>(k)];
                if (std::find(seen.begin(), seen.end(), w) != seen.end()) continue;
                seen.push_back(w);
                next.push_back(w);
                for (int b = ball_offsets[static_cast<std::size_t>(w)];
                     b < ball_offsets[static_cast<std::size_t>(w) + 1]; ++b) {
                  const auto i = static_cast<std::size_t>(balls[static_cast<std::size_t>(b)]);
                  best = std::min(best,
                                  std::sqrt(CGAL::squared_distance(q, centres[i])) - c.radius[i]);
                }
              }
            front.swap(next);
          }
          // Per band, a range query of the centres that could do better (d < best + band_max):
          // a plain sphere search allocates nothing per visited node, unlike the incremental
          // nearest-neighbour search, which made this stage malloc-bound.
          for (std::size_t b = 0; b < band_tree.size(); ++b) {
            const double reach = best + band_max[b];
            if (reach <= 0) continue;
            band_tree[b]->search(boost::make_function_output_iterator(
                                     Improve{&q, centres.data(), c.radius.data(), &best}),
                                 Sphere(q, reach, 0, KdTraits(pmap)));
          }
          worst = std::max(worst, std::abs(best));
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });

  // Balls to surface: a sphere leaves the surface, if at all, between the samples on it, so
  // the nearest surface point lies on the triangles at those four samples.
  std::vector<int> first, around;
  vertex_triangles(surface.triangles, surface.vertices.rows(), first, around);
  std::vector<Kernel::Triangle_3> triangles;
  triangles.reserve(static_cast<std::size_t>(surface.triangles.rows()));
  for (Eigen::Index t = 0; t < surface.triangles.rows(); ++t) {
    auto corner = [&](int k) {
      const Eigen::Index i = surface.triangles(t, k);
      return Point3(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2));
    };
    triangles.emplace_back(corner(0), corner(1), corner(2));
  }
  out.balls_to_surface_mm = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, nv), 0.0,
      [&](const tbb::blocked_range<int>& range, double worst) {
        std::vector<int> tris;
        for (int i = range.begin(); i != range.end(); ++i) {
          // The four samples' triangles, each once (neighbouring samples share most).
          tris.clear();
          for (int s : c.vertex_samples[static_cast<std::size_t>(i)])
            for (int b = first[static_cast<std::size_t>(s)];
                 b < first[static_cast<std::size_t>(s) + 1]; ++b) {
              const int t = around[static_cast<std::size_t>(b)];
              if (std::find(tris.begin(), tris.end(), t) == tris.end()) tris.push_back(t);
            }
          double d2 = 1e300;
          for (int t : tris)
            d2 = std::min(d2, CGAL::squared_distance(centres[static_cast<std::size_t>(i)],
                                                     triangles[static_cast<std::size_t>(t)]));
          worst = std::max(worst, std::abs(std::sqrt(d2) - c.radius[static_cast<std::size_t>(i)]));
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });
  out.hausdorff_mm = std::max(out.surface_to_balls_mm, out.balls_to_surface_mm);
  const double diag = bbox_diagonal_mm(surface.vertices);
  out.relative = diag > 0 ? out.hausdorff_mm / diag : 0;
  return out;
}

}  // namespace rvmedial
