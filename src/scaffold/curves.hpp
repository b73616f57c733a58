// Internal to the scaffold stage: the classification (edges, vertices, junction points,
// sheets, curves) of a pruned complex, run again after the significance step collapses.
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

// Everything of `s` but its complex and stats, from s.complex: face edges and areas, edge and
// vertex kinds, junction points, sheets, curves and the sheets' figures.
void classify(Scaffold& s, const TriangleMesh& surface, const ScaffoldParams& params);

// From s.face_sheet: the sheets at each vertex (vertex_sheet_offsets, vertex_sheets).
void vertex_sheet_lists(Scaffold& s);

// From s.face_sheet and s.curves: each sheet's faces, area, mean radius, curves and
// neighbours, and each curve's sheets. `s.sheets` must hold empty sheets, one per id.
void sheet_figures(Scaffold& s, const ComplexEdges& e);

}  // namespace rvmedial::detail
