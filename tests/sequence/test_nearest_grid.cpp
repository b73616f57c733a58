// The tracker's nearest-sample grid against brute force: random clouds, a sphere's surface
// (the tracker's case), flat and collinear sets, queries far outside, the distance limit and
// ties.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "sequence/nearest_fixtures.hpp"
#include "sequence/nearest_grid.hpp"

namespace rvmedial {
namespace {

using nearest_fixtures::brute_nearest;
using nearest_fixtures::uniform;

void expect_brute(const RowMatrix3d& p, const RowMatrix3d& queries, double max_distance) {
  const NearestGrid grid(p);
  int hits = 0;
  for (Eigen::Index i = 0; i < queries.rows(); ++i) {
    const int want = brute_nearest(p, queries.row(i), max_distance);
    ASSERT_EQ(grid.nearest(queries.row(i), max_distance), want) << "query " << i;
    hits += want >= 0;
  }
  EXPECT_GT(hits, 0);  // the cases must exercise found points, not only misses
}

TEST(NearestGrid, AgreesWithBruteForceInAVolumeAndBetweenSurfaces) {
  for (const nearest_fixtures::Case& c : nearest_fixtures::common_cases()) {
    SCOPED_TRACE(c.name);
    expect_brute(c.points, c.queries, c.max_distance);
  }
}

TEST(NearestGrid, HandlesFlatAndCollinearSets) {
  RowMatrix3d flat = uniform(1000, {0, 0, 0}, {50, 50, 0}, 5);
  expect_brute(flat, uniform(500, {-5, -5, -5}, {55, 55, 5}, 6), 4.0);
  RowMatrix3d line = uniform(400, {0, 0, 0}, {100, 0, 0}, 7);
  expect_brute(line, uniform(300, {-5, -2, -2}, {105, 2, 2}, 8), 3.0);
  const NearestGrid one(RowMatrix3d(Eigen::RowVector3d(1, 2, 3)));
  EXPECT_EQ(one.nearest(Eigen::RowVector3d(1, 2, 3.5), 1.0), 0);
  EXPECT_EQ(one.nearest(Eigen::RowVector3d(1, 2, 4.5), 1.0), -1);
  EXPECT_EQ(NearestGrid(RowMatrix3d(0, 3)).nearest(Eigen::RowVector3d(0, 0, 0), 1.0), -1);
}

TEST(NearestGrid, LimitIsInclusiveAndTiesGoToTheLowestIndex) {
  // A lattice: a query at a cube centre is equally near to 8 points, from several cubes.
  RowMatrix3d p(1000, 3);
  for (int i = 0; i < 1000; ++i) p.row(i) << (i % 10) * 2.0, (i / 10 % 10) * 2.0, (i / 100) * 2.0;
  RowMatrix3d shuffled = p;
  std::mt19937 rng(9);
  std::vector<int> order(1000);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  for (int i = 0; i < 1000; ++i) shuffled.row(i) = p.row(order[static_cast<std::size_t>(i)]);
  RowMatrix3d centres(729, 3);
  for (int i = 0; i < 729; ++i)
    centres.row(i) << (i % 9) * 2.0 + 1, (i / 9 % 9) * 2.0 + 1, (i / 81) * 2.0 + 1;
  expect_brute(shuffled, centres, 5.0);
  // With a far point the cubes are 128 mm: the whole lattice, and so every tie, in one cube.
  RowMatrix3d with_far(1001, 3);
  with_far << shuffled, Eigen::RowVector3d(1000, 1000, 1000);
  ASSERT_GE(NearestGrid(with_far).cube_mm(), 64.0);
  expect_brute(with_far, centres, 5.0);
  // Exactly at the limit counts; just beyond does not.
  const NearestGrid grid(p);
  EXPECT_EQ(grid.nearest(Eigen::RowVector3d(0, 0, -1.5), 1.5), 0);
  EXPECT_EQ(grid.nearest(Eigen::RowVector3d(0, 0, -1.5), 1.4999), -1);
}

}  // namespace
}  // namespace rvmedial
