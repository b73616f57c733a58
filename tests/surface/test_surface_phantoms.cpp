// The surface stage on analytic solids voxelised as label volumes: volume, position,
// topology and sampling quality against the exact shapes.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "phantom/phantom.hpp"
#include "surface/surface.hpp"

#include <Eigen/Geometry>

namespace rvmedial {
namespace {

// The ellipsoid of the issue: semi-axes 40 x 25 x 15 mm (analytic volume 62.83 ml), on the
// paper's in-plane spacing with 2.5 mm slices, centred away from the origin.
PhantomParams issue_ellipsoid() {
  PhantomParams p;
  p.shape = PhantomShape::Ellipsoid;
  p.semi_axes = {40, 25, 15};
  p.spacing = {0.39, 0.39, 2.5};
  p.centre = {12.3, -45.6, 78.9};
  return p;
}

// Distance-like residual of the ellipsoid equation: (|x/a| - 1) * c, about the distance in mm
// near the surface (an upper bound scale along the shortest axis).
double ellipsoid_residual_mm(const PhantomParams& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = (x - p.centre).cwiseQuotient(p.semi_axes);
  return (d.norm() - 1.0) * p.semi_axes.minCoeff();
}

TEST(SurfacePhantoms, EllipsoidAnisotropicVoxelsMatchesAnalyticShape) {
  const PhantomParams p = issue_ellipsoid();
  const Surface s = surface(make_phantom(p));
  const MeshMeasures m = measure_mesh(s.mesh);
  const double exact = phantom_volume_mm3(p);
  EXPECT_NEAR(exact / 1000.0, 62.83, 0.01);
  EXPECT_LT(std::abs(m.volume_mm3 - exact) / exact, 0.015) << "volume " << m.volume_ml() << " ml";
  EXPECT_LT((m.centroid - p.centre).norm(), 0.5) << "centroid " << m.centroid.transpose();
  EXPECT_TRUE(m.closed());
  EXPECT_TRUE(m.manifold());
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.euler_characteristic, 2);
  EXPECT_LT(m.edge_length_cv, 0.35);
  EXPECT_NEAR(m.edge_length_mean_mm, SurfaceParams{}.target_edge_mm, 0.25);
  // Every sample lies close to the true surface, and normals point outward.
  double worst = 0;
  int inward = 0;
  for (Eigen::Index i = 0; i < s.mesh.vertices.rows(); ++i) {
    const Eigen::Vector3d x = s.mesh.vertices.row(i).transpose();
    worst = std::max(worst, std::abs(ellipsoid_residual_mm(p, x)));
    const Eigen::Vector3d grad =
        (x - p.centre).cwiseQuotient(p.semi_axes.cwiseProduct(p.semi_axes));
    if (s.normals.row(i).dot(grad.normalized().transpose()) < 0.8) ++inward;
    EXPECT_NEAR(s.normals.row(i).norm(), 1.0, 1e-6);
  }
  EXPECT_LT(worst, 1.0) << "worst sample off the analytic surface (mm)";
  EXPECT_LT(inward, s.mesh.vertices.rows() / 200) << "normals far from the analytic normal";
}

TEST(SurfacePhantoms, ObliqueGridKeepsPhysicalSpace) {
  PhantomParams p = issue_ellipsoid();
  p.spacing = {0.7, 0.7, 1.5};
  p.direction = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Surface s = surface(make_phantom(p));
  const MeshMeasures m = measure_mesh(s.mesh);
  const double exact = phantom_volume_mm3(p);
  EXPECT_LT(std::abs(m.volume_mm3 - exact) / exact, 0.015);
  EXPECT_LT((m.centroid - p.centre).norm(), 0.5);
  // The solid is axis-aligned in physical space whatever the grid's orientation.
  const Eigen::Vector3d extent = m.bbox_max - m.bbox_min;
  EXPECT_NEAR(extent[0], 80, 1.5);
  EXPECT_NEAR(extent[1], 50, 1.5);
  EXPECT_NEAR(extent[2], 30, 1.5);
}

TEST(SurfacePhantoms, TorusHasGenusOne) {
  PhantomParams p;
  p.shape = PhantomShape::Torus;
  p.torus_major = 30;
  p.torus_minor = 10;
  p.spacing = {0.6, 0.6, 1.2};
  p.centre = {-3, 4, 5};
  const Surface s = surface(make_phantom(p));
  const MeshMeasures m = measure_mesh(s.mesh);
  EXPECT_EQ(m.euler_characteristic, 0);
  EXPECT_EQ(m.components, 1);
  EXPECT_TRUE(m.closed() && m.manifold());
  const double exact = phantom_volume_mm3(p);
  EXPECT_LT(std::abs(m.volume_mm3 - exact) / exact, 0.015);
}

TEST(SurfacePhantoms, RoundedBoxVolumeBySteinerFormula) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  p.box_half = {25, 15, 8};
  p.box_radius = 6;
  p.spacing = {0.5, 0.5, 0.5};
  const Surface s = surface(make_phantom(p));
  const MeshMeasures m = measure_mesh(s.mesh);
  const double exact = phantom_volume_mm3(p);
  EXPECT_LT(std::abs(m.volume_mm3 - exact) / exact, 0.015);
  EXPECT_EQ(m.euler_characteristic, 2);
}

TEST(SurfacePhantoms, TargetEdgeLengthControlsSampling) {
  PhantomParams p = issue_ellipsoid();
  p.spacing = {0.8, 0.8, 0.8};
  SurfaceParams fine, coarse;
  fine.target_edge_mm = 1.0;
  coarse.target_edge_mm = 2.0;
  const MeshMeasures mf = measure_mesh(surface(make_phantom(p), fine).mesh);
  const MeshMeasures mc = measure_mesh(surface(make_phantom(p), coarse).mesh);
  EXPECT_NEAR(mf.edge_length_mean_mm, 1.0, 0.25);
  EXPECT_NEAR(mc.edge_length_mean_mm, 2.0, 0.5);
  // Samples scale with area / edge^2.
  EXPECT_NEAR(static_cast<double>(mf.vertices) / mc.vertices, 4.0, 1.0);
}

// The slower path on request: CGAL isotropic remeshing instead of the relaxation, to the same
// volume and an even more even sampling.
TEST(SurfacePhantoms, CgalRemeshingOnRequest) {
  const PhantomParams p = issue_ellipsoid();
  SurfaceParams remeshed;
  remeshed.remesh_iterations = 3;
  const MeshMeasures r = measure_mesh(surface(make_phantom(p), remeshed).mesh);
  const MeshMeasures d = measure_mesh(surface(make_phantom(p)).mesh);
  EXPECT_TRUE(r.closed() && r.manifold());
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_NEAR(r.volume_mm3, d.volume_mm3, 0.002 * d.volume_mm3);
  EXPECT_LT(r.edge_length_cv, 0.2);
  EXPECT_LT(d.edge_length_cv, 0.25);
  std::printf("ellipsoid: edge CV %.3f relaxed, %.3f remeshed\n", d.edge_length_cv,
              r.edge_length_cv);
}

TEST(SurfacePhantoms, RejectsBadParameters) {
  const LabelImage img = make_phantom(issue_ellipsoid());
  SurfaceParams bad;
  bad.grid_spacing_mm = 0;
  EXPECT_THROW(surface(img, bad), ParameterError);
  bad = {};
  bad.target_edge_mm = -1;
  EXPECT_THROW(surface(img, bad), ParameterError);
  bad = {};
  bad.smoothing_sigma_mm = std::nan("");
  EXPECT_THROW(surface(img, bad), ParameterError);
  bad = {};
  bad.relax_iterations = -1;
  EXPECT_THROW(surface(img, bad), ParameterError);
  bad = {};
  bad.snap_gap = 0.5;
  EXPECT_THROW(surface(img, bad), ParameterError);
}

}  // namespace
}  // namespace rvmedial
