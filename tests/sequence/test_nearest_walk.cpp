// The nearest-sample walk along the Delaunay graph against the grid and brute force: random
// clouds with queries inside and far outside, two spheres (the tracker's case), a lattice
// (every query equally near to 8 points, every cube's points cospherical: the ties and the
// degenerate triangulation), two real heart phases, the distance limit, and a graph of the
// wrong points.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "sequence/nearest_fixtures.hpp"
#include "sequence/nearest_grid.hpp"
#include "sequence/nearest_walk.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {
namespace {

using nearest_fixtures::brute_nearest;
using nearest_fixtures::uniform;

// The walk's answers are brute force's and the grid's, query by query.
void expect_same(const RowMatrix3d& p, const RowMatrix3d& queries, double max_distance) {
  const std::vector<int> walked = nearest_points(queries, p, delaunay_graph(p), max_distance);
  ASSERT_EQ(walked, nearest_points(queries, p, max_distance));
  int hits = 0;
  for (Eigen::Index i = 0; i < queries.rows(); ++i) {
    ASSERT_EQ(walked[static_cast<std::size_t>(i)], brute_nearest(p, queries.row(i), max_distance))
        << "query " << i;
    hits += walked[static_cast<std::size_t>(i)] >= 0;
  }
  EXPECT_GT(hits, 0);  // the cases must exercise found points, not only misses
}

TEST(NearestWalk, AgreesWithBruteForceInAVolumeAndBetweenSurfaces) {
  for (const nearest_fixtures::Case& c : nearest_fixtures::common_cases()) {
    SCOPED_TRACE(c.name);
    expect_same(c.points, c.queries, c.max_distance);
  }
  // More queries with no limit, and from deep inside a sphere.
  const RowMatrix3d p = uniform(2000, {0, 0, 0}, {30, 20, 10}, 1);
  expect_same(p, uniform(5000, {-15, -15, -15}, {45, 35, 25}, 5), 1e3);
  std::mt19937 rng(6);
  expect_same(nearest_fixtures::sphere(rng, 3000, 30), nearest_fixtures::sphere(rng, 2000, 10),
              1e3);
}

TEST(NearestWalk, TiesOnALatticeGoToTheLowestIndex) {
  // Every query at a cube centre is equally near to 8 points, and the triangulation of the
  // lattice is all ties (8 cospherical points per cube); shuffled, so that the lowest index
  // is anywhere among them.
  RowMatrix3d p(1000, 3);
  for (int i = 0; i < 1000; ++i) p.row(i) << (i % 10) * 2.0, (i / 10 % 10) * 2.0, (i / 100) * 2.0;
  std::mt19937 rng(9);
  std::vector<int> order(1000);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  RowMatrix3d shuffled = p;
  for (int i = 0; i < 1000; ++i) shuffled.row(i) = p.row(order[static_cast<std::size_t>(i)]);
  RowMatrix3d centres(729, 3), faces(810, 3);
  for (int i = 0; i < 729; ++i)
    centres.row(i) << (i % 9) * 2.0 + 1, (i / 9 % 9) * 2.0 + 1, (i / 81) * 2.0 + 1;
  for (int i = 0; i < 810; ++i)  // face centres: 4 points equally near
    faces.row(i) << (i % 9) * 2.0 + 1, (i / 9 % 9) * 2.0 + 1, (i / 81) * 2.0;
  expect_same(shuffled, centres, 5.0);
  expect_same(shuffled, faces, 5.0);
  expect_same(shuffled, shuffled, 0.0);  // each point its own nearest, at distance 0
  // Exactly at the limit counts; just beyond does not.
  const DelaunayGraph g = delaunay_graph(p);
  const RowMatrix3d below = Eigen::RowVector3d(0, 0, -1.5);
  EXPECT_EQ(nearest_points(below, p, g, 1.5), std::vector<int>{0});
  EXPECT_EQ(nearest_points(below, p, g, 1.4999), std::vector<int>{-1});
}

TEST(NearestWalk, AgreesWithTheGridBetweenTwoHeartPhases) {
  std::vector<TriangleMesh> s;
  for (const char* f : {"phase_000.nii.gz", "phase_005.nii.gz"})
    s.push_back(surface(io::read_label_phases(
                            std::string(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/") + f)
                            .front())
                    .mesh);
  for (int k = 0; k < 2; ++k) {
    const RowMatrix3d &a = s[static_cast<std::size_t>(k)].vertices,
                      &b = s[static_cast<std::size_t>(1 - k)].vertices;
    EXPECT_EQ(nearest_points(a, b, delaunay_graph(b)), nearest_points(a, b));
    EXPECT_EQ(nearest_points(a, b, delaunay_graph(b), 2.0), nearest_points(a, b, 2.0));
  }
}

TEST(NearestWalk, NeedsTheGraphOfThePoints) {
  const RowMatrix3d p = uniform(50, {0, 0, 0}, {1, 1, 1}, 10);
  EXPECT_THROW(nearest_points(p, p, delaunay_graph(p.topRows(40))), ParameterError);
  EXPECT_EQ(nearest_points(RowMatrix3d(0, 3), p, delaunay_graph(p)), std::vector<int>{});
}

}  // namespace
}  // namespace rvmedial
