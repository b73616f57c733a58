// Internal to the scaffold stage: rim and seam curves, and the junction points.
#pragma once
#include "scaffold/scaffold.hpp"

namespace rvmedial::detail {

// Junction points from the vertex kinds of `s`: every A1A3 or A1^4 vertex with the vertices
// reachable from it along edges within `radius` (mm); overlapping ones are one point, of
// kind A1^4 if any member is. Fills s.points and s.vertex_point; the members other than the
// point's own vertex become seam or rim vertices.
void find_junctions(Scaffold& s, double radius);

// Maximal chains of rim edges and of seam edges, cut at junctions and wherever a chain
// branches (a vertex with other than two edges of the kind); the remaining chains are closed
// loops. Edges inside a junction belong to no curve. Fills s.curves and s.edge_curve (rims
// first, each from its smallest cut vertex) and the points' curves.
void trace_curves(Scaffold& s);

// An edge with both ends in the same junction.
bool inside_junction(const Scaffold& s, int edge);

}  // namespace rvmedial::detail
