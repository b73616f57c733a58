#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include <Eigen/Dense>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "surface/inside.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial::detail {

namespace {

constexpr char kUnknown = -1, kOut = 0, kIn = 1;
using Tri = std::array<int, 3>;

Eigen::Vector3d vec(const Triangulation& t, int s) {
  const Vec3& p = t.point[static_cast<std::size_t>(s)];
  return {p[0], p[1], p[2]};
}

char label_of(const std::vector<char>& label, int c) {
  return c < 0 ? kOut : label[static_cast<std::size_t>(c)];
}

// Topology of the inside region from its boundary: the facets between inside and outside
// cells, as a triangle mesh. When that is a closed 2-manifold, the inside region is a
// 3-manifold whose Euler characteristic is half its boundary's (for a ball: 1 and 2).
void topology_figures(const Triangulation& t, const std::vector<char>& label, VoronoiStats& stats) {
  std::vector<Tri> tris;
  int inside = 0;
  for (int i = 0; i < t.cell_count(); ++i) {
    if (label[static_cast<std::size_t>(i)] != kIn) continue;
    ++inside;
    const auto& v = t.cell_vertex[static_cast<std::size_t>(i)];
    for (int f = 0; f < 4; ++f) {
      if (label_of(label,
                   t.cell_neighbor[static_cast<std::size_t>(i)][static_cast<std::size_t>(f)]) ==
          kIn)
        continue;
      // Vertices of facet f, counter-clockwise seen from outside the (positive) cell.
      const auto a = static_cast<std::size_t>((f + 1) % 4),
                 b = static_cast<std::size_t>((f + 2) % 4),
                 d = static_cast<std::size_t>((f + 3) % 4);
      tris.push_back(f % 2 == 0 ? Tri{v[a], v[b], v[d]} : Tri{v[a], v[d], v[b]});
    }
  }
  const ClosedManifold m = closed_manifold(tris, t.sample_count());
  stats.inside_cells = inside;
  stats.boundary_manifold = m.closed_manifold;
  stats.boundary_euler_characteristic = m.euler_characteristic;
  stats.solid_euler_characteristic = m.euler_characteristic / 2;
}

// The surface triangles as Delaunay facets (walls), with what each says about its two
// cells.
struct WallScan {
  // Per triangle: the smaller cell having it as a facet and that facet's local index, or
  // (-1, -1) when the triangle is not a Delaunay facet.
  std::vector<std::pair<int, int>> where;
  std::vector<unsigned char> wall;  // per cell, bit i: facet opposite vertex i is a triangle
  std::vector<char> label;          // per cell: what its walls say, kUnknown without walls
  std::vector<char> contradictory;  // per cell: two of its walls disagree
};

// The surface's triangles, in its order, in internal sample numbers.
std::vector<Tri> internal_triangles(const Triangulation& t, const TriangleMesh& surface) {
  std::vector<Tri> tris(static_cast<std::size_t>(surface.triangles.rows()));
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int c = 0; c < 3; ++c)
      tris[i][static_cast<std::size_t>(c)] =
          t.internal[static_cast<std::size_t>(surface.triangles(static_cast<Eigen::Index>(i), c))];
  return tris;
}

// Per triangle, a cell having it as a facet and that facet's local index, or (-1, -1).
// Batched by the triangle's first sample: one pass over that sample's cells serves all of
// its triangles, and stops once they are all found.
std::vector<std::pair<int, int>> locate_facets(const Triangulation& t,
                                               const std::vector<Tri>& tris) {
  const int ns = t.sample_count();
  std::vector<int> offsets(static_cast<std::size_t>(ns) + 1, 0), owned(tris.size());
  for (const Tri& tri : tris) ++offsets[static_cast<std::size_t>(tri[0]) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < tris.size(); ++i)
      owned[static_cast<std::size_t>(fill[static_cast<std::size_t>(tris[i][0])]++)] =
          static_cast<int>(i);
  }
  std::vector<std::pair<int, int>> where(tris.size(), {-1, -1});
  tbb::parallel_for(0, ns, [&](int a) {
    const int tb = offsets[static_cast<std::size_t>(a)],
              te = offsets[static_cast<std::size_t>(a) + 1];
    int left = te - tb;
    for (int k = t.vertex_cell_offsets[static_cast<std::size_t>(a)];
         left > 0 && k < t.vertex_cell_offsets[static_cast<std::size_t>(a) + 1]; ++k) {
      const int cell = t.vertex_cells[static_cast<std::size_t>(k)];
      const auto& v = t.cell_vertex[static_cast<std::size_t>(cell)];
      auto at = [&](int s) {  // local index of sample s in the cell, or -1
        for (int l = 0; l < 4; ++l)
          if (v[static_cast<std::size_t>(l)] == s) return l;
        return -1;
      };
      for (int i = tb; i < te; ++i) {
        const auto tri = static_cast<std::size_t>(owned[static_cast<std::size_t>(i)]);
        if (where[tri].first >= 0) continue;
        const int ib = at(tris[tri][1]);
        if (ib < 0) continue;
        const int ic = at(tris[tri][2]);
        if (ic < 0) continue;
        // The cell holds a (it is one of a's cells), b and c: the facet is opposite the
        // fourth vertex, whose local index completes 0 + 1 + 2 + 3.
        where[tri] = {cell, 6 - ib - ic - at(a)};
        --left;
      }
    }
  });
  return where;
}

// Which side of triangle `tri`, facet f of cell c, the cell lies on: inside when the
// triangle (counter-clockwise seen from outside the surface) runs the way the facet does
// seen from outside the positively oriented cell, outside when it runs the other way.
char side_of_wall(const Triangulation& t, int c, int f, const Tri& tri) {
  const auto& v = t.cell_vertex[static_cast<std::size_t>(c)];
  const int a = v[static_cast<std::size_t>((f + 1) % 4)],
            b = v[static_cast<std::size_t>((f + 2) % 4)],
            d = v[static_cast<std::size_t>((f + 3) % 4)];
  const Tri out_ccw = f % 2 == 0 ? Tri{a, b, d} : Tri{a, d, b};
  int r = 0;
  while (tri[static_cast<std::size_t>(r)] != out_ccw[0]) ++r;
  return tri[static_cast<std::size_t>((r + 1) % 3)] == out_ccw[1] ? kIn : kOut;
}

// The walls' labels, given where the triangles are (locate_facets). In parallel: each wall
// ORs into its two cells' flags (facet bit, and what it says), so the result does not depend on
// the order of the walls.
WallScan scan_walls(const Triangulation& t, const std::vector<Tri>& tris,
                    std::vector<std::pair<int, int>> where) {
  const auto nc = static_cast<std::size_t>(t.cell_count());
  WallScan out;
  out.where = std::move(where);
  constexpr unsigned char kSaysIn = 1u << 4, kSaysOut = 1u << 5;
  std::vector<unsigned char> flags(nc, 0);
  auto mark = [&](int c, int f, char lab) {
    const auto bits = static_cast<unsigned char>((1u << f) | (lab == kIn ? kSaysIn : kSaysOut));
    __atomic_fetch_or(&flags[static_cast<std::size_t>(c)], bits, __ATOMIC_RELAXED);
  };
  tbb::parallel_for(std::size_t{0}, tris.size(), [&](std::size_t w) {
    const auto [cell, l] = out.where[w];
    if (cell < 0) return;
    const char side = side_of_wall(t, cell, l, tris[w]);
    mark(cell, l, side);
    const int other = t.cell_neighbor[static_cast<std::size_t>(cell)][static_cast<std::size_t>(l)];
    if (other >= 0) mark(other, t.mirror(other, cell), side == kIn ? kOut : kIn);
  });
  out.wall.resize(nc);
  out.label.resize(nc);
  out.contradictory.resize(nc);
  tbb::parallel_for(std::size_t{0}, nc, [&](std::size_t c) {
    const unsigned char f = flags[c];
    out.wall[c] = f & 15u;
    out.contradictory[c] = (f & kSaysIn) && (f & kSaysOut);
    out.label[c] = (f & kSaysIn) ? kIn : (f & kSaysOut) ? kOut : kUnknown;
  });
  return out;
}

bool is_delaunay_facet(const Triangulation& t, const Tri& tri) {
  return find_facet(t, tri[0], tri[1], tri[2]).first >= 0;
}

// A surface triangle that is not a Delaunay facet leaves a gap in the walls of the flood
// fill. Such triangles sit on nearly flat quads whose other diagonal is Delaunay: flipping
// the surface edge (which keeps the surface a closed manifold with the same samples)
// closes the gap. Flips `tris` in place and locates the flipped ones in `where`.
void flip_to_delaunay(const Triangulation& t, std::vector<Tri>& tris,
                      std::vector<std::pair<int, int>>& where) {
  std::vector<char> ok(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) ok[i] = where[i].first >= 0;
  // Triangles at each sample: a CSR of the input, and the changed lists after flips.
  std::vector<int> offsets(static_cast<std::size_t>(t.sample_count()) + 1, 0), at(3 * tris.size());
  for (const Tri& tri : tris)
    for (int v : tri) ++offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < tris.size(); ++i)
      for (int v : tris[i])
        at[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(i);
  }
  std::unordered_map<int, std::vector<int>> changed;
  auto triangles_at = [&](int v) {
    const auto it = changed.find(v);
    if (it != changed.end()) return it->second;
    return std::vector<int>(at.begin() + offsets[static_cast<std::size_t>(v)],
                            at.begin() + offsets[static_cast<std::size_t>(v) + 1]);
  };
  auto has = [](const Tri& tri, int v) { return tri[0] == v || tri[1] == v || tri[2] == v; };
  std::vector<int> flipped;
  for (bool again = true; again;) {
    again = false;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (ok[i]) continue;
      for (int e = 0; e < 3 && !ok[i]; ++e) {
        // tris[i] = (a, b, c) with shared edge b->c; neighbour (c, b, d). Flip to (a, b, d),
        // (a, d, c).
        const int a = tris[i][static_cast<std::size_t>(e)],
                  b = tris[i][static_cast<std::size_t>((e + 1) % 3)],
                  c = tris[i][static_cast<std::size_t>((e + 2) % 3)];
        int j = -1;
        for (int k : triangles_at(b))
          if (k != static_cast<int>(i) && has(tris[static_cast<std::size_t>(k)], c)) j = k;
        if (j < 0) continue;
        int d = -1;
        for (int v : tris[static_cast<std::size_t>(j)])
          if (v != b && v != c) d = v;
        bool edge_ad = false;
        for (int k : triangles_at(a))
          edge_ad = edge_ad || has(tris[static_cast<std::size_t>(k)], d);
        if (d < 0 || d == a || edge_ad) continue;
        const Tri t1{a, b, d}, t2{a, d, c};
        if (!is_delaunay_facet(t, t1) || !is_delaunay_facet(t, t2)) continue;
        // a gains j, d gains i, b loses j, c loses i.
        const int ii = static_cast<int>(i);
        auto edit = [&](int v, int add, int remove) {
          std::vector<int> list = triangles_at(v);
          if (remove >= 0) list.erase(std::remove(list.begin(), list.end(), remove), list.end());
          if (add >= 0) list.push_back(add);
          changed[v] = std::move(list);
        };
        edit(a, j, -1);
        edit(d, ii, -1);
        edit(b, -1, j);
        edit(c, -1, ii);
        tris[i] = t1;
        tris[static_cast<std::size_t>(j)] = t2;
        ok[i] = ok[static_cast<std::size_t>(j)] = 1;
        flipped.push_back(ii);
        flipped.push_back(j);
        again = true;
      }
    }
  }
  for (int i : flipped) {
    const Tri& tri = tris[static_cast<std::size_t>(i)];
    where[static_cast<std::size_t>(i)] = find_facet(t, tri[0], tri[1], tri[2]);
  }
}

// Cells labelled by the exact centroid test: those around the missing triangles'
// samples (`rings` rings of neighbours) and those whose walls disagree.
std::vector<int> exact_cells(const Triangulation& t, const std::vector<Tri>& missing, int rings,
                             const std::vector<char>& contradictory) {
  std::vector<int> exact;
  for (int i = 0; i < t.cell_count(); ++i)
    if (contradictory[static_cast<std::size_t>(i)]) exact.push_back(i);
  std::vector<int> ring;
  for (const Tri& m : missing) ring.insert(ring.end(), m.begin(), m.end());
  auto sort_unique = [](std::vector<int>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  sort_unique(ring);
  auto cells_of = [&](int s) {
    return std::make_pair(
        t.vertex_cells.begin() + t.vertex_cell_offsets[static_cast<std::size_t>(s)],
        t.vertex_cells.begin() + t.vertex_cell_offsets[static_cast<std::size_t>(s) + 1]);
  };
  for (int r = 1; r < rings; ++r) {
    std::vector<int> next = ring;
    for (int s : ring) {
      const auto [b, e] = cells_of(s);
      for (auto it = b; it != e; ++it)
        for (int v : t.cell_vertex[static_cast<std::size_t>(*it)]) next.push_back(v);
    }
    sort_unique(next);
    ring.swap(next);
  }
  for (int s : ring) {
    const auto [b, e] = cells_of(s);
    exact.insert(exact.end(), b, e);
  }
  sort_unique(exact);
  return exact;
}

// The labelled cells, in index order: the fills' seeds.
std::vector<int> labelled_cells(const std::vector<char>& label) {
  std::vector<int> cells;
  cells.reserve(label.size());
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] != kUnknown) cells.push_back(static_cast<int>(i));
  return cells;
}

// Breadth first from every labelled cell in index order, across non-wall facets.
void sequential_fill(const Triangulation& t, const std::vector<unsigned char>& wall,
                     std::vector<char>& label) {
  std::vector<int> queue = labelled_cells(label);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto i = static_cast<std::size_t>(queue[head]);
    for (int f = 0; f < 4; ++f) {
      if (wall[i] & (1u << f)) continue;
      const int j = t.cell_neighbor[i][static_cast<std::size_t>(f)];
      if (j < 0 || label[static_cast<std::size_t>(j)] != kUnknown) continue;
      label[static_cast<std::size_t>(j)] = label[i];
      queue.push_back(j);
    }
  }
}

// The same fill level by level, each level in parallel (a cell is claimed by an atomic
// exchange from unknown). False, with `label` partly filled, when a non-wall facet joins two
// labels: every such facet is seen from a side processed after the other side was labelled.
bool parallel_fill(const Triangulation& t, const std::vector<unsigned char>& wall,
                   std::vector<char>& label) {
  std::vector<int> frontier = labelled_cells(label);
  bool conflict = false;
  tbb::enumerable_thread_specific<std::vector<int>> next_by;
  while (!frontier.empty() && !conflict) {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, frontier.size()),
        [&](const tbb::blocked_range<std::size_t>& r) {
          std::vector<int>& next = next_by.local();
          for (std::size_t q = r.begin(); q != r.end(); ++q) {
            const auto i = static_cast<std::size_t>(frontier[q]);
            const char mine = label[i];
            for (int f = 0; f < 4; ++f) {
              if (wall[i] & (1u << f)) continue;
              const int j = t.cell_neighbor[i][static_cast<std::size_t>(f)];
              if (j < 0) continue;
              char seen = kUnknown;
              if (__atomic_compare_exchange_n(&label[static_cast<std::size_t>(j)], &seen, mine,
                                              false, __ATOMIC_RELAXED, __ATOMIC_RELAXED))
                next.push_back(j);
              else if (seen != mine)
                __atomic_store_n(&conflict, true, __ATOMIC_RELAXED);
            }
          }
        });
    frontier.clear();
    for (std::vector<int>& next : next_by) {
      frontier.insert(frontier.end(), next.begin(), next.end());
      next.clear();
    }
  }
  return !conflict;
}

}  // namespace

std::vector<char> label_cells(const Triangulation& t, const TriangleMesh& surface,
                              const VoronoiParams& params, VoronoiStats& stats) {
  const std::size_t nc = t.cell_vertex.size();
  std::vector<Tri> tris = internal_triangles(t, surface);
  std::vector<std::pair<int, int>> where = locate_facets(t, tris);
  if (std::any_of(where.begin(), where.end(), [](const auto& w) { return w.first < 0; }))
    flip_to_delaunay(t, tris, where);
  WallScan scan = scan_walls(t, tris, std::move(where));
  std::vector<Tri> missing;
  for (std::size_t i = 0; i < tris.size(); ++i)
    if (scan.where[i].first < 0) missing.push_back(tris[i]);
  stats.missing_surface_triangles = static_cast<int>(missing.size());
  std::vector<char>& label = scan.label;
  const std::vector<unsigned char>& wall = scan.wall;
  // Exact labels around surface triangles missing from the triangulation (and for cells
  // whose walls disagree): the flood fill would leak through the gap.
  const std::vector<int> exact = exact_cells(t, missing, params.repair_rings, scan.contradictory);
  if (!exact.empty()) {
    const InsideTest inside(surface);
    for (int i : exact) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (int s : t.cell_vertex[static_cast<std::size_t>(i)]) g += vec(t, s) / 4;
      label[static_cast<std::size_t>(i)] = inside.inside(g) ? kIn : kOut;
    }
  }
  stats.relabelled_cells = static_cast<int>(exact.size());

  // Flood fill across non-wall facets from every labelled cell; exactly labelled cells keep
  // their label. On a consistent surface every cell a fill reaches is connected without
  // crossing a wall only to seeds of one label, so the order does not matter and the fill
  // runs in parallel. Where two labels meet across a non-wall facet the order does matter:
  // then the fill is redone sequentially, breadth first from the seeds in index order.
  const std::vector<char> seeds = label;
  stats.labels_met = !parallel_fill(t, wall, label);
  if (stats.labels_met) {
    label = seeds;
    sequential_fill(t, wall, label);
  }
  // Cells no flood reached lie in pockets between walls; hull cells without a wall touch
  // the infinite (outside) cells.
  for (std::size_t i = 0; i < nc; ++i)
    if (label[i] == kUnknown) label[i] = kOut;
  return label;
}

void inside_figures(const Triangulation& t, const std::vector<char>& label, VoronoiStats& stats) {
  topology_figures(t, label, stats);
  stats.inside_volume_mm3 = 0;
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] != kIn) continue;
    const auto& v = t.cell_vertex[i];
    const Eigen::Vector3d p0 = vec(t, v[0]);
    Eigen::Matrix3d m;
    for (int k = 1; k < 4; ++k)
      m.row(k - 1) = (vec(t, v[static_cast<std::size_t>(k)]) - p0).transpose();
    stats.inside_volume_mm3 += std::abs(m.determinant()) / 6.0;
  }
}

}  // namespace rvmedial::detail
