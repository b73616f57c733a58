// Homotopy-keeping collapse of a polygon complex, shared by the medial stage's peel and the
// scaffold stage's pruning; and the extraction of what remains as a MedialComplex.
#pragma once
#include <array>
#include <vector>

#include "medial/complex_edges.hpp"
#include "medial/medial.hpp"

namespace rvmedial::detail {

// The complex to collapse: polygon faces as rings (CSR), plus edges that may bound no face
// (those that are face edges too are ignored), over vertices 0 .. vertex_count-1.
struct CollapseInput {
  const std::vector<int>* ring_offsets = nullptr;
  const std::vector<int>* ring = nullptr;
  const std::vector<std::array<int, 2>>* extra_edges = nullptr;  // smaller id first, sorted
  int vertex_count = 0;
  // complex_edges(*ring_offsets, *ring) when the caller has it (computed otherwise).
  const ComplexEdges* face_edges = nullptr;
};

struct CollapseResult {
  std::vector<char> face_alive;                // per face
  std::vector<std::array<int, 2>> bare_edges;  // surviving edges on no face
  std::vector<char> vertex_alive;              // per vertex: not removed with a hair
  int removed_faces = 0;
  int removed_edges = 0;  // edges removed with no face left on them (hairs)
};

// Elementary collapses, which keep the homotopy type: a face with `removable` set and a
// free edge (no other face on it) goes with that edge; an edge on no face with a free vertex
// (no other edge at it) goes with that vertex. Repeats until neither is left. Faces are taken
// first in index order (FIFO), or, when `priority` is given, lowest priority first (ties by
// index): with an importance as priority the least important part erodes first.
CollapseResult collapse(const CollapseInput& in, const std::vector<char>& removable,
                        const std::vector<double>* priority = nullptr);

// Source arrays of a complex to extract from (a MedialComplex, or the inner Voronoi diagram).
struct ComplexSource {
  const RowMatrix3d* vertices = nullptr;
  const std::vector<double>* radius = nullptr;
  const std::vector<std::array<int, 4>>* vertex_samples = nullptr;
  const std::vector<int>* face_offsets = nullptr;
  const std::vector<int>* face_vertices = nullptr;
  const std::vector<std::array<int, 2>>* generators = nullptr;
  const std::vector<char>* chosen = nullptr;
};

// The surviving faces, bare edges and isolated vertices (surviving vertices on neither:
// what a contractible part with nothing to keep collapsed to, e.g. the centre of samples
// all on one sphere) as a MedialComplex; vertices are renumbered in order of first use
// (faces, then bare edges, then isolated vertices).
// `vertex_map`, when given, receives the new id of every source vertex (-1 if dropped).
MedialComplex extract(const ComplexSource& source, const CollapseResult& kept,
                      std::vector<int>* vertex_map = nullptr);

}  // namespace rvmedial::detail
