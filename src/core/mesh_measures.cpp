#include "core/mesh_measures.hpp"

#include "core/union_find.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace rvmedial {
namespace {

struct HalfEdge {
  int a, b, tri;  // a < b
  bool operator<(const HalfEdge& o) const {
    return a != o.a ? a < o.a : b != o.b ? b < o.b : tri < o.tri;
  }
};

// Counts vertices whose incident triangles split into more than one edge-connected fan.
int count_nonmanifold_vertices(const TriangleMesh& mesh, const std::vector<HalfEdge>& edges) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int nt = static_cast<int>(mesh.triangles.rows());
  std::vector<int> parent(3 * static_cast<std::size_t>(nt));  // one node per (triangle, corner)
  std::iota(parent.begin(), parent.end(), 0);
  auto corner = [&](int t, int v) {
    for (int c = 0; c < 3; ++c)
      if (mesh.triangles(t, c) == v) return 3 * t + c;
    return -1;
  };
  // Triangles sharing an edge join their corners at both edge ends (only when manifold there).
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    if (j - i == 2) {
      for (int v : {edges[i].a, edges[i].b}) {
        const int c0 = corner(edges[i].tri, v), c1 = corner(edges[i + 1].tri, v);
        parent[find_root(parent, c0)] = find_root(parent, c1);
      }
    }
    i = j;
  }
  std::vector<int> fan_root(nv, -1);
  std::vector<char> bad(nv, 0);
  for (int t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) {
      const int v = mesh.triangles(t, c);
      const int r = find_root(parent, 3 * t + c);
      if (fan_root[v] < 0)
        fan_root[v] = r;
      else if (fan_root[v] != r)
        bad[v] = 1;
    }
  return static_cast<int>(std::count(bad.begin(), bad.end(), 1));
}

}  // namespace

MeshMeasures measure_mesh(const TriangleMesh& mesh) {
  MeshMeasures m;
  const auto& V = mesh.vertices;
  const auto& T = mesh.triangles;
  m.triangles = static_cast<int>(T.rows());
  std::vector<char> used(V.rows(), 0);
  for (int t = 0; t < T.rows(); ++t)
    for (int c = 0; c < 3; ++c) used[T(t, c)] = 1;
  m.vertices = static_cast<int>(std::count(used.begin(), used.end(), 1));

  if (V.rows() > 0) {
    m.bbox_min = m.bbox_max = V.row(0).transpose();
    for (int i = 0; i < V.rows(); ++i) {
      if (!used[i]) continue;
      m.bbox_min = m.bbox_min.cwiseMin(V.row(i).transpose());
      m.bbox_max = m.bbox_max.cwiseMax(V.row(i).transpose());
    }
    m.bbox_diagonal_mm = (m.bbox_max - m.bbox_min).norm();
  }

  // Volume and centroid relative to the bbox centre keep the sums well conditioned.
  const Eigen::Vector3d o = 0.5 * (m.bbox_min + m.bbox_max);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int t = 0; t < T.rows(); ++t) {
    const Eigen::Vector3d a = V.row(T(t, 0)).transpose() - o;
    const Eigen::Vector3d b = V.row(T(t, 1)).transpose() - o;
    const Eigen::Vector3d c = V.row(T(t, 2)).transpose() - o;
    const double vol6 = a.dot(b.cross(c));
    m.volume_mm3 += vol6 / 6.0;
    moment += vol6 / 24.0 * (a + b + c);
    m.area_mm2 += 0.5 * (b - a).cross(c - a).norm();
  }
  m.centroid = m.volume_mm3 != 0 ? Eigen::Vector3d(o + moment / m.volume_mm3) : o;

  // Sorted by (a, b, triangle): a counting sort by a, then each (short) run by the rest.
  std::vector<int> first(static_cast<std::size_t>(V.rows()) + 1, 0);
  for (int t = 0; t < T.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      ++first[static_cast<std::size_t>(std::min(T(t, c), T(t, (c + 1) % 3))) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<HalfEdge> edges(3 * static_cast<std::size_t>(T.rows()));
  {
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (int t = 0; t < T.rows(); ++t)
      for (int c = 0; c < 3; ++c) {
        const int a = T(t, c), b = T(t, (c + 1) % 3);
        edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(std::min(a, b))]++)] = {
            std::min(a, b), std::max(a, b), t};
      }
  }
  for (std::size_t v = 0; v + 1 < first.size(); ++v)
    std::sort(edges.begin() + first[v], edges.begin() + first[v + 1]);

  std::vector<int> parent(T.rows());
  std::iota(parent.begin(), parent.end(), 0);
  double len_sum = 0, len_sq = 0;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) {
      parent[find_root(parent, edges[j].tri)] = find_root(parent, edges[i].tri);
      ++j;
    }
    const std::size_t n = j - i;
    ++m.edges;
    if (n == 1) ++m.boundary_edges;
    if (n >= 3) ++m.nonmanifold_edges;
    const double len = (V.row(edges[i].a) - V.row(edges[i].b)).norm();
    len_sum += len;
    len_sq += len * len;
    i = j;
  }
  for (int t = 0; t < T.rows(); ++t)
    if (find_root(parent, t) == t) ++m.components;
  m.euler_characteristic = m.vertices - m.edges + m.triangles;
  if (m.edges > 0) {
    m.edge_length_mean_mm = len_sum / m.edges;
    const double var =
        std::max(0.0, len_sq / m.edges - m.edge_length_mean_mm * m.edge_length_mean_mm);
    m.edge_length_cv = m.edge_length_mean_mm > 0 ? std::sqrt(var) / m.edge_length_mean_mm : 0;
  }
  m.nonmanifold_vertices = count_nonmanifold_vertices(mesh, edges);
  return m;
}

ClosedManifold closed_manifold(const std::vector<std::array<int, 3>>& triangles, int vertex_count) {
  std::vector<int> offsets(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (const auto& t : triangles)
    for (int v : t) {
      if (v < 0 || v >= vertex_count) return {};
      ++offsets[static_cast<std::size_t>(v) + 1];
    }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  // Per corner at vertex v: the next and the previous vertex of its triangle.
  std::vector<std::array<int, 2>> fan(3 * triangles.size());
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (const auto& t : triangles)
      for (int c = 0; c < 3; ++c)
        fan[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(t[static_cast<std::size_t>(c)])]++)] = {
            t[static_cast<std::size_t>((c + 1) % 3)], t[static_cast<std::size_t>((c + 2) % 3)]};
  }
  const int bad = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, vertex_count), 0,
      [&](const tbb::blocked_range<int>& r, int n) {
        for (int v = r.begin(); v != r.end(); ++v) {
          const int b = offsets[static_cast<std::size_t>(v)],
                    e = offsets[static_cast<std::size_t>(v) + 1];
          if (b == e) continue;
          // Walk the fan: from a corner to the one whose previous vertex is this one's next.
          int at = b, steps = 0;
          do {
            int next = -1;
            for (int k = b; k < e; ++k)
              if (fan[static_cast<std::size_t>(k)][1] == fan[static_cast<std::size_t>(at)][0]) {
                if (next >= 0) next = -2;  // two candidates: not a manifold fan
                if (next == -1) next = k;
              }
            if (next < 0) break;
            at = next;
            ++steps;
          } while (at != b && steps <= e - b);
          if (at != b || steps != e - b) ++n;
        }
        return n;
      },
      std::plus<int>());
  if (bad > 0) return {};
  int used = 0;
  for (int v = 0; v < vertex_count; ++v)
    used += offsets[static_cast<std::size_t>(v) + 1] > offsets[static_cast<std::size_t>(v)];
  return {true, used - static_cast<int>(triangles.size()) / 2};
}

namespace {

// As measure_mesh sums them (relative to the bbox centre), so both give the same numbers.
template <bool WithArea>
std::pair<double, double> volume_area(const TriangleMesh& mesh) {
  const RowMatrix3d& V = mesh.vertices;
  if (V.rows() == 0) return {0, 0};
  const Eigen::Vector3d o = 0.5 * (V.colwise().minCoeff() + V.colwise().maxCoeff()).transpose();
  double volume = 0, area = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = V.row(mesh.triangles(t, 0)).transpose() - o,
                          b = V.row(mesh.triangles(t, 1)).transpose() - o,
                          c = V.row(mesh.triangles(t, 2)).transpose() - o;
    volume += a.dot(b.cross(c)) / 6.0;
    if constexpr (WithArea) area += 0.5 * (b - a).cross(c - a).norm();
  }
  return {volume, area};
}

}  // namespace

std::pair<double, double> mesh_volume_area(const TriangleMesh& mesh) {
  return volume_area<true>(mesh);
}

double mesh_volume_mm3(const TriangleMesh& mesh) {
  return volume_area<false>(mesh).first;
}

double bbox_diagonal_mm(const RowMatrix3d& points) {
  if (points.rows() == 0) return 0;
  return (points.colwise().maxCoeff() - points.colwise().minCoeff()).norm();
}

}  // namespace rvmedial
