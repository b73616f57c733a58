#include "medial/complex_edges.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>

#include "core/sort_short.hpp"

namespace rvmedial::detail {

ComplexEdges complex_edges(const std::vector<int>& ring_offsets, const std::vector<int>& ring) {
  ComplexEdges out;
  const std::size_t nf = ring_offsets.empty() ? 0 : ring_offsets.size() - 1;
  const std::size_t nk = ring.size();
  int nv = 0;
  for (int v : ring) nv = std::max(nv, v + 1);
  // Corner k runs from ring[k] to the next ring vertex; bucket the corners by their smaller
  // end (a counting sort), then sort each small bucket by (larger end, corner). Edge ids
  // follow (smaller end, larger end).
  std::vector<int> corner_face(nk), lower(nk), other(nk);
  std::vector<int> offsets(static_cast<std::size_t>(nv) + 1, 0);
  tbb::parallel_for(std::size_t{0}, nf, [&](std::size_t f) {
    const int b = ring_offsets[f], e = ring_offsets[f + 1];
    for (int k = b; k < e; ++k) {
      const int u = ring[static_cast<std::size_t>(k)],
                w = ring[static_cast<std::size_t>(k + 1 < e ? k + 1 : b)];
      corner_face[static_cast<std::size_t>(k)] = static_cast<int>(f);
      lower[static_cast<std::size_t>(k)] = std::min(u, w);
      other[static_cast<std::size_t>(k)] = std::max(u, w);
    }
  });
  for (int v : lower) ++offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> sorted(nk);
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < nk; ++k)
      sorted[static_cast<std::size_t>(fill[static_cast<std::size_t>(lower[k])]++)] =
          static_cast<int>(k);
  }
  // Per bucket: sort, and count its distinct edges.
  std::vector<int> edges_in(static_cast<std::size_t>(nv) + 1, 0);
  tbb::parallel_for(0, nv, [&](int v) {
    const auto b = sorted.begin() + offsets[static_cast<std::size_t>(v)],
               e = sorted.begin() + offsets[static_cast<std::size_t>(v) + 1];
    // By (larger end, corner) as one 64-bit key each (a bucket holds a few corners): the
    // same order as comparing the two, with no lookup of the larger end per comparison.
    thread_local std::vector<std::uint64_t> key;
    key.resize(static_cast<std::size_t>(e - b));
    for (std::size_t i = 0; i < key.size(); ++i)
      key[i] = (static_cast<std::uint64_t>(other[static_cast<std::size_t>(b[i])]) << 32) |
               static_cast<std::uint32_t>(b[i]);
    sort_short(key.data(), key.data() + key.size());
    for (std::size_t i = 0; i < key.size(); ++i) b[i] = static_cast<int>(key[i] & 0xffffffffu);
    int n = 0;
    for (auto it = b; it != e; ++it)
      n += it == b ||
           other[static_cast<std::size_t>(*it)] != other[static_cast<std::size_t>(*(it - 1))];
    edges_in[static_cast<std::size_t>(v) + 1] = n;
  });
  std::partial_sum(edges_in.begin(), edges_in.end(), edges_in.begin());
  const auto ne = static_cast<std::size_t>(edges_in.back());
  out.edge_of_corner.assign(nk, -1);
  out.face_count.assign(ne, 0);
  out.ends.resize(ne);
  // Faces per edge: a face that uses an edge twice counts once.
  tbb::parallel_for(0, nv, [&](int v) {
    int edge = edges_in[static_cast<std::size_t>(v)] - 1;
    int last_face = -1;
    for (int i = offsets[static_cast<std::size_t>(v)]; i < offsets[static_cast<std::size_t>(v) + 1];
         ++i) {
      const int k = sorted[static_cast<std::size_t>(i)];
      if (i == offsets[static_cast<std::size_t>(v)] ||
          other[static_cast<std::size_t>(k)] !=
              other[static_cast<std::size_t>(sorted[static_cast<std::size_t>(i) - 1])]) {
        ++edge;
        out.ends[static_cast<std::size_t>(edge)] = {v, other[static_cast<std::size_t>(k)]};
        last_face = -1;
      }
      out.edge_of_corner[static_cast<std::size_t>(k)] = edge;
      if (corner_face[static_cast<std::size_t>(k)] != last_face) {
        ++out.face_count[static_cast<std::size_t>(edge)];
        last_face = corner_face[static_cast<std::size_t>(k)];
      }
    }
  });
  out.face_offsets.assign(ne + 1, 0);
  std::partial_sum(out.face_count.begin(), out.face_count.end(), out.face_offsets.begin() + 1);
  out.faces.resize(static_cast<std::size_t>(out.face_offsets.back()));
  tbb::parallel_for(0, nv, [&](int v) {
    int edge = edges_in[static_cast<std::size_t>(v)] - 1, pos = 0, last_face = -1;
    for (int i = offsets[static_cast<std::size_t>(v)]; i < offsets[static_cast<std::size_t>(v) + 1];
         ++i) {
      const int k = sorted[static_cast<std::size_t>(i)];
      if (out.edge_of_corner[static_cast<std::size_t>(k)] != edge) {
        edge = out.edge_of_corner[static_cast<std::size_t>(k)];
        pos = out.face_offsets[static_cast<std::size_t>(edge)];
        last_face = -1;
      }
      if (corner_face[static_cast<std::size_t>(k)] != last_face) {
        out.faces[static_cast<std::size_t>(pos++)] = corner_face[static_cast<std::size_t>(k)];
        last_face = corner_face[static_cast<std::size_t>(k)];
      }
    }
  });
  return out;
}

ComplexEdges complex_edges(const std::vector<int>& ring_offsets, const std::vector<int>& ring,
                           const std::vector<std::array<int, 2>>& all_edges) {
  ComplexEdges out;
  const std::size_t nf = ring_offsets.empty() ? 0 : ring_offsets.size() - 1;
  const std::size_t nk = ring.size(), na = all_edges.size();
  int nv = 0;
  for (const auto& e : all_edges) nv = std::max(nv, e[1] + 1);
  // The listed edges by smaller end.
  std::vector<int> first(static_cast<std::size_t>(nv) + 1, 0);
  for (const auto& e : all_edges) ++first[static_cast<std::size_t>(e[0]) + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  // Per corner, its listed edge; per listed edge, the faces on it (a face that uses an edge
  // twice counts once).
  std::vector<int> listed(nk, -1), count(na, 0);
  std::vector<char> first_in_face(nk, 0);  // the corner's edge is not on an earlier corner
  bool missing = false;
  tbb::parallel_for(std::size_t{0}, nf, [&](std::size_t f) {
    const int b = ring_offsets[f], e = ring_offsets[f + 1];
    for (int k = b; k < e; ++k) {
      const int u = ring[static_cast<std::size_t>(k)],
                w = ring[static_cast<std::size_t>(k + 1 < e ? k + 1 : b)];
      const int lo = std::min(u, w), hi = std::max(u, w);
      int id = -1;
      if (lo >= 0 && lo < nv)
        for (int i = first[static_cast<std::size_t>(lo)];
             i < first[static_cast<std::size_t>(lo) + 1] && id < 0; ++i)
          if (all_edges[static_cast<std::size_t>(i)][1] == hi) id = i;
      if (id < 0) {
        __atomic_store_n(&missing, true, __ATOMIC_RELAXED);
        return;
      }
      listed[static_cast<std::size_t>(k)] = id;
      bool again = false;
      for (int j = b; j < k && !again; ++j) again = listed[static_cast<std::size_t>(j)] == id;
      if (again) continue;
      first_in_face[static_cast<std::size_t>(k)] = 1;
      __atomic_fetch_add(&count[static_cast<std::size_t>(id)], 1, __ATOMIC_RELAXED);
    }
  });
  if (missing) throw std::logic_error("complex_edges: a ring edge is not in the edge list");
  // Edge ids: the used listed edges, in list order.
  std::vector<int> id_of(na, -1);
  int ne = 0;
  for (std::size_t i = 0; i < na; ++i)
    if (count[i] > 0) id_of[i] = ne++;
  out.ends.resize(static_cast<std::size_t>(ne));
  out.face_count.resize(static_cast<std::size_t>(ne));
  tbb::parallel_for(std::size_t{0}, na, [&](std::size_t i) {
    if (id_of[i] < 0) return;
    out.ends[static_cast<std::size_t>(id_of[i])] = all_edges[i];
    out.face_count[static_cast<std::size_t>(id_of[i])] = count[i];
  });
  out.edge_of_corner.resize(nk);
  tbb::parallel_for(std::size_t{0}, nk, [&](std::size_t k) {
    out.edge_of_corner[k] = id_of[static_cast<std::size_t>(listed[k])];
  });
  out.face_offsets.assign(static_cast<std::size_t>(ne) + 1, 0);
  std::partial_sum(out.face_count.begin(), out.face_count.end(), out.face_offsets.begin() + 1);
  out.faces.resize(static_cast<std::size_t>(out.face_offsets.back()));
  // Faces per edge in increasing order: filled in any order, then each short list sorted.
  std::vector<int> fill(out.face_offsets.begin(), out.face_offsets.end() - 1);
  tbb::parallel_for(std::size_t{0}, nf, [&](std::size_t f) {
    const int b = ring_offsets[f], e = ring_offsets[f + 1];
    for (int k = b; k < e; ++k)
      if (first_in_face[static_cast<std::size_t>(k)])
        out.faces[static_cast<std::size_t>(__atomic_fetch_add(
            &fill[static_cast<std::size_t>(out.edge_of_corner[static_cast<std::size_t>(k)])], 1,
            __ATOMIC_RELAXED))] = static_cast<int>(f);
  });
  tbb::parallel_for(0, ne, [&](int edge) {
    std::sort(out.faces.begin() + out.face_offsets[static_cast<std::size_t>(edge)],
              out.faces.begin() + out.face_offsets[static_cast<std::size_t>(edge) + 1]);
  });
  return out;
}

}  // namespace rvmedial::detail
