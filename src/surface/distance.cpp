#include "surface/distance.hpp"

#include <itkIdentityTransform.h>
#include <itkLinearInterpolateImageFunction.h>
#include <itkResampleImageFilter.h>
#include <itkSignedMaurerDistanceMapImageFilter.h>
#include <itkSmoothingRecursiveGaussianImageFilter.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/itk_bridge.hpp"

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

// Linear resampling onto an isotropic grid with the same origin and orientation.
Field::Pointer resample_linear(Field::Pointer phi, double h, const Field::SizeType& size) {
  auto resample = itk::ResampleImageFilter<Field, Field>::New();
  resample->SetInput(phi);
  resample->SetTransform(itk::IdentityTransform<double, 3>::New());
  resample->SetInterpolator(itk::LinearInterpolateImageFunction<Field, double>::New());
  resample->SetOutputOrigin(phi->GetOrigin());
  resample->SetOutputDirection(phi->GetDirection());
  Field::SpacingType sp;
  sp.Fill(h);
  resample->SetOutputSpacing(sp);
  resample->SetSize(size);
  resample->SetDefaultPixelValue(1e6f);  // beyond the mask: outside
  resample->Update();
  return resample->GetOutput();
}

}  // namespace

ScalarGrid smooth_signed_distance(const LabelImage& mask, const SignedDistanceParams& params) {
  if (!(params.grid_spacing_mm > 0)) throw ParameterError("grid spacing must be > 0 mm");
  if (params.smoothing_sigma_mm < 0) throw ParameterError("smoothing sigma must be >= 0 mm");
  auto in = detail::to_itk<unsigned char>(mask, [](std::int32_t v) { return v ? 1 : 0; });
  auto out = detail::to_itk<unsigned char>(mask, [](std::int32_t v) { return v ? 0 : 1; });
  const auto d_in = distance_outside(in);    // at outside voxels: distance to inside centres
  const auto d_out = distance_outside(out);  // at inside voxels: distance to outside centres
  auto phi = detail::make_itk_image<float>(mask);
  {
    const float* a = d_in->GetBufferPointer();
    const float* b = d_out->GetBufferPointer();
    float* p = phi->GetBufferPointer();
    for (std::size_t i = 0; i < mask.voxels.size(); ++i) p[i] = mask.voxels[i] ? -b[i] : a[i];
  }

  const double h = params.grid_spacing_mm;
  Field::SizeType size;
  Size3 out_size;
  for (int a = 0; a < 3; ++a) {
    out_size[a] = static_cast<int>(std::floor((mask.size[a] - 1) * mask.spacing[a] / h)) + 1;
    size[a] = static_cast<itk::SizeValueType>(out_size[a]);
  }
  if (static_cast<double>(out_size[0]) * out_size[1] * out_size[2] > 4e8)
    throw ParameterError(
        "the isotropic grid would need over 400 million voxels; use a coarser --grid-spacing");
  Field::Pointer field = phi;
  const bool already_isotropic = std::abs(mask.spacing[0] - h) < 1e-9 * h &&
                                 std::abs(mask.spacing[1] - h) < 1e-9 * h &&
                                 std::abs(mask.spacing[2] - h) < 1e-9 * h;
  if (!already_isotropic) field = resample_linear(phi, h, size);

  itk::FixedArray<double, 3> sigma;
  for (int a = 0; a < 3; ++a)
    sigma[static_cast<unsigned>(a)] =
        params.smoothing_sigma_mm > 0
            ? std::max(params.smoothing_sigma_mm, params.slice_sigma_ratio * mask.spacing[a])
            : 0.0;
  if (params.smoothing_sigma_mm > 0) {
    auto smooth = itk::SmoothingRecursiveGaussianImageFilter<Field, Field>::New();
    smooth->SetInput(field);
    smooth->SetSigmaArray(sigma);
    smooth->Update();
    field = smooth->GetOutput();
  }

  ScalarGrid grid;
  static_cast<GridGeometry&>(grid) = detail::geometry_of(*field);
  const float* v = field->GetBufferPointer();
  grid.values.assign(v, v + grid.voxel_count());
  return grid;
}

}  // namespace rvmedial
