// Internal to the partition stage: the pieces of a subset of the faces.
#pragma once
#include <vector>

#include "medial/complex_edges.hpp"
#include "partition/partition.hpp"

namespace rvmedial::detail {

// The pieces of `faces` only (all faces when null), `edges` being every edge on them (all
// edges when null); other faces get piece -1. A trial cut needs only its sheet's pieces.
// `face_area`: face_areas(s.complex) if the caller has it (else computed here).
void build_pieces_of(const Scaffold& s, const ComplexEdges& e, Partition& p,
                     const std::vector<int>* faces, const std::vector<int>* edges,
                     const std::vector<double>* face_area = nullptr);

}  // namespace rvmedial::detail
