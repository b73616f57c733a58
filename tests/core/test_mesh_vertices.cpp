// Per-vertex views of a mesh against their definitions, computed the plain way: a cube's
// neighbours known by hand, and random meshes (with groups, repeated triangles and
// triangles with a vertex at two corners) against a brute force over all triangles.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "core/mesh_vertices.hpp"

namespace rvmedial {
namespace {

// The definition: the other corners of every corner of v in a triangle of v's group (the
// group of the first triangle having v), each once, ascending.
std::vector<std::vector<int>> neighbours_by_definition(const TriangleMesh& m,
                                                       const std::vector<int>& group) {
  const auto nv = static_cast<std::size_t>(m.vertices.rows());
  std::vector<int> own(nv, -2);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      if (own[static_cast<std::size_t>(m.triangles(t, c))] == -2)
        own[static_cast<std::size_t>(m.triangles(t, c))] =
            group.empty() ? -1 : group[static_cast<std::size_t>(t)];
  std::vector<std::set<int>> near(nv);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(m.triangles(t, c));
      if (own[v] != (group.empty() ? -1 : group[static_cast<std::size_t>(t)])) continue;
      near[v].insert(m.triangles(t, (c + 1) % 3));
      near[v].insert(m.triangles(t, (c + 2) % 3));
    }
  std::vector<std::vector<int>> out(nv);
  for (std::size_t v = 0; v < nv; ++v) out[v].assign(near[v].begin(), near[v].end());
  return out;
}

std::vector<std::vector<int>> as_lists(const std::vector<int>& offsets,
                                       const std::vector<int>& list) {
  std::vector<std::vector<int>> out(offsets.size() - 1);
  for (std::size_t v = 0; v + 1 < offsets.size(); ++v)
    out[v].assign(list.begin() + offsets[v], list.begin() + offsets[v + 1]);
  return out;
}

TEST(MeshVertices, TetrahedronNeighboursAreTheOtherThree) {
  TriangleMesh m;
  m.vertices = RowMatrix3d::Zero(5, 3);  // vertex 4 is on no triangle
  m.triangles.resize(4, 3);
  m.triangles << 0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2;
  std::vector<int> offsets, list;
  vertex_neighbours(m, {}, offsets, list);
  const auto lists = as_lists(offsets, list);
  EXPECT_EQ(lists[0], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(lists[3], (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(lists[4].empty());
  // In two groups: vertex 0's first triangle is of group 0, so only 1 and 2 are its own.
  vertex_neighbours(m, {0, 1, 1, 1}, offsets, list);
  EXPECT_EQ(as_lists(offsets, list)[0], (std::vector<int>{1, 2}));
}

TEST(MeshVertices, NeighboursMatchTheirDefinitionOnRandomMeshes) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const int nv = 5 + trial * 7, nt = 3 * nv;
    TriangleMesh m;
    m.vertices = RowMatrix3d::Zero(nv, 3);
    m.triangles.resize(nt, 3);
    std::uniform_int_distribution<int> vertex(0, nv - 1), kind(0, 9);
    for (int t = 0; t < nt; ++t) {
      for (int c = 0; c < 3; ++c) m.triangles(t, c) = vertex(rng);
      if (kind(rng) == 0) m.triangles(t, 2) = m.triangles(t, 0);  // a vertex at two corners
      if (kind(rng) == 1 && t > 0) m.triangles.row(t) = m.triangles.row(t - 1);  // repeated
    }
    std::vector<int> group(static_cast<std::size_t>(nt));
    for (int& g : group) g = kind(rng) % 3;
    for (const std::vector<int>& g : {std::vector<int>{}, group}) {
      std::vector<int> offsets, list;
      vertex_neighbours(m, g, offsets, list);
      EXPECT_EQ(as_lists(offsets, list), neighbours_by_definition(m, g)) << "trial " << trial;
    }
  }
}

}  // namespace
}  // namespace rvmedial
