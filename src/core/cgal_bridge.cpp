#include "core/cgal_bridge.hpp"

#include <algorithm>
#include <array>
#include <numeric>

namespace rvmedial::detail {

namespace {

// A closed, consistently oriented, manifold triangle mesh (two triangles per edge, one fan per
// vertex) as a Surface_mesh, its
// halfedges linked directly. Euler::add_face searches and re-links the border as it goes:
// 5.3 ms for a 60k-triangle heart surface, twice per phase in the Delaunay flips. The result
// is the mesh add_face builds, element for element: edges numbered in order of first
// appearance (triangle by triangle, corner by corner), each edge's first halfedge running
// the way it first appears, a face's halfedge the one into its first corner. False, with sm
// untouched, for any other mesh.
bool build_closed(const TriangleMesh& m, SurfaceMesh& sm) {
  const auto nv = static_cast<std::size_t>(m.vertices.rows());
  const auto nt = static_cast<std::size_t>(m.triangles.rows());
  auto corner = [&](std::size_t t, int c) {
    return m.triangles(static_cast<Eigen::Index>(t), c % 3);
  };
  // Per lower end vertex, the edges to higher ones in order of appearance (CSR).
  std::vector<int> first(nv + 1, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = corner(t, c), b = corner(t, c + 1);
      if (a < 0 || b < 0 || a == b || static_cast<std::size_t>(std::max(a, b)) >= nv) return false;
      ++first[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<int> upper(static_cast<std::size_t>(first.back())),
      edge_of(static_cast<std::size_t>(first.back()));
  std::vector<int> filled(first.begin(), first.end() - 1);
  std::vector<std::array<int, 2>> ends;  // per edge: its first halfedge's source and target
  std::vector<char> twice;               // per edge: seen the other way too
  std::vector<int> half(3 * nt);         // per corner: the halfedge to the next corner
  for (std::size_t t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      const int a = corner(t, c), b = corner(t, c + 1);
      const auto lo = static_cast<std::size_t>(std::min(a, b));
      const int hi = std::max(a, b);
      int k = first[lo];
      while (k < filled[lo] && upper[static_cast<std::size_t>(k)] != hi) ++k;
      int h;
      if (k == filled[lo]) {
        upper[static_cast<std::size_t>(k)] = hi;
        edge_of[static_cast<std::size_t>(k)] = static_cast<int>(ends.size());
        ++filled[lo];
        h = 2 * static_cast<int>(ends.size());
        ends.push_back({a, b});
        twice.push_back(0);
      } else {
        const auto e = static_cast<std::size_t>(edge_of[static_cast<std::size_t>(k)]);
        // Once before, the other way: the opposite halfedge. Else the mesh is not an
        // oriented manifold here.
        if (twice[e] || ends[e][0] == a) return false;
        twice[e] = 1;
        h = 2 * static_cast<int>(e) + 1;
      }
      half[3 * t + static_cast<std::size_t>(c)] = h;
    }
  if (std::find(twice.begin(), twice.end(), 0) != twice.end()) return false;  // open
  // Each vertex's triangles must form one fan (add_face refuses a second one): walked from
  // corner to corner across the edges into the vertex, they come round in as many steps as
  // the vertex has corners.
  std::vector<int> corner_of(2 * ends.size());  // halfedge -> the corner it leaves
  for (std::size_t k = 0; k < half.size(); ++k)
    corner_of[static_cast<std::size_t>(half[k])] = static_cast<int>(k);
  std::vector<int> corners(nv, 0);
  for (std::size_t k = 0; k < half.size(); ++k)
    ++corners[static_cast<std::size_t>(corner(k / 3, static_cast<int>(k % 3)))];
  std::vector<char> walked(nv, 0);
  for (std::size_t k = 0; k < half.size(); ++k) {
    const auto v = static_cast<std::size_t>(corner(k / 3, static_cast<int>(k % 3)));
    if (walked[v]) continue;
    walked[v] = 1;
    int steps = 0;
    std::size_t at = k;
    do {
      const std::size_t into = 3 * (at / 3) + (at % 3 + 2) % 3;  // the halfedge into v here
      at = static_cast<std::size_t>(corner_of[static_cast<std::size_t>(half[into] ^ 1)]);
      ++steps;
    } while (at != k && steps <= corners[v]);
    if (steps != corners[v]) return false;
  }

  using V = SurfaceMesh::Vertex_index;
  using H = SurfaceMesh::Halfedge_index;
  sm.reserve(static_cast<SurfaceMesh::size_type>(nv),
             static_cast<SurfaceMesh::size_type>(ends.size()),
             static_cast<SurfaceMesh::size_type>(nt));
  for (std::size_t v = 0; v < nv; ++v) {
    const auto i = static_cast<Eigen::Index>(v);
    sm.add_vertex(Point3(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)));
  }
  for (const auto& [a, b] : ends) sm.add_edge(V(a), V(b));  // halfedge 2e: a -> b
  for (std::size_t t = 0; t < nt; ++t) {
    const SurfaceMesh::Face_index f = sm.add_face();
    const H h[3] = {H(half[3 * t]), H(half[3 * t + 1]), H(half[3 * t + 2])};
    for (int c = 0; c < 3; ++c) {
      sm.set_next(h[c], h[(c + 1) % 3]);
      sm.set_face(h[c], f);
      sm.set_halfedge(sm.target(h[c]), h[c]);
    }
    sm.set_halfedge(f, h[2]);
  }
  return true;
}

}  // namespace

SurfaceMesh to_surface_mesh(const TriangleMesh& m) {
  SurfaceMesh sm;
  if (build_closed(m, sm)) return sm;
  sm.reserve(static_cast<SurfaceMesh::size_type>(m.vertices.rows()),
             static_cast<SurfaceMesh::size_type>(3 * m.triangles.rows() / 2),
             static_cast<SurfaceMesh::size_type>(m.triangles.rows()));
  std::vector<SurfaceMesh::Vertex_index> vid(static_cast<std::size_t>(m.vertices.rows()));
  for (Eigen::Index i = 0; i < m.vertices.rows(); ++i)
    vid[static_cast<std::size_t>(i)] =
        sm.add_vertex(Point3(m.vertices(i, 0), m.vertices(i, 1), m.vertices(i, 2)));
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    sm.add_face(vid[m.triangles(t, 0)], vid[m.triangles(t, 1)], vid[m.triangles(t, 2)]);
  return sm;
}

}  // namespace rvmedial::detail
