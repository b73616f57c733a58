// The regions stage: what each surface region of a phase holds of the solid, how the cycle's
// volumes give its function (ED, ES, EF), and which anatomy each region touches. This file:
// the solid split between the regions. See docs/regions.md.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/label_image.hpp"
#include "core/types.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {

struct RegionVolumeParams {
  // The solid is integrated on an isotropic grid of this spacing: every grid point inside
  // the surface stands for its voxel's volume (midpoint rule). On the example heart 0.5 mm
  // puts the total within 0.05 % of the surface's enclosed volume. mm, in (0, 10].
  double grid_mm = 0.5;
};

// Which region each voxel of a mask belongs to: the label of the sample nearest its centre.
// The nearest point of the surface is where the spoke through the voxel ends (the solid is
// the union of the medial balls, and each of its points lies on the spoke from its ball's
// centre to its nearest surface point), so a voxel goes to the region that the medial part
// its spoke comes from generates. Per voxel: -1 where `mask` is 0, else the label of its
// nearest sample (exact: found by a walk along the samples' Delaunay graph `graph`, from
// voronoi() or delaunay_graph(); between equally near samples either). Runs in parallel; the
// result does not depend on the thread count. Throws ParameterError when the sizes disagree.
std::vector<int> nearest_sample_labels(const GridGeometry& grid,
                                       const std::vector<std::uint8_t>& mask,
                                       const RowMatrix3d& samples, const DelaunayGraph& graph,
                                       const std::vector<int>& sample_label);

// A labelling of a grid held as runs along the voxel order (a phase's regions kept until its
// tracked ids are known: a few hundred kB instead of a full volume).
struct LabelRuns {
  GridGeometry grid;
  std::vector<std::int64_t> start;  // first voxel of each run
  std::vector<std::int32_t> length, label;
  bool empty() const { return start.empty(); }
};
// Runs of equal labels >= 0 (negative labels are background).
LabelRuns encode_runs(const GridGeometry& grid, const std::vector<int>& voxel_label);
// The volume: each run's voxels get value_of[label] (0 for a label beyond it), others 0.
LabelImage decode_runs(const LabelRuns& runs, const std::vector<int>& value_of);
// The runs of a grid that is a sub-block of `into` starting at voxel `offset` (same spacing
// and axes), as runs of `into`.
LabelRuns embed_runs(const LabelRuns& runs, const GridGeometry& into,
                     const std::array<int, 3>& offset);
// Voxels per label (labels 0 .. labels-1).
std::vector<long long> run_counts(const LabelRuns& runs, int labels);

struct RegionVolumes {
  std::vector<double> volume_ml;  // per label 0 .. labels-1
  double total_ml = 0;            // every grid point inside, labelled or not
  double grid_mm = 0;             // the grid used
  long long grid_points = 0;      // inside the surface
};

// The solid inside `surface` (closed, its vertices the samples) split between the labels of
// its samples by nearest_sample_labels(), on a grid of params.grid_mm. Throws
// ParameterError for a grid spacing out of range.
RegionVolumes region_volumes(const TriangleMesh& surface, const std::vector<int>& sample_label,
                             int labels, const RegionVolumeParams& params = {});

}  // namespace rvmedial
