#include "medial/medial.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/union_find.hpp"
#include "medial/collapse.hpp"
#include "medial/complex_edges.hpp"

namespace rvmedial {

namespace {

// Angle condition at one end: pq makes more than theta with every umbrella facet's plane,
// i.e. |u . n| > sin(theta) for the unit direction u and every umbrella normal n.
bool steep_at(const InnerVoronoi& v, int p, const Eigen::Vector3d& u, double sin_theta) {
  const int begin = v.umbrella_offsets[static_cast<std::size_t>(p)],
            end = v.umbrella_offsets[static_cast<std::size_t>(p) + 1];
  if (begin == end) return false;
  for (int k = begin; k < end; ++k)
    if (std::abs(u.dot(v.umbrella_normals.row(k).transpose())) <= sin_theta) return false;
  return true;
}

// 1 chosen by the angle condition, 2 by the ratio condition only, 0 not chosen, per facet.
void select(const InnerVoronoi& v, const TriangleMesh& surface, const MedialParams& params,
            std::vector<char>& chosen) {
  const double sin_theta = std::sin(params.theta_deg * M_PI / 180.0);
  tbb::parallel_for(0, v.facet_count(), [&](int f) {
    const auto [p, q] = v.generators[static_cast<std::size_t>(f)];
    const Eigen::Vector3d d =
        surface.vertices.row(q).transpose() - surface.vertices.row(p).transpose();
    const double len = d.norm();
    const Eigen::Vector3d u = d / len;
    if (steep_at(v, p, u, sin_theta) && steep_at(v, q, u, sin_theta))
      chosen[static_cast<std::size_t>(f)] = 1;
    else if (len > params.rho * v.umbrella_radius[static_cast<std::size_t>(p)] &&
             len > params.rho * v.umbrella_radius[static_cast<std::size_t>(q)])
      chosen[static_cast<std::size_t>(f)] = 2;
  });
}

}  // namespace

MedialComplex medial(const InnerVoronoi& v, const TriangleMesh& surface,
                     const MedialParams& params) {
  if (!(params.theta_deg > 0 && params.theta_deg < 90))
    throw ParameterError("theta must be between 0 and 90 degrees");
  if (!(params.rho > 0)) throw ParameterError("rho must be > 0");
  const int nf = v.facet_count();
  MedialStats stats;
  stats.inner_facets = nf;

  // The facets chosen, and the complex's edges (for the peel) meanwhile: they do not depend on the
  // choice.
  std::vector<char> chosen(static_cast<std::size_t>(nf), 0);
  detail::ComplexEdges face_edges;
  tbb::parallel_invoke([&] { face_edges = detail::complex_edges(v.ring_offsets, v.ring, v.edges); },
                       [&] { select(v, surface, params, chosen); });
  stats.chosen_angle = static_cast<int>(std::count(chosen.begin(), chosen.end(), 1));
  stats.chosen_ratio = static_cast<int>(std::count(chosen.begin(), chosen.end(), 2));
  for (char& c : chosen) c = c != 0;

  // The peel, on the whole inner Voronoi complex (vertices, edges, facets): elementary
  // collapses keep the homotopy type. An unchosen facet with a free edge (no other facet on
  // it) goes with that edge; an edge on no facet with a free vertex (no other edge at it)
  // goes with that vertex. Repeat until neither is left.
  std::vector<char> removable(chosen.size());
  for (std::size_t f = 0; f < chosen.size(); ++f) removable[f] = !chosen[f];
  const detail::CollapseResult kept = detail::collapse(
      {&v.ring_offsets, &v.ring, &v.edges, static_cast<int>(v.vertices.rows()), &face_edges},
      removable);
  MedialComplex out = detail::extract(
      {&v.vertices, &v.radius, &v.vertex_samples, &v.ring_offsets, &v.ring, &v.generators, &chosen},
      kept);
  out.stats = stats;
  out.stats.peeled = kept.removed_faces;
  out.stats.kept_for_topology =
      static_cast<int>(std::count(out.chosen.begin(), out.chosen.end(), char{0}));
  return out;
}

TriangleMesh triangulate(const MedialComplex& c, std::vector<int>* triangle_face) {
  TriangleMesh m;
  m.vertices = c.vertices;
  Eigen::Index nt = 0;
  for (int f = 0; f < c.face_count(); ++f)
    nt += c.face_offsets[static_cast<std::size_t>(f) + 1] -
          c.face_offsets[static_cast<std::size_t>(f)] - 2;
  m.triangles.resize(nt, 3);
  if (triangle_face) triangle_face->clear();
  Eigen::Index t = 0;
  for (int f = 0; f < c.face_count(); ++f) {
    const int b = c.face_offsets[static_cast<std::size_t>(f)],
              e = c.face_offsets[static_cast<std::size_t>(f) + 1];
    for (int k = b + 1; k + 1 < e; ++k) {
      m.triangles.row(t++) << c.face_vertices[static_cast<std::size_t>(b)],
          c.face_vertices[static_cast<std::size_t>(k)],
          c.face_vertices[static_cast<std::size_t>(k) + 1];
      if (triangle_face) triangle_face->push_back(f);
    }
  }
  return m;
}

ComplexTopology topology(const MedialComplex& c, const detail::ComplexEdges* given) {
  ComplexTopology t;
  const bool use_given = given && detail::fits(*given, c.face_vertices);
  detail::ComplexEdges own;
  if (!use_given) own = detail::complex_edges(c.face_offsets, c.face_vertices);
  const detail::ComplexEdges& edges = use_given ? *given : own;
  t.faces = c.face_count();
  t.edges = static_cast<int>(edges.face_count.size() + c.bare_edges.size());
  t.bare_edges = static_cast<int>(c.bare_edges.size());
  for (int n : edges.face_count) ++t.edges_by_face_count[std::min(n, 4) - 1];
  std::vector<int> parent(static_cast<std::size_t>(c.vertex_count()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) { return find_root(parent, x); };
  std::vector<char> used(static_cast<std::size_t>(c.vertex_count()), 0);
  for (int f = 0; f < c.face_count(); ++f) {
    const int b = c.face_offsets[static_cast<std::size_t>(f)],
              e = c.face_offsets[static_cast<std::size_t>(f) + 1];
    for (int k = b; k < e; ++k) {
      used[static_cast<std::size_t>(c.face_vertices[static_cast<std::size_t>(k)])] = 1;
      parent[static_cast<std::size_t>(find(c.face_vertices[static_cast<std::size_t>(k)]))] =
          find(c.face_vertices[static_cast<std::size_t>(b)]);
    }
  }
  for (const auto& e : c.bare_edges) {
    used[static_cast<std::size_t>(e[0])] = used[static_cast<std::size_t>(e[1])] = 1;
    parent[static_cast<std::size_t>(find(e[0]))] = find(e[1]);
  }
  for (int i : c.isolated_vertices) used[static_cast<std::size_t>(i)] = 1;
  for (int i = 0; i < c.vertex_count(); ++i) {
    t.vertices += used[static_cast<std::size_t>(i)];
    if (used[static_cast<std::size_t>(i)] && find(i) == i) ++t.components;
  }
  t.euler_characteristic = t.vertices - t.edges + t.faces;
  return t;
}

}  // namespace rvmedial
