#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <unordered_map>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "surface/inside.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial::detail {

namespace {

constexpr char kUnknown = -1, kOut = 0, kIn = 1;

char label_of(const std::vector<char>& label, DtCell c) {
  return c->info() < 0 ? kOut : label[static_cast<std::size_t>(c->info())];
}

// Topology of the inside region from its boundary: the facets between inside and outside
// cells, as a triangle mesh. When that is a closed 2-manifold, the inside region is a
// 3-manifold whose Euler characteristic is half its boundary's (for a ball: 1 and 2).
void topology_figures(const Triangulation& t, const std::vector<char>& label, VoronoiStats& stats) {
  std::vector<std::array<int, 3>> tris;
  int inside = 0;
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    if (label[i] != kIn) continue;
    ++inside;
    const DtCell c = t.cells[i];
    for (int f = 0; f < 4; ++f) {
      if (label_of(label, c->neighbor(f)) == kIn) continue;
      // Vertices of facet f, counter-clockwise seen from outside the cell.
      const int a = (f + 1) % 4, b = (f + 2) % 4, d = (f + 3) % 4;
      if (f % 2 == 0)
        tris.push_back({c->vertex(a)->info(), c->vertex(d)->info(), c->vertex(b)->info()});
      else
        tris.push_back({c->vertex(a)->info(), c->vertex(b)->info(), c->vertex(d)->info()});
    }
  }
  TriangleMesh boundary;
  boundary.vertices = RowMatrix3d::Zero(static_cast<Eigen::Index>(t.vertex_of.size()), 3);
  boundary.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t k = 0; k < tris.size(); ++k)
    boundary.triangles.row(static_cast<Eigen::Index>(k)) << tris[k][0], tris[k][1], tris[k][2];
  const MeshMeasures m = measure_mesh(boundary);
  stats.inside_cells = inside;
  stats.boundary_euler_characteristic = m.euler_characteristic;
  stats.boundary_manifold = m.closed() && m.manifold();
  // Not a manifold boundary: report the boundary's value, which then does not determine the
  // solid's (the check that matters, boundary_manifold, has failed anyway).
  stats.solid_euler_characteristic =
      stats.boundary_manifold ? m.euler_characteristic / 2 : m.euler_characteristic;
}

using Tri = std::array<int, 3>;

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
         static_cast<std::uint32_t>(std::max(a, b));
}

// Three sample indices (each below 2^21) as one key, independent of their order.
std::uint64_t triple_key(int a, int b, int c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 42) | (static_cast<std::uint64_t>(b) << 21) |
         static_cast<std::uint64_t>(c);
}

bool is_delaunay_facet(const Triangulation& t, const Tri& tri) {
  DtCell c;
  int i, j, k;
  return t.dt.is_facet(t.vertex_of[static_cast<std::size_t>(tri[0])],
                       t.vertex_of[static_cast<std::size_t>(tri[1])],
                       t.vertex_of[static_cast<std::size_t>(tri[2])], c, i, j, k);
}

// Per triangle, a finite cell having it as a facet and that facet's index, or (-1, -1):
// one pass over the cells with a hash of the triangles (much cheaper than CGAL's is_facet
// per triangle, which walks vertex stars).
std::vector<std::pair<int, int>> locate_facets(const Triangulation& t,
                                               const std::vector<Tri>& tris) {
  std::unordered_map<std::uint64_t, int> tri_of;
  tri_of.reserve(2 * tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i)
    tri_of.emplace(triple_key(tris[i][0], tris[i][1], tris[i][2]), static_cast<int>(i));
  std::vector<std::pair<int, int>> where(tris.size(), {-1, -1});
  for (std::size_t ci = 0; ci < t.cells.size(); ++ci)
    for (int f = 0; f < 4; ++f) {
      const DtCell c = t.cells[ci];
      const auto it =
          tri_of.find(triple_key(c->vertex((f + 1) % 4)->info(), c->vertex((f + 2) % 4)->info(),
                                 c->vertex((f + 3) % 4)->info()));
      if (it != tri_of.end() && where[static_cast<std::size_t>(it->second)].first < 0)
        where[static_cast<std::size_t>(it->second)] = {static_cast<int>(ci), f};
    }
  return where;
}

// A surface triangle that is not a Delaunay facet leaves a gap in the walls of the flood
// fill. Such triangles sit on nearly flat quads whose other diagonal is Delaunay: flipping
// the surface edge (which keeps the surface a closed manifold with the same samples)
// closes the gap. Returns the wall triangles; `missing` gets those still not Delaunay.
std::vector<Tri> delaunay_walls(const Triangulation& t, const TriangleMesh& surface,
                                std::vector<Tri>& missing,
                                std::vector<std::pair<int, int>>& where) {
  std::vector<Tri> tris(static_cast<std::size_t>(surface.triangles.rows()));
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int c = 0; c < 3; ++c)
      tris[i][static_cast<std::size_t>(c)] = surface.triangles(static_cast<Eigen::Index>(i), c);
  where = locate_facets(t, tris);
  std::vector<char> ok(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) ok[i] = where[i].first >= 0;
  missing.clear();
  if (std::all_of(ok.begin(), ok.end(), [](char v) { return v != 0; })) return tris;
  std::unordered_map<std::uint64_t, std::array<int, 2>> edge_tris;
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      auto [it, fresh] = edge_tris.try_emplace(edge_key(tris[i][c], tris[i][(c + 1) % 3]),
                                               std::array<int, 2>{-1, -1});
      it->second[it->second[0] < 0 ? 0 : 1] = static_cast<int>(i);
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      if (ok[i]) continue;
      for (int e = 0; e < 3 && !ok[i]; ++e) {
        // tris[i] = (a, b, c) with shared edge b->c; neighbour (c, b, d). Flip to (a, b, d), (a, d,
        // c).
        const int a = tris[i][static_cast<std::size_t>(e)],
                  b = tris[i][static_cast<std::size_t>((e + 1) % 3)],
                  c = tris[i][static_cast<std::size_t>((e + 2) % 3)];
        const auto& pair = edge_tris.at(edge_key(b, c));
        const int j = pair[0] == static_cast<int>(i) ? pair[1] : pair[0];
        if (j < 0) continue;
        int d = -1;
        for (int v : tris[static_cast<std::size_t>(j)])
          if (v != b && v != c) d = v;
        if (d < 0 || d == a || edge_tris.count(edge_key(a, d))) continue;
        const Tri t1{a, b, d}, t2{a, d, c};
        if (!is_delaunay_facet(t, t1) || !is_delaunay_facet(t, t2)) continue;
        edge_tris.erase(edge_key(b, c));
        edge_tris[edge_key(a, d)] = {static_cast<int>(i), j};
        auto retarget = [&](int u, int v, int from, int to) {
          auto& p = edge_tris.at(edge_key(u, v));
          (p[0] == from ? p[0] : p[1]) = to;
        };
        retarget(b, d, j, static_cast<int>(i));  // edge b-d moves from the neighbour to t1
        retarget(a, c, static_cast<int>(i), j);  // edge a-c moves from tris[i] to t2
        tris[i] = t1;
        tris[static_cast<std::size_t>(j)] = t2;
        ok[i] = ok[static_cast<std::size_t>(j)] = 1;
        changed = true;
      }
    }
  }
  missing.clear();
  for (std::size_t i = 0; i < tris.size(); ++i)
    if (!ok[i]) missing.push_back(tris[i]);
  where = locate_facets(t, tris);  // after flips
  return tris;
}

}  // namespace

std::vector<char> label_cells(const Triangulation& t, const TriangleMesh& surface,
                              const VoronoiParams& params, VoronoiStats& stats) {
  const std::size_t nc = t.cells.size();
  std::vector<char> label(nc, kUnknown);
  std::vector<unsigned char> wall(nc, 0);  // bit i: facet opposite vertex i is a surface triangle
  std::vector<char> fixed(nc, 0);
  std::vector<int> missing_vertices;
  std::vector<Tri> missing;
  std::vector<std::pair<int, int>> where;
  const std::vector<Tri> walls = delaunay_walls(t, surface, missing, where);
  stats.missing_surface_triangles = static_cast<int>(missing.size());
  for (const Tri& m : missing) missing_vertices.insert(missing_vertices.end(), m.begin(), m.end());

  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Tri& tri = walls[w];
    const DtVertex a = t.vertex_of[static_cast<std::size_t>(tri[0])];
    const DtVertex b = t.vertex_of[static_cast<std::size_t>(tri[1])];
    const DtVertex c = t.vertex_of[static_cast<std::size_t>(tri[2])];
    const auto [ci, l] = where[w];
    if (ci < 0) continue;  // still missing after the flips
    const DtCell cell = t.cells[static_cast<std::size_t>(ci)];
    const DtCell other = cell->neighbor(l);
    // The triangle is counter-clockwise seen from outside: a positive orientation of
    // (a, b, c, d) puts d on the outer side, so `cell` is then outside.
    const bool cell_outside = CGAL::orientation(a->point(), b->point(), c->point(),
                                                cell->vertex(l)->point()) == CGAL::POSITIVE;
    const std::pair<DtCell, char> sides[2] = {{cell, cell_outside ? kOut : kIn},
                                              {other, cell_outside ? kIn : kOut}};
    for (const auto& [side, lab] : sides) {
      if (side->info() < 0) continue;
      const auto idx = static_cast<std::size_t>(side->info());
      wall[idx] |= static_cast<unsigned char>(1u << (side == cell ? l : other->index(cell)));
      if (label[idx] != kUnknown && label[idx] != lab)
        fixed[idx] = 1;  // contradictory walls: decide exactly
      label[idx] = lab;
    }
  }

  // Exact labels around surface triangles missing from the triangulation (and for cells
  // whose walls disagree): the flood fill would leak through the gap.
  std::vector<std::size_t> exact;
  for (std::size_t i = 0; i < nc; ++i)
    if (fixed[i]) exact.push_back(i);
  if (!missing_vertices.empty()) {
    std::sort(missing_vertices.begin(), missing_vertices.end());
    missing_vertices.erase(std::unique(missing_vertices.begin(), missing_vertices.end()),
                           missing_vertices.end());
    std::vector<DtVertex> ring;
    for (int v : missing_vertices) ring.push_back(t.vertex_of[static_cast<std::size_t>(v)]);
    for (int r = 1; r < params.repair_rings; ++r) {
      std::vector<DtVertex> next = ring;
      for (DtVertex v : ring) t.dt.finite_adjacent_vertices(v, std::back_inserter(next));
      std::sort(next.begin(), next.end());
      next.erase(std::unique(next.begin(), next.end()), next.end());
      ring.swap(next);
    }
    for (DtVertex v : ring) {
      std::vector<DtCell> inc;
      t.dt.finite_incident_cells(v, std::back_inserter(inc));
      for (DtCell c : inc) exact.push_back(static_cast<std::size_t>(c->info()));
    }
  }
  std::sort(exact.begin(), exact.end());
  exact.erase(std::unique(exact.begin(), exact.end()), exact.end());
  if (!exact.empty()) {
    const InsideTest inside(surface);
    for (std::size_t i : exact) {
      const DtCell c = t.cells[i];
      const DtPoint g = CGAL::centroid(c->vertex(0)->point(), c->vertex(1)->point(),
                                       c->vertex(2)->point(), c->vertex(3)->point());
      label[i] = inside.inside(Eigen::Vector3d(g.x(), g.y(), g.z())) ? kIn : kOut;
      fixed[i] = 1;
    }
  }
  stats.relabelled_cells = static_cast<int>(exact.size());

  // Flood fill across non-wall facets, breadth first from every labelled cell in index
  // order (deterministic); exactly labelled cells keep their label.
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < nc; ++i)
    if (label[i] != kUnknown) queue.push_back(i);
  while (!queue.empty()) {
    const std::size_t i = queue.front();
    queue.pop_front();
    const DtCell c = t.cells[i];
    for (int f = 0; f < 4; ++f) {
      if (wall[i] & (1u << f)) continue;
      const DtCell n = c->neighbor(f);
      if (n->info() < 0) continue;
      const auto j = static_cast<std::size_t>(n->info());
      if (label[j] == kUnknown) {
        label[j] = label[i];
        queue.push_back(j);
      }
    }
  }
  // Cells no flood reached lie in pockets between walls; hull cells without a wall touch
  // the infinite (outside) cells.
  for (std::size_t i = 0; i < nc; ++i)
    if (label[i] == kUnknown) label[i] = kOut;
  topology_figures(t, label, stats);
  stats.inside_volume_mm3 = 0;
  for (std::size_t i = 0; i < nc; ++i)
    if (label[i] == kIn) stats.inside_volume_mm3 += std::abs(t.dt.tetrahedron(t.cells[i]).volume());
  return label;
}

}  // namespace rvmedial::detail
