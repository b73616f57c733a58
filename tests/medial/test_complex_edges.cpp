// The edge structure of a polygon complex: the lookup in a given edge list must give exactly
// what the sorting construction gives.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "medial/complex_edges.hpp"
#include "phantom/phantom.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {
namespace {

void expect_same(const detail::ComplexEdges& a, const detail::ComplexEdges& b) {
  EXPECT_EQ(a.ends, b.ends);
  EXPECT_EQ(a.face_count, b.face_count);
  EXPECT_EQ(a.edge_of_corner, b.edge_of_corner);
  EXPECT_EQ(a.face_offsets, b.face_offsets);
  EXPECT_EQ(a.faces, b.faces);
}

// Two squares sharing edge 1-2, a degenerate ring 4-5-4-6 that uses edges 4-5 and 4-6 twice
// each, and listed edges that bound no face (0-5, 3-6).
TEST(ComplexEdges, LookupInEdgeListMatchesSorting) {
  const std::vector<int> offsets{0, 4, 8, 12};
  const std::vector<int> ring{0, 1, 2, 3, 1, 4, 5, 2, 4, 5, 4, 6};
  const std::vector<std::array<int, 2>> listed{{0, 1}, {0, 3}, {0, 5}, {1, 2}, {1, 4},
                                               {2, 3}, {2, 5}, {3, 6}, {4, 5}, {4, 6}};
  const detail::ComplexEdges sorted = detail::complex_edges(offsets, ring),
                             looked_up = detail::complex_edges(offsets, ring, listed);
  expect_same(sorted, looked_up);
  ASSERT_EQ(looked_up.ends.size(), 8u);
  // Edges 01 03 12 14 23 25 45 46.
  EXPECT_EQ(looked_up.face_count[2], 2);  // 1-2 is on both squares
  EXPECT_EQ(looked_up.face_count[6], 2);  // 4-5: the second square, and the degenerate ring once
  EXPECT_EQ(looked_up.face_count[7], 1);  // 4-6: the degenerate ring, once
}

// A fan of 40 triangles around vertex 0 (closed: the last meets the first): 80 corners on
// edges at vertex 0, a bucket too long for sorting by insertion (sort_short).
TEST(ComplexEdges, ABucketOfManyCornersMatchesTheLookup) {
  const int n = 40;
  std::vector<int> offsets{0}, ring;
  std::vector<std::array<int, 2>> listed;
  for (int i = 1; i <= n; ++i) {
    const int next = i % n + 1;
    ring.insert(ring.end(), {0, i, next});
    offsets.push_back(static_cast<int>(ring.size()));
    listed.push_back({0, i});
    listed.push_back({std::min(i, next), std::max(i, next)});
  }
  std::sort(listed.begin(), listed.end());
  const detail::ComplexEdges sorted = detail::complex_edges(offsets, ring),
                             looked_up = detail::complex_edges(offsets, ring, listed);
  expect_same(sorted, looked_up);
  ASSERT_EQ(sorted.ends.size(), 2u * n);
  for (int i = 0; i < n; ++i) EXPECT_EQ(sorted.face_count[static_cast<std::size_t>(i)], 2);
}

TEST(ComplexEdges, MissingEdgeIsALogicError) {
  const std::vector<int> offsets{0, 3}, ring{0, 1, 2};
  EXPECT_THROW(detail::complex_edges(offsets, ring, {{0, 1}, {1, 2}}), std::logic_error);
}

TEST(ComplexEdges, InnerVoronoiComplexSameBothWays) {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {0.6, 0.6, 0.6};
  const InnerVoronoi v = voronoi(surface(make_phantom(p)).mesh);
  expect_same(detail::complex_edges(v.ring_offsets, v.ring),
              detail::complex_edges(v.ring_offsets, v.ring, v.edges));
}

}  // namespace
}  // namespace rvmedial
