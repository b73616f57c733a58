#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/spatial_order.hpp"

using namespace rvmedial;

namespace {

// Bit by bit, not by the magic masks of the implementation.
std::uint64_t interleave(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint64_t code = 0;
  for (int b = 0; b < 21; ++b) {
    code |= static_cast<std::uint64_t>((x >> b) & 1) << (3 * b);
    code |= static_cast<std::uint64_t>((y >> b) & 1) << (3 * b + 1);
    code |= static_cast<std::uint64_t>((z >> b) & 1) << (3 * b + 2);
  }
  return code;
}

}  // namespace

TEST(SpatialOrder, MortonCodeInterleavesTheBits) {
  EXPECT_EQ(morton_code(1, 0, 0), 1u);
  EXPECT_EQ(morton_code(0, 1, 0), 2u);
  EXPECT_EQ(morton_code(0, 0, 1), 4u);
  EXPECT_EQ(morton_code(0x1fffff, 0x1fffff, 0x1fffff), (std::uint64_t{1} << 63) - 1);
  std::mt19937 rng(7);
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t x = rng() & 0x1fffff, y = rng() & 0x1fffff, z = rng() & 0x1fffff;
    EXPECT_EQ(morton_code(x, y, z), interleave(x, y, z));
  }
}

// A shuffled, shifted integer lattice is ranked in the Morton order of its own coordinates:
// the cubes are powers of two, so the lattice's bits are the codes' top bits.
TEST(SpatialOrder, LatticeFollowsItsMortonOrder) {
  std::vector<std::array<std::uint32_t, 3>> cell;
  for (std::uint32_t z = 0; z < 8; ++z)
    for (std::uint32_t y = 0; y < 8; ++y)
      for (std::uint32_t x = 0; x < 8; ++x) cell.push_back({x, y, z});
  std::shuffle(cell.begin(), cell.end(), std::mt19937(3));
  std::vector<Vec3> points;
  for (const auto& c : cell) points.push_back({c[0] - 3.5, c[1] + 10.0, c[2] - 100.25});
  const std::vector<int> rank = spatial_ranks(points);
  std::vector<int> by_rank(rank.size());
  for (std::size_t i = 0; i < rank.size(); ++i)
    by_rank[static_cast<std::size_t>(rank[i])] = static_cast<int>(i);
  for (std::size_t r = 0; r < by_rank.size(); ++r) {
    const auto& c = cell[static_cast<std::size_t>(by_rank[r])];
    EXPECT_EQ(interleave(c[0], c[1], c[2]), r);
  }
}

TEST(SpatialOrder, RanksDependOnThePointsNotTheirOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40, 60);
  std::vector<Vec3> points(5000);
  for (Vec3& p : points) p = {u(rng), 0.3 * u(rng), 2 * u(rng)};
  const std::vector<int> rank = spatial_ranks(points);
  std::vector<int> sorted(rank);
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) EXPECT_EQ(sorted[i], static_cast<int>(i));
  std::vector<int> perm(points.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<Vec3> shuffled;
  for (int i : perm) shuffled.push_back(points[static_cast<std::size_t>(i)]);
  const std::vector<int> again = spatial_ranks(shuffled);
  for (std::size_t k = 0; k < perm.size(); ++k)
    EXPECT_EQ(again[k], rank[static_cast<std::size_t>(perm[k])]);
}

// Points in one cube (1000 mm / 2^21 is under 0.5 um) go in lexicographic order, coincident
// ones in index order.
TEST(SpatialOrder, PointsInOneCubeAreOrderedLexicographically) {
  const std::vector<Vec3> points{{0, 0, 0},
                                 {500, 500.0001, 500},
                                 {500, 500, 500.0001},
                                 {1000, 1000, 1000},
                                 {500, 500, 500.0001}};
  const std::vector<int> rank = spatial_ranks(points);
  EXPECT_EQ(rank[0], 0);
  EXPECT_EQ(rank[2], 1);
  EXPECT_EQ(rank[4], 2);
  EXPECT_EQ(rank[1], 3);
  EXPECT_EQ(rank[3], 4);
  EXPECT_TRUE(spatial_ranks({}).empty());
}
