#include "core/mesh_vertices.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <vector>

namespace rvmedial {

void vertex_neighbours(const TriangleMesh& m, const std::vector<int>& group,
                       std::vector<int>& offsets, std::vector<int>& list) {
  const auto nv = static_cast<std::size_t>(m.vertices.rows());
  std::vector<int> own(nv, -2);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      int& g = own[static_cast<std::size_t>(m.triangles(t, c))];
      if (g == -2) g = group.empty() ? -1 : group[static_cast<std::size_t>(t)];
    }
  std::vector<std::vector<int>> adj(nv);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const int g = group.empty() ? -1 : group[static_cast<std::size_t>(t)];
    for (int c = 0; c < 3; ++c) {
      const int v = m.triangles(t, c);
      if (own[static_cast<std::size_t>(v)] != g) continue;
      adj[static_cast<std::size_t>(v)].push_back(m.triangles(t, (c + 1) % 3));
      adj[static_cast<std::size_t>(v)].push_back(m.triangles(t, (c + 2) % 3));
    }
  }
  offsets.assign(nv + 1, 0);
  list.clear();
  for (std::size_t v = 0; v < nv; ++v) {
    std::sort(adj[v].begin(), adj[v].end());
    adj[v].erase(std::unique(adj[v].begin(), adj[v].end()), adj[v].end());
    list.insert(list.end(), adj[v].begin(), adj[v].end());
    offsets[v + 1] = static_cast<int>(list.size());
  }
}

void vertex_triangles(const RowMatrix3i& triangles, Eigen::Index vertex_count,
                      std::vector<int>& offsets, std::vector<int>& list) {
  offsets.assign(static_cast<std::size_t>(vertex_count) + 1, 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) ++offsets[static_cast<std::size_t>(triangles(t, k)) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  list.resize(static_cast<std::size_t>(offsets.back()));
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      list[static_cast<std::size_t>(fill[static_cast<std::size_t>(triangles(t, k))]++)] =
          static_cast<int>(t);
}

std::vector<double> vertex_areas(const TriangleMesh& mesh) {
  std::vector<double> area(static_cast<std::size_t>(mesh.vertices.rows()), 0.0);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)).transpose(),
                          b = mesh.vertices.row(mesh.triangles(t, 1)).transpose(),
                          c = mesh.vertices.row(mesh.triangles(t, 2)).transpose();
    const double third = (b - a).cross(c - a).norm() / 6;
    for (int k = 0; k < 3; ++k) area[static_cast<std::size_t>(mesh.triangles(t, k))] += third;
  }
  return area;
}

}  // namespace rvmedial
