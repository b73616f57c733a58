#include "voronoi/voronoi.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial {

namespace {

using namespace detail;

Eigen::Vector3d eig(const DtPoint& p) {
  return {p.x(), p.y(), p.z()};
}

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x)
    x = parent[static_cast<std::size_t>(x)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
  return x;
}

std::array<DtPoint, 4> cell_key(const Triangulation& t, int i) {
  const DtCell c = t.cells[static_cast<std::size_t>(i)];
  std::array<DtPoint, 4> p{c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                           c->vertex(3)->point()};
  std::sort(p.begin(), p.end());
  return p;
}

// Voronoi vertex id per inside cell (-1 for outside cells): cells that share one
// circumsphere (an exact predicate decides) become one vertex, so that grid-like, massively
// cospherical samples give no zero-length Voronoi edges and no spurious facets.
std::vector<int> merge_cospherical(const Triangulation& t, const std::vector<char>& inside,
                                   VoronoiStats& stats, std::vector<int>& representative) {
  const int nc = static_cast<int>(t.cells.size());
  std::vector<int> parent(static_cast<std::size_t>(nc));
  std::iota(parent.begin(), parent.end(), 0);
  // The exact tests in parallel (bit f of cospherical[i]: cell i and its neighbour f share a
  // sphere), the unions in order.
  std::vector<unsigned char> cospherical(static_cast<std::size_t>(nc), 0);
  tbb::parallel_for(0, nc, [&](int i) {
    if (!inside[static_cast<std::size_t>(i)]) return;
    const DtCell c = t.cells[static_cast<std::size_t>(i)];
    for (int f = 0; f < 4; ++f) {
      const DtCell n = c->neighbor(f);
      const int j = n->info();
      if (j <= i || !inside[static_cast<std::size_t>(j)]) continue;
      if (t.dt.side_of_sphere(c, n->vertex(n->index(c))->point()) == CGAL::ON_BOUNDARY)
        cospherical[static_cast<std::size_t>(i)] |= static_cast<unsigned char>(1u << f);
    }
  });
  for (int i = 0; i < nc; ++i)
    for (int f = 0; f < 4; ++f)
      if (cospherical[static_cast<std::size_t>(i)] & (1u << f)) {
        const int a = find_root(parent, i),
                  b = find_root(parent, t.cells[static_cast<std::size_t>(i)]->neighbor(f)->info());
        parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
  // One representative per class, the cell with the smallest sorted vertex tuple, and
  // vertex ids in that order: canonical, whatever order CGAL stores cells in.
  std::vector<std::array<DtPoint, 4>> key(static_cast<std::size_t>(nc));
  tbb::parallel_for(0, nc, [&](int i) {
    if (inside[static_cast<std::size_t>(i)]) key[static_cast<std::size_t>(i)] = cell_key(t, i);
  });
  auto less = [&](int a, int b) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
  };
  std::vector<int> best(static_cast<std::size_t>(nc), -1);
  for (int i = 0; i < nc; ++i) {
    if (!inside[static_cast<std::size_t>(i)]) continue;
    const auto r = static_cast<std::size_t>(find_root(parent, i));
    if (best[r] < 0 || less(i, best[r])) best[r] = i;
    if (static_cast<int>(r) != i) ++stats.merged_cells;
  }
  representative.clear();
  for (int i = 0; i < nc; ++i)
    if (inside[static_cast<std::size_t>(i)] && find_root(parent, i) == i)
      representative.push_back(best[static_cast<std::size_t>(i)]);
  tbb::parallel_sort(representative.begin(), representative.end(), less);
  std::vector<int> class_id(static_cast<std::size_t>(nc), -1);
  for (std::size_t k = 0; k < representative.size(); ++k)
    class_id[static_cast<std::size_t>(find_root(parent, representative[k]))] = static_cast<int>(k);
  std::vector<int> vertex(static_cast<std::size_t>(nc), -1);
  for (int i = 0; i < nc; ++i)
    if (inside[static_cast<std::size_t>(i)])
      vertex[static_cast<std::size_t>(i)] =
          class_id[static_cast<std::size_t>(find_root(parent, i))];
  return vertex;
}

// Voronoi facets dual to Delaunay edges all of whose cells are inside, sorted by their
// generator points (not sample indices, so that shuffled samples give the same order).
void inner_facets(const Triangulation& t, const std::vector<int>& vertex, InnerVoronoi& out) {
  std::vector<Delaunay::Edge> edges(t.dt.finite_edges_begin(), t.dt.finite_edges_end());
  const std::size_t ne = edges.size();
  // Ring of edge e into `ring` (vertex ids, consecutive repeats removed, canonical start and
  // direction); false when a cell around e is outside.
  auto ring_of = [&](std::size_t e, std::vector<int>& ring) {
    ring.clear();
    auto c = t.dt.incident_cells(edges[e]), done = c;
    do {
      const int id = c->info() < 0 ? -1 : vertex[static_cast<std::size_t>(c->info())];
      if (id < 0) return false;
      if (ring.empty() || ring.back() != id) ring.push_back(id);
    } while (++c != done);
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() < 3) return true;
    std::rotate(ring.begin(), std::min_element(ring.begin(), ring.end()), ring.end());
    if (ring.back() < ring[1]) std::reverse(ring.begin() + 1, ring.end());
    return true;
  };
  // Two parallel passes (sizes, then rings into one flat buffer), each edge in its own slot.
  std::vector<int> size(ne, -1);  // -1 not inner, 0 degenerate
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ne),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::vector<int> ring;
                      for (std::size_t e = r.begin(); e != r.end(); ++e)
                        if (ring_of(e, ring))
                          size[e] = ring.size() >= 3 ? static_cast<int>(ring.size()) : 0;
                    });
  std::vector<std::size_t> kept;
  for (std::size_t e = 0; e < ne; ++e) {
    if (size[e] > 0)
      kept.push_back(e);
    else if (size[e] == 0)
      ++out.stats.degenerate_facets;
  }
  auto key = [&](std::size_t e) {
    return std::minmax(edges[e].first->vertex(edges[e].second)->point(),
                       edges[e].first->vertex(edges[e].third)->point());
  };
  std::vector<std::pair<std::pair<DtPoint, DtPoint>, std::size_t>> order(kept.size());
  tbb::parallel_for(std::size_t{0}, kept.size(), [&](std::size_t i) {
    order[i] = {key(kept[i]), kept[i]};
  });
  tbb::parallel_sort(order.begin(), order.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
  out.generators.resize(order.size());
  out.ring_offsets.assign(order.size() + 1, 0);
  for (std::size_t f = 0; f < order.size(); ++f)
    out.ring_offsets[f + 1] = out.ring_offsets[f] + size[order[f].second];
  out.ring.resize(static_cast<std::size_t>(out.ring_offsets.back()));
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, order.size()),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::vector<int> ring;
                      for (std::size_t f = r.begin(); f != r.end(); ++f) {
                        const Delaunay::Edge& e = edges[order[f].second];
                        ring_of(order[f].second, ring);
                        std::copy(ring.begin(), ring.end(), out.ring.begin() + out.ring_offsets[f]);
                        const int p = e.first->vertex(e.second)->info(),
                                  q = e.first->vertex(e.third)->info();
                        out.generators[f] = {std::min(p, q), std::max(p, q)};
                      }
                    });
  out.stats.inner_facets = static_cast<int>(order.size());
}

// Inner poles, and umbrellas: the Delaunay facets at p whose dual Voronoi edge crosses the
// plane through p perpendicular to the pole vector (Dey & Zhao's cocone surface at p).
void poles_and_umbrellas(const Triangulation& t, const std::vector<char>& inside,
                         const TriangleMesh& surface, InnerVoronoi& out) {
  const std::size_t ns = t.vertex_of.size();
  out.inner_pole.resize(static_cast<Eigen::Index>(ns), 3);
  std::vector<double> best(ns, -1.0);
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    if (!inside[i]) continue;
    for (int k = 0; k < 4; ++k) {
      const DtVertex v = t.cells[i]->vertex(k);
      const auto s = static_cast<std::size_t>(v->info());
      const double d = CGAL::squared_distance(v->point(), t.centre[i]);
      if (d > best[s]) {
        best[s] = d;
        out.inner_pole.row(static_cast<Eigen::Index>(s)) = eig(t.centre[i]).transpose();
      }
    }
  }
  std::vector<Eigen::Vector3d> axis(ns);  // unit, from p towards its inner pole
  for (std::size_t s = 0; s < ns; ++s) {
    const Eigen::Vector3d p = surface.vertices.row(static_cast<Eigen::Index>(s)).transpose();
    if (best[s] > 0)
      axis[s] = (out.inner_pole.row(static_cast<Eigen::Index>(s)).transpose() - p).normalized();
    else {
      axis[s] =
          Eigen::Vector3d::UnitZ();  // no inside cell at p: cannot happen for a closed surface
      out.inner_pole.row(static_cast<Eigen::Index>(s)) = p.transpose();
    }
  }

  // Per facet (in parallel, one slot each): its unit normal, circumradius, and which of its
  // three samples have it in their umbrella; then a scatter into per-sample lists.
  const std::vector<Delaunay::Facet> facets(t.dt.finite_facets_begin(), t.dt.finite_facets_end());
  struct FacetData {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    double radius = 0;
    std::array<int, 3> sample{-1, -1, -1};  // samples whose umbrella holds the facet, or -1
  };
  std::vector<FacetData> data(facets.size());
  tbb::parallel_for(std::size_t{0}, facets.size(), [&](std::size_t fi) {
    DtCell c = facets[fi].first;
    int opp = facets[fi].second;
    DtCell m = c->neighbor(opp);
    if (c->info() < 0) {  // keep the finite cell in c
      std::swap(c, m);
      opp = c->index(m);
    }
    std::array<DtPoint, 3> tri{c->vertex((opp + 1) % 4)->point(), c->vertex((opp + 2) % 4)->point(),
                               c->vertex((opp + 3) % 4)->point()};
    std::sort(tri.begin(), tri.end());  // order-independent rounding (only |n . u| is used)
    const DtPoint &a = tri[0], &b = tri[1], &d = tri[2];
    const Eigen::Vector3d A = eig(a), B = eig(b), D = eig(d);
    Eigen::Vector3d normal = (B - A).cross(D - A);
    const double len = normal.norm();
    if (len == 0) return;
    normal /= len;
    const Eigen::Vector3d c1 = eig(t.centre[static_cast<std::size_t>(c->info())]);
    // Voronoi edge: segment to the neighbour's circumcentre, or a ray away from c's apex.
    const bool ray = m->info() < 0;
    const Eigen::Vector3d c2 =
        ray ? Eigen::Vector3d::Zero() : eig(t.centre[static_cast<std::size_t>(m->info())]);
    Eigen::Vector3d ray_dir = normal;
    if (ray && ray_dir.dot(eig(c->vertex(opp)->point()) - A) > 0) ray_dir = -ray_dir;
    FacetData& out_f = data[fi];
    out_f.normal = normal;
    out_f.radius = std::sqrt(CGAL::squared_radius(a, b, d));
    for (int k = 1; k <= 3; ++k) {
      const int sidx = c->vertex((opp + k) % 4)->info();
      const Eigen::Vector3d p = surface.vertices.row(sidx).transpose();
      const Eigen::Vector3d& n = axis[static_cast<std::size_t>(sidx)];
      const double s1 = (c1 - p).dot(n);
      const bool crosses =
          ray ? (s1 == 0 || (s1 > 0) != (ray_dir.dot(n) > 0)) : (s1 * (c2 - p).dot(n) <= 0);
      if (crosses) out_f.sample[static_cast<std::size_t>(k - 1)] = sidx;
    }
  });
  out.umbrella_radius.assign(ns, 0.0);
  out.umbrella_offsets.assign(ns + 1, 0);
  for (const FacetData& f : data)
    for (int sidx : f.sample)
      if (sidx >= 0) ++out.umbrella_offsets[static_cast<std::size_t>(sidx) + 1];
  for (std::size_t i = 0; i < ns; ++i) out.umbrella_offsets[i + 1] += out.umbrella_offsets[i];
  out.umbrella_normals.resize(out.umbrella_offsets.back(), 3);
  std::vector<int> fill(out.umbrella_offsets.begin(), out.umbrella_offsets.end() - 1);
  for (const FacetData& f : data)
    for (int sidx : f.sample) {
      if (sidx < 0) continue;
      out.umbrella_normals.row(fill[static_cast<std::size_t>(sidx)]++) = f.normal.transpose();
      out.umbrella_radius[static_cast<std::size_t>(sidx)] =
          std::max(out.umbrella_radius[static_cast<std::size_t>(sidx)], f.radius);
    }
}

}  // namespace

InnerVoronoi voronoi(const TriangleMesh& surface, const VoronoiParams& params) {
  if (params.repair_rings < 1) throw ParameterError("repair rings must be >= 1");
  Triangulation t;
  const auto start = std::chrono::steady_clock::now();
  build_triangulation(surface, t);
  InnerVoronoi out;
  out.stats.delaunay_vertices = static_cast<int>(t.dt.number_of_vertices());
  out.stats.delaunay_cells = static_cast<int>(t.cells.size());
  out.stats.delaunay_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto lap = [&, last = std::chrono::steady_clock::now()](double& slot) mutable {
    const auto now = std::chrono::steady_clock::now();
    slot = std::chrono::duration<double>(now - last).count();
    last = now;
  };
  const std::vector<char> inside = label_cells(t, surface, params, out.stats);
  lap(out.stats.labels_seconds);
  std::vector<int> representative;
  const std::vector<int> vertex = merge_cospherical(t, inside, out.stats, representative);
  out.vertices.resize(static_cast<Eigen::Index>(representative.size()), 3);
  out.radius.resize(representative.size());
  for (std::size_t v = 0; v < representative.size(); ++v) {
    const auto cell = static_cast<std::size_t>(representative[v]);
    out.vertices.row(static_cast<Eigen::Index>(v)) = eig(t.centre[cell]).transpose();
    out.radius[v] = t.radius[cell];
    std::array<int, 4> s{};
    for (int k = 0; k < 4; ++k) s[static_cast<std::size_t>(k)] = t.cells[cell]->vertex(k)->info();
    out.vertex_samples.push_back(s);
  }
  lap(out.stats.merge_seconds);
  inner_facets(t, vertex, out);
  for (std::size_t i = 0; i < t.cells.size(); ++i) {
    if (vertex[i] < 0) continue;
    for (int f = 0; f < 4; ++f) {
      const int j = t.cells[i]->neighbor(f)->info();
      if (j < 0 || vertex[static_cast<std::size_t>(j)] < 0) continue;
      const int a = vertex[i], b = vertex[static_cast<std::size_t>(j)];
      if (a < b) out.edges.push_back({a, b});
    }
  }
  tbb::parallel_sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  lap(out.stats.facets_seconds);
  poles_and_umbrellas(t, inside, surface, out);
  lap(out.stats.umbrella_seconds);
  return out;
}

}  // namespace rvmedial
