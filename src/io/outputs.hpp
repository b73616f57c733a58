// The .vtp files of a phase (surface, medial axis, scaffold) as rvmedial writes them, and the
// manual cut targets it reads. Library calls: the CLI and any other front end write the same
// files through these.
#pragma once
#include <filesystem>
#include <utility>
#include <vector>

#include "curvature/curvature.hpp"
#include "io/mesh_io.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"

namespace rvmedial::io {

// Each writer below writes what its *_content function returns (the Python module hands the
// same content out as arrays).

// surface.vtp: the mesh with outward point normals, and `point_data` (run: region, piece...).
PolyDataContent surface_content(const Surface& s, std::vector<io::NamedArray> point_data = {});
void write_surface(const Surface& s, const std::filesystem::path& path,
                   std::vector<io::NamedArray> point_data = {});

// medial.vtp: the pruned medial axis at its ball centres (the medial axis transform: each
// point with its `radius` touches the surface samples it was built from). Cells: isolated
// vertices as vertex cells, bare edges as lines, the polygons as triangles, so that the file
// alone has the reported Euler characteristic and components. Point data radius (mm), kind
// (0 interior, 1 rim, 2 seam, 3 A1A3, 4 A1^4), sheet (one of the vertex's sheets, -1 none),
// gaussian_curvature (1/mm^2, measured at the smoothed positions), smoothed_position (mm, 3
// components); cell data face (polygon, -1 on vertex and line cells) and sheet (-1 there).
// With a partition: point data piece (one of the vertex's pieces, -1 none), cell data piece;
// with `tracked` (tracked id per piece) also tracked_piece, point and cell data. With the
// surface `samples` the axis was built from, the spokes of each cell (float32, mm, 3
// components): spoke_0 and spoke_1 from the triangle's centroid (a point of its medial face,
// equidistant from the face's two generating samples) to those two samples.
PolyDataContent medial_content(const Scaffold& s, const CurvatureField& c,
                               const Partition* partition,
                               const std::vector<int>* tracked = nullptr,
                               const TriangleMesh* samples = nullptr);

// scaffold.vtp: the junction points as vertex cells (kind 3 A1A3 or 4 A1^4, point id), then
// the rim and seam curves as polylines (kind 1 rim or 2 seam, curve id), over the medial-axis
// vertices they use, at their ball centres as in medial.vtp (point data vertex: the index in
// medial.vtp; radius). With a partition, its cuts follow as polylines of kind 5 (curve -1,
// cut id in `cut`).
PolyDataContent scaffold_content(const Scaffold& s, const Partition* partition);
void write_scaffold(const Scaffold& s, const Partition* partition,
                    const std::filesystem::path& path);

// Manual targets for the partition, from a JSON file: {"targets": [{"phase": N (optional:
// every phase), "source": [x, y, z], "target": [x, y, z]}, ...]}, mm (LPS).
std::vector<std::pair<int, ManualTarget>> read_targets(const std::filesystem::path& path);

}  // namespace rvmedial::io
