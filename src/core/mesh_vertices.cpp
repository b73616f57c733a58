#include "core/mesh_vertices.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <vector>

#include "core/sort_short.hpp"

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
  // Two corners per kept triangle corner, counted, placed (CSR), then each run sorted and
  // deduplicated in place: no vector per vertex (which made this malloc-bound).
  auto each_kept = [&](auto&& fn) {
    for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
      const int g = group.empty() ? -1 : group[static_cast<std::size_t>(t)];
      for (int c = 0; c < 3; ++c) {
        const int v = m.triangles(t, c);
        if (own[static_cast<std::size_t>(v)] == g)
          fn(static_cast<std::size_t>(v), m.triangles(t, (c + 1) % 3), m.triangles(t, (c + 2) % 3));
      }
    }
  };
  std::vector<int> start(nv + 1, 0);
  each_kept([&](std::size_t v, int, int) { start[v + 1] += 2; });
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> all(static_cast<std::size_t>(start[nv]));
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    each_kept([&](std::size_t v, int a, int b) {
      all[static_cast<std::size_t>(fill[v]++)] = a;
      all[static_cast<std::size_t>(fill[v]++)] = b;
    });
  }
  offsets.assign(nv + 1, 0);
  list.clear();
  list.reserve(all.size() / 2);
  for (std::size_t v = 0; v < nv; ++v) {
    int* const b = all.data() + start[v];
    int* const e = all.data() + start[v + 1];
    sort_short(b, e);  // two corners per triangle at the vertex: about 12
    list.insert(list.end(), b, std::unique(b, e));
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
