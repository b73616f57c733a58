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
// that care check manifoldness on the TriangleMesh first. A closed, consistently oriented
// manifold mesh is linked directly instead (cgal_bridge.cpp), into the same mesh.
SurfaceMesh to_surface_mesh(const TriangleMesh& m);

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
