// Internal to the report: vertex clustering of a triangle mesh for the viewer, the algorithm
// of VTK's vtkQuadricClustering (Lindstrom's out-of-core clustering) in the settings the
// report uses, on plain arrays. See docs/report.md.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace rvmedial::report_detail {

// A simplified triangle mesh with values per triangle.
struct Part {
  std::vector<float> positions;  // xyz per vertex, mm
  std::vector<std::uint32_t> triangles;
  std::map<std::string, std::vector<float>> values;  // per triangle
};

// `mesh` simplified on a grid of cells of about `cell_mm` over its bounds, as
// vtkQuadricClustering does with UseInputPoints, UseInternalTriangles off and CopyCellData:
// the grid has ceil(extent / cell_mm) cells along each axis (VTK's AutoAdjustNumberOfDivisions
// coarsens it, by one factor on all axes, when it has more than twice as many cells as the
// mesh has vertices); each triangle whose corners lie in three different cells becomes one
// between them (the first of several between the same three cells; the rest are dropped), its
// quadric (the plane's, weighted by its area squared) added to each of the three; each cell's
// vertex is the input vertex in it of least quadric error; an output triangle keeps the
// values of `arrays` (one per input triangle) of the input triangle it comes from. The same
// triangles, vertices and values as VTK's filter (test Report.ClusteringIsVtks), without its
// record for every cell of the grid (19 MB for a heart's medial axis, allocated and cleared
// per call): 10 heart phases 4.76-4.82 s against 4.87-4.90 s CPU on one thread, peak memory
// 160 -> 142 MiB (3 alternated runs).
Part cluster_vertices(const TriangleMesh& mesh,
                      const std::vector<std::pair<std::string, std::vector<double>>>& arrays,
                      double cell_mm);

}  // namespace rvmedial::report_detail
