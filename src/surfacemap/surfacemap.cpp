#include "surfacemap/surfacemap.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "core/error.hpp"

namespace rvmedial {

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

SurfaceRegions surface_regions(const Scaffold& s, const Partition& part,
                               const TriangleMesh& surface, const SurfaceMapParams& params) {
  if (params.max_fill_rings < 0) throw ParameterError("max_fill_rings must be >= 0");
  if (part.face_piece.size() != static_cast<std::size_t>(s.complex.face_count()))
    throw ParameterError("surface_regions: the partition does not belong to this scaffold");
  const auto n = static_cast<std::size_t>(surface.vertices.rows());
  SurfaceRegions out;
  out.sample_piece.assign(n, -1);
  out.sample_sheet.assign(n, -1);
  out.sample_area = vertex_areas(surface);
  // The larger face wins; equal areas: the lower face index (faces in order: deterministic).
  const std::vector<double> area = face_areas(s.complex);
  std::vector<double> best(n, -1);
  for (int f = 0; f < s.complex.face_count(); ++f)
    for (int sample : s.complex.generators[static_cast<std::size_t>(f)]) {
      const auto i = static_cast<std::size_t>(sample);
      if (i >= n)
        throw ParameterError("surface_regions: a face's generator is not a sample of this surface");
      if (area[static_cast<std::size_t>(f)] > best[i]) {
        best[i] = area[static_cast<std::size_t>(f)];
        out.sample_piece[i] = part.face_piece[static_cast<std::size_t>(f)];
      }
    }
  // The rest: breadth-first from the labelled samples, in sample order, over the surface's
  // edges (an unlabelled sample takes the label of the neighbour that reaches it first).
  std::vector<int> offsets(n + 1, 0), adjacent;
  for (Eigen::Index t = 0; t < surface.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) offsets[static_cast<std::size_t>(surface.triangles(t, k)) + 1] += 2;
  for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
  adjacent.resize(static_cast<std::size_t>(offsets[n]));
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (Eigen::Index t = 0; t < surface.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(surface.triangles(t, k));
        adjacent[static_cast<std::size_t>(fill[v]++)] = surface.triangles(t, (k + 1) % 3);
        adjacent[static_cast<std::size_t>(fill[v]++)] = surface.triangles(t, (k + 2) % 3);
      }
  }
  std::vector<int> frontier, next;
  for (std::size_t i = 0; i < n; ++i)
    if (out.sample_piece[i] >= 0) {
      frontier.push_back(static_cast<int>(i));
      ++out.generated;
    }
  for (int ring = 0; ring < params.max_fill_rings && !frontier.empty(); ++ring) {
    next.clear();
    for (int v : frontier)
      for (int k = offsets[static_cast<std::size_t>(v)];
           k < offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        const auto w = static_cast<std::size_t>(adjacent[static_cast<std::size_t>(k)]);
        if (out.sample_piece[w] >= 0) continue;
        out.sample_piece[w] = out.sample_piece[static_cast<std::size_t>(v)];
        next.push_back(static_cast<int>(w));
        ++out.filled;
      }
    frontier.swap(next);
  }
  out.piece_area.assign(part.pieces.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int piece = out.sample_piece[i];
    if (piece < 0) continue;
    out.sample_sheet[i] = part.pieces[static_cast<std::size_t>(piece)].sheet;
    out.piece_area[static_cast<std::size_t>(piece)] += out.sample_area[i];
  }
  return out;
}

}  // namespace rvmedial
