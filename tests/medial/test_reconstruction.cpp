// The reconstruction error's searches (bounds from neighbouring samples' balls, exact
// searches by scan and by a kd-tree over balls, plane-bound pruning) against brute force over
// every ball and every triangle at each ball's samples.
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

// max over samples on no ball's sphere of |min over balls (|s - c| - r)|; `untouched`: their
// number.
double brute_surface_to_balls(const MedialComplex& c, const TriangleMesh& s, int& untouched) {
  std::vector<char> touched(static_cast<std::size_t>(s.vertices.rows()), 0);
  for (const auto& on : c.vertex_samples)
    for (int k : on) touched[static_cast<std::size_t>(k)] = 1;
  double worst = 0;
  untouched = 0;
  for (Eigen::Index i = 0; i < s.vertices.rows(); ++i) {
    if (touched[static_cast<std::size_t>(i)]) continue;
    ++untouched;
    double best = 1e300;
    for (int b = 0; b < c.vertex_count(); ++b)
      best = std::min(best, (s.vertices.row(i) - c.vertices.row(b)).norm() -
                                c.radius[static_cast<std::size_t>(b)]);
    worst = std::max(worst, std::abs(best));
  }
  return worst;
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

  int untouched = 0;
  const double surface_to_balls = brute_surface_to_balls(c, s, untouched);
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

// Balls of one half of the axis removed (as pruning removes branches): the samples they
// touched form a patch on no ball, whose bounds come in from the balls along its rim.
TEST(Reconstruction, HalfAnAxisAgreesWithBruteForce) {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {1, 1, 1};
  const testing::MedialRun r = testing::run_medial(make_phantom(p));
  const double middle = r.complex.vertices.col(0).mean();
  MedialComplex c;
  std::vector<int> kept;
  for (int b = 0; b < r.complex.vertex_count(); ++b)
    if (r.complex.vertices(b, 0) < middle) kept.push_back(b);
  c.vertices.resize(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    c.vertices.row(static_cast<Eigen::Index>(k)) = r.complex.vertices.row(kept[k]);
    c.radius.push_back(r.complex.radius[static_cast<std::size_t>(kept[k])]);
    c.vertex_samples.push_back(r.complex.vertex_samples[static_cast<std::size_t>(kept[k])]);
  }
  const ReconstructionError e = reconstruction_error(c, r.surface);
  int untouched = 0;
  const double want = brute_surface_to_balls(c, r.surface, untouched);
  EXPECT_GT(untouched, r.surface.vertices.rows() / 4);
  EXPECT_EQ(e.untouched_samples, untouched);
  EXPECT_GT(want, 5.0);  // the far tip is far from the kept half's balls
  EXPECT_NEAR(e.surface_to_balls_mm, want, 1e-12);
}

// Balls whose listed samples lie across the surface from them: every neighbour's ball is
// far, the bounds are loose and tens of samples need an exact search, past the scans into
// the kd-tree.
TEST(Reconstruction, LooseBoundsStillGiveTheExactMaximum) {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {1, 1, 1};
  const TriangleMesh s = testing::run_medial(make_phantom(p)).surface;
  const Eigen::Index n = s.vertices.rows();
  MedialComplex c;
  const int balls = 200;
  c.vertices.resize(balls, 3);
  const Eigen::RowVector3d centre = s.vertices.colwise().mean();
  for (int b = 0; b < balls; ++b) {
    const Eigen::Index at = (b * 7919) % n, across = (at + n / 2) % n;
    // 80 % of the way out from the centre: at least 1.6 mm inside, clear of every sample.
    c.vertices.row(b) = centre + 0.8 * (s.vertices.row(at) - centre);
    c.radius.push_back(0.5);
    c.vertex_samples.push_back({static_cast<int>(across), static_cast<int>((across + 1) % n),
                                static_cast<int>((across + 2) % n),
                                static_cast<int>((across + 3) % n)});
  }
  const ReconstructionError e = reconstruction_error(c, s);
  int untouched = 0;
  const double want = brute_surface_to_balls(c, s, untouched);
  EXPECT_EQ(e.untouched_samples, untouched);
  EXPECT_NEAR(e.surface_to_balls_mm, want, 1e-12);
}

}  // namespace
}  // namespace rvmedial
