#include "surface/labels.hpp"

#include <itkConnectedComponentImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// Fills the background not 6-connected to the image border (the cavities), returning how many
// voxels it filled. "Outside" spreads from the border by raster sweeps, forward then
// backward, until a pair of sweeps changes nothing: each sweep streams through memory, and a
// heart's background is settled after two or three pairs. (ITK's BinaryFillholeImageFilter
// builds shape label maps of every background component, perimeters included: 29 ms on a
// heart phase; a depth-first flood: 44 ms; these sweeps: 7 ms.)
std::size_t fill_cavities(LabelImage& mask) {
  const int nx = mask.size[0], ny = mask.size[1], nz = mask.size[2];
  const std::size_t n = mask.voxels.size();
  // 0 inside, 1 background not (yet) known outside, 2 outside.
  std::vector<unsigned char> state(n);
  for (std::size_t v = 0; v < n; ++v) state[v] = mask.voxels[v] ? 0 : 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) {
          unsigned char& s = state[mask.index(i, j, k)];
          if (s == 1) s = 2;
        }
  const std::size_t sy = static_cast<std::size_t>(nx),
                    sz = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  // Only voxels off the border change, so every neighbour they look at is in the grid.
  auto sweep = [&](bool forward) {
    bool changed = false;
    for (int kk = 1; kk < nz - 1; ++kk)
      for (int jj = 1; jj < ny - 1; ++jj) {
        const int k = forward ? kk : nz - 1 - kk, j = forward ? jj : ny - 1 - jj;
        const std::size_t row = mask.index(0, j, k);
        for (int ii = 1; ii < nx - 1; ++ii) {
          const std::size_t v = row + static_cast<std::size_t>(forward ? ii : nx - 1 - ii);
          if (state[v] != 1) continue;
          const bool out = forward
                               ? (state[v - 1] == 2 || state[v - sy] == 2 || state[v - sz] == 2)
                               : (state[v + 1] == 2 || state[v + sy] == 2 || state[v + sz] == 2);
          if (out) {
            state[v] = 2;
            changed = true;
          }
        }
      }
    return changed;
  };
  for (bool changed = true; changed;) {
    changed = sweep(true);
    changed = sweep(false) || changed;
  }
  std::size_t filled = 0;
  for (std::size_t v = 0; v < n; ++v)
    if (state[v] == 1) {
      mask.voxels[v] = 1;
      ++filled;
    }
  return filled;
}

}  // namespace

LabelSelection select_label(const LabelImage& image, const LabelSelectionParams& params) {
  if (image.voxels.size() != image.voxel_count() || image.voxel_count() == 0)
    throw InputError("the label image has no voxels");
  LabelSelection out;
  out.label = choose_label(image, params.label);

  // The bounding box, row by row (the first and last voxel of each row that has any).
  Size3 lo = image.size, hi{-1, -1, -1};
  const std::int32_t label = out.label;
  for (int k = 0; k < image.size[2]; ++k)
    for (int j = 0; j < image.size[1]; ++j) {
      const std::int32_t* row = image.voxels.data() + image.index(0, j, k);
      const std::int32_t* end = row + image.size[0];
      const std::int32_t* first = std::find(row, end, label);
      if (first == end) continue;
      int last = image.size[0] - 1;
      while (row[last] != label) --last;
      lo[0] = std::min(lo[0], static_cast<int>(first - row));
      hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], j);
      hi[1] = std::max(hi[1], j);
      lo[2] = std::min(lo[2], k);
      hi[2] = std::max(hi[2], k);
    }
  for (int a = 0; a < 3; ++a) out.touches_border |= lo[a] == 0 || hi[a] == image.size[a] - 1;

  // Crop to the object plus margin; where the margin leaves the image, pad with background.
  // Sized before anything is allocated: a fine image of a tiny object (or a huge margin)
  // would otherwise ask for billions of voxels.
  Size3 start;
  LabelImage& mask = out.mask;
  double object_voxels = 1, padded_voxels = 1;
  for (int a = 0; a < 3; ++a) {
    const double pad = std::ceil(params.margin_mm / image.spacing[a]) + 1;
    object_voxels *= hi[a] - lo[a] + 1;
    padded_voxels *= hi[a] - lo[a] + 1 + 2 * pad;
  }
  if (padded_voxels > params.max_voxels) {
    char what[512];
    std::snprintf(what, sizeof what,
                  "the working grid would hold %.0f million voxels (the object, %.3g x %.3g x "
                  "%.3g mm at %.3g x %.3g x %.3g mm voxels, with a margin of %.3g mm), over the "
                  "limit of %.0f million: ",
                  padded_voxels / 1e6, (hi[0] - lo[0] + 1) * image.spacing[0],
                  (hi[1] - lo[1] + 1) * image.spacing[1], (hi[2] - lo[2] + 1) * image.spacing[2],
                  image.spacing[0], image.spacing[1], image.spacing[2], params.margin_mm,
                  params.max_voxels / 1e6);
    if (object_voxels > params.max_voxels)
      throw InputError(std::string(what) +
                       "check the voxel spacing in the header (mm), or resample the image to "
                       "coarser voxels");
    throw ParameterError(std::string(what) +
                         "lower --margin (it need only exceed 3 x --sigma); for a small object "
                         "scale --sigma, --edge and --margin to it");
  }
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
    for (int j = lo[1]; j <= hi[1]; ++j) {
      const std::int32_t* from = image.voxels.data() + image.index(lo[0], j, k);
      std::int32_t* to =
          mask.voxels.data() + mask.index(lo[0] - start[0], j - start[1], k - start[2]);
      for (int i = 0; i <= hi[0] - lo[0]; ++i) to[i] = from[i] == label ? 1 : 0;
    }

  using Mask = itk::Image<unsigned char, 3>;
  using Labels = itk::Image<unsigned int, 3>;
  auto itk_mask = detail::to_itk<unsigned char>(
      mask, [](std::int32_t v) { return static_cast<unsigned char>(v); });
  auto cc = itk::ConnectedComponentImageFilter<Mask, Labels>::New();
  cc->SetInput(itk_mask);
  cc->SetFullyConnected(true);  // 26-connectivity: thick slices meet diagonally
  cc->Update();
  // The largest component (ties: the first found), and the others' sizes largest first: a
  // count per component, where ITK's RelabelComponentImageFilter would also rewrite and
  // copy the whole image (half the time of this step).
  const unsigned int* comp = cc->GetOutput()->GetBufferPointer();
  std::vector<std::size_t> sizes(cc->GetObjectCount() + 1, 0);
  for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
    if (comp[i] >= sizes.size()) sizes.resize(comp[i] + 1, 0);  // labels are 1..count
    ++sizes[comp[i]];
  }
  const auto largest =
      static_cast<unsigned int>(std::max_element(sizes.begin() + 1, sizes.end()) - sizes.begin());
  const double voxel_ml = mask.voxel_volume_mm3() / 1000.0;
  std::vector<std::size_t> others;
  for (std::size_t c = 1; c < sizes.size(); ++c)
    if (c != largest) others.push_back(sizes[c]);
  std::sort(others.rbegin(), others.rend());
  for (std::size_t n : others)
    out.discarded_components_ml.push_back(static_cast<double>(n) * voxel_ml);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < mask.voxels.size(); ++i) {
    mask.voxels[i] = comp[i] == largest ? 1 : 0;
    kept += comp[i] == largest;
  }
  const std::size_t filled = fill_cavities(mask);
  out.voxels = kept + filled;
  out.filled_cavities_ml = static_cast<double>(filled) * voxel_ml;
  return out;
}

}  // namespace rvmedial
