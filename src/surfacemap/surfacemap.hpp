// The surface-map stage: splits the surface into the regions that the medial axis's pieces
// generate (DESIGN.md, "sequence + surface map"). See docs/surfacemap.md.
#pragma once
#include <vector>

#include "core/mesh_vertices.hpp"  // vertex_areas, used with the regions
#include "core/types.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial {

struct SurfaceMapParams {
  // A sample that generates no face of the (pruned) medial axis takes the region of the
  // nearest labelled sample along the surface's edges, if it is within this many edges;
  // beyond that it stays -1. Edges (1 = neighbours only).
  int max_fill_rings = 1000;
};

struct SurfaceRegions {
  std::vector<int> sample_piece;    // per surface sample: piece index, -1 if unreached
  std::vector<int> sample_sheet;    // per surface sample: sheet of that piece, -1 likewise
  std::vector<double> sample_area;  // per sample: a third of its triangles' area, mm^2
  std::vector<double> piece_area;   // per piece: surface area of its region, mm^2
  int generated = 0;                // samples labelled by a face they generate
  int filled = 0;                   // samples labelled from their neighbours
};

// Each surface sample gets the piece of the medial-axis faces it generates (ties between
// pieces: the larger face); a piece left with no sample takes the generator of its largest
// face whose piece keeps another, so every piece owns a region (InternalError if none can
// be had); samples generating none (their faces were pruned) take their nearest labelled
// neighbour's along the surface, so the regions cover the surface.
// `surface` holds the samples the medial axis was built from.
SurfaceRegions surface_regions(const Scaffold& scaffold, const Partition& partition,
                               const TriangleMesh& surface, const SurfaceMapParams& params = {});

}  // namespace rvmedial
