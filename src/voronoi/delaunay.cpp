#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "voronoi/delaunay_detail.hpp"

namespace rvmedial::detail {

void build_triangulation(const TriangleMesh& surface, Triangulation& t) {
  const auto n = surface.vertices.rows();
  if (n < 4) throw InputError("the surface has fewer than 4 samples");
  std::vector<std::pair<DtPoint, int>> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i)
    pts.emplace_back(
        DtPoint(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2)),
        static_cast<int>(i));
  // Range insertion sorts spatially; CGAL's symbolic perturbation makes the triangulation of
  // cospherical points independent of the insertion order.
  t.dt.insert(pts.begin(), pts.end());
  if (t.dt.dimension() < 3) throw InputError("the surface samples are coplanar: there is no solid");
  if (static_cast<Eigen::Index>(t.dt.number_of_vertices()) != n)
    throw InputError("the surface has " +
                     std::to_string(n - static_cast<Eigen::Index>(t.dt.number_of_vertices())) +
                     " coincident samples");
  t.vertex_of.resize(static_cast<std::size_t>(n));
  for (DtVertex v : t.dt.finite_vertex_handles())
    t.vertex_of[static_cast<std::size_t>(v->info())] = v;
  for (DtCell c : t.dt.all_cell_handles()) c->info() = -1;
  t.cells.clear();
  t.cells.reserve(t.dt.number_of_finite_cells());
  for (DtCell c : t.dt.finite_cell_handles()) {
    c->info() = static_cast<int>(t.cells.size());
    t.cells.push_back(c);
  }
  t.centre.resize(t.cells.size());
  t.radius.resize(t.cells.size());
  tbb::parallel_for(std::size_t{0}, t.cells.size(), [&](std::size_t i) {
    const DtCell c = t.cells[i];
    // Points in lexicographic order, so that the rounding of the construction does not
    // depend on the order CGAL stores them in (shuffled input gives identical output).
    std::array<DtPoint, 4> p{c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                             c->vertex(3)->point()};
    std::sort(p.begin(), p.end());
    t.centre[i] = CGAL::circumcenter(p[0], p[1], p[2], p[3]);
    t.radius[i] = std::sqrt(CGAL::squared_distance(t.centre[i], p[0]));
  });
}

}  // namespace rvmedial::detail
