// Mesh input: checked, capped when open, voxelised and re-surfaced.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "phantom/phantom.hpp"
#include "surface/mesh_repair.hpp"
#include "surface/surface.hpp"

namespace rvmedial {
namespace {

PhantomParams ellipsoid() {
  PhantomParams p;
  p.semi_axes = {20, 14, 9};
  p.spacing = {0.5, 0.5, 0.5};
  p.centre = {-7, 3, 11};
  return p;
}

// A closed, coarse surface of the ellipsoid to play the role of an input mesh.
TriangleMesh ellipsoid_mesh() {
  SurfaceParams sp;
  sp.target_edge_mm = 2.0;
  return surface(make_phantom(ellipsoid()), sp).mesh;
}

std::string input_error(const TriangleMesh& m) {
  try {
    surface(m);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MeshInput, ClosedMeshKeepsItsVolume) {
  const TriangleMesh in = ellipsoid_mesh();
  const double v_in = measure_mesh(in).volume_mm3;
  const Surface s = surface(in);
  const MeshMeasures m = measure_mesh(s.mesh);
  EXPECT_LT(std::abs(m.volume_mm3 - v_in) / v_in, 0.02);
  EXPECT_EQ(m.euler_characteristic, 2);
  EXPECT_EQ(s.capped_holes, 0);
  EXPECT_EQ(s.label, 0);
}

TEST(MeshInput, InconsistentOrientationIsRepaired) {
  TriangleMesh in = ellipsoid_mesh();
  for (Eigen::Index t = 0; t < in.triangles.rows(); t += 2)
    std::swap(in.triangles(t, 0), in.triangles(t, 1));
  const ClosedMesh closed = close_mesh(in);
  EXPECT_NEAR(measure_mesh(closed.mesh).volume_mm3, measure_mesh(ellipsoid_mesh()).volume_mm3,
              1e-6);
}

TEST(MeshInput, OpenMeshIsCappedAndSaysSo) {
  const TriangleMesh full = ellipsoid_mesh();
  const PhantomParams p = ellipsoid();
  // Remove every triangle above z = centre + 6 mm: one hole, like a valve opening.
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < full.triangles.rows(); ++t) {
    double zmax = -1e9;
    for (int c = 0; c < 3; ++c) zmax = std::max(zmax, full.vertices(full.triangles(t, c), 2));
    if (zmax < p.centre[2] + 6) keep.push_back(static_cast<int>(t));
  }
  TriangleMesh open;
  open.vertices = full.vertices;
  open.triangles.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i)
    open.triangles.row(static_cast<Eigen::Index>(i)) = full.triangles.row(keep[i]);
  ASSERT_GT(measure_mesh(open).boundary_edges, 0);

  const Surface s = surface(open);
  EXPECT_EQ(s.capped_holes, 1);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes.front().find("capped 1 hole"), std::string::npos);
  const MeshMeasures m = measure_mesh(s.mesh);
  EXPECT_TRUE(m.closed());
  EXPECT_EQ(m.euler_characteristic, 2);
  // Exact volume of the ellipsoid cut flat at z = 6 mm above its centre (c = 9 mm):
  // V(h) = pi a b (2c/3 + h - h^3 / (3 c^2)) with h = 6.
  const double a = 20, b = 14, c = 9, h = 6;
  const double v_cut = M_PI * a * b * (2 * c / 3 + h - h * h * h / (3 * c * c));
  EXPECT_LT(std::abs(m.volume_mm3 - v_cut) / v_cut, 0.03)
      << m.volume_ml() << " ml vs " << v_cut / 1000;
}

TEST(MeshInput, NonManifoldMeshIsRejected) {
  // Two tetrahedra sharing one edge: that edge has four triangles.
  TriangleMesh m;
  m.vertices.resize(6, 3);
  m.vertices << 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0;
  m.triangles.resize(8, 3);
  m.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,  //
      0, 1, 4, 0, 5, 1, 0, 4, 5, 1, 5, 4;
  const std::string msg = input_error(m);
  EXPECT_NE(msg.find("non-manifold"), std::string::npos) << msg;
}

TEST(MeshInput, NonFiniteCoordinatesAreRejected) {
  TriangleMesh m = ellipsoid_mesh();
  m.vertices(3, 1) = std::nan("");
  EXPECT_NE(input_error(m).find("non-finite"), std::string::npos);
}

TEST(MeshInput, TooFewTrianglesIsRejected) {
  TriangleMesh m;
  m.vertices.resize(3, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.triangles.resize(1, 3);
  m.triangles << 0, 1, 2;
  EXPECT_FALSE(input_error(m).empty());
}

}  // namespace
}  // namespace rvmedial
