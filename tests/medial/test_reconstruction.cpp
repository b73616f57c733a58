// The reconstruction error's searches (a kd-tree over balls, plane-bound pruning) against
// brute force over every ball and every triangle at each ball's samples.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <vector>

#include "phantom/phantom.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

TEST(Reconstruction, SearchesAgreeWithBruteForce) {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {1, 1, 1};
  const testing::MedialRun r = testing::run_medial(make_phantom(p));
  const MedialComplex& c = r.complex;
  const TriangleMesh& s = r.surface;
  ASSERT_GT(c.vertex_count(), 1000);
  const ReconstructionError e = reconstruction_error(c, s);

  std::vector<char> touched(static_cast<std::size_t>(s.vertices.rows()), 0);
  for (const auto& on : c.vertex_samples)
    for (int k : on) touched[static_cast<std::size_t>(k)] = 1;
  double surface_to_balls = 0;
  int untouched = 0;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) {
    if (touched[static_cast<std::size_t>(i)]) continue;
    ++untouched;
    double best = 1e300;
    for (int b = 0; b < c.vertex_count(); ++b)
      best = std::min(best, (s.vertices.row(i) - c.vertices.row(b)).norm() -
                                c.radius[static_cast<std::size_t>(b)]);
    surface_to_balls = std::max(surface_to_balls, std::abs(best));
  }
  EXPECT_EQ(e.untouched_samples, untouched);
  ASSERT_GT(untouched, 0);  // else the search is not exercised
  EXPECT_NEAR(e.surface_to_balls_mm, surface_to_balls, 1e-12);

  std::vector<std::vector<int>> at(static_cast<std::size_t>(s.vertices.rows()));
  for (Eigen::Index t = 0; t < s.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      at[static_cast<std::size_t>(s.triangles(t, k))].push_back(static_cast<int>(t));
  double balls_to_surface = 0;
  for (int b = 0; b < c.vertex_count(); ++b) {
    const Eigen::Vector3d x = c.vertices.row(b).transpose();
    double d = 1e300;
    for (int v : c.vertex_samples[static_cast<std::size_t>(b)])
      for (int t : at[static_cast<std::size_t>(v)]) {
        const auto corner = [&](int k) {
          return Eigen::Vector3d(s.vertices.row(s.triangles(t, k)).transpose());
        };
        d = std::min(d, (x - closest_on_triangle(x, corner(0), corner(1), corner(2))).norm());
      }
    balls_to_surface =
        std::max(balls_to_surface, std::abs(d - c.radius[static_cast<std::size_t>(b)]));
  }
  EXPECT_GT(balls_to_surface, 0);
  EXPECT_NEAR(e.balls_to_surface_mm, balls_to_surface, 1e-9);
  EXPECT_DOUBLE_EQ(e.hausdorff_mm, std::max(surface_to_balls, balls_to_surface));
}

}  // namespace
}  // namespace rvmedial
