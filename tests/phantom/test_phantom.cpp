// The analytic generators: voxel volumes converge to the exact volumes.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "phantom/phantom.hpp"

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

}  // namespace
}  // namespace rvmedial
