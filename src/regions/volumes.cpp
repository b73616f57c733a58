#include "regions/volumes.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/voxelize.hpp"

namespace rvmedial {

namespace {

double distance2(const double* xyz, int s, const Vec3& q) {
  const double* p = xyz + 3 * static_cast<std::size_t>(s);
  const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  return dx * dx + dy * dy + dz * dz;
}

// From sample s, along the Delaunay graph to the sample nearest q: each step goes to the
// nearest neighbour if it is nearer (or as near and of a smaller index), so the walk never
// returns and ends where no neighbour is nearer, which for the Delaunay graph is the nearest
// sample (greedy routing). Ties between equally near samples end at either.
int walk(const DelaunayGraph& g, const double* xyz, int s, const Vec3& q) {
  double d = distance2(xyz, s, q);
  for (;;) {
    int best = s;
    double best_d = d;
    for (int k = g.offsets[static_cast<std::size_t>(s)];
         k < g.offsets[static_cast<std::size_t>(s) + 1]; ++k) {
      const int n = g.neighbours[static_cast<std::size_t>(k)];
      const double e = distance2(xyz, n, q);
      if (e < best_d || (e == best_d && n < best)) {
        best_d = e;
        best = n;
      }
    }
    if (best == s) return s;
    s = best;
    d = best_d;
  }
}

}  // namespace

std::vector<int> nearest_sample_labels(const GridGeometry& grid,
                                       const std::vector<std::uint8_t>& mask,
                                       const RowMatrix3d& samples, const DelaunayGraph& graph,
                                       const std::vector<int>& sample_label) {
  if (mask.size() != grid.voxel_count() ||
      sample_label.size() != static_cast<std::size_t>(samples.rows()) ||
      graph.point_count() != samples.rows())
    throw ParameterError("nearest_sample_labels: the mask, the labels or the graph do not match");
  std::vector<int> out(mask.size(), -1);
  if (samples.rows() == 0 || mask.empty()) return out;
  std::vector<double> xyz(3 * static_cast<std::size_t>(samples.rows()));
  for (Eigen::Index i = 0; i < samples.rows(); ++i)
    for (int c = 0; c < 3; ++c)
      xyz[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(c)] = samples(i, c);
  // Slice by slice in parallel (each writes its own voxels), rows in order, each voxel's walk
  // starting from the previous voxel's sample and each row's from the first of the row
  // before: most walks are a step or none. Every slice starts from sample 0, so the result
  // does not depend on the thread count.
  tbb::parallel_for(0, grid.size[2], [&](int k) {
    int row_seed = 0;
    for (int j = 0; j < grid.size[1]; ++j) {
      int s = row_seed;
      bool first = true;
      for (int i = 0; i < grid.size[0]; ++i) {
        const std::size_t v = grid.index(i, j, k);
        if (!mask[v]) continue;
        s = walk(graph, xyz.data(), s, grid.point(i, j, k));
        out[v] = sample_label[static_cast<std::size_t>(s)];
        if (first) row_seed = s;
        first = false;
      }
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
  const LabelImage grid = voxelize(surface, vp);
  std::vector<std::uint8_t> inside(grid.voxels.size());
  for (std::size_t v = 0; v < inside.size(); ++v) inside[v] = grid.voxels[v] != 0;
  const std::vector<int> label = nearest_sample_labels(
      grid, inside, surface.vertices, delaunay_graph(surface.vertices), sample_label);
  std::vector<long long> count(out.volume_ml.size(), 0);
  for (std::size_t v = 0; v < label.size(); ++v) {
    if (!inside[v]) continue;
    ++out.grid_points;
    if (label[v] >= 0 && label[v] < labels) ++count[static_cast<std::size_t>(label[v])];
  }
  const double ml = grid.voxel_volume_mm3() / 1000.0;
  for (std::size_t k = 0; k < count.size(); ++k)
    out.volume_ml[k] = static_cast<double>(count[k]) * ml;
  out.total_ml = static_cast<double>(out.grid_points) * ml;
  return out;
}

LabelRuns encode_runs(const GridGeometry& grid, const std::vector<int>& voxel_label) {
  LabelRuns out;
  out.grid = grid;
  for (std::size_t v = 0; v < voxel_label.size(); ++v) {
    const int l = voxel_label[v];
    if (l < 0) continue;
    if (!out.start.empty() && out.label.back() == l &&
        out.start.back() + out.length.back() == static_cast<std::int64_t>(v)) {
      ++out.length.back();
      continue;
    }
    out.start.push_back(static_cast<std::int64_t>(v));
    out.length.push_back(1);
    out.label.push_back(l);
  }
  return out;
}

LabelImage decode_runs(const LabelRuns& runs, const std::vector<int>& value_of) {
  LabelImage out;
  static_cast<GridGeometry&>(out) = runs.grid;
  out.voxels.assign(runs.grid.voxel_count(), 0);
  for (std::size_t r = 0; r < runs.start.size(); ++r) {
    const auto l = static_cast<std::size_t>(runs.label[r]);
    const int value = l < value_of.size() ? value_of[l] : 0;
    std::fill_n(out.voxels.begin() + runs.start[r], runs.length[r], value);
  }
  return out;
}

std::vector<long long> run_counts(const LabelRuns& runs, int labels) {
  std::vector<long long> out(static_cast<std::size_t>(std::max(labels, 0)), 0);
  for (std::size_t r = 0; r < runs.start.size(); ++r)
    if (runs.label[r] < labels) out[static_cast<std::size_t>(runs.label[r])] += runs.length[r];
  return out;
}

LabelRuns embed_runs(const LabelRuns& runs, const GridGeometry& into,
                     const std::array<int, 3>& offset) {
  LabelRuns out;
  out.grid = into;
  const GridGeometry& g = runs.grid;
  for (std::size_t r = 0; r < runs.start.size(); ++r) {
    std::int64_t v = runs.start[r], left = runs.length[r];
    while (left > 0) {  // a run of the sub-block may wrap rows; the rows of `into` are longer
      const int i = static_cast<int>(v % g.size[0]);
      const int j = static_cast<int>((v / g.size[0]) % g.size[1]);
      const int k = static_cast<int>(v / (static_cast<std::int64_t>(g.size[0]) * g.size[1]));
      const std::int64_t n = std::min<std::int64_t>(left, g.size[0] - i);
      out.start.push_back(
          static_cast<std::int64_t>(into.index(i + offset[0], j + offset[1], k + offset[2])));
      out.length.push_back(static_cast<std::int32_t>(n));
      out.label.push_back(runs.label[r]);
      v += n;
      left -= n;
    }
  }
  return out;
}

}  // namespace rvmedial
