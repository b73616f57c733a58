#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "core/angle_sum.hpp"
#include "core/error.hpp"
#include "core/union_find.hpp"
#include "medial/collapse.hpp"
#include "medial/complex_edges.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial {

std::vector<double> spoke_angles(const MedialComplex& m, const TriangleMesh& surface) {
  std::vector<double> angle(static_cast<std::size_t>(m.face_count()));
  tbb::parallel_for(0, m.face_count(), [&](int f) {
    const auto [p, q] = m.generators[static_cast<std::size_t>(f)];
    const Eigen::Vector3d P = surface.vertices.row(p).transpose(),
                          Q = surface.vertices.row(q).transpose();
    AngleSum sum;  // one atan2 per face, not per corner
    const int b = m.face_offsets[static_cast<std::size_t>(f)],
              e = m.face_offsets[static_cast<std::size_t>(f) + 1];
    for (int k = b; k < e; ++k) {
      const Eigen::Vector3d c =
          m.vertices.row(m.face_vertices[static_cast<std::size_t>(k)]).transpose();
      const Eigen::Vector3d u = P - c, w = Q - c;
      sum.add(u.dot(w), u.cross(w).norm());
    }
    angle[static_cast<std::size_t>(f)] = sum.total() / (e - b) * 180.0 / M_PI;
  });
  return angle;
}

std::vector<double> face_areas(const Scaffold& s) {
  return s.face_area.size() == static_cast<std::size_t>(s.complex.face_count())
             ? s.face_area
             : face_areas(s.complex);
}

const detail::ComplexEdges& face_edges(const Scaffold& s, detail::ComplexEdges& own) {
  if (detail::fits(s.face_edges, s.complex.face_vertices)) return s.face_edges;
  own = detail::complex_edges(s.complex.face_offsets, s.complex.face_vertices);
  return own;
}

std::vector<double> face_areas(const MedialComplex& m) {
  std::vector<double> area(static_cast<std::size_t>(m.face_count()), 0.0);
  tbb::parallel_for(0, m.face_count(), [&](int f) {
    const int b = m.face_offsets[static_cast<std::size_t>(f)],
              e = m.face_offsets[static_cast<std::size_t>(f) + 1];
    const Eigen::Vector3d a =
        m.vertices.row(m.face_vertices[static_cast<std::size_t>(b)]).transpose();
    for (int k = b + 1; k + 1 < e; ++k)
      area[static_cast<std::size_t>(f)] +=
          0.5 *
          (m.vertices.row(m.face_vertices[static_cast<std::size_t>(k)]).transpose() - a)
              .cross(m.vertices.row(m.face_vertices[static_cast<std::size_t>(k) + 1]).transpose() -
                     a)
              .norm();
  });
  return area;
}

double sample_spacing(const TriangleMesh& surface) {
  std::vector<double> len;
  len.reserve(static_cast<std::size_t>(surface.triangles.rows()));
  for (Eigen::Index t = 0; t < surface.triangles.rows(); ++t)
    len.push_back((surface.vertices.row(surface.triangles(t, 0)) -
                   surface.vertices.row(surface.triangles(t, 1)))
                      .norm());
  if (len.empty()) return 0;
  std::nth_element(len.begin(), len.begin() + static_cast<std::ptrdiff_t>(len.size() / 2),
                   len.end());
  return len[len.size() / 2];
}

namespace {

// Per-face values of the faces a pass kept, in their order (extract keeps the survivors in
// order, and a face's spoke angle and area are its own: the same values, not recomputed).
std::vector<double> kept_only(const std::vector<double>& per_face, const std::vector<char>& alive) {
  std::vector<double> out;
  for (std::size_t f = 0; f < per_face.size(); ++f)
    if (alive[f]) out.push_back(per_face[f]);
  return out;
}

// One collapse pass over `m` with the given removable faces and priority; `area`: m's face
// areas; `edges`: complex_edges of m's faces when the caller has them. `alive`, if given,
// receives the faces kept.
MedialComplex collapse_pass(const MedialComplex& m, const std::vector<char>& removable,
                            const std::vector<double>& priority, const std::vector<double>& area,
                            ScaffoldStats* stats, std::vector<char>* alive = nullptr,
                            const detail::ComplexEdges* edges = nullptr) {
  std::vector<std::array<int, 2>> bare = m.bare_edges;
  for (auto& e : bare)
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  std::sort(bare.begin(), bare.end());
  const detail::CollapseResult kept = detail::collapse(
      {&m.face_offsets, &m.face_vertices, &bare, m.vertex_count(), edges}, removable, &priority);
  if (stats) {
    stats->pruned_faces += kept.removed_faces;
    stats->pruned_edges += kept.removed_edges;
    for (std::size_t f = 0; f < area.size(); ++f)
      if (!kept.face_alive[f]) stats->pruned_area_mm2 += area[f];
  }
  MedialComplex out = detail::extract({&m.vertices, &m.radius, &m.vertex_samples, &m.face_offsets,
                                       &m.face_vertices, &m.generators, &m.chosen},
                                      kept);
  out.stats = m.stats;
  if (alive) *alive = kept.face_alive;
  return out;
}

// Per face, the area of its sheet (faces joined across edges with exactly two faces), from
// the faces' own areas.
std::vector<double> sheet_areas(const MedialComplex& m, const detail::ComplexEdges& e,
                                const std::vector<double>& area) {
  std::vector<int> parent(static_cast<std::size_t>(m.face_count()));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int x) { return find_root(parent, x); };
  for (std::size_t i = 0; i < e.ends.size(); ++i)
    if (e.face_count[i] == 2) {
      const auto faces = e.faces_of(static_cast<int>(i));
      parent[static_cast<std::size_t>(root(*faces.begin()))] = root(*(faces.begin() + 1));
    }
  std::vector<double> total(area.size(), 0.0), out(area.size());
  for (int f = 0; f < m.face_count(); ++f)
    total[static_cast<std::size_t>(root(f))] += area[static_cast<std::size_t>(f)];
  for (int f = 0; f < m.face_count(); ++f)
    out[static_cast<std::size_t>(f)] = total[static_cast<std::size_t>(root(f))];
  return out;
}

}  // namespace

MedialComplex prune(const MedialComplex& m, const TriangleMesh& surface,
                    const ScaffoldParams& params, ScaffoldStats* stats) {
  if (!(params.prune_angle_deg >= 0 && params.prune_angle_deg < 180))
    throw ParameterError("the pruning angle must be in [0, 180) degrees");
  if (stats) *stats = {};
  // Noise faces, by their spoke angle, least important first.
  const std::vector<double> angle = spoke_angles(m, surface);
  std::vector<char> removable(angle.size());
  for (std::size_t f = 0; f < angle.size(); ++f) removable[f] = angle[f] < params.prune_angle_deg;
  const std::vector<double> area_of_m = face_areas(m);
  std::vector<char> alive;
  const MedialComplex pruned = collapse_pass(m, removable, angle, area_of_m, stats, &alive);
  // Sheets far below the sampling (area under (20 % of a sample spacing)^2: Voronoi vertices
  // of nearly cospherical samples all but coincident or on one line, e.g. along a
  // cylinder's axis) are noise too, whatever their angle.
  const double spacing = sample_spacing(surface), tiny_area = 0.04 * spacing * spacing;
  const std::vector<double> area = kept_only(area_of_m, alive);
  if (std::none_of(area.begin(), area.end(), [&](double a) { return a < tiny_area; }))
    return pruned;
  const detail::ComplexEdges edges =
      detail::complex_edges(pruned.face_offsets, pruned.face_vertices);
  const std::vector<double> sheet_area = sheet_areas(pruned, edges, area);
  std::vector<char> tiny(sheet_area.size());
  for (std::size_t f = 0; f < tiny.size(); ++f) tiny[f] = sheet_area[f] < tiny_area;
  if (std::none_of(tiny.begin(), tiny.end(), [](char t) { return t != 0; })) return pruned;
  return collapse_pass(pruned, tiny, kept_only(angle, alive), area, stats, nullptr, &edges);
}

}  // namespace rvmedial
