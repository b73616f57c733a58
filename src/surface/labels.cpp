#include "surface/labels.hpp"

#include <itkBinaryFillholeImageFilter.h>
#include <itkConnectedComponentImageFilter.h>
#include <itkRelabelComponentImageFilter.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/itk_bridge.hpp"

namespace rvmedial {

namespace {

std::string describe_labels(const std::map<int, std::size_t>& counts, double voxel_ml) {
  std::ostringstream s;
  bool first = true;
  for (const auto& [label, n] : counts) {
    if (label == 0) continue;
    s << (first ? "" : ", ") << label << " (" << n << " voxels, " << n * voxel_ml << " ml)";
    first = false;
  }
  return s.str();
}

int choose_label(const LabelImage& image, int requested) {
  std::map<int, std::size_t> counts;
  for (std::int32_t v : image.voxels)
    if (v != 0) ++counts[v];
  const double voxel_ml = image.voxel_volume_mm3() / 1000.0;
  if (counts.empty()) throw InputError("the segmentation is empty: every voxel is 0 (background)");
  if (requested != 0) {
    if (!counts.count(requested))
      throw InputError("label " + std::to_string(requested) + " is absent; labels present: " +
                       describe_labels(counts, voxel_ml) + "; choose one with --label");
    return requested;
  }
  if (counts.size() > 1)
    throw InputError("several labels are present: " + describe_labels(counts, voxel_ml) +
                     "; choose the right ventricle with --label N");
  return counts.begin()->first;
}

}  // namespace

LabelSelection select_label(const LabelImage& image, const LabelSelectionParams& params) {
  if (image.voxels.size() != image.voxel_count() || image.voxel_count() == 0)
    throw InputError("the label image has no voxels");
  LabelSelection out;
  out.label = choose_label(image, params.label);

  Size3 lo = image.size, hi{-1, -1, -1};
  for (int k = 0; k < image.size[2]; ++k)
    for (int j = 0; j < image.size[1]; ++j)
      for (int i = 0; i < image.size[0]; ++i)
        if (image.voxels[image.index(i, j, k)] == out.label) {
          const int ijk[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], ijk[a]);
            hi[a] = std::max(hi[a], ijk[a]);
          }
        }
  for (int a = 0; a < 3; ++a) out.touches_border |= lo[a] == 0 || hi[a] == image.size[a] - 1;

  // Crop to the object plus margin; where the margin leaves the image, pad with background.
  Size3 start;
  LabelImage& mask = out.mask;
  for (int a = 0; a < 3; ++a) {
    const int pad = static_cast<int>(std::ceil(params.margin_mm / image.spacing[a])) + 1;
    start[a] = lo[a] - pad;
    mask.size[a] = hi[a] - lo[a] + 1 + 2 * pad;
  }
  mask.spacing = image.spacing;
  mask.direction = image.direction;
  mask.origin = image.point(start[0], start[1], start[2]);
  mask.voxels.assign(mask.voxel_count(), 0);
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i)
        if (image.voxels[image.index(i, j, k)] == out.label)
          mask.voxels[mask.index(i - start[0], j - start[1], k - start[2])] = 1;

  using Mask = itk::Image<unsigned char, 3>;
  using Labels = itk::Image<unsigned int, 3>;
  auto itk_mask = detail::to_itk<unsigned char>(
      mask, [](std::int32_t v) { return static_cast<unsigned char>(v); });
  auto cc = itk::ConnectedComponentImageFilter<Mask, Labels>::New();
  cc->SetInput(itk_mask);
  cc->SetFullyConnected(true);  // 26-connectivity: thick slices meet diagonally
  auto relabel = itk::RelabelComponentImageFilter<Labels, Labels>::New();
  relabel->SetInput(cc->GetOutput());
  relabel->Update();
  const double voxel_ml = mask.voxel_volume_mm3() / 1000.0;
  const auto& sizes = relabel->GetSizeOfObjectsInPixels();
  for (std::size_t c = 1; c < sizes.size(); ++c)
    out.discarded_components_ml.push_back(sizes[c] * voxel_ml);

  const unsigned int* comp = relabel->GetOutput()->GetBufferPointer();
  auto largest = detail::make_itk_image<unsigned char>(mask);
  unsigned char* lp = largest->GetBufferPointer();
  std::size_t before = 0;
  for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
    lp[i] = comp[i] == 1 ? 1 : 0;
    before += lp[i];
  }
  auto fill = itk::BinaryFillholeImageFilter<Mask>::New();
  fill->SetInput(largest);
  fill->SetForegroundValue(1);
  fill->SetFullyConnected(false);
  fill->Update();
  const unsigned char* fp = fill->GetOutput()->GetBufferPointer();
  for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
    mask.voxels[i] = fp[i] ? 1 : 0;
    out.voxels += fp[i] ? 1 : 0;
  }
  out.filled_cavities_ml = static_cast<double>(out.voxels - before) * voxel_ml;
  return out;
}

}  // namespace rvmedial
