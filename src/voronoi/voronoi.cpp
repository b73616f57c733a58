#include "voronoi/voronoi.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial {

namespace {

using namespace detail;

Eigen::Vector3d eig(const DtPoint& p) { return {p.x(), p.y(), p.z()}; }

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x)
    x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
  return x;
}

// Voronoi vertex id per inside cell (-1 for outside cells): cells that share one
// circumsphere (an exact predicate decides) become one vertex, so that grid-like, massively
// cospherical samples give no zero-length Voronoi edges and no spurious facets.
std::vector<int> merge_cospherical(const Triangulation& t, const std::vector<char>& inside, VoronoiStats& stats,
                                   std::vector<int>& representative) {
  const int nc = static_cast<int>(t.cells.size());
  std::vector<int> parent(static_cast<std::size_t>(nc));
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < nc; ++i) {
    if (!inside[static_cast<std::size_t>(i)]) continue;
    const DtCell c = t.cells[static_cast<std::size_t>(i)];
    for (int f = 0; f < 4; ++f) {
      const DtCell n = c->neighbor(f);
      const int j = n->info();
      if (j <= i || !inside[static_cast<std::size_t>(j)]) continue;
      const DtPoint& opposite = n->vertex(n->index(c))->point();
      if (t.dt.side_of_sphere(c, opposite) == CGAL::ON_BOUNDARY) {
        const int a = find_root(parent, i), b = find_root(parent, j);
        parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  }
  std::vector<int> vertex(static_cast<std::size_t>(nc), -1);
  representative.clear();
  for (int i = 0; i < nc; ++i) {
    if (!inside[static_cast<std::size_t>(i)]) continue;
    const int r = find_root(parent, i);
    if (r == i) {
      vertex[static_cast<std::size_t>(i)] = static_cast<int>(representative.size());
      representative.push_back(i);
    } else {
      ++stats.merged_cells;
    }
  }
  for (int i = 0; i < nc; ++i)
    if (inside[static_cast<std::size_t>(i)]) vertex[static_cast<std::size_t>(i)] = vertex[static_cast<std::size_t>(find_root(parent, i))];
  return vertex;
}

// Voronoi facets dual to Delaunay edges all of whose cells are inside, sorted by (p, q).
void inner_facets(const Triangulation& t, const std::vector<int>& vertex, InnerVoronoi& out) {
  struct Facet {
    std::array<int, 2> pq;
    std::vector<int> ring;
  };
  std::vector<Facet> facets;
  std::vector<int> ring;
  for (auto e = t.dt.finite_edges_begin(); e != t.dt.finite_edges_end(); ++e) {
    ring.clear();
    bool inner = true;
    auto c = t.dt.incident_cells(*e), done = c;
    do {
      const int id = c->info() < 0 ? -1 : vertex[static_cast<std::size_t>(c->info())];
      if (id < 0) {
        inner = false;
        break;
      }
      if (ring.empty() || ring.back() != id) ring.push_back(id);
    } while (++c != done);
    if (!inner) continue;
    while (ring.size() > 1 && ring.front() == ring.back()) ring.pop_back();
    if (ring.size() < 3) {
      ++out.stats.degenerate_facets;
      continue;
    }
    const int p = e->first->vertex(e->second)->info(), q = e->first->vertex(e->third)->info();
    facets.push_back({{std::min(p, q), std::max(p, q)}, ring});
  }
  std::sort(facets.begin(), facets.end(), [](const Facet& a, const Facet& b) { return a.pq < b.pq; });
  out.generators.reserve(facets.size());
  out.ring_offsets.assign(1, 0);
  for (const Facet& f : facets) {
    out.generators.push_back(f.pq);
    out.ring.insert(out.ring.end(), f.ring.begin(), f.ring.end());
    out.ring_offsets.push_back(static_cast<int>(out.ring.size()));
  }
  out.stats.inner_facets = static_cast<int>(facets.size());
}

// Inner poles, and umbrellas: the Delaunay facets at p whose dual Voronoi edge crosses the
// plane through p perpendicular to the pole vector (Dey & Zhao's cocone surface at p).
void poles_and_umbrellas(const Triangulation& t, const std::vector<char>& inside, const TriangleMesh& surface,
                         InnerVoronoi& out) {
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
    if (best[s] > 0) axis[s] = (out.inner_pole.row(static_cast<Eigen::Index>(s)).transpose() - p).normalized();
    else {
      axis[s] = Eigen::Vector3d::UnitZ();  // no inside cell at p: cannot happen for a closed surface
      out.inner_pole.row(static_cast<Eigen::Index>(s)) = p.transpose();
    }
  }

  std::vector<std::vector<std::pair<Eigen::Vector3d, double>>> umbrella(ns);
  for (auto f = t.dt.finite_facets_begin(); f != t.dt.finite_facets_end(); ++f) {
    DtCell c = f->first;
    int opp = f->second;
    DtCell m = c->neighbor(opp);
    if (c->info() < 0) {  // keep the finite cell in c
      std::swap(c, m);
      opp = c->index(m);
    }
    const DtPoint& a = c->vertex((opp + 1) % 4)->point();
    const DtPoint& b = c->vertex((opp + 2) % 4)->point();
    const DtPoint& d = c->vertex((opp + 3) % 4)->point();
    const Eigen::Vector3d A = eig(a), B = eig(b), D = eig(d);
    Eigen::Vector3d normal = (B - A).cross(D - A);
    const double len = normal.norm();
    if (len == 0) continue;
    normal /= len;
    const Eigen::Vector3d c1 = eig(t.centre[static_cast<std::size_t>(c->info())]);
    // Voronoi edge: segment to the neighbour's circumcentre, or a ray away from c's apex.
    const bool ray = m->info() < 0;
    Eigen::Vector3d c2 = ray ? Eigen::Vector3d::Zero() : eig(t.centre[static_cast<std::size_t>(m->info())]);
    Eigen::Vector3d ray_dir = normal;
    if (ray && ray_dir.dot(eig(c->vertex(opp)->point()) - A) > 0) ray_dir = -ray_dir;
    const double circumradius = std::sqrt(CGAL::squared_radius(a, b, d));
    for (int k = 1; k <= 3; ++k) {
      const int s = c->vertex((opp + k) % 4)->info();
      const Eigen::Vector3d p = surface.vertices.row(s).transpose();
      const Eigen::Vector3d& n = axis[static_cast<std::size_t>(s)];
      const double s1 = (c1 - p).dot(n);
      const bool crosses = ray ? (s1 == 0 || (s1 > 0) != (ray_dir.dot(n) > 0)) : (s1 * (c2 - p).dot(n) <= 0);
      if (crosses) umbrella[static_cast<std::size_t>(s)].emplace_back(normal, circumradius);
    }
  }
  out.umbrella_radius.assign(ns, 0.0);
  out.umbrella_offsets.assign(1, 0);
  std::size_t total = 0;
  for (const auto& u : umbrella) total += u.size();
  out.umbrella_normals.resize(static_cast<Eigen::Index>(total), 3);
  Eigen::Index row = 0;
  for (std::size_t s = 0; s < ns; ++s) {
    for (const auto& [n, r] : umbrella[s]) {
      out.umbrella_normals.row(row++) = n.transpose();
      out.umbrella_radius[s] = std::max(out.umbrella_radius[s], r);
    }
    out.umbrella_offsets.push_back(static_cast<int>(row));
  }
}

}  // namespace

InnerVoronoi voronoi(const TriangleMesh& surface, const VoronoiParams& params) {
  if (params.repair_rings < 1) throw ParameterError("repair rings must be >= 1");
  Triangulation t;
  build_triangulation(surface, t);
  InnerVoronoi out;
  out.stats.delaunay_vertices = static_cast<int>(t.dt.number_of_vertices());
  out.stats.delaunay_cells = static_cast<int>(t.cells.size());
  const std::vector<char> inside = label_cells(t, surface, params, out.stats);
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
  std::sort(out.edges.begin(), out.edges.end());
  out.edges.erase(std::unique(out.edges.begin(), out.edges.end()), out.edges.end());
  poles_and_umbrellas(t, inside, surface, out);
  return out;
}

}  // namespace rvmedial
