// Checking and closing an input surface mesh before it is voxelised.
#pragma once
#include "core/types.hpp"

namespace rvmedial {

struct ClosedMesh {
  TriangleMesh mesh;     // closed, consistently oriented outward
  int capped_holes = 0;  // boundary loops closed by triangulating them (e.g. valve openings)
  int components = 0;    // connected components of the closed mesh
};

// Throws InputError for a mesh with no triangles, out-of-range indices, non-finite points,
// or non-manifold edges/vertices (the message counts them). Holes are capped by a
// minimal-area triangulation of each boundary loop (CGAL triangulate_hole).
ClosedMesh close_mesh(const TriangleMesh& mesh);

}  // namespace rvmedial
