// The signed distance of a stack of slices is taken slice by slice, wherever the slice axis
// lies: the same stack with its slice axis last or first must give the same field.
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

TEST(SignedDistance, SliceAxisFirstOrLastGivesTheSameField) {
  PhantomParams p;
  p.semi_axes = {22, 16, 14};
  p.spacing = {0.5, 0.5, 3};
  // A label cropped as the surface stage crops it (every slice's border outside).
  const LabelImage mask = select_label(make_phantom(p)).mask;
  const ScalarGrid last = smooth_signed_distance(mask);
  const ScalarGrid first = smooth_signed_distance(swap_first_and_last(mask));
  ASSERT_EQ(last.size[0], first.size[2]);
  ASSERT_EQ(last.size[2], first.size[0]);
  int near = 0;
  double worst = 0;
  for (int k = 0; k < last.size[2]; ++k)
    for (int j = 0; j < last.size[1]; ++j)
      for (int i = 0; i < last.size[0]; ++i) {
        const float a = last.values[last.index(i, j, k)];
        const float b = first.values[first.index(k, j, i)];
        if (std::abs(a) > 4) continue;  // far from the surface: never contoured
        ++near;
        worst = std::max(worst, static_cast<double>(std::abs(a - b)));
      }
  EXPECT_GT(near, 10000);
  EXPECT_LT(worst, 1e-4);  // mm: float rounding of the smoothing sums, nothing more
  // And the field is a distance: its zero level is near the ellipsoid.
  int crossings = 0;
  for (std::size_t v = 0; v + 1 < last.values.size(); ++v)
    crossings += (last.values[v] < 0) != (last.values[v + 1] < 0);
  EXPECT_GT(crossings, 1000);
}

}  // namespace
}  // namespace rvmedial
