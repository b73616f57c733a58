// Internal to the voronoi stage: the CGAL Delaunay triangulation and per-cell data.
// Included by src/voronoi/*.cpp only (CGAL types stay out of public headers).
#pragma once
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <vector>

#include "core/types.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::detail {

using DtKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using DtPoint = DtKernel::Point_3;
using DtVb = CGAL::Triangulation_vertex_base_with_info_3<int, DtKernel>;  // info: sample index
using DtCb = CGAL::Triangulation_cell_base_with_info_3<
    int, DtKernel,
    CGAL::Delaunay_triangulation_cell_base_3<DtKernel>>;  // info: cell index, -1 infinite
using DtTds = CGAL::Triangulation_data_structure_3<DtVb, DtCb>;
using Delaunay = CGAL::Delaunay_triangulation_3<DtKernel, DtTds>;
using DtCell = Delaunay::Cell_handle;
using DtVertex = Delaunay::Vertex_handle;

struct Triangulation {
  Delaunay dt;
  std::vector<DtCell> cells;        // finite cells; cells[i]->info() == i
  std::vector<DtVertex> vertex_of;  // by sample index
  std::vector<DtPoint> centre;      // circumcentre per finite cell
  std::vector<double> radius;       // circumradius per finite cell, mm
};

// Delaunay triangulation of the mesh vertices, cells indexed, circumcentres computed.
void build_triangulation(const TriangleMesh& surface, Triangulation& t);

// Labels every finite cell inside (1) or outside (0) the solid bounded by `surface`.
// Surface triangles that are Delaunay facets are walls: a flood fill from their two sides
// labels all cells, so the inside cells triangulate exactly the polyhedron whose boundary
// is the surface. Around surface triangles that are not Delaunay facets the cells are
// labelled by an exact test of their centroid instead. Fills the label figures of `stats`.
std::vector<char> label_cells(const Triangulation& t, const TriangleMesh& surface,
                              const VoronoiParams& params, VoronoiStats& stats);

}  // namespace rvmedial::detail
