// The distance transform against brute force: random masks on anisotropic grids, with every
// axis counted and with each axis left out (slices transformed on their own).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "surface/edt.hpp"

namespace rvmedial {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> brute_force(const GridGeometry& g, const std::vector<unsigned char>& seed,
                                const std::array<bool, 3>& axes) {
  std::vector<double> d2(seed.size(), kInf);
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i)
        for (int c = 0; c < g.size[2]; ++c)
          for (int b = 0; b < g.size[1]; ++b)
            for (int a = 0; a < g.size[0]; ++a) {
              if (!seed[g.index(a, b, c)]) continue;
              const int o[3] = {a - i, b - j, c - k};
              double s = 0;
              bool same_slice = true;
              for (int x = 0; x < 3; ++x) {
                if (!axes[static_cast<std::size_t>(x)] && o[x] != 0) same_slice = false;
                const double mm = o[x] * g.spacing[static_cast<std::size_t>(x)];
                s += mm * mm;
              }
              double& best = d2[g.index(i, j, k)];
              if (same_slice && s < best) best = s;
            }
  return d2;
}

void expect_same(const std::vector<double>& got, const std::vector<double>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t v = 0; v < got.size(); ++v) {
    if (want[v] == kInf) {
      EXPECT_EQ(got[v], kInf) << "voxel " << v;
    } else {
      EXPECT_NEAR(got[v], want[v], 1e-12 * (1 + want[v])) << "voxel " << v;
    }
  }
}

TEST(DistanceTransform, EqualsBruteForceOnRandomMasks) {
  std::mt19937 rng(7);
  GridGeometry g;
  g.size = {23, 17, 6};
  g.spacing = {0.39, 0.7, 5.0};
  for (const double density : {0.002, 0.03, 0.3}) {
    std::bernoulli_distribution pick(density);
    std::vector<unsigned char> seed(g.voxel_count());
    for (auto& s : seed) s = pick(rng);
    for (const std::array<bool, 3> axes :
         {std::array<bool, 3>{true, true, true}, std::array<bool, 3>{false, true, true},
          std::array<bool, 3>{true, false, true}, std::array<bool, 3>{true, true, false}}) {
      SCOPED_TRACE(testing::Message()
                   << "density " << density << ", axes " << axes[0] << axes[1] << axes[2]);
      expect_same(squared_distances(g, seed, axes), brute_force(g, seed, axes));
    }
  }
}

// A slice, row or whole grid without seeds is unreachable: +infinity, not a large number.
TEST(DistanceTransform, UnreachableVoxelsAreInfinite) {
  GridGeometry g;
  g.size = {5, 4, 3};
  g.spacing = {1, 1, 4};
  std::vector<unsigned char> seed(g.voxel_count(), 0);
  for (double d : squared_distances(g, seed)) EXPECT_EQ(d, kInf);
  seed[g.index(2, 1, 0)] = 1;  // one seed, in the first slice
  const std::vector<double> d2 = squared_distances(g, seed, {true, true, false});
  EXPECT_EQ(d2[g.index(2, 1, 0)], 0.0);
  EXPECT_DOUBLE_EQ(d2[g.index(4, 3, 0)], 4.0 + 4.0);
  for (int k = 1; k < 3; ++k) EXPECT_EQ(d2[g.index(2, 1, k)], kInf);
  // Counting the slice axis, the other slices reach it.
  EXPECT_DOUBLE_EQ(squared_distances(g, seed)[g.index(2, 1, 2)], 64.0);
  EXPECT_THROW(squared_distances(g, std::vector<unsigned char>(3)), Error);
}

}  // namespace
}  // namespace rvmedial
