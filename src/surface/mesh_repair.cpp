#include "surface/mesh_repair.hpp"

#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include <algorithm>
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
  std::vector<std::vector<SurfaceMesh::Face_index>> caps;
  for (auto h : borders) {
    caps.emplace_back();
    PMP::triangulate_hole(sm, h, std::back_inserter(caps.back()));
    ++out.capped_holes;
  }
  if (!CGAL::is_closed(sm)) throw InputError("the mesh has holes that could not be capped");
  auto fcc = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:cc", 0).first;
  out.components = static_cast<int>(PMP::connected_components(sm, fcc));
  PMP::orient_to_bound_a_volume(sm);
  // Faces are only added after the garbage was collected, so a face's index is its row in
  // out.mesh: the input's triangles first, in their order, then the caps.
  std::vector<double> cap_area;
  for (const auto& cap : caps) {
    double a = 0;
    for (auto f : cap) a += PMP::face_area(f, sm);
    cap_area.push_back(a);
  }
  std::vector<std::size_t> order(caps.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return cap_area[a] > cap_area[b]; });
  out.triangle_hole.assign(sm.number_of_faces(), -1);
  for (std::size_t rank = 0; rank < order.size(); ++rank)
    for (auto f : caps[order[rank]]) out.triangle_hole[f.idx()] = static_cast<int>(rank);
  out.mesh = detail::from_surface_mesh(std::move(sm));
  return out;
}

}  // namespace rvmedial
