// Per-vertex views of a triangle mesh on plain arrays: neighbours (CSR) and area shares.
#pragma once
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

// Neighbours of each vertex (CSR: list[offsets[v] .. offsets[v+1]), ascending): the other
// vertices of its triangles in its own group (the group of its first triangle), so that a
// vertex is never pulled across a seam; `group` empty: all triangles, one group.
void vertex_neighbours(const TriangleMesh& m, const std::vector<int>& group,
                       std::vector<int>& offsets, std::vector<int>& list);

// Triangles at each vertex (CSR: list[offsets[v] .. offsets[v+1]), in triangle order).
void vertex_triangles(const RowMatrix3i& triangles, Eigen::Index vertex_count,
                      std::vector<int>& offsets, std::vector<int>& list);

// A third of the area of each vertex's triangles (the vertex's share of the surface), mm^2.
std::vector<double> vertex_areas(const TriangleMesh& mesh);

}  // namespace rvmedial
