// Internal: the edges of a polygon complex given as rings (CSR), with their faces.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace rvmedial::detail {

struct ComplexEdges {
  std::vector<int> edge_of_corner;  // per ring corner k: edge (ring[k], ring[k+1 cyclic])
  std::vector<int> face_count;      // per edge: faces using it
  std::vector<int> face_offsets;    // per edge: faces in faces[face_offsets[e] .. [e+1])
  std::vector<int> faces;
  std::vector<std::array<int, 2>> ends;  // per edge: its two vertices, smaller first

  struct Range {
    const int* b;
    const int* e;
    const int* begin() const { return b; }
    const int* end() const { return e; }
  };
  Range faces_of(int edge) const {
    return {faces.data() + face_offsets[static_cast<std::size_t>(edge)],
            faces.data() + face_offsets[static_cast<std::size_t>(edge) + 1]};
  }
};

// Whether `e` can be the edges of the rings `ring` (a cheap check of a cached result).
inline bool fits(const ComplexEdges& e, const std::vector<int>& ring) {
  return e.edge_of_corner.size() == ring.size() && e.face_count.size() == e.ends.size();
}

// Edges numbered in order of (smaller vertex, larger vertex). O(corners), parallel.
ComplexEdges complex_edges(const std::vector<int>& ring_offsets, const std::vector<int>& ring);

// The same, given a sorted, duplicate-free list of edges (smaller vertex first) that holds
// every ring edge, such as the inner Voronoi diagram's: each corner's edge is then looked up,
// not sorted for, and every step runs in parallel. Throws std::logic_error when a ring edge is
// missing from the list.
ComplexEdges complex_edges(const std::vector<int>& ring_offsets, const std::vector<int>& ring,
                           const std::vector<std::array<int, 2>>& all_edges);

}  // namespace rvmedial::detail
