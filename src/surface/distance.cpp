#include "surface/distance.hpp"

#include <itkSignedMaurerDistanceMapImageFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/itk_bridge.hpp"
#include "surface/gaussian_resample.hpp"

namespace rvmedial {

namespace {

using Mask = itk::Image<unsigned char, 3>;
using Field = itk::Image<float, 3>;

// Maurer's map: outside the foreground, the distance to the nearest foreground voxel centre.
Field::Pointer distance_outside(Mask::Pointer mask) {
  auto f = itk::SignedMaurerDistanceMapImageFilter<Mask, Field>::New();
  f->SetInput(mask);
  f->SetBackgroundValue(0);
  f->SetInsideIsPositive(false);
  f->SetSquaredDistance(false);
  f->SetUseImageSpacing(true);
  f->Update();
  return f->GetOutput();
}

constexpr double kSeparate = 1e5;  // mm: the slice-axis spacing that decouples slices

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
  // With a slice axis, distances are taken within each slice only: a spacing far larger
  // than any in-slice distance along that axis makes Maurer's map two-dimensional.
  GridGeometry metric = mask;
  if (axis >= 0) metric.spacing[static_cast<std::size_t>(axis)] = kSeparate;
  auto in = detail::make_itk_image<unsigned char>(metric),
       out = detail::make_itk_image<unsigned char>(metric);
  {
    unsigned char* pi = in->GetBufferPointer();
    unsigned char* po = out->GetBufferPointer();
    for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
      pi[i] = mask.voxels[i] ? 1 : 0;
      po[i] = mask.voxels[i] ? 0 : 1;
    }
  }
  const auto d_in = distance_outside(in);    // at outside voxels: distance to inside centres
  const auto d_out = distance_outside(out);  // at inside voxels: distance to outside centres
  ScalarGrid phi;
  static_cast<GridGeometry&>(phi) = mask;
  phi.values.resize(mask.voxel_count());
  {
    const float* a = d_in->GetBufferPointer();
    const float* b = d_out->GetBufferPointer();
    for (std::size_t i = 0; i < mask.voxels.size(); ++i)
      phi.values[i] = mask.voxels[i] ? -b[i] : a[i];
  }
  if (axis >= 0) close_caps(mask, axis, phi.values.data());

  const double h = params.grid_spacing_mm;
  double voxels = 1;
  for (int a = 0; a < 3; ++a) voxels *= std::floor((mask.size[a] - 1) * mask.spacing[a] / h) + 1;
  if (voxels > 4e8)
    throw ParameterError(
        "the contour grid would need over 400 million points; use a larger --edge");
  std::array<double, 3> sigma{};
  if (params.smoothing_sigma_mm > 0)
    for (std::size_t a = 0; a < 3; ++a)
      sigma[a] = std::max(params.smoothing_sigma_mm, params.slice_sigma_ratio * mask.spacing[a]);
  return gaussian_resample(phi, h, sigma);
}

}  // namespace rvmedial
