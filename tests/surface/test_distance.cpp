// The signed distance of a stack of slices: slice by slice as tiles of one 2D image when the
// slice axis is the last one, in 3D with the slice axis decoupled otherwise. The two must
// give the same field, wherever the slice axis lies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "phantom/phantom.hpp"
#include "surface/distance.hpp"
#include "surface/labels.hpp"

namespace rvmedial {
namespace {

// The image with axes (i, j, k) relabelled (k, j, i): the slice axis moves from last to first.
LabelImage swap_first_and_last(const LabelImage& in) {
  LabelImage out = in;
  out.size = {in.size[2], in.size[1], in.size[0]};
  out.spacing = {in.spacing[2], in.spacing[1], in.spacing[0]};
  for (int k = 0; k < in.size[2]; ++k)
    for (int j = 0; j < in.size[1]; ++j)
      for (int i = 0; i < in.size[0]; ++i)
        out.voxels[out.index(k, j, i)] = in.voxels[in.index(i, j, k)];
  return out;
}

TEST(SignedDistance, SliceTilesAgreeWithDecoupledSlices) {
  PhantomParams p;
  p.semi_axes = {22, 16, 14};
  p.spacing = {0.5, 0.5, 3};
  // A label cropped as the surface stage crops it (every slice's border outside).
  const LabelImage mask = select_label(make_phantom(p)).mask;
  const ScalarGrid tiled = smooth_signed_distance(mask);
  const ScalarGrid decoupled = smooth_signed_distance(swap_first_and_last(mask));
  ASSERT_EQ(tiled.size[0], decoupled.size[2]);
  ASSERT_EQ(tiled.size[2], decoupled.size[0]);
  int near = 0;
  double worst = 0;
  for (int k = 0; k < tiled.size[2]; ++k)
    for (int j = 0; j < tiled.size[1]; ++j)
      for (int i = 0; i < tiled.size[0]; ++i) {
        const float a = tiled.values[tiled.index(i, j, k)];
        const float b = decoupled.values[decoupled.index(k, j, i)];
        if (std::abs(a) > 4) continue;  // far from the surface: never contoured
        ++near;
        worst = std::max(worst, static_cast<double>(std::abs(a - b)));
      }
  EXPECT_GT(near, 10000);
  EXPECT_LT(worst, 1e-4);  // mm: float rounding of the smoothing sums, nothing more
  // And the field is a distance: its zero level is near the ellipsoid.
  int crossings = 0;
  for (std::size_t v = 0; v + 1 < tiled.values.size(); ++v)
    crossings += (tiled.values[v] < 0) != (tiled.values[v + 1] < 0);
  EXPECT_GT(crossings, 1000);
}

}  // namespace
}  // namespace rvmedial
