// The inner Voronoi diagram: cell labels that triangulate exactly the solid, poles and
// umbrellas that agree with the surface, and degeneracies merged.
#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>

#include <Eigen/LU>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/spatial_order.hpp"
#include "phantom/phantom.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {
namespace {

Surface ellipsoid() {
  PhantomParams p;
  p.semi_axes = {20, 12.5, 7.5};
  p.spacing = {0.5, 0.5, 0.5};
  p.centre = {4, -3, 2};
  return surface(make_phantom(p));
}

TriangleMesh ellipsoid_surface() {
  return ellipsoid().mesh;
}

TEST(Voronoi, InsideCellsTriangulateTheSolid) {
  const TriangleMesh s = ellipsoid_surface();
  const InnerVoronoi v = voronoi(s);
  // Every surface triangle bounds the inside cells (after flips), so their volume is the
  // surface's to rounding, the solid is a ball and its boundary a sphere.
  EXPECT_EQ(v.stats.missing_surface_triangles, 0);
  EXPECT_NEAR(v.stats.inside_volume_mm3, measure_mesh(s).volume_mm3,
              1e-6 * measure_mesh(s).volume_mm3);
  EXPECT_EQ(v.stats.solid_euler_characteristic, 1);
  EXPECT_EQ(v.stats.boundary_euler_characteristic, 2);
  EXPECT_TRUE(v.stats.boundary_manifold);
  EXPECT_GT(v.facet_count(), 0);
  // Facets are ordered by their generator points' spatial ranks (smaller rank first).
  std::vector<Vec3> points(static_cast<std::size_t>(s.vertices.rows()));
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i)
    points[static_cast<std::size_t>(i)] = {s.vertices(i, 0), s.vertices(i, 1), s.vertices(i, 2)};
  const std::vector<int> rank = spatial_ranks(points);
  auto key = [&](std::size_t f) {
    const int a = rank[static_cast<std::size_t>(v.generators[f][0])],
              b = rank[static_cast<std::size_t>(v.generators[f][1])];
    return std::pair(std::min(a, b), std::max(a, b));
  };
  for (std::size_t f = 0; f + 1 < v.generators.size(); ++f) {
    EXPECT_LT(v.generators[f][0], v.generators[f][1]);
    EXPECT_LT(key(f), key(f + 1));
  }
}

// Two overlapping closed surfaces given as one make walls that contradict each other (the
// part of one solid inside the other is bounded by an inside-facing and an outside-facing
// wall): the fill meets both labels and then runs in a fixed order, so the labels stay the
// same whatever the thread count.
TEST(Voronoi, ContradictoryWallsGiveTheSameLabelsOnAnyThreadCount) {
  const TriangleMesh one = ellipsoid_surface();
  TriangleMesh s;
  s.vertices.resize(2 * one.vertices.rows(), 3);
  s.triangles.resize(2 * one.triangles.rows(), 3);
  s.vertices << one.vertices, one.vertices.rowwise() + Eigen::RowVector3d(7.3, 2.1, 1.7);
  s.triangles << one.triangles, one.triangles.array() + static_cast<int>(one.vertices.rows());
  const InnerVoronoi a = voronoi(s);
  InnerVoronoi b;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    b = voronoi(s);
  }
  EXPECT_TRUE(a.stats.labels_met);
  EXPECT_EQ(a.stats.inside_cells, b.stats.inside_cells);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.generators, b.generators);
  EXPECT_FALSE(voronoi(one).stats.labels_met);
}

TEST(Voronoi, PolesPointInwardAndUmbrellasAreSurfaceLike) {
  const Surface reference = ellipsoid();
  const TriangleMesh& s = reference.mesh;
  const InnerVoronoi v = voronoi(s);
  int aligned = 0, with_umbrella = 0;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) {
    const Eigen::Vector3d axis = (v.inner_pole.row(i) - s.vertices.row(i)).normalized().transpose();
    aligned += axis.dot(-reference.normals.row(i).transpose()) > 0.9;
    const int n = v.umbrella_offsets[static_cast<std::size_t>(i) + 1] -
                  v.umbrella_offsets[static_cast<std::size_t>(i)];
    with_umbrella += n >= 3;
    // rho_p: umbrella triangles are about the sampling size (1 mm edges).
    EXPECT_LT(v.umbrella_radius[static_cast<std::size_t>(i)], 3.0);
  }
  EXPECT_GT(aligned, 0.99 * s.vertices.rows());
  EXPECT_EQ(with_umbrella, s.vertices.rows());
}

TEST(Voronoi, TorusSolidHasItsTopology) {
  PhantomParams p;
  p.shape = PhantomShape::Torus;
  p.torus_major = 20;
  p.torus_minor = 7;
  p.spacing = {0.5, 0.5, 0.5};
  const InnerVoronoi v = voronoi(surface(make_phantom(p)).mesh);
  EXPECT_EQ(v.stats.solid_euler_characteristic, 0);
  EXPECT_EQ(v.stats.boundary_euler_characteristic, 0);
  EXPECT_TRUE(v.stats.boundary_manifold);
}

// Samples exactly on one sphere (integer points with x^2 + y^2 + z^2 = 15^2, closed by
// their convex hull): every tetrahedron has the same circumsphere, so the exact
// cosphericity test must merge all inside cells into one Voronoi vertex at the centre, and
// every facet collapses. Floating-point points on a sphere would not be cospherical.
TEST(Voronoi, CosphericalSamplesMergeIntoOneVertex) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> pts;
  const int R = 15;
  for (int x = -R; x <= R; ++x)
    for (int y = -R; y <= R; ++y)
      for (int z = -R; z <= R; ++z)
        if (x * x + y * y + z * z == R * R) pts.emplace_back(x + 100, y - 50, z + 7);
  ASSERT_GT(pts.size(), 100u);
  detail::SurfaceMesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  const TriangleMesh s = detail::from_surface_mesh(hull);
  ASSERT_GT(measure_mesh(s).volume_mm3, 0);
  ASSERT_EQ(s.vertices.rows(), static_cast<Eigen::Index>(pts.size()));

  const InnerVoronoi v = voronoi(s);
  EXPECT_EQ(v.vertices.rows(), 1);
  EXPECT_NEAR((v.vertices.row(0).transpose() - Eigen::Vector3d(100, -50, 7)).norm(), 0, 1e-9);
  EXPECT_NEAR(v.radius[0], R, 1e-9);
  EXPECT_EQ(v.facet_count(), 0);
  EXPECT_EQ(v.stats.merged_cells + 1, v.stats.inside_cells);
  EXPECT_GT(v.stats.degenerate_facets, 0);
}

// The Delaunay graph against brute force: pq is an edge when it is an edge of a tetrahedron
// whose circumsphere holds no other point (random points: in general position, so the
// triangulation is unique). Every list ascending, every edge in both lists.
TEST(Voronoi, DelaunayGraphIsTheEmptySphereGraph) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-5, 5);
  const int n = 40;
  RowMatrix3d p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) << u(rng), u(rng), u(rng);
  std::set<std::pair<int, int>> truth;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c)
        for (int d = c + 1; d < n; ++d) {
          // The circumcentre x solves 2 (q - p_a) . x = |q|^2 - |p_a|^2 for q = p_b, p_c, p_d.
          Eigen::Matrix3d m;
          Eigen::Vector3d rhs;
          const int others[3] = {b, c, d};
          for (int r = 0; r < 3; ++r) {
            m.row(r) = 2 * (p.row(others[r]) - p.row(a));
            rhs(r) = p.row(others[r]).squaredNorm() - p.row(a).squaredNorm();
          }
          if (std::abs(m.determinant()) < 1e-9) continue;
          const Eigen::Vector3d x = m.fullPivLu().solve(rhs);
          const double r2 = (p.row(a).transpose() - x).squaredNorm();
          bool empty = true;
          for (int e = 0; e < n && empty; ++e)
            if (e != a && e != b && e != c && e != d)
              empty = (p.row(e).transpose() - x).squaredNorm() > r2;
          if (!empty) continue;
          const int v[4] = {a, b, c, d};
          for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) truth.insert({v[i], v[j]});
        }
  const DelaunayGraph g = delaunay_graph(p);
  ASSERT_EQ(g.point_count(), n);
  std::set<std::pair<int, int>> got;
  for (int a = 0; a < n; ++a) {
    const auto first = g.neighbours.begin() + g.offsets[static_cast<std::size_t>(a)],
               last = g.neighbours.begin() + g.offsets[static_cast<std::size_t>(a) + 1];
    EXPECT_TRUE(std::is_sorted(first, last));
    for (auto q = first; q != last; ++q) {
      EXPECT_NE(*q, a);
      if (a < *q) got.insert({a, *q});
      const auto back = g.neighbours.begin() + g.offsets[static_cast<std::size_t>(*q)];
      EXPECT_TRUE(std::binary_search(
          back, g.neighbours.begin() + g.offsets[static_cast<std::size_t>(*q) + 1], a));
    }
  }
  EXPECT_GT(truth.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(got, truth);
  // The pipeline's graph is the same one.
  const TriangleMesh s = ellipsoid_surface();
  const InnerVoronoi v = voronoi(s);
  const DelaunayGraph direct = delaunay_graph(s.vertices);
  EXPECT_EQ(v.graph.offsets, direct.offsets);
  EXPECT_EQ(v.graph.neighbours, direct.neighbours);
  EXPECT_THROW(delaunay_graph(p.topRows(3)), InputError);
}

TEST(Voronoi, RejectsTooFewOrFlatSamples) {
  TriangleMesh flat;
  flat.vertices.resize(4, 3);
  flat.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
  flat.triangles.resize(2, 3);
  flat.triangles << 0, 1, 2, 1, 3, 2;
  EXPECT_THROW(voronoi(flat), InputError);
}

}  // namespace
}  // namespace rvmedial
