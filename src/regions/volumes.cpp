#include "regions/volumes.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "sequence/nearest_grid.hpp"
#include "surface/voxelize.hpp"

namespace rvmedial {

std::vector<int> nearest_sample_labels(const GridGeometry& grid,
                                       const std::vector<std::int32_t>& mask,
                                       const RowMatrix3d& samples,
                                       const std::vector<int>& sample_label) {
  if (mask.size() != grid.voxel_count() ||
      sample_label.size() != static_cast<std::size_t>(samples.rows()))
    throw ParameterError("nearest_sample_labels: the mask or the labels do not match");
  std::vector<int> out(mask.size(), -1);
  if (samples.rows() == 0) return out;
  const NearestGrid nearest(samples);
  const double anywhere = std::numeric_limits<double>::infinity();
  // One slice per task: a slice's voxels are neighbours, so their queries open the same cubes.
  tbb::parallel_for(
      tbb::blocked_range<int>(0, grid.size[2]), [&](const tbb::blocked_range<int>& ks) {
        for (int k = ks.begin(); k != ks.end(); ++k)
          for (int j = 0; j < grid.size[1]; ++j)
            for (int i = 0; i < grid.size[0]; ++i) {
              const std::size_t v = grid.index(i, j, k);
              if (mask[v] == 0) continue;
              const Vec3 p = grid.point(i, j, k);
              const int s = nearest.nearest(Eigen::RowVector3d(p[0], p[1], p[2]), anywhere);
              if (s >= 0) out[v] = sample_label[static_cast<std::size_t>(s)];
            }
      });
  return out;
}

RegionVolumes region_volumes(const TriangleMesh& surface, const std::vector<int>& sample_label,
                             int labels, const RegionVolumeParams& params) {
  if (!(params.grid_mm > 0 && params.grid_mm <= 10))
    throw ParameterError("--volume-grid must be within (0, 10] mm, got " +
                         std::to_string(params.grid_mm));
  RegionVolumes out;
  out.grid_mm = params.grid_mm;
  out.volume_ml.assign(static_cast<std::size_t>(std::max(labels, 0)), 0.0);
  VoxelizeParams vp;
  vp.spacing_mm = params.grid_mm;
  vp.margin_mm = params.grid_mm;  // one voxel of background all round is enough
  const LabelImage inside = voxelize(surface, vp);
  const std::vector<int> label =
      nearest_sample_labels(inside, inside.voxels, surface.vertices, sample_label);
  std::vector<long long> count(out.volume_ml.size(), 0);
  for (std::size_t v = 0; v < label.size(); ++v) {
    if (inside.voxels[v] == 0) continue;
    ++out.grid_points;
    if (label[v] >= 0 && label[v] < labels) ++count[static_cast<std::size_t>(label[v])];
  }
  const double ml = inside.voxel_volume_mm3() / 1000.0;
  for (std::size_t k = 0; k < count.size(); ++k)
    out.volume_ml[k] = static_cast<double>(count[k]) * ml;
  out.total_ml = static_cast<double>(out.grid_points) * ml;
  return out;
}

}  // namespace rvmedial
