#include "surface/distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "surface/edt.hpp"
#include "surface/gaussian_resample.hpp"

namespace rvmedial {

namespace {

// The value of a voxel with no voxel of the other class in reach (an empty slice, or one all
// inside): far, with its own sign; close_caps replaces it.
constexpr double kSeparate = 1e5;  // mm

// The axis whose spacing exceeds `ratio` times the smallest one (the slice axis of a stack
// of slices), or -1 for a nearly isotropic image.
int slice_axis(const GridGeometry& g, double ratio) {
  const auto mx = std::max_element(g.spacing.begin(), g.spacing.end());
  const double mn = *std::min_element(g.spacing.begin(), g.spacing.end());
  return *mx > ratio * mn ? static_cast<int>(mx - g.spacing.begin()) : -1;
}

// Slices with no inside voxel got distances of about kSeparate. Beyond the last slice of
// the object they must still close it: an empty slice gets +C, with C the largest inside
// depth of its non-empty neighbour slices, so linear interpolation between the two slices
// puts the surface at depth d / (d + C) of the slice gap: a dome of half a slice height at
// the deepest point, rather than the flat plateau that 3D distances give.
void close_caps(const GridGeometry& g, int axis, float* phi) {
  const int n = g.size[static_cast<std::size_t>(axis)];
  std::vector<double> depth(static_cast<std::size_t>(n), 0.0);
  std::vector<char> has_inside(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int s = axis == 0 ? i : axis == 1 ? j : k;
        const float v = phi[g.index(i, j, k)];
        if (v < 0) {
          has_inside[static_cast<std::size_t>(s)] = 1;
          depth[static_cast<std::size_t>(s)] =
              std::max(depth[static_cast<std::size_t>(s)], static_cast<double>(-v));
        }
      }
  const double deepest = *std::max_element(depth.begin(), depth.end());
  std::vector<double> cap(static_cast<std::size_t>(n), deepest);
  for (int s = 0; s < n; ++s) {
    if (has_inside[static_cast<std::size_t>(s)]) continue;
    double c = 0;
    if (s > 0 && has_inside[static_cast<std::size_t>(s - 1)])
      c = std::max(c, depth[static_cast<std::size_t>(s - 1)]);
    if (s + 1 < n && has_inside[static_cast<std::size_t>(s + 1)])
      c = std::max(c, depth[static_cast<std::size_t>(s + 1)]);
    if (c > 0) cap[static_cast<std::size_t>(s)] = c;
  }
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const int s = axis == 0 ? i : axis == 1 ? j : k;
        float& v = phi[g.index(i, j, k)];
        if (!has_inside[static_cast<std::size_t>(s)])
          v = static_cast<float>(cap[static_cast<std::size_t>(s)]);
        else if (v < -0.5 * kSeparate)
          v = static_cast<float>(-cap[static_cast<std::size_t>(s)]);  // slice all inside
      }
}

}  // namespace

ScalarGrid smooth_signed_distance(const LabelImage& mask, const SignedDistanceParams& params) {
  if (!(params.grid_spacing_mm > 0)) throw ParameterError("grid spacing must be > 0 mm");
  if (params.smoothing_sigma_mm < 0) throw ParameterError("smoothing sigma must be >= 0 mm");
  const int axis = params.shape_based_slices ? slice_axis(mask, params.slice_anisotropy) : -1;
  const double h = params.grid_spacing_mm;
  // Before any distance is computed.
  double voxels = 1;
  for (int a = 0; a < 3; ++a) voxels *= std::floor((mask.size[a] - 1) * mask.spacing[a] / h) + 1;
  if (!(voxels <= params.max_voxels))
    throw ParameterError("the contour grid would need " + std::to_string(voxels / 1e6) +
                         " million points, over the limit of " +
                         std::to_string(params.max_voxels / 1e6) + " million; use a larger --edge");
  std::array<double, 3> sigma{};
  if (params.smoothing_sigma_mm > 0)
    for (std::size_t a = 0; a < 3; ++a)
      sigma[a] = std::max(params.smoothing_sigma_mm, params.slice_sigma_ratio * mask.spacing[a]);
  ScalarGrid phi;
  static_cast<GridGeometry&>(phi) = mask;
  phi.values.resize(mask.voxel_count());
  // Each voxel: the distance to the nearest voxel centre of the other class, within its slice
  // if there is a slice axis. One exact transform per class, each kept at the other class's
  // voxels.
  const std::array<bool, 3> axes{axis != 0, axis != 1, axis != 2};
  std::vector<unsigned char> seed(mask.voxels.size());
  std::vector<double> d2;  // one buffer for both maps
  for (const bool inside : {true, false}) {
    for (std::size_t v = 0; v < seed.size(); ++v) seed[v] = (mask.voxels[v] != 0) == inside;
    squared_distances(mask, seed, axes, d2);
    for (std::size_t v = 0; v < seed.size(); ++v) {
      if (seed[v]) continue;  // this class's own voxels get the other transform
      const double d =
          d2[v] == std::numeric_limits<double>::infinity() ? kSeparate : std::sqrt(d2[v]);
      phi.values[v] = static_cast<float>(inside ? d : -d);
    }
  }
  if (axis >= 0) close_caps(mask, axis, phi.values.data());
  return gaussian_resample(phi, h, sigma);
}

}  // namespace rvmedial
