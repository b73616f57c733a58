// Properties that hold whatever the shape: determinism, independence of the sample order,
// homotopy kept by the peel, and degenerate (cospherical) input handled combinatorially.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "phantom/phantom.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

using Face = std::vector<std::array<double, 3>>;

// The complex as a sorted list of polygons given by vertex coordinates (each polygon
// rotated to start at its smallest vertex), and the sorted radii: equal lists mean the same
// complex up to numbering.
std::pair<std::vector<Face>, std::vector<double>> canonical(const MedialComplex& c) {
  std::vector<Face> faces;
  for (int f = 0; f < c.face_count(); ++f) {
    Face face;
    for (int k = c.face_offsets[static_cast<std::size_t>(f)];
         k < c.face_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
      const int v = c.face_vertices[static_cast<std::size_t>(k)];
      face.push_back({c.vertices(v, 0), c.vertices(v, 1), c.vertices(v, 2)});
    }
    std::rotate(face.begin(), std::min_element(face.begin(), face.end()), face.end());
    if (face.size() > 2 && face.back() < face[1]) std::reverse(face.begin() + 1, face.end());
    faces.push_back(face);
  }
  std::sort(faces.begin(), faces.end());
  std::vector<double> radii = c.radius;
  std::sort(radii.begin(), radii.end());
  return {faces, radii};
}

TriangleMesh ellipsoid_surface(double spacing = 0.6) {
  PhantomParams p;
  p.semi_axes = {22, 14, 8};
  p.spacing = {spacing, spacing, spacing};
  p.centre = {1, 2, 3};
  return surface(make_phantom(p)).mesh;
}

TEST(MedialProperties, SameInputSameOutput) {
  const TriangleMesh s = ellipsoid_surface();
  const MedialComplex a = testing::run_medial_on_surface(s).complex,
                      b = testing::run_medial_on_surface(s).complex;
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.face_vertices, b.face_vertices);
  EXPECT_EQ(a.generators, b.generators);
}

TEST(MedialProperties, ShuffledSamplesGiveTheIdenticalComplex) {
  const TriangleMesh s = ellipsoid_surface();
  std::vector<int> perm(static_cast<std::size_t>(s.vertices.rows()));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  TriangleMesh shuffled;
  shuffled.vertices.resize(s.vertices.rows(), 3);
  for (std::size_t i = 0; i < perm.size(); ++i)
    shuffled.vertices.row(perm[i]) = s.vertices.row(static_cast<Eigen::Index>(i));
  shuffled.triangles.resize(s.triangles.rows(), 3);
  for (Eigen::Index t = 0; t < s.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      shuffled.triangles(t, c) = perm[static_cast<std::size_t>(s.triangles(t, c))];
  // Triangles in another order too.
  std::vector<Eigen::Index> order(static_cast<std::size_t>(s.triangles.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(11));
  TriangleMesh reordered = shuffled;
  for (std::size_t t = 0; t < order.size(); ++t)
    reordered.triangles.row(static_cast<Eigen::Index>(t)) = shuffled.triangles.row(order[t]);

  const auto a = canonical(testing::run_medial_on_surface(s).complex);
  const auto b = canonical(testing::run_medial_on_surface(reordered).complex);
  EXPECT_EQ(a.first.size(), b.first.size());
  EXPECT_TRUE(a.first == b.first) << "polygons differ";
  EXPECT_TRUE(a.second == b.second) << "radii differ";
}

TEST(MedialProperties, EveryChosenFacetSurvivesAndTopologyIsKept) {
  const testing::MedialRun r = testing::run_medial_on_surface(ellipsoid_surface());
  const MedialStats& st = r.complex.stats;
  EXPECT_EQ(r.complex.face_count(), st.chosen_angle + st.chosen_ratio + st.kept_for_topology);
  EXPECT_EQ(st.inner_facets, r.complex.face_count() + st.peeled);
  EXPECT_EQ(topology(r.complex).euler_characteristic, r.voronoi.stats.solid_euler_characteristic);
  // Every radius is the distance from the ball centre to its four samples.
  for (int i = 0; i < r.complex.vertex_count(); ++i)
    for (int s : r.complex.vertex_samples[static_cast<std::size_t>(i)])
      EXPECT_NEAR((r.complex.vertices.row(i) - r.surface.vertices.row(s)).norm(),
                  r.complex.radius[static_cast<std::size_t>(i)], 1e-6);
}

// Marching-cubes vertices of a solid voxelised on a grid symmetric about its centre, neither
// kept off grid points nor relaxed: massively cospherical. Merging coincident circumcentres must
// leave one component with the solid's Euler characteristic, and no spurious seam structure.
TEST(MedialProperties, CosphericalGridSamplesKeepTopology) {
  PhantomParams p;
  p.semi_axes = {15, 10, 6};
  p.spacing = {0.5, 0.5, 0.5};
  SurfaceParams sp;
  sp.relax_iterations = 0;
  sp.snap_gap = 0;
  sp.smoothing_sigma_mm = 0;
  const testing::MedialRun r = testing::run_medial(make_phantom(p), sp);
  const ComplexTopology t = topology(r.complex);
  EXPECT_GT(r.voronoi.stats.merged_cells, 100);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.components, 1);
  std::printf("grid samples: %d cells merged, %d faces, %d edges with 3+ faces of %d\n",
              r.voronoi.stats.merged_cells, t.faces,
              t.edges_by_face_count[2] + t.edges_by_face_count[3], t.edges);
}

}  // namespace
}  // namespace rvmedial
