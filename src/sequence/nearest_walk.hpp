// Nearest-point queries along the Delaunay graph of the points: greedy walks, the queries in
// a spatial order so that each walk starts next to where the one before it ended. Where the
// graph is at hand (a phase's samples: the Voronoi stage builds it) this finds what
// NearestGrid finds, faster: on two heart phases, both directions, 7.5 instead of 11.1 ms
// (one thread, bench_nearest).
#pragma once
#include <limits>
#include <vector>

#include "core/types.hpp"
#include "sequence/nearest_grid.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {

// Per point of `queries`, the index of its nearest point of `points` within max_distance
// (mm), the lowest index among equally near ones, -1 when none is that near: the very
// answers of nearest_points(queries, points, max_distance) (NearestGrid), found along
// `graph`, the Delaunay graph of `points` (delaunay_graph(points), or the `graph` voronoi()
// returns for a surface whose samples they are), in parallel. Throws ParameterError if
// the graph is not of as many points.
std::vector<int> nearest_points(const RowMatrix3d& queries, const RowMatrix3d& points,
                                const DelaunayGraph& graph,
                                double max_distance = std::numeric_limits<double>::infinity());

// The same answers whether or not the graph is at hand: walked along `graph` if it is given,
// searched on NearestGrid if it is null.
inline std::vector<int> nearest_points(
    const RowMatrix3d& queries, const RowMatrix3d& points, const DelaunayGraph* graph,
    double max_distance = std::numeric_limits<double>::infinity()) {
  return graph ? nearest_points(queries, points, *graph, max_distance)
               : nearest_points(queries, points, max_distance);
}

}  // namespace rvmedial
