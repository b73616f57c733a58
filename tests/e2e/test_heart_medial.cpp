// The medial axis of every phase of the example heart, from labels and from meshes: the RV
// is a solid ball, so its medial axis must be one component with Euler characteristic 1,
// before and after the scaffold stage's pruning.
// Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include "support/heart.hpp"

#include <cstdio>

#include "io/image_io.hpp"
#include "io/mesh_io.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "support/pipeline.hpp"
#include "support/scaffold_checks.hpp"

namespace rvmedial {
namespace {

using testing::phase_file;

void expect_ball_topology(const testing::MedialRun& r, const char* what, int phase) {
  const ComplexTopology t = topology(r.complex);
  EXPECT_EQ(r.voronoi.stats.solid_euler_characteristic, 1);
  EXPECT_TRUE(r.voronoi.stats.boundary_manifold);
  EXPECT_FALSE(r.voronoi.stats.labels_met);  // the walls agree: the fill ran in parallel
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler_characteristic, 1);
  const ReconstructionError e = reconstruction_error(r.complex, r.surface);
  EXPECT_LT(e.relative, 0.01);
  // The scaffold: pruning keeps the topology; every edge one class, every face one sheet.
  const Scaffold s = scaffold(r.complex, r.surface);
  testing::expect_consistent(s);
  const ComplexTopology tp = topology(s.complex);
  EXPECT_EQ(tp.components, 1);
  EXPECT_EQ(tp.euler_characteristic, 1);
  const ScaffoldCounts n = s.counts();
  // Curvature and partition, with no manual input: every face in one piece of its sheet,
  // every piece a disk, cuts along ridges (mean |K| on their inner vertices at least twice
  // their sheet's) and none shorter than 3 % of its sheet's perimeter.
  const CurvatureField c = curvature(s);
  EXPECT_LE(c.area_after_mm2, c.area_before_mm2);
  const Partition part = partition(s, c);
  ASSERT_EQ(part.face_piece.size(), static_cast<std::size_t>(s.complex.face_count()));
  for (std::size_t f = 0; f < part.face_piece.size(); ++f) {
    ASSERT_GE(part.face_piece[f], 0);
    EXPECT_EQ(part.pieces[static_cast<std::size_t>(part.face_piece[f])].sheet, s.face_sheet[f]);
  }
  int disks = 0;
  for (const Piece& piece : part.pieces) disks += piece.disk();
  EXPECT_EQ(disks, static_cast<int>(part.pieces.size()));
  for (const Cut& cut : part.cuts) {
    EXPECT_GE(cut.mean_abs_curvature, 2 * c.sheet_mean_abs[static_cast<std::size_t>(cut.sheet)]);
    double perimeter = 0;
    for (int k : s.sheets[static_cast<std::size_t>(cut.sheet)].curves)
      perimeter += s.curves[static_cast<std::size_t>(k)].length_mm;
    EXPECT_GE(cut.length_mm, 0.03 * perimeter);
  }
  std::printf("%s phase %02d: %zu pieces, %zu cuts, curvature %.3f s, partition %.3f s\n", what,
              phase, part.pieces.size(), part.cuts.size(), c.seconds, part.seconds);
  std::printf(
      "%s phase %02d: %d faces, %d bare edges, %d kept for topology, Euler %d, %d component(s), "
      "reconstruction %.2f %%; scaffold: pruned %d faces, %d sheets, %d rims, %d seams, %d A1A3, "
      "%d A1^4\n",
      what, phase, t.faces, t.bare_edges, r.complex.stats.kept_for_topology, t.euler_characteristic,
      t.components, 100 * e.relative, s.stats.pruned_faces, n.sheets, n.rim_curves, n.seam_curves,
      n.a1a3_points, n.a14_points);
}

class HeartMedial : public ::testing::TestWithParam<int> {};

TEST_P(HeartMedial, FromLabels) {
  const LabelImage img =
      io::read_label_phases(phase_file("labels_0p39x0p39x5mm", GetParam(), "nii.gz")).front();
  expect_ball_topology(testing::run_medial(img), "labels", GetParam());
}

TEST_P(HeartMedial, FromMeshes) {
  const TriangleMesh mesh = io::read_mesh(phase_file("meshes_closed", GetParam(), "vtk"));
  expect_ball_topology(testing::run_medial(mesh), "meshes", GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllPhases, HeartMedial, ::testing::Range(0, 25));

}  // namespace
}  // namespace rvmedial
