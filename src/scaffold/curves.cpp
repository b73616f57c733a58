#include "scaffold/curves.hpp"
#include "core/union_find.hpp"

#include <numeric>

namespace rvmedial::detail {

namespace {

bool is_junction(PointKind k) {
  return k == PointKind::A1A3 || k == PointKind::A14;
}

void trace_kind(Scaffold& s, EdgeKind kind) {
  const MedialComplex& c = s.complex;
  const auto nv = static_cast<std::size_t>(c.vertex_count());
  std::vector<int> offsets(nv + 1, 0);
  for (std::size_t i = 0; i < s.edges.size(); ++i)
    if (s.edge_kind[i] == kind && !inside_junction(s, static_cast<int>(i)))
      for (int v : s.edges[i]) ++offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> at(static_cast<std::size_t>(offsets.back()));
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t i = 0; i < s.edges.size(); ++i)
      if (s.edge_kind[i] == kind && !inside_junction(s, static_cast<int>(i)))
        for (int v : s.edges[i])
          at[static_cast<std::size_t>(fill[static_cast<std::size_t>(v)]++)] = static_cast<int>(i);
  }
  auto degree = [&](int v) {
    return offsets[static_cast<std::size_t>(v) + 1] - offsets[static_cast<std::size_t>(v)];
  };
  auto cut = [&](int v) {
    return s.vertex_point[static_cast<std::size_t>(v)] >= 0 || degree(v) != 2;
  };
  auto other_end = [&](int e, int v) {
    const auto& ends = s.edges[static_cast<std::size_t>(e)];
    return ends[0] == v ? ends[1] : ends[0];
  };
  auto length = [&](int a, int b) { return (c.vertices.row(a) - c.vertices.row(b)).norm(); };
  // Walks from vertex v along edge e until a cut vertex (or back to the start of a loop).
  auto walk = [&](int v, int e, bool closed) {
    ScaffoldCurve curve;
    curve.kind = kind;
    curve.closed = closed;
    curve.vertices.push_back(v);
    const int id = static_cast<int>(s.curves.size());
    for (int cur = v;;) {
      s.edge_curve[static_cast<std::size_t>(e)] = id;
      const int next = other_end(e, cur);
      curve.length_mm += length(cur, next);
      if (closed ? next == v : cut(next)) {
        if (!closed) curve.vertices.push_back(next);
        break;
      }
      curve.vertices.push_back(next);
      int step = -1;
      for (int k = offsets[static_cast<std::size_t>(next)];
           k < offsets[static_cast<std::size_t>(next) + 1]; ++k)
        if (at[static_cast<std::size_t>(k)] != e &&
            s.edge_curve[static_cast<std::size_t>(at[static_cast<std::size_t>(k)])] < 0)
          step = at[static_cast<std::size_t>(k)];
      if (step < 0) break;  // cannot happen: next has two edges of the kind
      cur = next;
      e = step;
    }
    if (!closed)
      curve.end_points = {s.vertex_point[static_cast<std::size_t>(curve.vertices.front())],
                          s.vertex_point[static_cast<std::size_t>(curve.vertices.back())]};
    for (int p : curve.end_points)
      if (p >= 0) s.points[static_cast<std::size_t>(p)].curves.push_back(id);
    s.curves.push_back(std::move(curve));
  };
  for (int v = 0; v < static_cast<int>(nv); ++v) {
    if (!cut(v)) continue;
    for (int k = offsets[static_cast<std::size_t>(v)]; k < offsets[static_cast<std::size_t>(v) + 1];
         ++k)
      if (s.edge_curve[static_cast<std::size_t>(at[static_cast<std::size_t>(k)])] < 0)
        walk(v, at[static_cast<std::size_t>(k)], false);
  }
  for (std::size_t e = 0; e < s.edges.size(); ++e)
    if (s.edge_kind[e] == kind && s.edge_curve[e] < 0 && !inside_junction(s, static_cast<int>(e)))
      walk(s.edges[e][0], static_cast<int>(e), true);
}

}  // namespace

bool inside_junction(const Scaffold& s, int edge) {
  const auto& e = s.edges[static_cast<std::size_t>(edge)];
  const int p = s.vertex_point[static_cast<std::size_t>(e[0])];
  return p >= 0 && p == s.vertex_point[static_cast<std::size_t>(e[1])];
}

void find_junctions(Scaffold& s, double radius) {
  const MedialComplex& c = s.complex;
  const int nv = c.vertex_count();
  std::vector<int> offsets(static_cast<std::size_t>(nv) + 1, 0),
      seam(static_cast<std::size_t>(nv), 0);
  for (std::size_t i = 0; i < s.edges.size(); ++i)
    for (int v : s.edges[i]) {
      ++offsets[static_cast<std::size_t>(v) + 1];
      seam[static_cast<std::size_t>(v)] += s.edge_kind[i] == EdgeKind::Seam;
    }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> at(static_cast<std::size_t>(offsets.back()));
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (const auto& e : s.edges) {
      at[static_cast<std::size_t>(fill[static_cast<std::size_t>(e[0])]++)] = e[1];
      at[static_cast<std::size_t>(fill[static_cast<std::size_t>(e[1])]++)] = e[0];
    }
  }
  // Each junction vertex's cluster: the vertices reachable along edges within `radius` of
  // it. A vertex in two clusters joins them.
  std::vector<int> parent(static_cast<std::size_t>(nv)), owner(static_cast<std::size_t>(nv), -1),
      stamp(static_cast<std::size_t>(nv), -1), queue;
  std::iota(parent.begin(), parent.end(), 0);
  for (int j = 0; j < nv; ++j) {
    if (!is_junction(s.vertex_kind[static_cast<std::size_t>(j)])) continue;
    queue.assign(1, j);
    stamp[static_cast<std::size_t>(j)] = j;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int v = queue[head];
      int& o = owner[static_cast<std::size_t>(v)];
      if (o < 0)
        o = j;
      else
        parent[static_cast<std::size_t>(find_root(parent, o))] = find_root(parent, j);
      for (int k = offsets[static_cast<std::size_t>(v)];
           k < offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        const int w = at[static_cast<std::size_t>(k)];
        if (stamp[static_cast<std::size_t>(w)] == j ||
            (c.vertices.row(w) - c.vertices.row(j)).norm() > radius)
          continue;
        stamp[static_cast<std::size_t>(w)] = j;
        queue.push_back(w);
      }
    }
  }
  // One point per group, numbered in order of its first junction vertex; its vertex is the
  // junction vertex with the most seam edges.
  std::vector<int> point_of_root(static_cast<std::size_t>(nv), -1);
  s.vertex_point.assign(static_cast<std::size_t>(nv), -1);
  for (int j = 0; j < nv; ++j) {
    if (!is_junction(s.vertex_kind[static_cast<std::size_t>(j)])) continue;
    int& id = point_of_root[static_cast<std::size_t>(find_root(parent, j))];
    if (id < 0) {
      id = static_cast<int>(s.points.size());
      s.points.emplace_back();
      s.points.back().vertex = j;
      s.points.back().kind = PointKind::A1A3;
    }
    ScaffoldPoint& p = s.points[static_cast<std::size_t>(id)];
    if (s.vertex_kind[static_cast<std::size_t>(j)] == PointKind::A14) p.kind = PointKind::A14;
    if (seam[static_cast<std::size_t>(j)] > seam[static_cast<std::size_t>(p.vertex)]) p.vertex = j;
  }
  for (int v = 0; v < nv; ++v) {
    if (owner[static_cast<std::size_t>(v)] < 0) continue;
    const int id = point_of_root[static_cast<std::size_t>(
        find_root(parent, owner[static_cast<std::size_t>(v)]))];
    s.vertex_point[static_cast<std::size_t>(v)] = id;
    s.points[static_cast<std::size_t>(id)].members.push_back(v);
  }
  for (ScaffoldPoint& p : s.points) {
    p.position = c.vertices.row(p.vertex).transpose();
    p.radius = c.radius[static_cast<std::size_t>(p.vertex)];
    for (int v : p.members)
      if (v != p.vertex && is_junction(s.vertex_kind[static_cast<std::size_t>(v)]))
        s.vertex_kind[static_cast<std::size_t>(v)] = PointKind::Seam;
    s.vertex_kind[static_cast<std::size_t>(p.vertex)] = p.kind;
  }
}

void trace_curves(Scaffold& s) {
  s.edge_curve.assign(s.edges.size(), -1);
  trace_kind(s, EdgeKind::Rim);
  trace_kind(s, EdgeKind::Seam);
}

}  // namespace rvmedial::detail
