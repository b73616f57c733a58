// The medial axis against shapes whose medial axis is known (DESIGN.md): an ellipsoid's
// planar sheet and a torus's core circle, from label volumes through the surface stage.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <vector>

#include "phantom/phantom.hpp"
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
  const ReconstructionError e = reconstruction_error(r.complex, r.surface, r.voronoi.inner_pole);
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
// (rho = 8) also keeps short fins in the equatorial plane on the outer side: there the
// chords pq between samples above and below the equator pass |pq| > rho rho_p from about
// 14 degrees up, and their bisector facet reaches about 1.4 mm outwards (1.25 % of the
// diagonal at 1 mm sampling; finer sampling makes the fins longer). The pruning of noise
// sheets (issue 4) removes them; until then the test holds 99.9 % of the vertices to 1 %.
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
  std::vector<double> d;
  for (Eigen::Index i = 0; i < r.complex.vertices.rows(); ++i)
    d.push_back(testing::distance_to_circle(r.complex.vertices.row(i).transpose(), p.centre, 30) /
                r.diagonal);
  std::sort(d.begin(), d.end());
  const double q999 = d[static_cast<std::size_t>(0.999 * static_cast<double>(d.size()))];
  EXPECT_LT(q999, 0.01);
  EXPECT_LT(d.back(), 0.015);
  std::printf(
      "torus: 99.9 %% of vertices within %.2f %%, worst %.2f %% of the diagonal; %d faces\n",
      100 * q999, 100 * d.back(), t.faces);
}

}  // namespace
}  // namespace rvmedial
