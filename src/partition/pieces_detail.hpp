// Internal to the partition stage: the pieces of a subset of the faces.
#pragma once
#include <vector>

#include "medial/complex_edges.hpp"
#include "partition/partition.hpp"

namespace rvmedial::detail {

// Faces of `sheet` on edge `edge`, counted up to 3 (3: three or more). Two faces join as one
// piece only across an uncut edge that holds exactly two of their sheet's faces.
inline int sheet_faces_on(const Scaffold& s, const ComplexEdges& e, int edge, int sheet) {
  int n = 0;
  for (int f : e.faces_of(edge)) n += s.face_sheet[static_cast<std::size_t>(f)] == sheet;
  return n < 3 ? n : 3;
}

// The pieces of `faces` only (all faces when null), `edges` being every edge on them (all
// edges when null); other faces get piece -1. A trial cut needs only its sheet's pieces.
// `face_area`: face_areas(s.complex) if the caller has it (else computed here).
void build_pieces_of(const Scaffold& s, const ComplexEdges& e, Partition& p,
                     const std::vector<int>* faces, const std::vector<int>* edges,
                     const std::vector<double>* face_area = nullptr);

}  // namespace rvmedial::detail
