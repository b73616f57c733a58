// Internal: TriangleMesh <-> CGAL::Surface_mesh. Included by .cpp files only, so that CGAL
// types never appear in public headers.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include "core/types.hpp"

namespace rvmedial::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

// Faces that cannot be added (they would make the mesh non-manifold) are skipped; callers
// that care check manifoldness on the TriangleMesh first.
inline SurfaceMesh to_surface_mesh(const TriangleMesh& m) {
  SurfaceMesh sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(m.vertices.rows()),
             static_cast<SurfaceMesh::size_type>(3 * m.triangles.rows() / 2),
             static_cast<SurfaceMesh::size_type>(m.triangles.rows()));
  std::vector<SurfaceMesh::Vertex_index> vid(static_cast<std::size_t>(m.vertices.rows()));
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    vid[static_cast<std::size_t>(i)] =
        sm.add_vertex(Point3(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)));
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    sm.add_face(vid[m.triangles(t, 0)], vid[m.triangles(t, 1)], vid[m.triangles(t, 2)]);
  return sm;
}

// Compacts indices (drops removed elements) and copies out.
inline TriangleMesh from_surface_mesh(SurfaceMesh sm) {
  sm.collect_garbage();
  TriangleMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(sm.number_of_vertices()), 3);
  for (auto v : sm.vertices()) {
    const Point3& p = sm.point(v);
    m.vertices.row(static_cast<Eigen::Index>(v.idx())) << p.x(), p.y(), p.z();
  }
  m.triangles.resize(static_cast<Eigen::Index>(sm.number_of_faces()), 3);
  Eigen::Index t = 0;
  for (auto f : sm.faces()) {
    int c = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      m.triangles(t, c++) = static_cast<int>(v.idx());
    ++t;
  }
  return m;
}

}  // namespace rvmedial::detail
