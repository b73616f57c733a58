// How well the medial balls reconstruct the surface.
#pragma once
#include "core/types.hpp"
#include "medial/medial.hpp"

namespace rvmedial {

struct ReconstructionParams {
  // Centres near the inner pole that seed each exact search (the result is the same for
  // any count; 8 measured fastest on the heart among 1, 4, 8, 16 and 32).
  int neighbours = 8;
};

struct ReconstructionError {
  double surface_to_balls_mm = 0;  // max over samples s of |min_i (|s - c_i| - r_i)|
  double balls_to_surface_mm = 0;  // max over balls of |distance(c_i, surface) - r_i|
  double hausdorff_mm = 0;         // the larger of the two
  double relative = 0;             // hausdorff / surface bounding-box diagonal
  int untouched_samples = 0;       // samples on no ball's sphere
};

// Two-sided Hausdorff-type distance between the boundary of the union of medial balls and
// the surface. Surface to balls: zero for a sample on a ball's sphere (one of the ball's
// Delaunay tetrahedron's vertices); for any other sample outside every ball, its distance to the
// union, and inside one, its depth (a lower bound of its distance to the union's boundary); found
// exactly by an incremental nearest-centre search bounded by the largest radius, seeded by
// the `neighbours` centres nearest to the sample's inner pole (InnerVoronoi).
// Balls to surface: how far each sphere reaches past, or stops short of, the surface at its
// nearest point, searched on the triangles at the ball's four samples.
ReconstructionError reconstruction_error(const MedialComplex& complex, const TriangleMesh& surface,
                                         const RowMatrix3d& inner_poles,
                                         const ReconstructionParams& params = {});

}  // namespace rvmedial
