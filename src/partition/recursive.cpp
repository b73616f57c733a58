#include <algorithm>
#include <cmath>
#include <map>
#include <queue>

#include "partition/pieces_detail.hpp"
#include "partition/search.hpp"

namespace rvmedial::partition_detail {

// One round of recursive subdivision: every piece that still holds enough curvature gets the
// cheapest path from a cut on its boundary to its rim or a junction that passes the rules.
void recursive_cuts(Context& x, Partition& out, int level) {
  const Scaffold& s = x.s;
  const PartitionParams& p = x.p;
  build_pieces(s, x.e, out);
  const Partition before = out;
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  // Distance from the cuts within the sheets (along interior edges), up to two median edge
  // lengths: a ridge already cut is a band a few vertices wide, and a new cut must leave it.
  std::vector<double> lengths;
  for (std::size_t v = 0; v < nv; ++v)
    for (int k = x.offsets[v]; k < x.offsets[v + 1]; ++k)
      lengths.push_back((s.complex.vertices.row(static_cast<Eigen::Index>(v)) -
                         s.complex.vertices.row(x.adjacent[static_cast<std::size_t>(k)].first))
                            .norm());
  if (lengths.empty()) return;
  std::nth_element(lengths.begin(),
                   lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2),
                   lengths.end());
  const double reach = 2 * lengths[lengths.size() / 2];
  std::vector<double> cut_distance(nv, 1e300);
  {
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (std::size_t v = 0; v < nv; ++v)
      if (x.on_cut[v]) {
        cut_distance[v] = 0;
        queue.emplace(0.0, static_cast<int>(v));
      }
    while (!queue.empty()) {
      const auto [d, v] = queue.top();
      queue.pop();
      if (d > cut_distance[static_cast<std::size_t>(v)]) continue;
      for (int k = x.offsets[static_cast<std::size_t>(v)];
           k < x.offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        const int w = x.adjacent[static_cast<std::size_t>(k)].first;
        const double nd = d + (s.complex.vertices.row(v) - s.complex.vertices.row(w)).norm();
        if (nd < reach && nd < cut_distance[static_cast<std::size_t>(w)]) {
          cut_distance[static_cast<std::size_t>(w)] = nd;
          queue.emplace(nd, w);
        }
      }
    }
  }
  for (std::size_t piece = 0; piece < before.pieces.size(); ++piece) {
    const Piece& info = before.pieces[piece];
    const int sheet = info.sheet;
    const double k_sheet = x.c.sheet_mean_abs[static_cast<std::size_t>(sheet)];
    if (info.area_mm2 < p.recursive_min_area * s.sheets[static_cast<std::size_t>(sheet)].area_mm2 ||
        k_sheet <= 0)
      continue;
    // The piece's vertices, its integrated |K| and extent.
    std::vector<char> in_piece(nv, 0);
    for (int f : x.sheet_faces[static_cast<std::size_t>(sheet)])
      if (before.face_piece[static_cast<std::size_t>(f)] == static_cast<int>(piece))
        for (int k = s.complex.face_offsets[static_cast<std::size_t>(f)];
             k < s.complex.face_offsets[static_cast<std::size_t>(f) + 1]; ++k)
          in_piece[static_cast<std::size_t>(s.complex.face_vertices[static_cast<std::size_t>(k)])] =
              1;
    double integrated = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    std::vector<int> sources, through;
    std::vector<char> is_target(nv, 0);
    std::vector<char> rim(nv, 0);
    for (int v : x.rim[static_cast<std::size_t>(sheet)]) rim[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!in_piece[v]) continue;
      lo = lo.cwiseMin(s.complex.vertices.row(static_cast<Eigen::Index>(v)).transpose());
      hi = hi.cwiseMax(s.complex.vertices.row(static_cast<Eigen::Index>(v)).transpose());
      if (!x.c.fixed[v]) integrated += std::abs(x.c.gaussian[v]) * x.c.vertex_area[v];
      if (x.on_cut[v])
        sources.push_back(static_cast<int>(v));
      else if (rim[v] || (s.vertex_point[v] >= 0 && s.vertex_kind[v] != PointKind::Interior))
        is_target[v] = 1;  // the rim, or a junction's members on the boundary (where a cut
                           // must end to divide the piece)
      else if (s.vertex_point[v] >= 0)
        through.push_back(static_cast<int>(v));  // a junction's inner members lead there
    }
    if (integrated < p.recursive_min_curvature || sources.empty()) continue;
    const double extent = (hi - lo).norm();
    const Search r = dijkstra(x, sheet, sources, is_target, through,
                              {&before.face_piece, static_cast<int>(piece), &cut_distance, reach},
                              p.max_candidates);
    std::vector<std::pair<double, int>> candidates;
    for (std::size_t v = 0; v < nv; ++v)
      if (is_target[v] && r.cost[v] < 1e300)
        candidates.emplace_back(r.cost[v], static_cast<int>(v));
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > static_cast<std::size_t>(p.max_candidates))
      candidates.resize(static_cast<std::size_t>(p.max_candidates));
    int non_disks_before = -1;
    for (const auto& [cost, target] : candidates) {
      std::vector<int> edges;
      Cut cut = trace(x, r, target, sheet, -1, edges);
      cut.level = level;
      // Its ridge over most of its length: the median |K| of its free vertices beyond `reach`
      // from the cuts (nearer ones carry the curvature of the ridge already cut) at least
      // ridge_ratio times the sheet's mean. (A mean would let a few vertices on the old ridge
      // carry a path across flat ground.)
      std::vector<double> ks;
      for (int v : cut.vertices)
        if (!x.c.fixed[static_cast<std::size_t>(v)] &&
            cut_distance[static_cast<std::size_t>(v)] >= reach)
          ks.push_back(std::abs(x.c.gaussian[static_cast<std::size_t>(v)]));
      if (ks.empty()) continue;
      std::nth_element(ks.begin(), ks.begin() + static_cast<std::ptrdiff_t>(ks.size() / 2),
                       ks.end());
      const Eigen::Vector3d start = s.complex.vertices.row(cut.vertices.front()).transpose(),
                            end = s.complex.vertices.row(target).transpose();
      if ((end - start).norm() < p.min_target_distance * extent ||
          ks[ks.size() / 2] < p.ridge_ratio * k_sheet)
        continue;
      // Both sides within the piece keep enough of its area; no new non-disk piece.
      Partition trial;
      trial.cuts = out.cuts;
      trial.cuts.push_back(cut);
      detail::build_pieces_of(s, x.e, trial, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                              &x.sheet_touch_edges[static_cast<std::size_t>(sheet)], &x.face_area);
      std::map<int, double> sides;
      for (int f : x.sheet_faces[static_cast<std::size_t>(sheet)])
        if (before.face_piece[static_cast<std::size_t>(f)] == static_cast<int>(piece))
          sides[trial.face_piece[static_cast<std::size_t>(f)]] +=
              x.face_area[static_cast<std::size_t>(f)];
      if (sides.size() < 2) continue;
      double smallest = 1e300;
      for (const auto& [k, a] : sides) smallest = std::min(smallest, a);
      if (smallest < std::max(p.min_piece_area * info.area_mm2, p.min_part_share * x.total_area))
        continue;
      if (non_disks_before < 0) {
        Partition now;
        now.cuts = out.cuts;
        detail::build_pieces_of(s, x.e, now, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                                &x.sheet_touch_edges[static_cast<std::size_t>(sheet)],
                                &x.face_area);
        non_disks_before = non_disks(now, sheet);
      }
      if (non_disks(trial, sheet) > non_disks_before) continue;
      accept(x, out, std::move(cut), edges);
      break;
    }
  }
}

}  // namespace rvmedial::partition_detail
