// Even sampling of a contoured level set without remeshing: vertices slide within their
// tangent planes towards the area-weighted centre of their triangles and are projected back
// onto the level set of the field they were contoured from. See docs/surface.md, step 9.
#pragma once
#include "core/label_image.hpp"
#include "core/types.hpp"

namespace rvmedial {

struct RelaxParams {
  int iterations = 5;    // Jacobi rounds of tangential smoothing + projection
  int newton_steps = 2;  // projection steps onto the level set per round
  double step = 1.0;     // fraction of the way to the centre moved per round, (0, 1]
};

// `mesh`: a closed contour of `phi` at `level` (vertices on the level set, triangles
// consistently oriented). Returns the same connectivity with moved vertices. A round's move
// that would turn a triangle over (against its normal before the round) is undone for that
// triangle's vertices. Deterministic for any thread count (every vertex reads the previous
// round's positions only).
TriangleMesh relax_on_level(const TriangleMesh& mesh, const ScalarGrid& phi, double level,
                            const RelaxParams& params = {});

// Grid values within `gap` of `level` moved to level +- gap (keeping their side; a value on
// the level goes outside): flying edges then puts no vertex within about gap / |grad phi| of
// a grid point, so no cluster of near-duplicate vertices and no degenerate triangle forms
// where the level set passes close to a grid point.
ScalarGrid keep_off_level(const ScalarGrid& phi, double level, double gap);

// Edge flips until every edge is locally Delaunay (its two opposite angles sum to at most
// pi), skipping flips that would create an existing edge or turn a triangle over. A
// surface mesh whose edges are locally Delaunay has its triangles among the 3D Delaunay
// facets of its vertices where the sampling is dense (the walls the voronoi stage needs).
TriangleMesh delaunay_flips(const TriangleMesh& mesh);

// The component with the most triangles (triangles sharing a vertex are connected), with
// its vertices renumbered in their original order.
TriangleMesh largest_component(const TriangleMesh& mesh);

}  // namespace rvmedial
