// The scaffold against shapes whose medial axis is known, from label volumes through every
// stage: an ellipsoid (one sheet, one rim loop), r-offsets of boxes (13 sheets, derived in
// support/analytic_medial.hpp) and of a triangular prism (9 sheets, three meeting along the
// incentre seam; derived there too). Counts must be exact; pruning must keep the topology and
// bring every medial-axis vertex within 1 % of the diagonal of the analytic axis while the
// analytic axis stays within 1.5 % of the medial axis.
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "phantom/phantom.hpp"
#include "scaffold/scaffold.hpp"
#include "support/analytic_medial.hpp"
#include "support/pipeline.hpp"
#include "support/scaffold_checks.hpp"

namespace rvmedial {
namespace {

using testing::MedialRun;

struct Expected {
  int sheets, rims, seams, a1a3, a14;
};

void expect_scaffold(const PhantomParams& p, double edge_mm, const Expected& want,
                     const std::function<double(const Eigen::Vector3d&)>& distance,
                     const std::vector<Eigen::Vector3d>& axis_points, const char* name) {
  SurfaceParams sp;
  sp.target_edge_mm = edge_mm;
  const MedialRun r = testing::run_medial(make_phantom(p), sp);
  const Scaffold s = scaffold(r.complex, r.surface);
  testing::expect_consistent(s);
  const ScaffoldCounts n = s.counts();
  EXPECT_EQ(n.sheets, want.sheets);
  EXPECT_EQ(n.rim_curves, want.rims);
  EXPECT_EQ(n.seam_curves, want.seams);
  EXPECT_EQ(n.a1a3_points, want.a1a3);
  EXPECT_EQ(n.a14_points, want.a14);
  if (want.seams == 0)  // then no edge may carry three faces or more
    for (int f : s.edge_faces) EXPECT_LT(f, 3);
  // Pruning keeps the topology.
  const ComplexTopology before = topology(r.complex), after = topology(s.complex);
  EXPECT_EQ(after.euler_characteristic, before.euler_characteristic);
  EXPECT_EQ(after.components, before.components);
  EXPECT_EQ(after.euler_characteristic, 1);
  EXPECT_EQ(after.components, 1);
  double worst = 0, coverage = 0;
  for (Eigen::Index i = 0; i < s.complex.vertices.rows(); ++i)
    worst = std::max(worst, distance(s.complex.vertices.row(i).transpose()));
  for (const Eigen::Vector3d& x : axis_points)
    coverage = std::max(
        coverage,
        std::sqrt(
            (s.complex.vertices.rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff()));
  EXPECT_LE(worst / r.diagonal, 0.01);
  EXPECT_LE(coverage / r.diagonal, 0.015);
  std::printf(
      "%s, edge %.1f mm: %d sheets, %d rims, %d seams, %d A1A3, %d A1^4; pruned %d faces (%.1f "
      "mm^2); worst vertex %.2f %%, coverage %.2f %% of the diagonal\n",
      name, edge_mm, n.sheets, n.rim_curves, n.seam_curves, n.a1a3_points, n.a14_points,
      s.stats.pruned_faces, s.stats.pruned_area_mm2, 100 * worst / r.diagonal,
      100 * coverage / r.diagonal);
}

void expect_ellipsoid(const Eigen::Vector3d& spacing, double edge_mm) {
  PhantomParams p;
  p.semi_axes = {40, 25, 15};
  p.spacing = spacing;
  p.centre = {7.5, -12.25, 30};
  const testing::EllipsoidSheet sheet(p.semi_axes, p.centre);
  expect_scaffold(
      p, edge_mm, {1, 1, 0, 0, 0}, [&](const Eigen::Vector3d& x) { return sheet.distance(x); },
      sheet.samples(20, 60), "ellipsoid");
}

// One sheet bounded by one rim loop, no seam, no junction; also no edge with three faces.
TEST(ScaffoldShapes, EllipsoidIsotropic) {
  expect_ellipsoid({0.5, 0.5, 0.5}, 1.0);
}
TEST(ScaffoldShapes, EllipsoidIsotropicDenser) {
  expect_ellipsoid({0.5, 0.5, 0.5}, 0.8);
}
TEST(ScaffoldShapes, EllipsoidIsotropicCoarser) {
  expect_ellipsoid({0.5, 0.5, 0.5}, 1.3);
}
TEST(ScaffoldShapes, EllipsoidMildlyAnisotropic) {
  expect_ellipsoid({1.0, 0.39, 0.39}, 1.0);
}
TEST(ScaffoldShapes, EllipsoidThickSlices) {
  expect_ellipsoid({0.39, 0.39, 2.5}, 1.0);
}

void expect_box(const Eigen::Vector3d& half, double radius, double edge_mm) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  p.box_half = half;
  p.box_radius = radius;
  const testing::PolygonalAxis axis = testing::box_axis(half, p.centre);
  expect_scaffold(
      p, edge_mm, {13, 12, 12, 8, 4}, [&](const Eigen::Vector3d& x) { return axis.distance(x); },
      axis.samples(15), "box");
}

// 13 sheets, 12 rims, 12 seams, 8 A1A3 and 4 A1^4 points (derivation in analytic_medial.hpp).
TEST(ScaffoldShapes, BoxSamplesAtOneMillimetre) {
  expect_box({30, 20, 12}, 5, 1.0);
}
TEST(ScaffoldShapes, BoxSamplesAtOnePointThreeMillimetres) {
  expect_box({30, 20, 12}, 5, 1.3);
}
TEST(ScaffoldShapes, BoxSamplesAtZeroPointEightMillimetres) {
  expect_box({30, 20, 12}, 5, 0.8);
}
TEST(ScaffoldShapes, FlatterBoxAtOneMillimetre) {
  expect_box({25, 18, 8}, 4, 1.0);
}
TEST(ScaffoldShapes, FlatterBoxAtOnePointThreeMillimetres) {
  expect_box({25, 18, 8}, 4, 1.3);
}

void expect_prism(double edge_mm) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedPrism;
  p.centre = {3, -2, 1};
  const testing::PolygonalAxis axis =
      testing::prism_axis(p.prism_triangle, p.prism_half_length, p.centre);
  expect_scaffold(
      p, edge_mm, {9, 9, 7, 6, 2}, [&](const Eigen::Vector3d& x) { return axis.distance(x); },
      axis.samples(15), "prism");
}

// Sheets meeting along a seam: the three long sheets of the rounded prism meet along the
// incentre line; 9 sheets, 9 rims, 7 seams, 6 A1A3, 2 A1^4 (derivation in
// analytic_medial.hpp).
TEST(ScaffoldShapes, PrismAtOneMillimetre) {
  expect_prism(1.0);
}
TEST(ScaffoldShapes, PrismAtZeroPointEightMillimetres) {
  expect_prism(0.8);
}

}  // namespace
}  // namespace rvmedial
