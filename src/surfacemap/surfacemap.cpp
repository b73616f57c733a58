#include "surfacemap/surfacemap.hpp"

#include <algorithm>
#include <string>

#include "core/error.hpp"
#include "core/mesh_vertices.hpp"

namespace rvmedial {

SurfaceRegions surface_regions(const Scaffold& s, const Partition& part,
                               const TriangleMesh& surface, const SurfaceMapParams& params) {
  if (params.max_fill_rings < 0) throw ParameterError("max_fill_rings must be >= 0");
  if (part.face_piece.size() != static_cast<std::size_t>(s.complex.face_count()))
    throw ParameterError("surface_regions: the partition does not belong to this scaffold");
  const auto n = static_cast<std::size_t>(surface.vertices.rows());
  SurfaceRegions out;
  out.sample_piece.assign(n, -1);
  out.sample_sheet.assign(n, -1);
  out.sample_area = vertex_areas(surface);
  // The larger face wins; equal areas: the lower face index (faces in order: deterministic).
  const std::vector<double> area = face_areas(s);
  std::vector<double> best(n, -1);
  for (int f = 0; f < s.complex.face_count(); ++f)
    for (int sample : s.complex.generators[static_cast<std::size_t>(f)]) {
      const auto i = static_cast<std::size_t>(sample);
      if (i >= n)
        throw ParameterError("surface_regions: a face's generator is not a sample of this surface");
      if (area[static_cast<std::size_t>(f)] > best[i]) {
        best[i] = area[static_cast<std::size_t>(f)];
        out.sample_piece[i] = part.face_piece[static_cast<std::size_t>(f)];
      }
    }
  // Every piece owns a region: one whose faces all lost their samples to larger faces of other
  // pieces takes the generator of its largest face whose piece keeps another sample.
  std::vector<int> count(part.pieces.size(), 0);
  for (int piece : out.sample_piece)
    if (piece >= 0) ++count[static_cast<std::size_t>(piece)];
  std::vector<std::pair<double, int>> claim(part.pieces.size(), {-1.0, -1});  // (area, sample)
  for (int f = 0; f < s.complex.face_count(); ++f) {
    const auto piece = static_cast<std::size_t>(part.face_piece[static_cast<std::size_t>(f)]);
    if (count[piece] > 0) continue;
    for (int sample : s.complex.generators[static_cast<std::size_t>(f)]) {
      const int owner = out.sample_piece[static_cast<std::size_t>(sample)];
      if ((owner < 0 || count[static_cast<std::size_t>(owner)] >= 2) &&
          area[static_cast<std::size_t>(f)] > claim[piece].first)
        claim[piece] = {area[static_cast<std::size_t>(f)], sample};
    }
  }
  for (std::size_t piece = 0; piece < claim.size(); ++piece) {
    if (count[piece] > 0) continue;
    const int sample = claim[piece].second;
    const int owner = sample >= 0 ? out.sample_piece[static_cast<std::size_t>(sample)] : -1;
    if (sample < 0 || (owner >= 0 && count[static_cast<std::size_t>(owner)] < 2))
      throw InternalError("surface map: piece " + std::to_string(piece) +
                          " can own no surface sample (every generator of its faces is the last "
                          "sample of another piece): please report this with the input");
    if (owner >= 0) --count[static_cast<std::size_t>(owner)];
    out.sample_piece[static_cast<std::size_t>(sample)] = static_cast<int>(piece);
    ++count[piece];
  }
  // The rest: breadth-first from the labelled samples, in sample order, over the surface's
  // edges (an unlabelled sample takes the label of the neighbour that reaches it first).
  std::vector<int> offsets, adjacent;
  vertex_neighbours(surface, {}, offsets, adjacent);
  std::vector<int> frontier, next;
  for (std::size_t i = 0; i < n; ++i)
    if (out.sample_piece[i] >= 0) {
      frontier.push_back(static_cast<int>(i));
      ++out.generated;
    }
  for (int ring = 0; ring < params.max_fill_rings && !frontier.empty(); ++ring) {
    next.clear();
    for (int v : frontier)
      for (int k = offsets[static_cast<std::size_t>(v)];
           k < offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        const auto w = static_cast<std::size_t>(adjacent[static_cast<std::size_t>(k)]);
        if (out.sample_piece[w] >= 0) continue;
        out.sample_piece[w] = out.sample_piece[static_cast<std::size_t>(v)];
        next.push_back(static_cast<int>(w));
        ++out.filled;
      }
    frontier.swap(next);
  }
  out.piece_area.assign(part.pieces.size(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int piece = out.sample_piece[i];
    if (piece < 0) continue;
    out.sample_sheet[i] = part.pieces[static_cast<std::size_t>(piece)].sheet;
    out.piece_area[static_cast<std::size_t>(piece)] += out.sample_area[i];
  }
  return out;
}

}  // namespace rvmedial
