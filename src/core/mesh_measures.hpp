// Measures of a triangle mesh on plain arrays: volume, area, topology, sampling quality.
#pragma once
#include <array>
#include <utility>
#include <vector>
#include "core/types.hpp"

namespace rvmedial {

struct MeshMeasures {
  int vertices = 0;
  int triangles = 0;
  double volume_mm3 = 0;  // signed (divergence theorem); > 0 for outward orientation
  double area_mm2 = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // of the enclosed volume, mm
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  // mm
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();  // mm
  double bbox_diagonal_mm = 0;
  int edges = 0;
  int boundary_edges = 0;        // edges with one triangle
  int nonmanifold_edges = 0;     // edges with three or more triangles
  int nonmanifold_vertices = 0;  // vertices whose triangles form more than one fan
  int components = 0;            // connected through shared edges
  int euler_characteristic = 0;  // V - E + F over referenced vertices
  double edge_length_mean_mm = 0;
  double edge_length_cv = 0;  // standard deviation / mean of edge lengths

  bool closed() const { return boundary_edges == 0; }
  bool manifold() const { return nonmanifold_edges == 0 && nonmanifold_vertices == 0; }
  double volume_ml() const { return volume_mm3 / 1000.0; }
};

// Computes every figure above in one pass over the edges; O(F log F).
MeshMeasures measure_mesh(const TriangleMesh& mesh);

// The two figures hot loops need, without the edge analysis: O(F) and O(V).
double mesh_volume_mm3(const TriangleMesh& mesh);  // signed, as in MeshMeasures
// Signed volume and area, the same numbers as measure_mesh's.
std::pair<double, double> mesh_volume_area(const TriangleMesh& mesh);
double bbox_diagonal_mm(const RowMatrix3d& points);

// Whether triangles (vertex indices below vertex_count) form a closed, consistently
// oriented 2-manifold: around every used vertex one fan in which each directed edge occurs
// once and is followed by its reverse. If so, its Euler characteristic V - F/2. O(F),
// parallel: the cheap check for the large meshes of the voronoi stage.
struct ClosedManifold {
  bool closed_manifold = false;
  int euler_characteristic = 0;  // 0 unless closed_manifold
};
ClosedManifold closed_manifold(const std::vector<std::array<int, 3>>& triangles, int vertex_count);

}  // namespace rvmedial
