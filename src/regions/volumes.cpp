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
#include "sequence/nearest_grid.hpp"
#include "surface/voxelize.hpp"

namespace rvmedial {

namespace {

// Boxes of voxels, [lo, hi) per axis, labelled from a list of candidate samples that surely
// holds the nearest sample of every voxel centre in the box (exact, not approximate): with c
// the box's centre, r the distance from c to its farthest voxel centre and d0 the distance
// from c to its nearest candidate, any voxel's nearest sample lies within d0 + 2r of c. When
// all candidates there carry one label the box takes it whole; otherwise it is halved along
// its longest side (in mm), and a half's list is filtered from its parent's (its own ball
// lies inside the parent's). Deep inside a region a box of several mm is settled at once, so
// the cost follows the region borders, not the volume (a nearest-point query per voxel costs
// about 4 us deep inside, where the bucket search opens hundreds of empty cubes).
class BoxLabeller {
 public:
  BoxLabeller(const GridGeometry& g, const std::vector<std::uint8_t>& mask, const RowMatrix3d& s,
              const std::vector<int>& label, double tolerance, std::vector<int>& out)
      : g_(g), mask_(mask), label_(label), out_(out), tolerance_(tolerance) {
    for (std::vector<double>* axis : {&x_, &y_, &z_})
      axis->resize(static_cast<std::size_t>(s.rows()));
    for (Eigen::Index i = 0; i < s.rows(); ++i) {
      x_[static_cast<std::size_t>(i)] = s(i, 0);
      y_[static_cast<std::size_t>(i)] = s(i, 1);
      z_[static_cast<std::size_t>(i)] = s(i, 2);
    }
    // Inside voxels per box in O(1): a summed-volume table of the mask.
    const std::size_t nx = static_cast<std::size_t>(g.size[0]) + 1,
                      ny = static_cast<std::size_t>(g.size[1]) + 1;
    sum_.assign(nx * ny * (static_cast<std::size_t>(g.size[2]) + 1), 0);
    for (int k = 0; k < g.size[2]; ++k)
      for (int j = 0; j < g.size[1]; ++j)
        for (int i = 0; i < g.size[0]; ++i)
          sum_[at(i + 1, j + 1, k + 1)] = mask[g.index(i, j, k)] + sum_[at(i, j + 1, k + 1)] +
                                          sum_[at(i + 1, j, k + 1)] + sum_[at(i + 1, j + 1, k)] -
                                          sum_[at(i, j, k + 1)] - sum_[at(i, j + 1, k)] -
                                          sum_[at(i + 1, j, k)] + sum_[at(i, j, k)];
  }

  long long inside(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
    return sum_[at(hi[0], hi[1], hi[2])] - sum_[at(lo[0], hi[1], hi[2])] -
           sum_[at(hi[0], lo[1], hi[2])] - sum_[at(hi[0], hi[1], lo[2])] +
           sum_[at(lo[0], lo[1], hi[2])] + sum_[at(lo[0], hi[1], lo[2])] +
           sum_[at(hi[0], lo[1], lo[2])] - sum_[at(lo[0], lo[1], lo[2])];
  }

  // The box's centre and the distance from it to its farthest voxel centre, mm.
  std::pair<Eigen::RowVector3d, double> ball(const std::array<int, 3>& lo,
                                             const std::array<int, 3>& hi) const {
    const Vec3 c =
        g_.point(0.5 * (lo[0] + hi[0] - 1), 0.5 * (lo[1] + hi[1] - 1), 0.5 * (lo[2] + hi[2] - 1));
    const Eigen::RowVector3d centre(c[0], c[1], c[2]);
    double r = 0;
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 p = g_.point(corner & 1 ? hi[0] - 1 : lo[0], corner & 2 ? hi[1] - 1 : lo[1],
                              corner & 4 ? hi[2] - 1 : lo[2]);
      r = std::max(r, (Eigen::RowVector3d(p[0], p[1], p[2]) - centre).norm());
    }
    return {centre, r};
  }

  void label(const std::array<int, 3>& lo, const std::array<int, 3>& hi,
             const std::vector<int>& parent, int depth = 0) const {
    if (inside(lo, hi) == 0 || parent.empty()) return;
    const auto [c, r] = ball(lo, hi);
    // Squared distances from the centre to every candidate, once.
    thread_local std::vector<double> d2;
    d2.resize(parent.size());
    double best2 = std::numeric_limits<double>::infinity();
    int best = -1;
    for (std::size_t k = 0; k < parent.size(); ++k) {
      const auto i = static_cast<std::size_t>(parent[k]);
      const double dx = x_[i] - c[0], dy = y_[i] - c[1], dz = z_[i] - c[2];
      d2[k] = dx * dx + dy * dy + dz * dz;
      if (d2[k] < best2 || (d2[k] == best2 && parent[k] < best)) {
        best2 = d2[k];
        best = parent[k];
      }
    }
    const int l = label_[static_cast<std::size_t>(best)];
    const bool one_voxel = hi[0] - lo[0] == 1 && hi[1] - lo[1] == 1 && hi[2] - lo[2] == 1;
    if (one_voxel) {
      if (mask_[g_.index(lo[0], lo[1], lo[2])]) out_[g_.index(lo[0], lo[1], lo[2])] = l;
      return;
    }
    const double reach = (std::sqrt(best2) + 2 * r) * (1 + 1e-12) + 1e-12, reach2 = reach * reach;
    // Settled when no sample of another label is within reach - 2 tolerance: then every
    // voxel's sample of label l is at most 2 tolerance farther than its nearest.
    const double close = std::max(reach - 2 * tolerance_, 0.0), close2 = close * close;
    // One list per depth, kept by the thread: no allocation per box once they have grown.
    // (Grown before any reference into it is held: halving a box of at most 2^31 voxels takes
    // at most 96 levels.)
    thread_local std::vector<std::vector<int>> lists(96);
    std::vector<int>& mine = lists[static_cast<std::size_t>(depth)];
    mine.clear();
    bool uniform = true;
    for (std::size_t k = 0; k < parent.size(); ++k)
      if (d2[k] <= reach2) {
        mine.push_back(parent[k]);
        uniform = uniform && (label_[static_cast<std::size_t>(parent[k])] == l || d2[k] > close2);
      }
    if (uniform) {
      for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j)
          for (int i = lo[0]; i < hi[0]; ++i)
            if (mask_[g_.index(i, j, k)]) out_[g_.index(i, j, k)] = l;
      return;
    }
    int axis = 0;
    double longest = -1;
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      const double mm = (hi[k] - lo[k] - 1) * g_.spacing[k];
      if (hi[k] - lo[k] > 1 && mm > longest) {
        longest = mm;
        axis = a;
      }
    }
    const auto k = static_cast<std::size_t>(axis);
    const int mid = (lo[k] + hi[k]) / 2;
    std::array<int, 3> hi1 = hi, lo2 = lo;
    hi1[k] = mid;
    lo2[k] = mid;
    label(lo, hi1, mine, depth + 1);
    label(lo2, hi, mine, depth + 1);
  }

 private:
  std::size_t at(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * (static_cast<std::size_t>(g_.size[1]) + 1) +
            static_cast<std::size_t>(j)) *
               (static_cast<std::size_t>(g_.size[0]) + 1) +
           static_cast<std::size_t>(i);
  }
  const GridGeometry& g_;
  const std::vector<std::uint8_t>& mask_;
  std::vector<double> x_, y_, z_;  // the samples, one array per axis
  const std::vector<int>& label_;
  std::vector<int>& out_;
  double tolerance_;
  std::vector<std::int32_t> sum_;
};

}  // namespace

std::vector<int> nearest_sample_labels(const GridGeometry& grid,
                                       const std::vector<std::uint8_t>& mask,
                                       const RowMatrix3d& samples,
                                       const std::vector<int>& sample_label, double tolerance_mm) {
  if (mask.size() != grid.voxel_count() ||
      sample_label.size() != static_cast<std::size_t>(samples.rows()))
    throw ParameterError("nearest_sample_labels: the mask or the labels do not match");
  std::vector<int> out(mask.size(), -1);
  if (samples.rows() == 0 || mask.empty()) return out;
  const NearestGrid nearest(samples);
  const BoxLabeller labeller(grid, mask, samples, sample_label, std::max(tolerance_mm, 0.0), out);
  // Top boxes of about 8 mm, each with its candidates from the bucket grid; in parallel (each
  // writes its own voxels, so the result does not depend on the thread count).
  std::array<int, 3> step{};
  for (int a = 0; a < 3; ++a)
    step[static_cast<std::size_t>(a)] =
        std::max(1, static_cast<int>(std::lround(8.0 / grid.spacing[static_cast<std::size_t>(a)])));
  std::array<int, 3> boxes{};
  for (int a = 0; a < 3; ++a)
    boxes[static_cast<std::size_t>(a)] =
        (grid.size[static_cast<std::size_t>(a)] + step[static_cast<std::size_t>(a)] - 1) /
        step[static_cast<std::size_t>(a)];
  const int count = boxes[0] * boxes[1] * boxes[2];
  tbb::parallel_for(0, count, [&](int b) {
    const std::array<int, 3> index{b % boxes[0], (b / boxes[0]) % boxes[1],
                                   b / (boxes[0] * boxes[1])};
    std::array<int, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      const auto k = static_cast<std::size_t>(a);
      lo[k] = index[k] * step[k];
      hi[k] = std::min(lo[k] + step[k], grid.size[k]);
    }
    if (labeller.inside(lo, hi) == 0) return;
    const auto [c, r] = labeller.ball(lo, hi);
    const int s0 = nearest.nearest(c, std::numeric_limits<double>::infinity());
    std::vector<int> candidates;
    nearest.within(c, ((samples.row(s0) - c).norm() + 2 * r) * (1 + 1e-12) + 1e-12, candidates);
    std::sort(candidates.begin(), candidates.end());
    labeller.label(lo, hi, candidates);
  });
  return out;
}

RegionVolumes region_volumes(const TriangleMesh& surface, const std::vector<int>& sample_label,
                             int labels, const RegionVolumeParams& params) {
  if (!(params.tolerance >= 0 && params.tolerance <= 1))
    throw ParameterError("the regional volumes' tolerance must be within [0, 1], got " +
                         std::to_string(params.tolerance));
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
  const std::vector<int> label = nearest_sample_labels(grid, inside, surface.vertices, sample_label,
                                                       params.tolerance * sample_spacing(surface));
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
