// How well the medial balls reconstruct the surface.
#pragma once
#include "core/types.hpp"
#include "medial/medial.hpp"

namespace rvmedial {

struct ReconstructionError {
  double surface_to_balls_mm = 0;  // max over samples s of |min_i (|s - c_i| - r_i)|
  double balls_to_surface_mm = 0;  // max over balls of |distance(c_i, surface) - r_i|
  double hausdorff_mm = 0;         // the larger of the two
  double relative = 0;             // hausdorff / surface bounding-box diagonal
  int untouched_samples = 0;       // samples on no ball's sphere
};

// Two-sided Hausdorff-type distance between the boundary of the union of medial balls and
// the surface. Surface to balls: zero for a sample on a ball's sphere (one of the ball's
// Delaunay tetrahedron's vertices); for any other sample, its distance to the union. The balls
// are taken to be empty of samples, as Delaunay circumspheres (medial()'s balls) are: each
// sample's distance to one ball near it (through its neighbours' balls) bounds its distance
// to the union, and samples get an exact nearest search among the balls as points
// (centre, radius) of R^4 in decreasing order of that bound until it falls to the worst found,
// which makes the maximum exact. (With balls that hold samples, a sample inside one is only
// counted, by its depth, if it is searched.)
// Balls to surface: how far each sphere reaches past, or stops short of, the surface at its
// nearest point, searched on the triangles at the ball's four samples (exact distances only
// for balls whose plane-distance bound could exceed the worst so far).
ReconstructionError reconstruction_error(const MedialComplex& complex, const TriangleMesh& surface);

}  // namespace rvmedial
