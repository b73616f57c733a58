// The voronoi stage: 3D Delaunay triangulation of the surface samples (CGAL, exact
// predicates) and the inner part of its dual Voronoi diagram, with the poles and umbrellas
// that the Dey-Zhao medial-axis selection needs. See docs/voronoi.md.
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

struct VoronoiParams {
  // Cells next to a surface triangle that is not a Delaunay facet cannot be labelled by the
  // flood fill; they are labelled by whether their centroid is inside the surface. This is
  // how many rings of vertex neighbours around such a triangle get that exact test.
  int repair_rings = 1;
};

struct VoronoiStats {
  int delaunay_vertices = 0;
  int delaunay_cells = 0;        // finite tetrahedra
  int inside_cells = 0;          // tetrahedra labelled inside the solid
  double inside_volume_mm3 = 0;  // their total volume (equals the surface's when labels are right)
  int missing_surface_triangles = 0;  // surface triangles that are not Delaunay facets
  int relabelled_cells = 0;           // cells labelled by the exact centroid test instead
  // The flood fill met both labels across a non-wall facet (walls that contradict each other,
  // e.g. two overlapping surfaces given as one); then the fill order decides and it runs
  // sequentially.
  bool labels_met = false;
  int merged_cells = 0;                // cells merged into a cospherical neighbour's vertex
  int repositioned_cells = 0;          // inside slivers whose far circumcentre was replaced
  int inner_facets = 0;                // Voronoi facets whose every vertex is inside
  int degenerate_facets = 0;           // facets collapsed to fewer than three vertices
  int solid_euler_characteristic = 0;  // V - E + F - T of the inside tetrahedra
  // Of the inside region's boundary surface; both Euler figures are 0 unless it is manifold.
  int boundary_euler_characteristic = 0;
  bool boundary_manifold = false;  // the inside region's boundary is a closed 2-manifold
  // Wall time of each step; the labels run beside the circumcentres, merging and facets
  // beside the poles and umbrellas (and the inside figures above), so these overlap.
  double delaunay_seconds = 0;  // Delaunay triangulation and its copy into flat arrays
  double labels_seconds = 0;    // inside/outside labels
  double merge_seconds = 0;     // cospherical merging
  double facets_seconds = 0;    // inner facets and edges
  double umbrella_seconds = 0;  // poles and umbrellas
};

// The Delaunay graph of a set of points: p and q are neighbours when pq is a Delaunay edge
// (their Voronoi cells share a facet). Point p's neighbours, ascending, are
// neighbours[offsets[p]] .. neighbours[offsets[p + 1] - 1]. A walk along it that always moves
// to a neighbour nearer to a query point ends at the point nearest to it (greedy routing:
// a point that is not the nearest always has a Delaunay neighbour that is nearer).
struct DelaunayGraph {
  std::vector<int> offsets;  // size points + 1
  std::vector<int> neighbours;
  int point_count() const { return offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1; }
};

// The part of the Voronoi diagram inside the solid.
struct InnerVoronoi {
  RowMatrix3d vertices;        // Voronoi vertices (circumcentres, cospherical cells merged), mm
  std::vector<double> radius;  // circumradius of each vertex's tetrahedra, mm
  std::vector<std::array<int, 4>> vertex_samples;  // the four samples on each vertex's ball
  // Facets: one per Delaunay edge pq all of whose tetrahedra are inside; a polygon given as
  // the ring of vertex indices ring[ring_offsets[f]] .. ring[ring_offsets[f + 1] - 1], in
  // circular order from its smallest vertex id, repeated vertices removed. Sorted by their
  // generator points (by their spatial_ranks, smaller first), vertices by their tetrahedra's
  // sorted points: the same samples in any order give the same diagram.
  std::vector<std::array<int, 2>> generators;  // (p, q) sample indices, p < q
  std::vector<int> ring_offsets;               // size facets + 1
  std::vector<int> ring;
  // Every Voronoi edge between two inside vertices (dual to a Delaunay facet between two
  // inside cells of distinct circumspheres), smaller vertex first, sorted. Where the solid is
  // about one tetrahedron thick these bound no inner facet but still carry its topology.
  std::vector<std::array<int, 2>> edges;
  // Per sample p (in the surface's vertex order):
  RowMatrix3d inner_pole;               // farthest inside Voronoi vertex, mm
  std::vector<double> umbrella_radius;  // rho_p: largest circumradius of p's umbrella facets, mm
  // Unit normals of p's umbrella facets: rows umbrella_offsets[p] .. umbrella_offsets[p+1]-1.
  std::vector<int> umbrella_offsets;
  RowMatrix3d umbrella_normals;
  DelaunayGraph graph;  // the samples' Delaunay graph, in the surface's vertex order
  VoronoiStats stats;

  int facet_count() const { return static_cast<int>(generators.size()); }
};

// `samples` are the surface vertices; `triangles` the closed, outward-oriented surface
// through them (used to tell inside from outside). Throws InputError for fewer than 4
// samples or samples that are all coplanar.
InnerVoronoi voronoi(const TriangleMesh& surface, const VoronoiParams& params = {});

// The Delaunay graph of any points (CGAL, exact predicates). Throws InputError for fewer than
// 4 points, coincident points or points that are all coplanar.
DelaunayGraph delaunay_graph(const RowMatrix3d& points);

}  // namespace rvmedial
