#include "surface/remesh.hpp"

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"

namespace rvmedial {

namespace PMP = CGAL::Polygon_mesh_processing;
using detail::SurfaceMesh;

TriangleMesh remesh_evenly(const TriangleMesh& closed_mesh, const RemeshParams& params) {
  if (!(params.target_edge_mm > 0)) throw ParameterError("target edge length must be > 0 mm");
  if (params.iterations < 0) throw ParameterError("remeshing iterations must be >= 0");
  SurfaceMesh sm = detail::to_surface_mesh(closed_mesh);
  if (sm.number_of_faces() == 0) throw InputError("the surface has no triangles");
  PMP::keep_largest_connected_components(sm, 1);
  PMP::remove_degenerate_faces(sm);
  sm.collect_garbage();
  if (!CGAL::is_closed(sm)) throw Error("internal error: the surface to remesh is not closed");
  if (PMP::volume(sm) < 0) PMP::reverse_face_orientations(sm);
  if (params.iterations > 0)
    PMP::isotropic_remeshing(faces(sm), params.target_edge_mm, sm,
                             CGAL::parameters::number_of_iterations(params.iterations));
  return detail::from_surface_mesh(std::move(sm));
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const TriangleMesh& mesh) {
  SurfaceMesh sm = detail::to_surface_mesh(mesh);
  auto vnormals = sm.add_property_map<SurfaceMesh::Vertex_index, detail::Kernel::Vector_3>(
                        "v:normal", CGAL::NULL_VECTOR)
                      .first;
  PMP::compute_vertex_normals(sm, vnormals);
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> n(mesh.vertices.rows(), 3);
  for (auto v : sm.vertices()) {
    const auto& x = vnormals[v];
    n.row(static_cast<Eigen::Index>(v.idx())) << x.x(), x.y(), x.z();
  }
  return n;
}

}  // namespace rvmedial
