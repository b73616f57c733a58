#include "voronoi/voronoi.hpp"
#include "core/union_find.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial {

namespace {

using namespace detail;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using u128 = unsigned __int128;

K::Point_3 pt(const Triangulation& t, int s) {
  const Vec3& p = t.point[static_cast<std::size_t>(s)];
  return {p[0], p[1], p[2]};
}

// The cell's four point ranks, sorted, packed: orders cells by their sorted points.
u128 cell_key(const Triangulation& t, int c) {
  std::array<int, 4> r{};
  for (int k = 0; k < 4; ++k)
    r[static_cast<std::size_t>(k)] = t.rank[static_cast<std::size_t>(
        t.cell_vertex[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)])];
  std::sort(r.begin(), r.end());
  u128 key = 0;
  for (int v : r) key = (key << 21) | static_cast<u128>(v);
  return key;
}

// `items` sorted by `less`, where bucket(x) in [0, buckets) orders them first: a counting
// sort by bucket, then each (small) bucket sorted, in parallel.
template <typename T, typename Bucket, typename Less>
std::vector<T> bucket_sort(const std::vector<T>& items, int buckets, Bucket bucket, Less less) {
  std::vector<int> offsets(static_cast<std::size_t>(buckets) + 1, 0);
  for (const T& x : items) ++offsets[bucket(x) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<T> sorted(items.size());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (const T& x : items) sorted[static_cast<std::size_t>(fill[bucket(x)]++)] = x;
  tbb::parallel_for(0, buckets, [&](int b) {
    std::sort(sorted.begin() + offsets[static_cast<std::size_t>(b)],
              sorted.begin() + offsets[static_cast<std::size_t>(b) + 1], less);
  });
  return sorted;
}

// An inside cell whose four points are numerically coplanar (grid-aligned samples on two
// faces of a box: a rectangle, which is also concyclic) has an ill-defined circumcentre that
// rounding throws anywhere, though its neighbours' are sound. Such cells (t.unsound()) get
// the mean of their sound inside neighbours' centres (sorted, so that the rounding is
// canonical), in rounds so that runs of them are filled from their ends; a cell with no sound
// inside cell near it keeps its centroid. The topology is unchanged; the radius is the mean
// distance to the four points.
int reposition_slivers(Triangulation& t, const std::vector<char>& inside) {
  auto vec = [&](int s) {
    const Vec3& p = t.point[static_cast<std::size_t>(s)];
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  std::vector<char> bad(static_cast<std::size_t>(t.cell_count()));
  std::vector<int> fix;
  for (int c = 0; c < t.cell_count(); ++c) {
    bad[static_cast<std::size_t>(c)] = inside[static_cast<std::size_t>(c)] && t.unsound(c);
    if (bad[static_cast<std::size_t>(c)]) fix.push_back(c);
  }
  for (std::vector<int> left = fix; !left.empty();) {
    std::vector<std::pair<int, Vec3>> moved;
    std::vector<int> still;
    for (int c : left) {
      std::vector<Vec3> good;
      for (int n : t.cell_neighbor[static_cast<std::size_t>(c)])
        if (n >= 0 && inside[static_cast<std::size_t>(n)] && !bad[static_cast<std::size_t>(n)])
          good.push_back(t.centre[static_cast<std::size_t>(n)]);
      if (good.empty()) {
        still.push_back(c);
        continue;
      }
      std::sort(good.begin(), good.end());
      Vec3 m{0, 0, 0};
      for (const Vec3& g : good)
        for (int k = 0; k < 3; ++k)
          m[static_cast<std::size_t>(k)] +=
              g[static_cast<std::size_t>(k)] / static_cast<double>(good.size());
      moved.emplace_back(c, m);
    }
    if (moved.empty()) {  // no sound neighbour anywhere near: the centroid
      for (int c : still) {
        Vec3 m{0, 0, 0};
        for (int s : t.cell_vertex[static_cast<std::size_t>(c)])
          for (int k = 0; k < 3; ++k)
            m[static_cast<std::size_t>(k)] +=
                t.point[static_cast<std::size_t>(s)][static_cast<std::size_t>(k)] / 4;
        moved.emplace_back(c, m);
      }
      still.clear();
    }
    for (const auto& [c, m] : moved) {
      t.centre[static_cast<std::size_t>(c)] = m;
      double r = 0;
      for (int s : t.cell_vertex[static_cast<std::size_t>(c)])
        r += (vec(s) - Eigen::Vector3d(m[0], m[1], m[2])).norm() / 4;
      t.radius[static_cast<std::size_t>(c)] = r;
      bad[static_cast<std::size_t>(c)] = 0;
    }
    left.swap(still);
  }
  return static_cast<int>(fix.size());
}

// False when sample q is certainly off cell c's circumsphere: its distance from the computed
// centre differs from the radius by more than the centre's error bound allows (distances
// are 1-Lipschitz in the centre, and their own rounding is a few ulps). Saves the exact test
// for almost every pair.
bool maybe_on_sphere(const Triangulation& t, int c, int q) {
  const Vec3& m = t.centre[static_cast<std::size_t>(c)];
  const Vec3& p = t.point[static_cast<std::size_t>(q)];
  const double d = std::sqrt((m[0] - p[0]) * (m[0] - p[0]) + (m[1] - p[1]) * (m[1] - p[1]) +
                             (m[2] - p[2]) * (m[2] - p[2]));
  const double r = t.radius[static_cast<std::size_t>(c)];
  constexpr double kUlp = std::numeric_limits<double>::epsilon();
  return !(std::abs(d - r) > 2 * t.centre_error[static_cast<std::size_t>(c)] + 16 * kUlp * (d + r));
}

// Voronoi vertex id per inside cell (-1 for outside cells): cells that share one
// circumsphere (an exact predicate decides) become one vertex, so that grid-like, massively
// cospherical samples give no zero-length Voronoi edges and no spurious facets.
std::vector<int> merge_cospherical(const Triangulation& t, const std::vector<char>& inside,
                                   VoronoiStats& stats, std::vector<int>& representative) {
  const int nc = t.cell_count();
  // The exact tests in parallel (bit f of cospherical[i]: cell i and its neighbour f share a
  // sphere), the unions in order.
  std::vector<unsigned char> cospherical(static_cast<std::size_t>(nc), 0);
  tbb::parallel_for(0, nc, [&](int i) {
    if (!inside[static_cast<std::size_t>(i)]) return;
    const auto& v = t.cell_vertex[static_cast<std::size_t>(i)];
    for (int f = 0; f < 4; ++f) {
      const int j = t.cell_neighbor[static_cast<std::size_t>(i)][static_cast<std::size_t>(f)];
      if (j <= i || !inside[static_cast<std::size_t>(j)]) continue;
      const int q =
          t.cell_vertex[static_cast<std::size_t>(j)][static_cast<std::size_t>(t.mirror(j, i))];
      if (!maybe_on_sphere(t, i, q)) continue;
      if (CGAL::side_of_oriented_sphere(pt(t, v[0]), pt(t, v[1]), pt(t, v[2]), pt(t, v[3]),
                                        pt(t, q)) == CGAL::ON_ORIENTED_BOUNDARY)
        cospherical[static_cast<std::size_t>(i)] |= static_cast<unsigned char>(1u << f);
    }
  });
  std::vector<int> root(static_cast<std::size_t>(nc));  // a union-find, then flattened
  std::iota(root.begin(), root.end(), 0);
  for (int i = 0; i < nc; ++i)
    for (int f = 0; f < 4; ++f)
      if (cospherical[static_cast<std::size_t>(i)] & (1u << f)) {
        const int a = find_root(root, i),
                  b = find_root(
                      root,
                      t.cell_neighbor[static_cast<std::size_t>(i)][static_cast<std::size_t>(f)]);
        root[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
  for (int i = 0; i < nc; ++i)  // a parent has a smaller index: its root is final already
    root[static_cast<std::size_t>(i)] =
        root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
  // One representative per class, the cell with the smallest sorted point tuple, and vertex
  // ids in that order: canonical, whatever order CGAL stores cells in. Almost every class is
  // a single cell, so only the merged cells are visited one by one.
  std::vector<u128> key(static_cast<std::size_t>(nc), 0);
  tbb::parallel_for(0, nc, [&](int i) {
    if (inside[static_cast<std::size_t>(i)]) key[static_cast<std::size_t>(i)] = cell_key(t, i);
  });
  std::vector<int> best(static_cast<std::size_t>(nc));
  std::iota(best.begin(), best.end(), 0);
  for (int i = 0; i < nc; ++i) {
    const int r = root[static_cast<std::size_t>(i)];
    if (r == i || !inside[static_cast<std::size_t>(i)]) continue;
    ++stats.merged_cells;
    if (key[static_cast<std::size_t>(i)] <
        key[static_cast<std::size_t>(best[static_cast<std::size_t>(r)])])
      best[static_cast<std::size_t>(r)] = i;
  }
  // Classes sorted by their representative's key (unique: no two cells share four points),
  // bucketed by the key's top 21 bits, the smallest point rank.
  std::vector<int> best_of_class;
  for (int i = 0; i < nc; ++i)
    if (inside[static_cast<std::size_t>(i)] && root[static_cast<std::size_t>(i)] == i)
      best_of_class.push_back(best[static_cast<std::size_t>(i)]);
  representative = bucket_sort(
      best_of_class, t.sample_count(),
      [&](int c) { return static_cast<std::size_t>(key[static_cast<std::size_t>(c)] >> 63); },
      [&](int a, int b) {
        return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
      });
  std::vector<int> class_id(static_cast<std::size_t>(nc), -1);
  tbb::parallel_for(std::size_t{0}, representative.size(), [&](std::size_t k) {
    class_id[static_cast<std::size_t>(root[static_cast<std::size_t>(representative[k])])] =
        static_cast<int>(k);
  });
  std::vector<int> vertex(static_cast<std::size_t>(nc), -1);
  tbb::parallel_for(0, nc, [&](int i) {
    if (inside[static_cast<std::size_t>(i)])
      vertex[static_cast<std::size_t>(i)] =
          class_id[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
  });
  return vertex;
}

constexpr int kEdgeEnds[6][4] = {{0, 1, 2, 3}, {0, 2, 1, 3}, {0, 3, 1, 2},
                                 {1, 2, 0, 3}, {1, 3, 0, 2}, {2, 3, 0, 1}};
// The local edge joining local vertices i and j (kEdgeEnds' inverse).
constexpr int kEdgeOf[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};

// The Voronoi polygon dual to local edge e of cell c: the vertex ids of the cells around
// the edge, in circulation order, consecutive repeats removed, from the smallest id and in
// the direction of its smaller neighbour. c must be the smallest cell around the edge.
// False when a cell around the edge is outside (or beyond the hull).
bool facet_ring(const Triangulation& t, const std::vector<int>& vertex, int c, int e,
                std::vector<int>& ring) {
  ring.clear();
  const auto& cv = t.cell_vertex[static_cast<std::size_t>(c)];
  const int a = cv[static_cast<std::size_t>(kEdgeEnds[e][0])],
            b = cv[static_cast<std::size_t>(kEdgeEnds[e][1])];
  int shared = cv[static_cast<std::size_t>(kEdgeEnds[e][2])];
  int cur = c;
  do {
    const int id = vertex[static_cast<std::size_t>(cur)];
    if (ring.empty() || ring.back() != id) ring.push_back(id);
    // Leave through the other facet at edge ab; the next cell shares it.
    const auto& v = t.cell_vertex[static_cast<std::size_t>(cur)];
    int out = -1, next_shared = -1;
    for (int k = 0; k < 4; ++k) {
      const int s = v[static_cast<std::size_t>(k)];
      if (s == shared)
        out = k;
      else if (s != a && s != b)
        next_shared = s;
    }
    const int next = t.cell_neighbor[static_cast<std::size_t>(cur)][static_cast<std::size_t>(out)];
    if (next < 0 || vertex[static_cast<std::size_t>(next)] < 0) return false;
    shared = next_shared;
    cur = next;
  } while (cur != c);
  while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
  if (ring.size() < 3) return true;
  std::rotate(ring.begin(), std::min_element(ring.begin(), ring.end()), ring.end());
  if (ring.back() < ring[1]) std::reverse(ring.begin() + 1, ring.end());
  return true;
}

// Voronoi facets dual to Delaunay edges all of whose cells are inside, sorted by their
// generator points (not sample indices, so that shuffled samples give the same order).
void inner_facets(const Triangulation& t, const std::vector<int>& vertex, InnerVoronoi& out) {
  struct Found {
    std::uint64_t key;  // generator ranks (smaller, larger)
    std::array<int, 2> generators;
    int size;            // ring size, 0 when degenerate
    std::size_t offset;  // ring in its part's buffer
    const std::vector<int>* rings;
  };
  struct Part {
    std::vector<Found> found;
    std::vector<int> rings;
  };
  // One walk per inner edge, from the smallest cell around it (the walk then never meets a
  // smaller one): a sample's cells are listed in increasing order, so for sample a the first
  // of its cells having b > a as a vertex is the smallest cell around edge ab. Every cell
  // around ab is one of a's, so edges with an outside cell are known before any walk (over
  // 40 % of the walks otherwise). The rings go into per-thread buffers.
  const int ns = t.sample_count();
  tbb::enumerable_thread_specific<Part> parts;
  tbb::enumerable_thread_specific<std::vector<int>> seen_by(
      [&] { return std::vector<int>(static_cast<std::size_t>(ns), -1); });
  tbb::parallel_for(tbb::blocked_range<int>(0, ns), [&](const tbb::blocked_range<int>& r) {
    std::vector<int> ring;
    Part& part = parts.local();
    std::vector<int>& seen = seen_by.local();  // seen[b] == a: edge ab is taken or not inner
    for (int a = r.begin(); a != r.end(); ++a) {
      for (int k = t.vertex_cell_offsets[static_cast<std::size_t>(a)];
           k < t.vertex_cell_offsets[static_cast<std::size_t>(a) + 1]; ++k) {
        const int c = t.vertex_cells[static_cast<std::size_t>(k)];
        if (vertex[static_cast<std::size_t>(c)] < 0)
          for (int b : t.cell_vertex[static_cast<std::size_t>(c)])
            seen[static_cast<std::size_t>(b)] = a;
      }
      for (int k = t.vertex_cell_offsets[static_cast<std::size_t>(a)];
           k < t.vertex_cell_offsets[static_cast<std::size_t>(a) + 1]; ++k) {
        const int c = t.vertex_cells[static_cast<std::size_t>(k)];
        const auto& cv = t.cell_vertex[static_cast<std::size_t>(c)];
        int ia = 0;
        while (cv[static_cast<std::size_t>(ia)] != a) ++ia;
        for (int j = 0; j < 4; ++j) {
          const int b = cv[static_cast<std::size_t>(j)];
          if (b <= a || seen[static_cast<std::size_t>(b)] == a) continue;
          seen[static_cast<std::size_t>(b)] = a;
          if (!facet_ring(t, vertex, c, kEdgeOf[ia][j], ring)) continue;
          const int oa = t.original[static_cast<std::size_t>(a)],
                    ob = t.original[static_cast<std::size_t>(b)];
          const auto ra = static_cast<std::uint64_t>(t.rank[static_cast<std::size_t>(a)]),
                     rb = static_cast<std::uint64_t>(t.rank[static_cast<std::size_t>(b)]);
          const int size = ring.size() >= 3 ? static_cast<int>(ring.size()) : 0;
          part.found.push_back({(std::min(ra, rb) << 32) | std::max(ra, rb),
                                {std::min(oa, ob), std::max(oa, ob)},
                                size,
                                part.rings.size(),
                                nullptr});
          if (size > 0) part.rings.insert(part.rings.end(), ring.begin(), ring.end());
        }
      }
    }
  });
  std::vector<Found> all;
  for (Part& part : parts) {
    for (Found& f : part.found) f.rings = &part.rings;
    all.insert(all.end(), part.found.begin(), part.found.end());
  }
  const auto degenerate =
      std::stable_partition(all.begin(), all.end(), [](const Found& f) { return f.size > 0; });
  out.stats.degenerate_facets = static_cast<int>(all.end() - degenerate);
  all.erase(degenerate, all.end());
  // Sorted by key, bucketed by its smaller rank.
  all = bucket_sort(
      all, ns, [](const Found& f) { return static_cast<std::size_t>(f.key >> 32); },
      [](const Found& a, const Found& b) { return a.key < b.key; });
  const std::size_t nf = all.size();
  out.generators.resize(nf);
  out.ring_offsets.assign(nf + 1, 0);
  for (std::size_t f = 0; f < nf; ++f) out.ring_offsets[f + 1] = out.ring_offsets[f] + all[f].size;
  out.ring.resize(static_cast<std::size_t>(out.ring_offsets.back()));
  tbb::parallel_for(std::size_t{0}, nf, [&](std::size_t f) {
    const Found& x = all[f];
    std::copy_n(x.rings->begin() + static_cast<std::ptrdiff_t>(x.offset), x.size,
                out.ring.begin() + out.ring_offsets[f]);
    out.generators[f] = x.generators;
  });
  out.stats.inner_facets = static_cast<int>(nf);
}

// Every Voronoi edge between two inside vertices, smaller id first, sorted, unique: bucketed
// by the smaller id (counted and filled in parallel, in cell order), each small bucket sorted.
std::vector<std::array<int, 2>> voronoi_edges(const Triangulation& t,
                                              const std::vector<int>& vertex, int vertex_count) {
  std::vector<int> offsets(static_cast<std::size_t>(vertex_count) + 1, 0);
  auto for_each_pair = [&](auto&& visit) {
    tbb::parallel_for(0, t.cell_count(), [&](int c) {
      const int a = vertex[static_cast<std::size_t>(c)];
      if (a < 0) return;
      for (int j : t.cell_neighbor[static_cast<std::size_t>(c)]) {
        const int b = j < 0 ? -1 : vertex[static_cast<std::size_t>(j)];
        if (b > a) visit(a, b);
      }
    });
  };
  for_each_pair([&](int a, int) {
    __atomic_fetch_add(&offsets[static_cast<std::size_t>(a) + 1], 1, __ATOMIC_RELAXED);
  });
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> other(static_cast<std::size_t>(offsets.back()));
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for_each_pair([&](int a, int b) {
      other[static_cast<std::size_t>(
          __atomic_fetch_add(&fill[static_cast<std::size_t>(a)], 1, __ATOMIC_RELAXED))] = b;
    });
  }
  std::vector<int> distinct(static_cast<std::size_t>(vertex_count) + 1, 0);
  tbb::parallel_for(0, vertex_count, [&](int a) {
    const auto b = other.begin() + offsets[static_cast<std::size_t>(a)],
               e = other.begin() + offsets[static_cast<std::size_t>(a) + 1];
    std::sort(b, e);
    distinct[static_cast<std::size_t>(a) + 1] = static_cast<int>(std::unique(b, e) - b);
  });
  std::partial_sum(distinct.begin(), distinct.end(), distinct.begin());
  std::vector<std::array<int, 2>> edges(static_cast<std::size_t>(distinct.back()));
  tbb::parallel_for(0, vertex_count, [&](int a) {
    for (int k = 0;
         k < distinct[static_cast<std::size_t>(a) + 1] - distinct[static_cast<std::size_t>(a)]; ++k)
      edges[static_cast<std::size_t>(distinct[static_cast<std::size_t>(a)] + k)] = {
          a, other[static_cast<std::size_t>(offsets[static_cast<std::size_t>(a)] + k)]};
  });
  return edges;
}

}  // namespace

InnerVoronoi voronoi(const TriangleMesh& surface, const VoronoiParams& params) {
  if (params.repair_rings < 1) throw ParameterError("repair rings must be >= 1");
  using Clock = std::chrono::steady_clock;
  auto seconds_since = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  const auto start = Clock::now();
  Triangulation t = build_triangulation(surface);
  InnerVoronoi out;
  out.stats.delaunay_vertices = t.sample_count();
  out.stats.delaunay_cells = t.cell_count();
  out.stats.delaunay_seconds = seconds_since(start);
  // Independent passes run side by side, so that one's sequential steps leave no core idle:
  // the labels with the circumcentres, then the Voronoi vertices and facets with the poles,
  // umbrellas and the inside region's figures. Each stage's time is its own wall time.
  std::vector<char> inside;
  const auto labels_start = Clock::now();
  tbb::parallel_invoke(
      [&] {
        inside = label_cells(t, surface, params, out.stats);
        out.stats.labels_seconds = seconds_since(labels_start);
      },
      [&] { circumcentres(t); });
  out.stats.repositioned_cells = reposition_slivers(t, inside);
  auto vertices_and_facets = [&] {
    const auto merge_start = Clock::now();
    std::vector<int> representative;
    const std::vector<int> vertex = merge_cospherical(t, inside, out.stats, representative);
    out.vertices.resize(static_cast<Eigen::Index>(representative.size()), 3);
    out.radius.resize(representative.size());
    out.vertex_samples.resize(representative.size());
    tbb::parallel_for(std::size_t{0}, representative.size(), [&](std::size_t v) {
      const auto cell = static_cast<std::size_t>(representative[v]);
      for (int k = 0; k < 3; ++k)
        out.vertices(static_cast<Eigen::Index>(v), k) = t.centre[cell][static_cast<std::size_t>(k)];
      out.radius[v] = t.radius[cell];
      for (int k = 0; k < 4; ++k)
        out.vertex_samples[v][static_cast<std::size_t>(k)] =
            t.original[static_cast<std::size_t>(t.cell_vertex[cell][static_cast<std::size_t>(k)])];
    });
    out.stats.merge_seconds = seconds_since(merge_start);
    const auto facets_start = Clock::now();
    tbb::parallel_invoke(
        [&] { inner_facets(t, vertex, out); },
        [&] { out.edges = voronoi_edges(t, vertex, static_cast<int>(representative.size())); });
    out.stats.facets_seconds = seconds_since(facets_start);
  };
  auto umbrellas = [&] {
    const auto umbrella_start = Clock::now();
    poles_and_umbrellas(t, inside, out);
    out.stats.umbrella_seconds = seconds_since(umbrella_start);
  };
  tbb::parallel_invoke(
      vertices_and_facets, umbrellas, [&] { inside_figures(t, inside, out.stats); },
      [&] { out.graph = sample_graph(t); });
  return out;
}

DelaunayGraph delaunay_graph(const RowMatrix3d& points) {
  TriangleMesh m;
  m.vertices = points;
  return sample_graph(build_triangulation(m));
}

}  // namespace rvmedial
