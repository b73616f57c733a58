#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "core/spatial_order.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<int, K>;  // info: sample index
using Cb = CGAL::Triangulation_cell_base_with_info_3<
    int, K, CGAL::Delaunay_triangulation_cell_base_3<K>>;  // info: finite cell index
using Delaunay = CGAL::Delaunay_triangulation_3<K, CGAL::Triangulation_data_structure_3<Vb, Cb>>;

Point to_point(const Vec3& p) {
  return {p[0], p[1], p[2]};
}

// CGAL's own range insertion, with its spatial sort run in parallel: sorted the same way
// (multiscale Hilbert order), then inserted one by one, each next to the last. Vertex info:
// the sample's index in `given`. CGAL's symbolic perturbation makes the triangulation of
// cospherical points independent of the insertion order.
void insert_samples(const std::vector<Vec3>& given, Delaunay& dt) {
  std::vector<Point> pts(given.size());
  for (std::size_t i = 0; i < given.size(); ++i) pts[i] = to_point(given[i]);
  std::vector<std::size_t> order(given.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  using Pmap = CGAL::Pointer_property_map<Point>::type;
  CGAL::spatial_sort<CGAL::Parallel_tag>(
      order.begin(), order.end(),
      CGAL::Spatial_sort_traits_adapter_3<K, Pmap>(CGAL::make_property_map(pts)));
  // Inserted from a copy in that order: reading the points in sequence, not through the
  // order, makes the insertion about 5 % faster (200k samples).
  std::vector<Point> sorted(order.size());
  tbb::parallel_for(std::size_t{0}, order.size(),
                    [&](std::size_t k) { sorted[k] = pts[order[k]]; });
  Delaunay::Cell_handle hint;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Delaunay::Vertex_handle v = dt.insert(sorted[k], hint);
    v->info() = static_cast<int>(order[k]);
    hint = v->cell();
  }
}

// Samples renumbered in CGAL's insertion order (a spatial, Hilbert order: CGAL stores the
// vertices in the order it inserted them); vertex info becomes the internal number.
void renumber_samples(Delaunay& dt, const std::vector<Vec3>& given, const std::vector<int>& rank,
                      Triangulation& t) {
  const std::size_t n = given.size();
  t.original.resize(n);
  t.internal.resize(n);
  t.point.resize(n);
  t.rank.resize(n);
  int k = 0;
  for (Delaunay::Vertex_handle v : dt.finite_vertex_handles()) {
    const auto i = static_cast<std::size_t>(v->info()), ki = static_cast<std::size_t>(k);
    t.original[ki] = v->info();
    t.internal[i] = k;
    t.point[ki] = given[i];
    t.rank[ki] = rank[i];
    v->info() = k++;
  }
}

// The finite cells sorted by their first sample in the internal order (CGAL reuses freed
// cells in any order); cell info becomes the position, -1 for infinite cells.
std::vector<Delaunay::Cell_handle> cells_in_spatial_order(Delaunay& dt, std::size_t n) {
  std::vector<Delaunay::Cell_handle> all;
  all.reserve(dt.number_of_cells());
  for (Delaunay::Cell_handle c : dt.all_cell_handles()) all.push_back(c);
  std::vector<int> first(all.size());  // per cell: its first sample, -1 if infinite
  const Delaunay::Vertex_handle infinite = dt.infinite_vertex();
  tbb::parallel_for(std::size_t{0}, all.size(), [&](std::size_t i) {
    const Delaunay::Cell_handle c = all[i];
    c->info() = -1;
    first[i] = c->has_vertex(infinite)
                   ? -1
                   : std::min(std::min(c->vertex(0)->info(), c->vertex(1)->info()),
                              std::min(c->vertex(2)->info(), c->vertex(3)->info()));
  });
  std::vector<int> first_offsets(n + 1, 0);
  for (int m : first)
    if (m >= 0) ++first_offsets[static_cast<std::size_t>(m) + 1];
  std::partial_sum(first_offsets.begin(), first_offsets.end(), first_offsets.begin());
  std::vector<Delaunay::Cell_handle> cells(static_cast<std::size_t>(first_offsets.back()));
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (first[i] < 0) continue;
    const int pos = first_offsets[static_cast<std::size_t>(first[i])]++;
    all[i]->info() = pos;
    cells[static_cast<std::size_t>(pos)] = all[i];
  }
  return cells;
}

// t.vertex_cell_offsets and t.vertex_cells from t.cell_vertex (each list in cell order).
void list_cells_at_samples(Triangulation& t) {
  const std::size_t nc = t.cell_vertex.size();
  t.vertex_cell_offsets.assign(t.point.size() + 1, 0);
  for (const auto& cv : t.cell_vertex)
    for (int s : cv) ++t.vertex_cell_offsets[static_cast<std::size_t>(s) + 1];
  std::partial_sum(t.vertex_cell_offsets.begin(), t.vertex_cell_offsets.end(),
                   t.vertex_cell_offsets.begin());
  t.vertex_cells.resize(4 * nc);
  std::vector<int> fill(t.vertex_cell_offsets.begin(), t.vertex_cell_offsets.end() - 1);
  for (std::size_t c = 0; c < nc; ++c)
    for (int s : t.cell_vertex[c])
      t.vertex_cells[static_cast<std::size_t>(fill[static_cast<std::size_t>(s)]++)] =
          static_cast<int>(c);
}

}  // namespace

Triangulation build_triangulation(const TriangleMesh& surface) {
  const auto n = surface.vertices.rows();
  if (n < 4) throw InputError("the surface has fewer than 4 samples");
  if (n > kMaxSamples)
    throw InputError("the surface has " + std::to_string(n) + " samples, more than the " +
                     std::to_string(kMaxSamples) +
                     " supported: use a coarser surface (--edge, in mm)");
  std::vector<Vec3> given(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    given[static_cast<std::size_t>(i)] = {surface.vertices(i, 0), surface.vertices(i, 1),
                                          surface.vertices(i, 2)};
  // The samples' spatial ranks while CGAL inserts: only the centres and keys need them.
  std::vector<int> rank;
  auto ranks = [&] { rank = spatial_ranks(given); };
  auto dt = std::make_unique<Delaunay>();
  tbb::parallel_invoke(ranks, [&] { insert_samples(given, *dt); });
  if (dt->dimension() < 3) throw InputError("the surface samples are coplanar: there is no solid");
  if (static_cast<Eigen::Index>(dt->number_of_vertices()) != n)
    throw InputError("the surface has " +
                     std::to_string(n - static_cast<Eigen::Index>(dt->number_of_vertices())) +
                     " coincident samples");
  // Internal samples and cells in a spatial order: things near each other in space are then
  // near each other in memory, which every later pass over the arrays gains from; nothing
  // downstream depends on either order.
  Triangulation t;
  renumber_samples(*dt, given, rank, t);
  const std::vector<Delaunay::Cell_handle> cells =
      cells_in_spatial_order(*dt, static_cast<std::size_t>(n));
  t.cell_vertex.resize(cells.size());
  t.cell_neighbor.resize(cells.size());
  tbb::parallel_for(std::size_t{0}, cells.size(), [&](std::size_t i) {
    const Delaunay::Cell_handle c = cells[i];
    for (int k = 0; k < 4; ++k) {
      t.cell_vertex[i][static_cast<std::size_t>(k)] = c->vertex(k)->info();
      t.cell_neighbor[i][static_cast<std::size_t>(k)] = c->neighbor(k)->info();  // -1: infinite
    }
  });
  // CGAL's triangulation is no longer needed: freed while the cells at each sample are listed.
  tbb::parallel_invoke([&] { dt.reset(); }, [&] { list_cells_at_samples(t); });
  return t;
}

DelaunayGraph sample_graph(const Triangulation& t) {
  const auto n = static_cast<std::size_t>(t.sample_count());
  // Each sample's degree from Euler's formula, without visiting its neighbours: with the
  // infinite vertex, the link of every sample is a triangulated sphere, so its C finite and
  // H infinite cells (H: the hull triangles at it) give (C + H) / 2 + 2 link vertices, one
  // of them the infinite vertex when H > 0.
  std::vector<int> hull(n, 0);
  for (std::size_t c = 0; c < t.cell_vertex.size(); ++c)
    for (int i = 0; i < 4; ++i)
      if (t.cell_neighbor[c][static_cast<std::size_t>(i)] < 0)
        for (int j = 0; j < 4; ++j)
          if (j != i)
            ++hull[static_cast<std::size_t>(t.cell_vertex[c][static_cast<std::size_t>(j)])];
  DelaunayGraph g;
  g.offsets.assign(n + 1, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const int cells = t.vertex_cell_offsets[s + 1] - t.vertex_cell_offsets[s];
    g.offsets[static_cast<std::size_t>(t.original[s]) + 1] =
        (cells + hull[s]) / 2 + 2 - (hull[s] > 0 ? 1 : 0);
  }
  std::partial_sum(g.offsets.begin(), g.offsets.end(), g.offsets.begin());
  g.neighbours.resize(static_cast<std::size_t>(g.offsets[n]));
  // Then the neighbours, gathered from the cells at each sample, each once by a stamp of the
  // thread's; branch-free: three in four vertices met are repeats, and a branch on that
  // mispredicted often enough to double the time. (Sorting the repeats away took 40 ms of a
  // heart phase.)
  struct Scratch {
    std::vector<std::uint32_t> stamp;
    std::vector<int> list;
  };
  tbb::enumerable_thread_specific<Scratch> scratch(
      Scratch{std::vector<std::uint32_t>(n, ~std::uint32_t{0}), {}});
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t s) {
    Scratch& w = scratch.local();
    const int first = t.vertex_cell_offsets[s], last = t.vertex_cell_offsets[s + 1];
    w.list.resize(3 * static_cast<std::size_t>(last - first) + 1);
    const auto mark = static_cast<std::uint32_t>(s);
    w.stamp[s] = mark;
    std::size_t count = 0;
    for (int k = first; k < last; ++k)
      for (int v :
           t.cell_vertex[static_cast<std::size_t>(t.vertex_cells[static_cast<std::size_t>(k)])]) {
        w.list[count] = v;
        count += w.stamp[static_cast<std::size_t>(v)] != mark;
        w.stamp[static_cast<std::size_t>(v)] = mark;
      }
    const auto o = static_cast<std::size_t>(t.original[s]);
    if (static_cast<int>(count) != g.offsets[o + 1] - g.offsets[o])
      throw InternalError("the Delaunay triangulation's link of sample " + std::to_string(o) +
                          " is not a sphere");
    int* const out = g.neighbours.data() + g.offsets[o];
    for (std::size_t k = 0; k < count; ++k)
      out[k] = t.original[static_cast<std::size_t>(w.list[k])];
    std::sort(out, out + count);
  });
  return g;
}

void circumcentres(Triangulation& t) {
  const std::size_t nc = t.cell_vertex.size();
  t.centre.resize(nc);
  t.radius.resize(nc);
  t.centre_error.resize(nc);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Vec3& p : t.point)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[static_cast<std::size_t>(k)]);
      hi[k] = std::max(hi[k], p[static_cast<std::size_t>(k)]);
    }
  const double limit = 0.5 * (hi - lo).norm();
  auto vec = [&](int s) {
    const Vec3& p = t.point[static_cast<std::size_t>(s)];
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  tbb::parallel_for(std::size_t{0}, nc, [&](std::size_t i) {
    // Points in rank order, so that the rounding of the construction does not depend on
    // the order CGAL stores them in (shuffled input gives identical output).
    std::array<int, 4> v = t.cell_vertex[i];
    std::sort(v.begin(), v.end(), [&](int a, int b) {
      return t.rank[static_cast<std::size_t>(a)] < t.rank[static_cast<std::size_t>(b)];
    });
    const Point p0 = to_point(t.point[static_cast<std::size_t>(v[0])]);
    const Point c = CGAL::circumcenter(p0, to_point(t.point[static_cast<std::size_t>(v[1])]),
                                       to_point(t.point[static_cast<std::size_t>(v[2])]),
                                       to_point(t.point[static_cast<std::size_t>(v[3])]));
    t.centre[i] = {c.x(), c.y(), c.z()};
    t.radius[i] = std::sqrt(CGAL::squared_distance(c, p0));
    const auto& cv = t.cell_vertex[i];
    const Eigen::Vector3d a = vec(cv[0]), b = vec(cv[1]), d = vec(cv[2]), e = vec(cv[3]);
    const double longest =
        std::sqrt(std::max({(a - b).squaredNorm(), (a - d).squaredNorm(), (a - e).squaredNorm(),
                            (b - d).squaredNorm(), (b - e).squaredNorm(), (d - e).squaredNorm()}));
    const double volume6 = std::abs((b - a).cross(d - a).dot(e - a));
    const bool unsound = volume6 < 1e-12 * longest * longest * longest || !std::isfinite(c.x()) ||
                         !std::isfinite(c.y()) || !std::isfinite(c.z()) || !(t.radius[i] <= limit);
    // CGAL's construction divides 3x3 determinants of translated coordinates (entries up to
    // the longest edge L and its square): each has a rounding error of about 12 ulps of L^4
    // or L^3, so the centre's is about 12 ulps x L^3 / (6 volume) x (L + R). Taken 1000
    // times larger, to be safe.
    constexpr double kUlp = std::numeric_limits<double>::epsilon();
    t.centre_error[i] =
        unsound ? std::numeric_limits<double>::infinity()
                : 12e3 * kUlp * longest * longest * longest / volume6 * (longest + t.radius[i]);
  });
}

std::pair<int, int> find_facet(const Triangulation& t, int a, int b, int c) {
  for (int k = t.vertex_cell_offsets[static_cast<std::size_t>(a)];
       k < t.vertex_cell_offsets[static_cast<std::size_t>(a) + 1]; ++k) {
    const int cell = t.vertex_cells[static_cast<std::size_t>(k)];
    const auto& v = t.cell_vertex[static_cast<std::size_t>(cell)];
    int hits = 0, other = -1;
    for (int i = 0; i < 4; ++i) {
      const int s = v[static_cast<std::size_t>(i)];
      if (s == a || s == b || s == c)
        ++hits;
      else
        other = i;
    }
    if (hits == 3) return {cell, other};
  }
  return {-1, -1};
}

}  // namespace rvmedial::detail
