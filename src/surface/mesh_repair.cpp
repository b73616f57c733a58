#include "surface/mesh_repair.hpp"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <array>
#include <iterator>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"
#include "core/mesh_measures.hpp"

namespace rvmedial {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::Point3;
using detail::SurfaceMesh;

ClosedMesh close_mesh(const TriangleMesh& mesh) {
  const auto nv = mesh.vertices.rows();
  if (mesh.triangles.rows() < 4) throw InputError("the mesh has fewer than 4 triangles");
  if (!mesh.vertices.allFinite())
    throw InputError("the mesh has non-finite (NaN or infinite) coordinates");
  if ((mesh.triangles.array() < 0).any() || (mesh.triangles.array() >= nv).any())
    throw InputError("the mesh has triangle indices out of range");
  const MeshMeasures m = measure_mesh(mesh);
  if (!m.manifold())
    throw InputError(
        "non-manifold mesh: " + std::to_string(m.nonmanifold_edges) +
        " edges shared by three or more triangles and " + std::to_string(m.nonmanifold_vertices) +
        " vertices joining separate fans; repair it (e.g. MeshLab's 'Repair non manifold "
        "edges/vertices') or pass the label volume instead");

  std::vector<Point3> points;
  points.reserve(static_cast<std::size_t>(nv));
  for (Eigen::Index i = 0; i < nv; ++i)
    points.emplace_back(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2));
  std::vector<std::array<std::size_t, 3>> faces;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    faces.push_back({static_cast<std::size_t>(mesh.triangles(t, 0)),
                     static_cast<std::size_t>(mesh.triangles(t, 1)),
                     static_cast<std::size_t>(mesh.triangles(t, 2))});
  // Inconsistent triangle orientation is common in exported meshes; fix it in the soup.
  PMP::orient_polygon_soup(points, faces);
  SurfaceMesh sm;
  PMP::polygon_soup_to_polygon_mesh(points, faces, sm);
  PMP::remove_isolated_vertices(sm);  // unreferenced points would break the orientation test
  sm.collect_garbage();

  ClosedMesh out;
  std::vector<SurfaceMesh::Halfedge_index> borders;
  PMP::extract_boundary_cycles(sm, std::back_inserter(borders));
  for (auto h : borders) {
    std::vector<SurfaceMesh::Face_index> patch;
    PMP::triangulate_hole(sm, h, std::back_inserter(patch));
    ++out.capped_holes;
  }
  if (!CGAL::is_closed(sm)) throw InputError("the mesh has holes that could not be capped");
  auto fcc = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:cc", 0).first;
  out.components = static_cast<int>(PMP::connected_components(sm, fcc));
  PMP::orient_to_bound_a_volume(sm);
  out.mesh = detail::from_surface_mesh(std::move(sm));
  return out;
}

}  // namespace rvmedial
