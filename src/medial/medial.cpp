#include "medial/medial.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numeric>

#include "core/error.hpp"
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

}  // namespace

MedialComplex medial(const InnerVoronoi& v, const TriangleMesh& surface,
                     const MedialParams& params) {
  if (!(params.theta_deg > 0 && params.theta_deg < 90))
    throw ParameterError("theta must be between 0 and 90 degrees");
  if (!(params.rho > 0)) throw ParameterError("rho must be > 0");
  const int nf = v.facet_count();
  const double sin_theta = std::sin(params.theta_deg * M_PI / 180.0);
  MedialComplex out;
  out.stats.inner_facets = nf;

  // 1 chosen by the angle condition, 2 by the ratio condition only, 0 not chosen.
  std::vector<char> chosen(static_cast<std::size_t>(nf), 0);
  tbb::parallel_for(0, nf, [&](int f) {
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
  out.stats.chosen_angle = static_cast<int>(std::count(chosen.begin(), chosen.end(), 1));
  out.stats.chosen_ratio = static_cast<int>(std::count(chosen.begin(), chosen.end(), 2));
  for (char& c : chosen) c = c != 0;

  // The peel, on the whole inner Voronoi complex (vertices, edges, facets): elementary
  // collapses keep the homotopy type. An unchosen facet with a free edge (no other facet on
  // it) goes with that edge; an edge on no facet with a free vertex (no other edge at it)
  // goes with that vertex. Repeat until neither is left.
  const detail::ComplexEdges edges = detail::complex_edges(v.ring_offsets, v.ring);
  const int ne_faces = static_cast<int>(edges.ends.size());
  std::vector<std::array<int, 2>> all_edges = edges.ends;  // facet edges, then bare edges
  {
    std::size_t k = 0;
    for (const auto& e : v.edges) {
      while (k < edges.ends.size() && edges.ends[k] < e) ++k;
      if (k == edges.ends.size() || edges.ends[k] != e) all_edges.push_back(e);
    }
  }
  const int ne = static_cast<int>(all_edges.size());
  std::vector<int> count(static_cast<std::size_t>(ne), 0);
  std::copy(edges.face_count.begin(), edges.face_count.end(), count.begin());
  std::vector<char> edge_alive(static_cast<std::size_t>(ne), 1);
  const auto nv = static_cast<std::size_t>(v.vertices.rows());
  std::vector<int> degree(nv, 0);
  for (const auto& e : all_edges)
    for (int end : e) ++degree[static_cast<std::size_t>(end)];
  std::vector<int> vertex_edge_offsets(nv + 1, 0), vertex_edges(2 * all_edges.size());
  std::partial_sum(degree.begin(), degree.end(), vertex_edge_offsets.begin() + 1);
  {
    std::vector<int> fill(vertex_edge_offsets.begin(), vertex_edge_offsets.end() - 1);
    for (int e = 0; e < ne; ++e)
      for (int end : all_edges[static_cast<std::size_t>(e)])
        vertex_edges[static_cast<std::size_t>(fill[static_cast<std::size_t>(end)]++)] = e;
  }
  std::vector<char> alive(static_cast<std::size_t>(nf), 1);
  std::vector<char> vertex_alive(static_cast<std::size_t>(v.vertices.rows()), 1);
  auto corners = [&](int f) {
    return std::make_pair(v.ring_offsets[static_cast<std::size_t>(f)],
                          v.ring_offsets[static_cast<std::size_t>(f) + 1]);
  };
  auto free_edge_of = [&](int f) {
    const auto [b, e] = corners(f);
    for (int k = b; k < e; ++k) {
      const int edge = edges.edge_of_corner[static_cast<std::size_t>(k)];
      if (edge_alive[static_cast<std::size_t>(edge)] && count[static_cast<std::size_t>(edge)] == 1)
        return edge;
    }
    return -1;
  };
  std::deque<int> face_queue, edge_queue;  // edge_queue: bare edges that may have a free vertex
  for (int f = 0; f < nf; ++f)
    if (!chosen[static_cast<std::size_t>(f)] && free_edge_of(f) >= 0) face_queue.push_back(f);
  for (int e = ne_faces; e < ne; ++e) edge_queue.push_back(e);
  auto remove_edge = [&](int e) {
    edge_alive[static_cast<std::size_t>(e)] = 0;
    for (int end : all_edges[static_cast<std::size_t>(e)])
      if (--degree[static_cast<std::size_t>(end)] == 1)
        for (int k = vertex_edge_offsets[static_cast<std::size_t>(end)];
             k < vertex_edge_offsets[static_cast<std::size_t>(end) + 1]; ++k)
          if (edge_alive[static_cast<std::size_t>(vertex_edges[static_cast<std::size_t>(k)])])
            edge_queue.push_back(vertex_edges[static_cast<std::size_t>(k)]);
  };
  while (!face_queue.empty() || !edge_queue.empty()) {
    if (!face_queue.empty()) {
      const int f = face_queue.front();
      face_queue.pop_front();
      if (!alive[static_cast<std::size_t>(f)]) continue;
      const int free = free_edge_of(f);
      if (free < 0) continue;
      alive[static_cast<std::size_t>(f)] = 0;
      ++out.stats.peeled;
      const auto [b, e] = corners(f);
      for (int k = b; k < e; ++k) {
        const int edge = edges.edge_of_corner[static_cast<std::size_t>(k)];
        const int left = --count[static_cast<std::size_t>(edge)];
        if (edge == free) continue;
        if (left == 1) {
          for (int g : edges.faces_of(edge))
            if (alive[static_cast<std::size_t>(g)] && !chosen[static_cast<std::size_t>(g)])
              face_queue.push_back(g);
        } else if (left == 0) {
          edge_queue.push_back(edge);
        }
      }
      remove_edge(free);
      continue;
    }
    const int e = edge_queue.front();
    edge_queue.pop_front();
    if (!edge_alive[static_cast<std::size_t>(e)] || count[static_cast<std::size_t>(e)] != 0)
      continue;
    const auto& ends = all_edges[static_cast<std::size_t>(e)];
    for (int end : {ends[1], ends[0]})
      if (degree[static_cast<std::size_t>(end)] == 1) {
        vertex_alive[static_cast<std::size_t>(end)] = 0;
        remove_edge(e);
        break;
      }
  }
  std::vector<std::array<int, 2>> bare;
  for (int e = 0; e < ne; ++e)
    if (edge_alive[static_cast<std::size_t>(e)] && count[static_cast<std::size_t>(e)] == 0)
      bare.push_back(all_edges[static_cast<std::size_t>(e)]);

  // Compact: vertices used by the remaining facets, in order of first use.
  std::vector<int> remap(static_cast<std::size_t>(v.vertices.rows()), -1);
  std::vector<int> kept_vertices;
  out.face_offsets.assign(1, 0);
  for (int f = 0; f < nf; ++f) {
    if (!alive[static_cast<std::size_t>(f)]) continue;
    for (int k = v.ring_offsets[static_cast<std::size_t>(f)];
         k < v.ring_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
      const int old = v.ring[static_cast<std::size_t>(k)];
      if (remap[static_cast<std::size_t>(old)] < 0) {
        remap[static_cast<std::size_t>(old)] = static_cast<int>(kept_vertices.size());
        kept_vertices.push_back(old);
      }
      out.face_vertices.push_back(remap[static_cast<std::size_t>(old)]);
    }
    out.face_offsets.push_back(static_cast<int>(out.face_vertices.size()));
    out.generators.push_back(v.generators[static_cast<std::size_t>(f)]);
    out.chosen.push_back(chosen[static_cast<std::size_t>(f)]);
    if (!chosen[static_cast<std::size_t>(f)]) ++out.stats.kept_for_topology;
  }
  for (const auto& e : bare) {
    std::array<int, 2> mapped{};
    for (int k = 0; k < 2; ++k) {
      const int old = e[static_cast<std::size_t>(k)];
      if (remap[static_cast<std::size_t>(old)] < 0) {
        remap[static_cast<std::size_t>(old)] = static_cast<int>(kept_vertices.size());
        kept_vertices.push_back(old);
      }
      mapped[static_cast<std::size_t>(k)] = remap[static_cast<std::size_t>(old)];
    }
    out.bare_edges.push_back(mapped);
  }
  // What a contractible part collapses to when nothing of it is chosen (a ball whose samples
  // are all cospherical: the centre).
  for (int i = 0; i < static_cast<int>(v.vertices.rows()); ++i)
    if (vertex_alive[static_cast<std::size_t>(i)] && degree[static_cast<std::size_t>(i)] == 0) {
      out.isolated_vertices.push_back(static_cast<int>(kept_vertices.size()));
      kept_vertices.push_back(i);
    }
  out.vertices.resize(static_cast<Eigen::Index>(kept_vertices.size()), 3);
  out.radius.resize(kept_vertices.size());
  out.vertex_samples.resize(kept_vertices.size());
  for (std::size_t i = 0; i < kept_vertices.size(); ++i) {
    out.vertex_samples[i] = v.vertex_samples[static_cast<std::size_t>(kept_vertices[i])];
    out.vertices.row(static_cast<Eigen::Index>(i)) = v.vertices.row(kept_vertices[i]);
    out.radius[i] = v.radius[static_cast<std::size_t>(kept_vertices[i])];
  }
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

ComplexTopology topology(const MedialComplex& c) {
  ComplexTopology t;
  const detail::ComplexEdges edges = detail::complex_edges(c.face_offsets, c.face_vertices);
  t.faces = c.face_count();
  t.edges = static_cast<int>(edges.face_count.size() + c.bare_edges.size());
  t.bare_edges = static_cast<int>(c.bare_edges.size());
  for (int n : edges.face_count) ++t.edges_by_face_count[std::min(n, 4) - 1];
  std::vector<int> parent(static_cast<std::size_t>(c.vertex_count()));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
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
