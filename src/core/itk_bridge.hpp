// Internal: copies between LabelImage / GridGeometry and itk::Image. Included by .cpp files
// only, and only by those that include no Eigen header (see core/label_image.hpp).
#pragma once
#include <itkImage.h>
#include <itkMultiThreaderBase.h>

#include <algorithm>
#include <mutex>

#include "core/label_image.hpp"

namespace rvmedial::detail {

// ITK 5.2 (Debian 12's) makes its global singletons (the object factories, SingletonIndex,
// the global release-data flag, the threader's defaults) on first use without a lock: threads
// that use ITK for the first time at once can crash the process (ITK issue #5493: about 1 in
// 300 such starts inside a TBB parallel_for; fixed after 5.2). Every use of ITK here starts
// with this (make_itk_image, io's image readers and writers): the first use, made once on one
// thread while any other waits (call_once).
inline void initialize_itk_globals() {
  static std::once_flag once;
  std::call_once(once, [] {
    itk::Image<unsigned char, 3>::New()->ShouldIReleaseData();
    itk::MultiThreaderBase::GetGlobalDefaultNumberOfThreads();
  });
}

template <typename Pixel>
typename itk::Image<Pixel, 3>::Pointer make_itk_image(const GridGeometry& g, Pixel fill = Pixel{}) {
  initialize_itk_globals();
  using Image = itk::Image<Pixel, 3>;
  auto img = Image::New();
  typename Image::RegionType region;
  typename Image::SpacingType sp;
  typename Image::PointType org;
  typename Image::DirectionType dir;
  for (int a = 0; a < 3; ++a) {
    region.SetSize(a, static_cast<itk::SizeValueType>(g.size[a]));
    region.SetIndex(a, 0);
    sp[a] = g.spacing[a];
    org[a] = g.origin[a];
    for (int b = 0; b < 3; ++b) dir(a, b) = g.dir(a, b);
  }
  img->SetRegions(region);
  img->SetSpacing(sp);
  img->SetOrigin(org);
  img->SetDirection(dir);
  img->Allocate();
  img->FillBuffer(fill);
  return img;
}

// An ITK image with the geometry of `ref` whose pixels are `f(label)` per voxel.
template <typename Pixel, typename F>
typename itk::Image<Pixel, 3>::Pointer to_itk(const LabelImage& ref, F&& f) {
  auto img = make_itk_image<Pixel>(ref);
  std::transform(ref.voxels.begin(), ref.voxels.end(), img->GetBufferPointer(), f);
  return img;
}

template <typename Image>
GridGeometry geometry_of(const Image& img) {
  GridGeometry g;
  const auto region = img.GetLargestPossibleRegion();
  for (int a = 0; a < 3; ++a) {
    g.size[a] = static_cast<int>(region.GetSize(a));
    g.spacing[a] = img.GetSpacing()[a];
    g.origin[a] = img.GetOrigin()[a];
    for (int b = 0; b < 3; ++b)
      g.direction[static_cast<std::size_t>(3 * a + b)] = img.GetDirection()(a, b);
  }
  return g;
}

}  // namespace rvmedial::detail
