// Internal to the voronoi stage: the Delaunay triangulation as flat arrays.
// CGAL builds it (delaunay.cpp) and is then dropped: every later pass reads these arrays,
// which is several times faster than walking CGAL's handles (cache-friendly, parallel).
#pragma once
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/types.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::detail {

using Vec3 = std::array<double, 3>;

// Samples are numbered internally in CGAL's insertion order (spatially coherent), not the
// surface's: original[s] is internal sample s's vertex index in the surface, internal[i]
// the other way. Everything below uses internal numbers; the stage's output the surface's.
struct Triangulation {
  std::vector<int> original;
  std::vector<int> internal;
  std::vector<Vec3> point;  // per sample, mm
  // Per sample: its place in the spatial order of the points (spatial_ranks). Keys built
  // from ranks order things by the points themselves, so that shuffled samples give the
  // same diagram, and things near in space get near places in the arrays.
  std::vector<int> rank;
  // Finite cells, positively oriented (as CGAL stores them). cell_neighbor[c][i] is the
  // cell across the facet opposite cell_vertex[c][i], or -1 for the infinite cells beyond
  // the convex hull.
  std::vector<std::array<int, 4>> cell_vertex;
  std::vector<std::array<int, 4>> cell_neighbor;
  std::vector<Vec3> centre;    // circumcentre per cell, mm (circumcentres())
  std::vector<double> radius;  // circumradius per cell, mm (circumcentres())
  // Per cell (circumcentres()): a bound on the distance between the computed and the exact
  // circumcentre, mm; infinite when the centre cannot be trusted at all (unsound()).
  std::vector<double> centre_error;
  // Cells at each sample: vertex_cells[vertex_cell_offsets[s] .. vertex_cell_offsets[s+1]).
  std::vector<int> vertex_cell_offsets;
  std::vector<int> vertex_cells;

  int cell_count() const { return static_cast<int>(cell_vertex.size()); }
  // Cell c's circumcentre cannot be trusted: the cell is numerically flat (volume below 1e-12
  // of the cube of the longest edge), or the centre is not finite, or its radius is above half
  // the samples' bounding-box diagonal, which no inner ball can have.
  bool unsound(int c) const {
    return !(centre_error[static_cast<std::size_t>(c)] < std::numeric_limits<double>::infinity());
  }
  int sample_count() const { return static_cast<int>(point.size()); }
  // Local index in cell n of its neighbour c (n and c adjacent finite cells).
  int mirror(int n, int c) const {
    const auto& nb = cell_neighbor[static_cast<std::size_t>(n)];
    for (int i = 0; i < 4; ++i)
      if (nb[static_cast<std::size_t>(i)] == c) return i;
    return -1;
  }
};

// Samples are limited to 2^21 so that three or four ranks pack into one 64-bit key.
constexpr int kMaxSamples = 1 << 21;

// Delaunay triangulation of the mesh vertices (CGAL, exact predicates), as flat arrays:
// everything but what circumcentres() fills.
Triangulation build_triangulation(const TriangleMesh& surface);

// The samples' Delaunay graph (every finite edge), in the surface's numbering.
DelaunayGraph sample_graph(const Triangulation& t);

// Fills t.centre, t.radius and t.centre_error.
void circumcentres(Triangulation& t);

// A cell having triangle (a, b, c) as a facet, and that facet's local index; (-1, -1) when
// the triangle is not a Delaunay facet.
std::pair<int, int> find_facet(const Triangulation& t, int a, int b, int c);

// Labels every cell inside (1) or outside (0) the solid bounded by `surface`.
// Surface triangles that are Delaunay facets are walls: a flood fill from their two sides
// labels all cells, so the inside cells triangulate exactly the polyhedron whose boundary
// is the surface. Around surface triangles that are not Delaunay facets the cells are
// labelled by an exact test of their centroid instead. Fills the missing-triangle and
// relabelled-cell counts of `stats`.
std::vector<char> label_cells(const Triangulation& t, const TriangleMesh& surface,
                              const VoronoiParams& params, VoronoiStats& stats);

// The inside region's figures in `stats`: cell count, volume, boundary manifold and Euler
// characteristics (a check of the labels, which nothing downstream needs, so it runs beside
// the later passes).
void inside_figures(const Triangulation& t, const std::vector<char>& label, VoronoiStats& stats);

// Inner poles, umbrellas and umbrella radii of every sample (umbrellas.cpp).
void poles_and_umbrellas(const Triangulation& t, const std::vector<char>& inside,
                         InnerVoronoi& out);

}  // namespace rvmedial::detail
