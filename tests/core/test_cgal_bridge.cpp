// TriangleMesh -> CGAL::Surface_mesh: the direct build of closed meshes gives the mesh that
// CGAL's add_face gives, element for element; other meshes take add_face's path.
#include <gtest/gtest.h>

#include "core/cgal_bridge.hpp"
#include "phantom/phantom.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

using detail::SurfaceMesh;

SurfaceMesh by_add_face(const TriangleMesh& m) {
  SurfaceMesh sm;
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    sm.add_vertex(detail::Point3(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)));
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    sm.add_face(SurfaceMesh::Vertex_index(m.triangles(t, 0)),
                SurfaceMesh::Vertex_index(m.triangles(t, 1)),
                SurfaceMesh::Vertex_index(m.triangles(t, 2)));
  return sm;
}

void expect_same(const SurfaceMesh& a, const SurfaceMesh& b) {
  ASSERT_EQ(a.number_of_vertices(), b.number_of_vertices());
  ASSERT_EQ(a.number_of_halfedges(), b.number_of_halfedges());
  ASSERT_EQ(a.number_of_faces(), b.number_of_faces());
  EXPECT_TRUE(a.is_valid(false));
  for (auto h : a.halfedges()) {
    ASSERT_EQ(a.target(h), b.target(h)) << h;
    ASSERT_EQ(a.next(h), b.next(h)) << h;
    ASSERT_EQ(a.prev(h), b.prev(h)) << h;
    ASSERT_EQ(a.face(h), b.face(h)) << h;
  }
  for (auto f : a.faces()) ASSERT_EQ(a.halfedge(f), b.halfedge(f)) << f;
  for (auto v : a.vertices()) {
    ASSERT_EQ(a.point(v), b.point(v));
    // Vertex halfedges may differ: any halfedge into the vertex will do (one on the border,
    // if there is one).
    if (a.halfedge(v) != SurfaceMesh::null_halfedge()) EXPECT_EQ(a.target(a.halfedge(v)), v);
  }
}

TriangleMesh phantom_surface() {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {1, 1, 1};
  return testing::run_medial(make_phantom(p)).surface;
}

TEST(CgalBridge, ClosedMeshesAsAddFaceBuildsThem) {
  const TriangleMesh m = phantom_surface();
  ASSERT_GT(m.triangles.rows(), 1000);
  expect_same(detail::to_surface_mesh(m), by_add_face(m));
  // Another triangle order and corner rotation: other edge numbers, still the same.
  TriangleMesh r = m;
  for (Eigen::Index t = 0; t < r.triangles.rows(); ++t) {
    const Eigen::Index s = (t * 7919) % r.triangles.rows();
    r.triangles.row(t) = m.triangles.row(s);
    if (t % 2) r.triangles.row(t) << m.triangles(s, 1), m.triangles(s, 2), m.triangles(s, 0);
  }
  expect_same(detail::to_surface_mesh(r), by_add_face(r));
}

TEST(CgalBridge, OpenOrMisorientedMeshesTakeAddFacesPath) {
  const TriangleMesh m = phantom_surface();
  TriangleMesh open = m;  // one triangle removed: a hole
  open.triangles.conservativeResize(m.triangles.rows() - 1, 3);
  const SurfaceMesh o = detail::to_surface_mesh(open);
  expect_same(o, by_add_face(open));
  EXPECT_FALSE(CGAL::is_closed(o));
  TriangleMesh flipped = m;  // one triangle facing the other way
  flipped.triangles.row(5) << m.triangles(5, 0), m.triangles(5, 2), m.triangles(5, 1);
  expect_same(detail::to_surface_mesh(flipped), by_add_face(flipped));
}

// Two closed tetrahedra sharing one vertex: every edge has two triangles, but the vertex
// has two fans, which add_face does not join (it skips faces there).
TEST(CgalBridge, TwoFansAtAVertexTakeAddFacesPath) {
  TriangleMesh m;
  m.vertices.resize(7, 3);
  m.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, -1;
  m.triangles.resize(8, 3);
  m.triangles << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,  // the first, outward
      0, 4, 5, 0, 6, 4, 0, 5, 6, 4, 6, 5;             // its mirror image, reversed
  const SurfaceMesh sm = detail::to_surface_mesh(m);
  expect_same(sm, by_add_face(m));
  EXPECT_LT(sm.number_of_faces(), 8u);  // add_face's refusal, kept
}

}  // namespace
}  // namespace rvmedial
