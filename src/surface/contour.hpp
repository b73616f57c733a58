// The zero level of a scalar grid as a triangle mesh in physical space (VTK flying edges).
#pragma once
#include "core/types.hpp"

namespace rvmedial {

// Triangles of the iso-surface `level` of `grid`, in mm, LPS. Points on one grid edge are
// shared, so a level set away from the grid border gives a closed mesh. Orientation is not
// guaranteed (remeshing orients).
TriangleMesh contour(const ScalarGrid& grid, double level = 0.0);

}  // namespace rvmedial
