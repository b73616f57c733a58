#include "medial/collapse.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <deque>
#include <numeric>
#include <queue>

#include "medial/complex_edges.hpp"

namespace rvmedial::detail {

namespace {

// Faces to try, FIFO or lowest priority first.
class FaceQueue {
 public:
  explicit FaceQueue(const std::vector<double>* priority) : priority_(priority) {}
  void push(int f) {
    if (priority_)
      heap_.emplace((*priority_)[static_cast<std::size_t>(f)], f);
    else
      fifo_.push_back(f);
  }
  bool empty() const { return priority_ ? heap_.empty() : fifo_.empty(); }
  int pop() {
    if (priority_) {
      const int f = heap_.top().second;
      heap_.pop();
      return f;
    }
    const int f = fifo_.front();
    fifo_.pop_front();
    return f;
  }

 private:
  const std::vector<double>* priority_;
  std::deque<int> fifo_;
  std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>
      heap_;
};

}  // namespace

CollapseResult collapse(const CollapseInput& in, const std::vector<char>& removable,
                        const std::vector<double>* priority) {
  const std::vector<int>& offsets = *in.ring_offsets;
  const int nf = offsets.empty() ? 0 : static_cast<int>(offsets.size()) - 1;
  ComplexEdges computed;
  if (!in.face_edges) computed = complex_edges(offsets, *in.ring);
  const ComplexEdges& edges = in.face_edges ? *in.face_edges : computed;
  const int ne_faces = static_cast<int>(edges.ends.size());
  std::vector<std::array<int, 2>> all_edges = edges.ends;  // face edges, then bare edges
  if (in.extra_edges) {
    std::size_t k = 0;
    for (const auto& e : *in.extra_edges) {
      while (k < edges.ends.size() && edges.ends[k] < e) ++k;
      if (k == edges.ends.size() || edges.ends[k] != e) all_edges.push_back(e);
    }
  }
  const int ne = static_cast<int>(all_edges.size());
  const auto nv = static_cast<std::size_t>(in.vertex_count);
  std::vector<int> count(static_cast<std::size_t>(ne), 0);  // live faces on each edge
  std::copy(edges.face_count.begin(), edges.face_count.end(), count.begin());
  std::vector<char> edge_alive(static_cast<std::size_t>(ne), 1);
  std::vector<int> degree(nv, 0);  // live edges at each vertex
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
  CollapseResult out;
  out.face_alive.assign(static_cast<std::size_t>(nf), 1);
  out.vertex_alive.assign(nv, 1);
  std::vector<char>& alive = out.face_alive;

  auto free_edge_of = [&](int f) {
    for (int k = offsets[static_cast<std::size_t>(f)]; k < offsets[static_cast<std::size_t>(f) + 1];
         ++k) {
      const int edge = edges.edge_of_corner[static_cast<std::size_t>(k)];
      if (edge_alive[static_cast<std::size_t>(edge)] && count[static_cast<std::size_t>(edge)] == 1)
        return edge;
    }
    return -1;
  };
  FaceQueue faces(priority);
  std::deque<int> edge_queue;  // edges that may have lost their last face or gained a free end
  {
    std::vector<char> start(static_cast<std::size_t>(nf), 0);
    tbb::parallel_for(0, nf, [&](int f) {
      start[static_cast<std::size_t>(f)] =
          removable[static_cast<std::size_t>(f)] && free_edge_of(f) >= 0;
    });
    for (int f = 0; f < nf; ++f)
      if (start[static_cast<std::size_t>(f)]) faces.push(f);
  }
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
  while (!faces.empty() || !edge_queue.empty()) {
    if (!faces.empty()) {
      const int f = faces.pop();
      if (!alive[static_cast<std::size_t>(f)]) continue;
      const int free = free_edge_of(f);
      if (free < 0) continue;
      alive[static_cast<std::size_t>(f)] = 0;
      ++out.removed_faces;
      for (int k = offsets[static_cast<std::size_t>(f)];
           k < offsets[static_cast<std::size_t>(f) + 1]; ++k) {
        const int edge = edges.edge_of_corner[static_cast<std::size_t>(k)];
        const int left = --count[static_cast<std::size_t>(edge)];
        if (edge == free) continue;
        if (left == 1) {
          for (int g : edges.faces_of(edge))
            if (alive[static_cast<std::size_t>(g)] && removable[static_cast<std::size_t>(g)])
              faces.push(g);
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
        out.vertex_alive[static_cast<std::size_t>(end)] = 0;
        remove_edge(e);
        ++out.removed_edges;
        break;
      }
  }
  for (int e = 0; e < ne; ++e)
    if (edge_alive[static_cast<std::size_t>(e)] && count[static_cast<std::size_t>(e)] == 0)
      out.bare_edges.push_back(all_edges[static_cast<std::size_t>(e)]);
  return out;
}

MedialComplex extract(const ComplexSource& s, const CollapseResult& kept,
                      std::vector<int>* vertex_map) {
  MedialComplex out;
  const auto nv = static_cast<std::size_t>(s.vertices->rows());
  std::vector<int> remap(nv, -1), kept_vertices;
  auto use = [&](int old) {
    int& id = remap[static_cast<std::size_t>(old)];
    if (id < 0) {
      id = static_cast<int>(kept_vertices.size());
      kept_vertices.push_back(old);
    }
    return id;
  };
  out.face_offsets.assign(1, 0);
  const int nf = static_cast<int>(kept.face_alive.size());
  for (int f = 0; f < nf; ++f) {
    if (!kept.face_alive[static_cast<std::size_t>(f)]) continue;
    for (int k = (*s.face_offsets)[static_cast<std::size_t>(f)];
         k < (*s.face_offsets)[static_cast<std::size_t>(f) + 1]; ++k)
      out.face_vertices.push_back(use((*s.face_vertices)[static_cast<std::size_t>(k)]));
    out.face_offsets.push_back(static_cast<int>(out.face_vertices.size()));
    out.generators.push_back((*s.generators)[static_cast<std::size_t>(f)]);
    out.chosen.push_back(s.chosen ? (*s.chosen)[static_cast<std::size_t>(f)] : char{1});
  }
  for (const auto& e : kept.bare_edges) out.bare_edges.push_back({use(e[0]), use(e[1])});
  for (std::size_t i = 0; i < nv; ++i)
    if (kept.vertex_alive[i] && remap[i] < 0)
      out.isolated_vertices.push_back(use(static_cast<int>(i)));
  out.vertices.resize(static_cast<Eigen::Index>(kept_vertices.size()), 3);
  out.radius.resize(kept_vertices.size());
  out.vertex_samples.resize(kept_vertices.size());
  for (std::size_t i = 0; i < kept_vertices.size(); ++i) {
    const auto old = static_cast<std::size_t>(kept_vertices[i]);
    out.vertices.row(static_cast<Eigen::Index>(i)) =
        s.vertices->row(static_cast<Eigen::Index>(old));
    out.radius[i] = (*s.radius)[old];
    out.vertex_samples[i] = (*s.vertex_samples)[old];
  }
  if (vertex_map) *vertex_map = std::move(remap);
  return out;
}

}  // namespace rvmedial::detail
