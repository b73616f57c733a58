// The analytic generators: voxel volumes converge to the exact volumes.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "phantom/phantom.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace rvmedial {
namespace {

double voxel_volume(const LabelImage& img) {
  std::size_t n = 0;
  for (auto v : img.voxels) n += v != 0;
  return n * img.voxel_volume_mm3();
}

TEST(Phantom, VoxelVolumesMatchExactVolumes) {
  for (PhantomShape shape :
       {PhantomShape::Ellipsoid, PhantomShape::RoundedBox, PhantomShape::Torus}) {
    PhantomParams p;
    p.shape = shape;
    p.spacing = {0.5, 0.5, 0.5};
    const double exact = phantom_volume_mm3(p);
    EXPECT_NEAR(voxel_volume(make_phantom(p)) / exact, 1.0, 0.005) << static_cast<int>(shape);
  }
}

TEST(Phantom, SteinerVolumeOfRoundedBox) {
  PhantomParams p;
  p.shape = PhantomShape::RoundedBox;
  p.box_half = {1, 1, 1};
  p.box_radius = 0;
  EXPECT_DOUBLE_EQ(phantom_volume_mm3(p), 8.0);
  p.box_half = {1e-9, 1e-9, 1e-9};
  p.box_radius = 2;
  EXPECT_NEAR(phantom_volume_mm3(p), 4.0 / 3.0 * M_PI * 8, 1e-6);  // a ball
}

TEST(Phantom, GeometryIsPhysical) {
  PhantomParams p;
  p.centre = {10, 20, 30};
  p.spacing = {0.4, 0.5, 2.0};
  const LabelImage img = make_phantom(p);
  EXPECT_EQ(img.spacing[2], 2.0);
  // The voxel nearest the centre is inside; one beyond the x semi-axis is not.
  EXPECT_TRUE(phantom_contains(p, p.centre));
  EXPECT_FALSE(phantom_contains(p, p.centre + Eigen::Vector3d(40.5, 0, 0)));
  EXPECT_TRUE(phantom_contains(p, p.centre + Eigen::Vector3d(39.5, 0, 0)));
}

TEST(Phantom, ParsesShapesAndRejectsUnknown) {
  EXPECT_EQ(parse_phantom_shape("torus"), PhantomShape::Torus);
  EXPECT_EQ(parse_phantom_shape("rounded-box"), PhantomShape::RoundedBox);
  EXPECT_THROW(parse_phantom_shape("cube"), ParameterError);
  PhantomParams p;
  p.shape = PhantomShape::Torus;
  p.torus_major = 5;
  p.torus_minor = 10;
  EXPECT_THROW(make_phantom(p), ParameterError);
}

// The twisted slab's distance: a point at height t along the patch's unit normal is at
// distance t (inside the domain, away from its border); its curvature is the closed form's.
TEST(Phantom, TwistedSlabDistanceAndCurvature) {
  const TwistedSlab t;
  for (double u : {-20.0, -3.0, 0.0, 2.0, 15.0})
    for (double v : {-9.0, -6.0, 7.0, 10.0}) {
      const double e = 1e-5;
      const Eigen::Vector3d su = (t.point(u + e, v) - t.point(u - e, v)) / (2 * e),
                            sv = (t.point(u, v + e) - t.point(u, v - e)) / (2 * e);
      const Eigen::Vector3d n = su.cross(sv).normalized();
      for (double h : {-2.5, 1.0, 2.0})
        EXPECT_NEAR(t.distance(t.point(u, v) + h * n), std::abs(h), 1e-4);
      // K = (L N - M^2) / (E G - F^2) from finite differences of the parametrisation.
      const double d = 1e-3;
      const Eigen::Vector3d suu = (t.point(u + d, v) - 2 * t.point(u, v) + t.point(u - d, v)) /
                                  (d * d),
                            svv = (t.point(u, v + d) - 2 * t.point(u, v) + t.point(u, v - d)) /
                                  (d * d),
                            suv = (t.point(u + d, v + d) - t.point(u + d, v - d) -
                                   t.point(u - d, v + d) + t.point(u - d, v - d)) /
                                  (4 * d * d);
      const double K = (suu.dot(n) * svv.dot(n) - std::pow(suv.dot(n), 2)) /
                       (su.squaredNorm() * sv.squaredNorm() - std::pow(su.dot(sv), 2));
      EXPECT_NEAR(t.gaussian_curvature(u, v), K, 1e-6) << u << ", " << v;
    }
  EXPECT_NEAR(t.distance({0, 0, 0}), t.hole, 1e-6);  // the hole: nearest is its rim
  PhantomParams p;
  p.shape = PhantomShape::TwistedSlab;
  EXPECT_THROW(phantom_volume_mm3(p), ParameterError);
  EXPECT_TRUE(phantom_contains(p, p.centre + t.point(10, 5)));
  EXPECT_FALSE(phantom_contains(p, p.centre + Eigen::Vector3d(0, 0, 0)));
}

}  // namespace
}  // namespace rvmedial
