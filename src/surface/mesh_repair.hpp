// Checking and closing an input surface mesh before it is voxelised.
#pragma once
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

struct ClosedMesh {
  TriangleMesh mesh;     // closed, consistently oriented outward
  int capped_holes = 0;  // boundary loops closed by triangulating them (e.g. valve openings)
  int components = 0;    // connected components of the closed mesh
  // Per triangle of `mesh`: -1 for the input's own (which keep their order, so triangle t <
  // input triangles is input triangle t), else the hole its cap closed, the largest cap (by
  // area) first. An open endocardial RV has two: tricuspid and pulmonary.
  std::vector<int> triangle_hole;
};

// Throws InputError for a mesh with no triangles, out-of-range indices, non-finite points,
// or non-manifold edges/vertices (the message counts them). Holes are capped by a
// minimal-area triangulation of each boundary loop (CGAL triangulate_hole).
ClosedMesh close_mesh(const TriangleMesh& mesh);

}  // namespace rvmedial
