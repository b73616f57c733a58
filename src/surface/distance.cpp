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

// Maurer's map: outside the foreground, the distance to the nearest foreground voxel centre.
template <unsigned D, typename Real = float>
typename itk::Image<Real, D>::Pointer distance_outside(
    typename itk::Image<unsigned char, D>::Pointer mask) {
  auto f = itk::SignedMaurerDistanceMapImageFilter<itk::Image<unsigned char, D>,
                                                   itk::Image<Real, D>>::New();
  f->SetInput(mask);
  f->SetBackgroundValue(0);
  f->SetInsideIsPositive(false);
  f->SetSquaredDistance(false);
  f->SetUseImageSpacing(true);
  f->Update();
  return f->GetOutput();
}

constexpr double kSeparate = 1e5;  // mm: the slice-axis spacing that decouples slices

// Signed distances within each slice of a stack whose slice axis is the last one: the slices
// as tiles of one 2D image, stacked along its second axis, so that Maurer's maps make two
// passes instead of three (of which one, across slices, would find nothing) and ITK runs
// once, not once per slice: 69 against 79 ms for the two maps of a heart phase. In double:
// ITK's Maurer works in the output pixel type on coordinates along whole image lines, which
// in float, over a stack of 26 tiles, is off by 1e-4 mm; double is off by under a float's
// ulp against the 3D maps. A voxel's distance to another tile's object is at least the
// tiles' separation minus its distance to its own, so distances up to half the separation
// are exact: `exact_mm` of them, with background rows added between tiles where the mask's
// own empty rows are too few. Inside voxels are exact when every slice's border is outside
// (its own outside voxels are then nearer than any other tile's): false is returned, and
// nothing done, otherwise. Slices without inside voxels get kSeparate, as in 3D.
bool slice_distances(const LabelImage& mask, double exact_mm, float* phi) {
  const int nx = mask.size[0], ny = mask.size[1], nz = mask.size[2];
  int lo = ny, hi = -1;  // rows holding inside voxels, over all slices
  std::vector<char> empty(static_cast<std::size_t>(nz), 1);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (mask.voxels[mask.index(i, j, k)]) {
          if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) return false;
          lo = std::min(lo, j);
          hi = std::max(hi, j);
          empty[static_cast<std::size_t>(k)] = 0;
        }
  if (hi < 0) return false;
  const int needed = static_cast<int>(std::ceil(2 * exact_mm / mask.spacing[1]));
  const int gap = std::max(0, needed - (ny - hi + lo));
  const int rows = ny + gap;  // per tile
  using Mask2 = itk::Image<unsigned char, 2>;
  auto make = [&](bool inside) {
    auto img = Mask2::New();
    Mask2::RegionType region;
    region.SetSize(0, static_cast<itk::SizeValueType>(nx));
    region.SetSize(1, static_cast<itk::SizeValueType>(rows) * static_cast<itk::SizeValueType>(nz));
    img->SetRegions(region);
    Mask2::SpacingType sp;
    sp[0] = mask.spacing[0];
    sp[1] = mask.spacing[1];
    img->SetSpacing(sp);
    img->Allocate();
    img->FillBuffer(0);  // the gap rows: neither class, never the nearest
    unsigned char* p = img->GetBufferPointer();
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::size_t from = mask.index(0, j, k);
        unsigned char* to = p + (static_cast<std::size_t>(k) * rows + j) * nx;
        for (int i = 0; i < nx; ++i)
          to[i] = (mask.voxels[from + static_cast<std::size_t>(i)] != 0) == inside ? 1 : 0;
      }
    return img;
  };
  // One map at a time (each ~11 MB for a heart phase), its class's voxels copied out.
  for (const bool inside : {false, true}) {
    const auto d = distance_outside<2, double>(make(!inside));
    const double* src = d->GetBufferPointer();
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j) {
        const std::size_t to = mask.index(0, j, k);
        const std::size_t from = (static_cast<std::size_t>(k) * rows + j) * nx;
        for (int i = 0; i < nx; ++i) {
          const std::size_t v = to + static_cast<std::size_t>(i);
          if (empty[static_cast<std::size_t>(k)])
            phi[v] = static_cast<float>(kSeparate);
          else if ((mask.voxels[v] != 0) == inside)
            phi[v] = static_cast<float>(inside ? -src[from + static_cast<std::size_t>(i)]
                                               : src[from + static_cast<std::size_t>(i)]);
        }
      }
  }
  return true;
}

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
  if (voxels > 4e8)
    throw ParameterError(
        "the contour grid would need over 400 million points; use a larger --edge");
  std::array<double, 3> sigma{};
  if (params.smoothing_sigma_mm > 0)
    for (std::size_t a = 0; a < 3; ++a)
      sigma[a] = std::max(params.smoothing_sigma_mm, params.slice_sigma_ratio * mask.spacing[a]);
  ScalarGrid phi;
  static_cast<GridGeometry&>(phi) = mask;
  phi.values.resize(mask.voxel_count());
  // Distances that can matter: those the smoothing gathers (within gaussian_resample's reach,
  // 4 sigma + a voxel per axis) around grid points that can be contoured (the volume search
  // keeps its level within 2 grid spacings, and a cell spans under 2 more).
  const double exact_mm = std::hypot(gaussian_reach_mm(sigma[0], mask.spacing[0]),
                                     gaussian_reach_mm(sigma[1], mask.spacing[1])) +
                          4 * h;
  if (axis != 2 || !slice_distances(mask, exact_mm, phi.values.data())) {
    // With a slice axis, distances are taken within each slice only: a spacing far larger
    // than any in-slice distance along that axis makes Maurer's map two-dimensional.
    GridGeometry metric = mask;
    if (axis >= 0) metric.spacing[static_cast<std::size_t>(axis)] = kSeparate;
    auto in = detail::make_itk_image<unsigned char>(metric),
         out = detail::make_itk_image<unsigned char>(metric);
    unsigned char* pi = in->GetBufferPointer();
    unsigned char* po = out->GetBufferPointer();
    for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
      pi[i] = mask.voxels[i] ? 1 : 0;
      po[i] = mask.voxels[i] ? 0 : 1;
    }
    const auto d_in = distance_outside<3>(in);    // at outside voxels: to inside centres
    const auto d_out = distance_outside<3>(out);  // at inside voxels: to outside centres
    const float* a = d_in->GetBufferPointer();
    const float* b = d_out->GetBufferPointer();
    for (std::size_t i = 0; i < mask.voxels.size(); ++i)
      phi.values[i] = mask.voxels[i] ? -b[i] : a[i];
  }
  if (axis >= 0) close_caps(mask, axis, phi.values.data());
  return gaussian_resample(phi, h, sigma);
}

}  // namespace rvmedial
