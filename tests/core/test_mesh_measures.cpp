// Mesh measures on shapes with known answers.
#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <random>
#include <set>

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

// The edge figures by brute force: each edge's triangles in a map (ordered by its ends, as the
// lengths are summed), components by flooding triangles across edges, and a vertex is
// non-manifold when the triangles at it fall apart, joined only across its edges with exactly
// two triangles.
struct EdgeFigures {
  int edges = 0, boundary = 0, nonmanifold_edges = 0, nonmanifold_vertices = 0, components = 0;
  double mean = 0, cv = 0;
};

EdgeFigures brute_edges(const TriangleMesh& m) {
  std::map<std::pair<int, int>, std::vector<int>> edge;  // (lower, upper) -> triangles
  for (int t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = m.triangles(t, c), b = m.triangles(t, (c + 1) % 3);
      edge[{std::min(a, b), std::max(a, b)}].push_back(t);
    }
  EdgeFigures f;
  double sum = 0, sq = 0;
  for (const auto& [ends, tris] : edge) {
    ++f.edges;
    f.boundary += tris.size() == 1;
    f.nonmanifold_edges += tris.size() >= 3;
    const double len = (m.vertices.row(ends.first) - m.vertices.row(ends.second)).norm();
    sum += len;
    sq += len * len;
  }
  f.mean = sum / f.edges;
  f.cv = std::sqrt(std::max(0.0, sq / f.edges - f.mean * f.mean)) / f.mean;
  std::vector<int> component(static_cast<std::size_t>(m.triangles.rows()), -1);
  for (int t0 = 0; t0 < m.triangles.rows(); ++t0) {
    if (component[static_cast<std::size_t>(t0)] >= 0) continue;
    std::vector<int> stack{t0};
    component[static_cast<std::size_t>(t0)] = f.components;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int c = 0; c < 3; ++c) {
        const int a = m.triangles(t, c), b = m.triangles(t, (c + 1) % 3);
        for (int u : edge[{std::min(a, b), std::max(a, b)}])
          if (component[static_cast<std::size_t>(u)] < 0) {
            component[static_cast<std::size_t>(u)] = f.components;
            stack.push_back(u);
          }
      }
    }
    ++f.components;
  }
  for (int v = 0; v < m.vertices.rows(); ++v) {
    std::vector<int> at;
    for (int t = 0; t < m.triangles.rows(); ++t)
      for (int c = 0; c < 3; ++c)
        if (m.triangles(t, c) == v) at.push_back(t);
    if (at.empty()) continue;
    std::set<int> reached{at[0]};
    for (bool grew = true; grew;) {
      grew = false;
      for (const auto& [ends, tris] : edge)
        if ((ends.first == v || ends.second == v) && tris.size() == 2 &&
            reached.count(tris[0]) != reached.count(tris[1])) {
          reached.insert(tris[0]);
          reached.insert(tris[1]);
          grew = true;
        }
    }
    f.nonmanifold_vertices += reached.size() < std::set<int>(at.begin(), at.end()).size();
  }
  return f;
}

void expect_brute(const TriangleMesh& m, const char* what) {
  const MeshMeasures got = measure_mesh(m);
  const EdgeFigures want = brute_edges(m);
  EXPECT_EQ(got.edges, want.edges) << what;
  EXPECT_EQ(got.boundary_edges, want.boundary) << what;
  EXPECT_EQ(got.nonmanifold_edges, want.nonmanifold_edges) << what;
  EXPECT_EQ(got.nonmanifold_vertices, want.nonmanifold_vertices) << what;
  EXPECT_EQ(got.components, want.components) << what;
  EXPECT_EQ(got.edge_length_mean_mm, want.mean) << what;  // the same sums in the same order
  EXPECT_EQ(got.edge_length_cv, want.cv) << what;
}

TEST(MeshMeasures, EdgeFiguresMatchBruteForce) {
  // A subdivided octahedron (a closed sphere of 512 triangles), its vertices jittered.
  TriangleMesh s;
  std::vector<Eigen::RowVector3d> pts = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                         {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  std::vector<std::array<int, 3>> tris = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                          {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int round = 0; round < 3; ++round) {
    std::map<std::pair<int, int>, int> mid;
    auto middle = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      if (!mid.count(key)) {
        mid[key] = static_cast<int>(pts.size());
        pts.push_back(((pts[static_cast<std::size_t>(a)] + pts[static_cast<std::size_t>(b)]) / 2)
                          .normalized());
      }
      return mid[key];
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& [a, b, c] : tris) {
      const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      next.insert(next.end(), {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}});
    }
    tris = next;
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  s.vertices.resize(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i)
    s.vertices.row(static_cast<Eigen::Index>(i)) =
        pts[i] + Eigen::RowVector3d(jitter(rng), jitter(rng), jitter(rng));
  s.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c)
      s.triangles(static_cast<Eigen::Index>(t), c) = tris[t][static_cast<std::size_t>(c)];
  expect_brute(s, "closed sphere");
  ASSERT_TRUE(measure_mesh(s).closed() && measure_mesh(s).manifold());

  TriangleMesh open = s;  // every seventh triangle removed: holes, some meeting at vertices
  open.triangles.resize(0, 3);
  for (Eigen::Index t = 0; t < s.triangles.rows(); ++t)
    if (t % 7) {
      open.triangles.conservativeResize(open.triangles.rows() + 1, 3);
      open.triangles.bottomRows(1) = s.triangles.row(t);
    }
  expect_brute(open, "sphere with holes");

  TriangleMesh book = s;  // a third page on an edge, a triangle twice, a triangle apart
  const int a = s.triangles(0, 0), b = s.triangles(0, 1), n = static_cast<int>(s.vertices.rows());
  book.vertices.conservativeResize(n + 4, 3);
  book.vertices.bottomRows(4) << 3, 3, 3, 4, 3, 3, 3, 4, 3, 3, 3, 4;
  book.triangles.conservativeResize(s.triangles.rows() + 3, 3);
  book.triangles.bottomRows(3) << a, b, n, s.triangles.row(1), n + 1, n + 2, n + 3;
  expect_brute(book, "a third page, a repeat, a triangle apart");
  ASSERT_GT(measure_mesh(book).nonmanifold_edges, 0);

  TriangleMesh degenerate = s;  // a triangle repeating a vertex: the sorted-edge pass
  degenerate.triangles(9, 1) = degenerate.triangles(9, 0);
  expect_brute(degenerate, "a degenerate triangle");
}

}  // namespace
}  // namespace rvmedial
