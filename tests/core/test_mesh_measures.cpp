// Mesh measures on shapes with known answers.
#include <gtest/gtest.h>

#include "core/mesh_measures.hpp"

namespace rvmedial {
namespace {

// Unit cube [0,1]^3 as 12 outward triangles.
TriangleMesh cube() {
  TriangleMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.vertices.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.triangles.resize(12, 3);
  m.triangles << 0, 2, 1, 1, 2, 3,  // z = 0
      4, 5, 6, 5, 7, 6,             // z = 1
      0, 1, 4, 1, 5, 4,             // y = 0
      2, 6, 3, 3, 6, 7,             // y = 1
      0, 4, 2, 2, 4, 6,             // x = 0
      1, 3, 5, 3, 7, 5;             // x = 1
  return m;
}

TEST(MeshMeasures, UnitCube) {
  const MeshMeasures m = measure_mesh(cube());
  EXPECT_NEAR(m.volume_mm3, 1.0, 1e-12);
  EXPECT_NEAR(m.area_mm2, 6.0, 1e-12);
  EXPECT_NEAR((m.centroid - Eigen::Vector3d::Constant(0.5)).norm(), 0, 1e-12);
  EXPECT_EQ(m.euler_characteristic, 2);
  EXPECT_EQ(m.components, 1);
  EXPECT_TRUE(m.closed());
  EXPECT_TRUE(m.manifold());
  EXPECT_NEAR(m.bbox_diagonal_mm, std::sqrt(3.0), 1e-12);
}

TEST(MeshMeasures, OpenAndNonManifold) {
  TriangleMesh m = cube();
  m.triangles.conservativeResize(11, 3);  // one triangle removed: a hole of three edges
  MeshMeasures mm = measure_mesh(m);
  EXPECT_EQ(mm.boundary_edges, 3);
  EXPECT_FALSE(mm.closed());
  EXPECT_EQ(mm.euler_characteristic, 1);

  // Two cubes sharing one vertex only: that vertex joins two fans.
  TriangleMesh two = cube();
  TriangleMesh other = cube();
  other.vertices.rowwise() += Eigen::RowVector3d(1, 1, 1);
  two.vertices.conservativeResize(16, 3);
  two.vertices.bottomRows(8) = other.vertices;
  two.triangles.conservativeResize(24, 3);
  two.triangles.bottomRows(12) = other.triangles.array() + 8;
  // Merge vertex 7 of the first cube with vertex 0 of the second (both at (1,1,1)).
  for (Eigen::Index t = 12; t < 24; ++t)
    for (int c = 0; c < 3; ++c)
      if (two.triangles(t, c) == 8) two.triangles(t, c) = 7;
  mm = measure_mesh(two);
  EXPECT_EQ(mm.nonmanifold_vertices, 1);
  EXPECT_EQ(mm.nonmanifold_edges, 0);
  EXPECT_EQ(mm.components, 2);
  EXPECT_FALSE(mm.manifold());
}

}  // namespace
}  // namespace rvmedial
