// The surface stage on every phase of the example heart, from label volumes (0.39 x 0.39 x
// 5 mm) and from the closed meshes, against the meshes' volumes listed in the example's
// README. Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include "support/heart.hpp"

#include <cstdio>

#include "core/mesh_measures.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"
#include "surface/surface.hpp"

namespace rvmedial {
namespace {

using testing::kMeshVolumesMl;
using testing::phase_file;

void expect_good_surface(const Surface& s, double reference_ml, double tolerance) {
  const MeshMeasures m = measure_mesh(s.mesh);
  EXPECT_TRUE(m.closed());
  EXPECT_TRUE(m.manifold());
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.euler_characteristic, 2);
  EXPECT_LT(m.edge_length_cv, 0.35);
  EXPECT_LT(std::abs(m.volume_ml() - reference_ml) / reference_ml, tolerance)
      << m.volume_ml() << " ml vs " << reference_ml << " ml";
}

class HeartPhase : public ::testing::TestWithParam<int> {};

TEST_P(HeartPhase, FromLabelsWithinThreePercent) {
  const int phase = GetParam();
  const LabelImage img =
      io::read_label_phases(phase_file("labels_0p39x0p39x5mm", phase, "nii.gz")).front();
  expect_good_surface(surface(img), kMeshVolumesMl[phase], 0.03);
}

TEST_P(HeartPhase, FromMeshesWithinTwoPercent) {
  const int phase = GetParam();
  const TriangleMesh mesh = io::read_mesh(phase_file("meshes_closed", phase, "vtk"));
  EXPECT_NEAR(measure_mesh(mesh).volume_ml(), kMeshVolumesMl[phase], 0.01);
  expect_good_surface(surface(mesh), kMeshVolumesMl[phase], 0.02);
}

INSTANTIATE_TEST_SUITE_P(AllPhases, HeartPhase, ::testing::Range(0, 25));

TEST(HeartOpenMesh, EndocardialSurfaceIsCapped) {
  const TriangleMesh open = io::read_mesh(phase_file("meshes_endocardial_open_obj", 0, "obj"));
  EXPECT_FALSE(measure_mesh(open).closed());
  const Surface s = surface(open);
  EXPECT_EQ(s.capped_holes, 2);  // tricuspid and pulmonary valve openings
  // Flat caps close a cavity that the reference closes with valve caps: within 3 %.
  expect_good_surface(s, kMeshVolumesMl[0], 0.03);
}

}  // namespace
}  // namespace rvmedial
