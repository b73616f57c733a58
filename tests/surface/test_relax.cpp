// The relaxation path of the surface stage on a sphere's distance field: flying-edges vertices
// kept off grid points, made locally Delaunay, slid along the level set.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "surface/contour.hpp"
#include "surface/relax.hpp"

namespace rvmedial {
namespace {

constexpr double kRadius = 10;
const Eigen::Vector3d kCentre(0.3, -0.2, 0.1);  // off the grid's symmetry

ScalarGrid sphere_field() {
  ScalarGrid g;
  g.size = {27, 27, 27};
  g.spacing = {1, 1, 1};
  g.origin = {-13, -13, -13};
  g.values.resize(g.voxel_count());
  for (int k = 0; k < 27; ++k)
    for (int j = 0; j < 27; ++j)
      for (int i = 0; i < 27; ++i) {
        const Vec3 p = g.point(i, j, k);
        g.values[g.index(i, j, k)] = static_cast<float>((to_eigen(p) - kCentre).norm() - kRadius);
      }
  return g;
}

TriangleMesh flying_edges(const ScalarGrid& phi, double gap) {
  TriangleMesh m = largest_component(contour(keep_off_level(phi, 0, gap), 0));
  if (mesh_volume_mm3(m) < 0) m.triangles.col(1).swap(m.triangles.col(2));
  return m;
}

double worst_off_sphere(const TriangleMesh& m) {
  double worst = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    worst = std::max(worst, std::abs((m.vertices.row(v).transpose() - kCentre).norm() - kRadius));
  return worst;
}

double min_edge(const TriangleMesh& m) {
  double e = 1e9;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      e = std::min(
          e,
          (m.vertices.row(m.triangles(t, k)) - m.vertices.row(m.triangles(t, (k + 1) % 3))).norm());
  return e;
}

// Per edge, the sum of the two angles opposite it, radians.
std::vector<double> opposite_angle_sums(const TriangleMesh& m) {
  std::map<std::pair<int, int>, double> sum;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = m.triangles(t, k), b = m.triangles(t, (k + 1) % 3),
                c = m.triangles(t, (k + 2) % 3);
      const Eigen::Vector3d u = m.vertices.row(a) - m.vertices.row(c),
                            w = m.vertices.row(b) - m.vertices.row(c);
      sum[{std::min(a, b), std::max(a, b)}] += std::atan2(u.cross(w).norm(), u.dot(w));
    }
  std::vector<double> out;
  for (const auto& [e, s] : sum) out.push_back(s);
  return out;
}

TEST(Relax, KeepOffLevelMovesOnlyValuesNearTheLevel) {
  ScalarGrid g;
  g.size = {5, 1, 1};
  g.values = {-0.5f, -0.05f, 0.0f, 0.02f, 0.3f};
  const ScalarGrid out = keep_off_level(g, 0.0, 0.1);
  EXPECT_EQ(out.values, (std::vector<float>{-0.5f, -0.1f, 0.1f, 0.1f, 0.3f}));
}

TEST(Relax, LargestComponentKeepsTheBiggestAndRenumbers) {
  TriangleMesh m;
  m.vertices.resize(10, 3);
  for (int v = 0; v < 10; ++v) m.vertices.row(v) << v, v * v, 1;
  // A tetrahedron on 0-3 (4 triangles) and an octahedron's 8 triangles on 4-9.
  m.triangles.resize(12, 3);
  m.triangles << 0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0, 4, 5, 6, 4, 6, 7, 4, 7, 8, 4, 8, 5, 9, 6, 5, 9,
      7, 6, 9, 8, 7, 9, 5, 8;
  const TriangleMesh big = largest_component(m);
  ASSERT_EQ(big.triangles.rows(), 8);
  ASSERT_EQ(big.vertices.rows(), 6);
  EXPECT_EQ(big.vertices.row(0), m.vertices.row(4));
  EXPECT_EQ(big.triangles.row(0), (Eigen::RowVector3i(0, 1, 2)));
}

TEST(Relax, SphereSamplesStayOnItAndEvenOut) {
  const ScalarGrid phi = sphere_field();
  const TriangleMesh raw = flying_edges(phi, 0);
  const TriangleMesh kept = flying_edges(phi, 0.1);
  // Kept off the grid points, no edge is shorter than about sqrt(2) times the gap.
  EXPECT_GT(min_edge(kept), 0.1);
  const TriangleMesh flipped = delaunay_flips(kept);
  const TriangleMesh relaxed = delaunay_flips(relax_on_level(flipped, phi, 0));
  const MeshMeasures before = measure_mesh(raw), after = measure_mesh(relaxed);
  EXPECT_TRUE(after.closed() && after.manifold());
  EXPECT_EQ(after.components, 1);
  EXPECT_EQ(after.euler_characteristic, 2);
  EXPECT_EQ(relaxed.vertices.rows(), kept.vertices.rows());
  EXPECT_NEAR(after.volume_mm3, 4.0 / 3.0 * M_PI * std::pow(kRadius, 3), 0.01 * after.volume_mm3);
  EXPECT_LT(worst_off_sphere(relaxed), 0.05);  // trilinear interpolation of |x| - R
  EXPECT_LT(after.edge_length_cv, 0.7 * before.edge_length_cv);
  EXPECT_GT(min_edge(relaxed), 2 * min_edge(kept));
  for (double s : opposite_angle_sums(relaxed)) ASSERT_LE(s, M_PI + 1e-6);
  std::printf(
      "sphere r 10 on a 1 mm grid: edge CV %.3f -> %.3f, shortest edge %.3f -> %.3f mm, "
      "farthest vertex %.4f mm off the sphere\n",
      before.edge_length_cv, after.edge_length_cv, min_edge(raw), min_edge(relaxed),
      worst_off_sphere(relaxed));
}

TEST(Relax, SameVerticesOnAnyThreadCount) {
  const ScalarGrid phi = sphere_field();
  const TriangleMesh m = delaunay_flips(flying_edges(phi, 0.1));
  TriangleMesh one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = relax_on_level(m, phi, 0);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = relax_on_level(m, phi, 0);
  }
  EXPECT_EQ(one.vertices, two.vertices);
  EXPECT_EQ(one.triangles, m.triangles);
}

TEST(Relax, RejectsBadParameters) {
  const ScalarGrid phi = sphere_field();
  const TriangleMesh m = flying_edges(phi, 0.1);
  EXPECT_THROW(relax_on_level(m, phi, 0, {-1}), ParameterError);
  EXPECT_THROW(relax_on_level(m, phi, 0, {5, 2, 0.0}), ParameterError);
}

}  // namespace
}  // namespace rvmedial
