#include "surface/remesh.hpp"

#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>

#include <cmath>

#include <Eigen/Geometry>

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
  // Angle-weighted (Thuermer & Wuethrich 1998): each triangle's unit normal times its angle at
  // the vertex. CGAL 5.5's compute_vertex_normals solves a small optimisation per vertex (the
  // most visible normal), 5 % of a heart phase's time, for a normal that is only written out.
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> n =
      Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>::Zero(mesh.vertices.rows(), 3);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) p[k] = mesh.vertices.row(mesh.triangles(t, k)).transpose();
    const Eigen::Vector3d face = (p[1] - p[0]).cross(p[2] - p[0]);
    if (face.norm() == 0) continue;
    const Eigen::Vector3d unit = face.normalized();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(a.cross(b).norm(), a.dot(b));
      n.row(mesh.triangles(t, k)) += angle * unit.transpose();
    }
  }
  for (Eigen::Index v = 0; v < n.rows(); ++v) {
    const double len = n.row(v).norm();
    if (len > 0) n.row(v) /= len;
  }
  return n;
}

}  // namespace rvmedial
