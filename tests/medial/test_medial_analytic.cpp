// The medial axis against shapes whose medial axis is known (DESIGN.md): an ellipsoid's
// planar sheet and a torus's core circle, from label volumes through the surface stage.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "phantom/phantom.hpp"
#include "scaffold/scaffold.hpp"
#include "support/analytic_medial.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

using testing::EllipsoidSheet;
using testing::MedialRun;

struct SheetFigures {
  double far_area_fraction = 0;  // MA area farther than 1 % of the diagonal from the sheet
  double worst_vertex = 0;       // largest vertex distance to the sheet / diagonal
  double worst_coverage = 0;     // largest distance of a sheet point to the MA / diagonal
  double mean_radius_error = 0;  // over vertices within 1 % of the sheet, / diagonal
};

SheetFigures compare(const MedialRun& r, const EllipsoidSheet& sheet) {
  SheetFigures f;
  const auto& V = r.triangles.vertices;
  double area = 0, far = 0;
  for (Eigen::Index t = 0; t < r.triangles.triangles.rows(); ++t) {
    const Eigen::Vector3d a = V.row(r.triangles.triangles(t, 0)),
                          b = V.row(r.triangles.triangles(t, 1)),
                          c = V.row(r.triangles.triangles(t, 2));
    const double ar = 0.5 * (b - a).cross(c - a).norm();
    area += ar;
    if (sheet.distance((a + b + c) / 3) > 0.01 * r.diagonal) far += ar;
  }
  f.far_area_fraction = far / area;
  double radius_error = 0;
  int near = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double d = sheet.distance(V.row(i).transpose());
    f.worst_vertex = std::max(f.worst_vertex, d / r.diagonal);
    if (d < 0.01 * r.diagonal) {
      radius_error += std::abs(r.complex.radius[static_cast<std::size_t>(i)] -
                               sheet.radius_at(V.row(i).transpose()));
      ++near;
    }
  }
  f.mean_radius_error = radius_error / std::max(1, near) / r.diagonal;
  // Coverage: distance from sheet points to the nearest MA vertex (an upper bound of the
  // distance to the MA itself).
  for (const Eigen::Vector3d& x : sheet.samples(20, 60)) {
    const double d = std::sqrt((V.rowwise() - x.transpose()).rowwise().squaredNorm().minCoeff());
    f.worst_coverage = std::max(f.worst_coverage, d / r.diagonal);
  }
  return f;
}

void expect_ellipsoid_medial_axis(const Eigen::Vector3d& spacing) {
  PhantomParams p;
  p.semi_axes = {40, 25, 15};
  p.spacing = spacing;
  p.centre = {7.5, -12.25, 30};
  const MedialRun r = testing::run_medial(make_phantom(p));
  const SheetFigures f = compare(r, EllipsoidSheet(p.semi_axes, p.centre));
  EXPECT_LE(f.far_area_fraction, 0.01);
  EXPECT_LE(f.worst_vertex, 0.03);
  EXPECT_LE(f.worst_coverage, 0.015);
  EXPECT_LT(f.mean_radius_error, 0.005);
  const ComplexTopology t = topology(r.complex);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.components, 1);
  const ReconstructionError e = reconstruction_error(r.complex, r.surface);
  EXPECT_LT(e.relative, 0.01);
  std::printf(
      "ellipsoid %.2fx%.2fx%.2f: far area %.4f %%, worst vertex %.2f %%, coverage %.2f %%, radius "
      "error %.3f %%, "
      "reconstruction %.3f %% of the diagonal; %d faces, %d edges with 3+ faces\n",
      spacing[0], spacing[1], spacing[2], 100 * f.far_area_fraction, 100 * f.worst_vertex,
      100 * f.worst_coverage, 100 * f.mean_radius_error, 100 * e.relative, t.faces,
      t.edges_by_face_count[2] + t.edges_by_face_count[3]);
}

TEST(MedialAnalytic, EllipsoidIsotropicVoxels) {
  expect_ellipsoid_medial_axis({0.5, 0.5, 0.5});
}

// Mild anisotropy, coarse along the long semi-axis (1 mm against 0.39 mm): 3D distances.
TEST(MedialAnalytic, EllipsoidMildlyAnisotropicVoxels) {
  expect_ellipsoid_medial_axis({1.0, 0.39, 0.39});
}

// The paper's in-plane spacing with 2.5 mm slices across the thin axis: slice-by-slice
// (shape-based) interpolation. With 3D distances this case had a third of the medial-axis
// area off the sheet (flat caps and terraces between slices).
TEST(MedialAnalytic, EllipsoidThickSlices) {
  expect_ellipsoid_medial_axis({0.39, 0.39, 2.5});
}

// The core circle is 1D, so the Voronoi axis is a thin band around it. The ratio condition
// (rho = 8) also keeps short fins in the equatorial plane on the outer side: chords pq
// between samples above and below the equator pass |pq| > rho rho_p from about 14 degrees
// up, and their bisector facets reach about 1.4 mm outwards (1.25 % of the diagonal at 1 mm
// sampling). Their spokes are 24-39 degrees apart, so the scaffold stage's pruning (45
// degrees) removes them: the pruned axis holds every vertex within 1 % of the diagonal.
TEST(MedialAnalytic, TorusCoreCircle) {
  PhantomParams p;
  p.shape = PhantomShape::Torus;
  p.torus_major = 30;
  p.torus_minor = 10;
  p.spacing = {0.5, 0.5, 0.5};
  p.centre = {-4, 6, 2};
  const MedialRun r = testing::run_medial(make_phantom(p));
  const ComplexTopology t = topology(r.complex);
  EXPECT_EQ(t.euler_characteristic, 0);
  EXPECT_EQ(t.components, 1);
  auto worst = [&](const MedialComplex& c) {
    double d = 0;
    for (Eigen::Index i = 0; i < c.vertices.rows(); ++i)
      d = std::max(d, testing::distance_to_circle(c.vertices.row(i).transpose(), p.centre, 30));
    return d / r.diagonal;
  };
  const MedialComplex pruned = prune(r.complex, r.surface, ScaffoldParams{});
  const ComplexTopology tp = topology(pruned);
  EXPECT_EQ(tp.euler_characteristic, 0);
  EXPECT_EQ(tp.components, 1);
  EXPECT_LT(worst(pruned), 0.01);
  EXPECT_LT(worst(r.complex), 0.015);  // before pruning: the fins
  std::printf("torus: worst vertex %.2f %% of the diagonal (%.2f %% before pruning); %d faces\n",
              100 * worst(pruned), 100 * worst(r.complex), tp.faces);
}

}  // namespace
}  // namespace rvmedial
