// Even resampling of a closed surface: marching-cubes vertices cluster near grid points,
// which gives a Voronoi medial axis full of spurious structure; isotropic remeshing to one
// target edge length removes that.
#pragma once
#include "core/types.hpp"

namespace rvmedial {

struct RemeshParams {
  double target_edge_mm = 1.0;  // edge length the remeshing aims for, mm
  int iterations = 3;           // split/collapse/flip/relax rounds (CGAL isotropic remeshing)
};

// Keeps the largest connected component, orients it outward, removes degenerate
// triangles and remeshes it isotropically (new vertices are projected onto the input).
TriangleMesh remesh_evenly(const TriangleMesh& closed_mesh, const RemeshParams& params = {});

// Unit outward vertex normals: the triangles' normals weighted by their angles at the vertex.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals(const TriangleMesh& mesh);

}  // namespace rvmedial
