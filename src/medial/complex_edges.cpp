#include "medial/complex_edges.hpp"

#include <algorithm>
#include <array>

namespace rvmedial::detail {

ComplexEdges complex_edges(const std::vector<int>& ring_offsets, const std::vector<int>& ring) {
  ComplexEdges out;
  const std::size_t nf = ring_offsets.empty() ? 0 : ring_offsets.size() - 1;
  struct Corner {
    std::uint64_t key;
    int corner, face;
  };
  std::vector<Corner> corners;
  corners.reserve(ring.size());
  for (std::size_t f = 0; f < nf; ++f) {
    const int b = ring_offsets[f], e = ring_offsets[f + 1];
    for (int k = b; k < e; ++k) {
      const int u = ring[static_cast<std::size_t>(k)],
                w = ring[static_cast<std::size_t>(k + 1 < e ? k + 1 : b)];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(u, w)) << 32) |
                                static_cast<std::uint32_t>(std::max(u, w));
      corners.push_back({key, k, static_cast<int>(f)});
    }
  }
  std::sort(corners.begin(), corners.end(), [](const Corner& a, const Corner& b) {
    return a.key != b.key ? a.key < b.key : a.corner < b.corner;
  });
  out.edge_of_corner.assign(ring.size(), -1);
  out.face_offsets.assign(1, 0);
  for (std::size_t i = 0; i < corners.size();) {
    std::size_t j = i;
    const int edge = static_cast<int>(out.face_count.size());
    int last_face = -1, n = 0;
    while (j < corners.size() && corners[j].key == corners[i].key) {
      out.edge_of_corner[static_cast<std::size_t>(corners[j].corner)] = edge;
      if (corners[j].face != last_face) {  // a face that uses an edge twice counts once
        out.faces.push_back(corners[j].face);
        last_face = corners[j].face;
        ++n;
      }
      ++j;
    }
    out.face_count.push_back(n);
    out.face_offsets.push_back(static_cast<int>(out.faces.size()));
    out.ends.push_back(
        {static_cast<int>(corners[i].key >> 32), static_cast<int>(corners[i].key & 0xffffffffu)});
    i = j;
  }
  return out;
}

}  // namespace rvmedial::detail
