#include "partition/partition.hpp"
#include "core/union_find.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "core/error.hpp"
#include "medial/complex_edges.hpp"
#include "partition/pieces_detail.hpp"
#include "partition/search.hpp"

namespace rvmedial {

using namespace partition_detail;

namespace {

// Non-disk pieces of `sheet` with the cuts of `out` plus `extra` (a trial), if given.
int sheet_non_disks(const Context& x, const Partition& out, int sheet, const Cut* extra) {
  Partition q;
  q.cuts = out.cuts;
  if (extra) q.cuts.push_back(*extra);
  detail::build_pieces_of(x.s, x.e, q, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                          &x.sheet_touch_edges[static_cast<std::size_t>(sheet)], &x.face_area);
  return non_disks(q, sheet);
}

void automatic_cuts(Context& x, Partition& out, int sheet) {
  const Scaffold& s = x.s;
  const ScaffoldSheet& sh = s.sheets[static_cast<std::size_t>(sheet)];
  // The sheet's extent: the diagonal of its vertices' bounding box.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int f = 0; f < s.complex.face_count(); ++f)
    if (s.face_sheet[static_cast<std::size_t>(f)] == sheet)
      for (int k = s.complex.face_offsets[static_cast<std::size_t>(f)];
           k < s.complex.face_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
        lo =
            lo.cwiseMin(s.complex.vertices.row(s.complex.face_vertices[static_cast<std::size_t>(k)])
                            .transpose());
        hi =
            hi.cwiseMax(s.complex.vertices.row(s.complex.face_vertices[static_cast<std::size_t>(k)])
                            .transpose());
      }
  const double extent = (hi - lo).norm();
  const double k_sheet = x.c.sheet_mean_abs[static_cast<std::size_t>(sheet)];
  if (extent <= 0 || k_sheet <= 0) return;
  // Non-disk pieces of the sheet with the cuts so far: computed when a candidate first gets
  // that far, then carried from point to point (only this loop cuts the sheet).
  int non_disks_before = -1;
  for (std::size_t pi = 0; pi < s.points.size(); ++pi) {
    const ScaffoldPoint& point = s.points[pi];
    if (point.kind != PointKind::A1A3) continue;
    // From the junction's boundary vertices, through the rest of the junction.
    const std::vector<int> members = members_in(s, point, sheet);
    if (members.empty()) continue;
    const std::vector<int> sources = boundary_members(s, members);
    // Targets: the sheet's rim vertices, other points' members, vertices of earlier cuts.
    std::vector<char> is_target(static_cast<std::size_t>(s.complex.vertex_count()), 0);
    for (int v : x.rim[static_cast<std::size_t>(sheet)]) is_target[static_cast<std::size_t>(v)] = 1;
    for (std::size_t q = 0; q < s.points.size(); ++q)
      if (q != pi)
        for (int v : boundary_members(s, members_in(s, s.points[q], sheet)))
          is_target[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < is_target.size(); ++v)
      if (x.on_cut[v]) is_target[v] = 1;
    for (int v : point.members) is_target[static_cast<std::size_t>(v)] = 0;
    // Candidates: targets far enough from the point; only the cheapest max_candidates count.
    std::vector<char> far(is_target.size(), 0);
    for (std::size_t v = 0; v < is_target.size(); ++v)
      far[v] = is_target[v] &&
               (s.complex.vertices.row(static_cast<Eigen::Index>(v)).transpose() - point.position)
                       .norm() >= x.p.min_target_distance * extent;
    const Search r = dijkstra(x, sheet, sources, is_target, members, {}, x.p.max_candidates, &far);
    std::vector<std::pair<double, int>> candidates;
    for (std::size_t v = 0; v < is_target.size(); ++v)
      if (far[v] && r.cost[v] < 1e300) candidates.emplace_back(r.cost[v], static_cast<int>(v));
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > static_cast<std::size_t>(x.p.max_candidates))
      candidates.resize(static_cast<std::size_t>(x.p.max_candidates));
    if (candidates.empty()) continue;
    // Every candidate's path is one of the search's: together they are the trials' pool.
    std::vector<Cut> cuts(candidates.size());
    std::vector<std::vector<int>> paths(candidates.size());
    std::vector<int> pool;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      cuts[k] = trace(x, r, candidates[k].second, sheet, static_cast<int>(pi), paths[k]);
      pool.insert(pool.end(), paths[k].begin(), paths[k].end());
    }
    const TrialParts parts_with(x, sheet, std::move(pool));
    const std::size_t parts_before = parts_with({}).size();
    std::vector<Eigen::Vector3d> rejected;  // targets tried: their neighbours end alike
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const Eigen::Vector3d at = s.complex.vertices.row(candidates[k].second).transpose();
      if (std::any_of(rejected.begin(), rejected.end(),
                      [&](const Eigen::Vector3d& r) { return (r - at).norm() < 0.05 * extent; }))
        continue;
      rejected.push_back(at);
      Cut& cut = cuts[k];
      const std::vector<int>& edges = paths[k];
      if (cut.mean_abs_curvature < x.p.ridge_ratio * k_sheet) continue;
      const std::vector<double> parts = parts_with(edges);
      if (parts.size() <= parts_before) continue;  // does not divide the sheet
      if (*std::min_element(parts.begin(), parts.end()) <
          std::max(x.p.min_piece_area * sh.area_mm2, x.p.min_part_share * x.total_area))
        continue;
      // Nor may a cut leave more of the sheet's pieces that are not disks.
      if (non_disks_before < 0) non_disks_before = sheet_non_disks(x, out, sheet, nullptr);
      const int non_disks_after = sheet_non_disks(x, out, sheet, &cut);
      if (non_disks_after > non_disks_before) continue;
      accept(x, out, std::move(cut), edges);
      non_disks_before = non_disks_after;  // the count with the cuts so far, for the next point
      break;
    }
  }
}

}  // namespace

void validate(const PartitionParams& params) {
  if (!(params.flat_cost > 0) || !(params.min_target_distance >= 0) ||
      !(params.min_piece_area >= 0 && params.min_piece_area < 0.5) || !(params.ridge_ratio >= 0) ||
      params.max_candidates < 1 || !(params.min_sheet_area >= 0) || params.recursive_levels < 0 ||
      !(params.recursive_min_area >= 0) || !(params.recursive_min_curvature >= 0) ||
      params.label_smoothing < 0 || params.label_smoothing > 100 ||
      !(params.min_part_share >= 0 && params.min_part_share < 0.5) || params.snap_hops < 0 ||
      params.snap_hops > 1000)
    throw ParameterError("partition parameters out of range");
}

Partition partition(const Scaffold& s, const CurvatureField& c, const PartitionParams& params,
                    const std::vector<ManualTarget>& manual) {
  validate(params);
  const auto start = std::chrono::steady_clock::now();
  Partition out;
  Context x = make_context(s, c, params);
  double total = 0;
  for (const ScaffoldSheet& sh : s.sheets) total += sh.area_mm2;
  std::vector<char> manual_sheet(s.sheets.size(), 0);
  for (const ManualTarget& m : manual) {
    int best = -1;
    double bd = 1e300;
    for (std::size_t q = 0; q < s.points.size(); ++q)
      if (s.points[q].kind == PointKind::A1A3 && (s.points[q].position - m.source).norm() < bd) {
        bd = (s.points[q].position - m.source).norm();
        best = static_cast<int>(q);
      }
    if (best < 0)
      throw InputError("targets: the medial axis has no A1A3 point to start a cut from");
    const ScaffoldPoint& point = s.points[static_cast<std::size_t>(best)];
    // The rim vertex nearest the target among those a path from the point reaches, over the
    // point's sheets.
    int sheet = -1, target = -1;
    Search r;
    bd = 1e300;
    for (std::size_t k = 0; k < s.sheets.size(); ++k) {
      const std::vector<int> members = members_in(s, point, static_cast<int>(k));
      if (members.empty()) continue;
      std::vector<char> is_target(static_cast<std::size_t>(s.complex.vertex_count()), 0);
      for (int v : x.rim[k]) is_target[static_cast<std::size_t>(v)] = 1;
      for (int v : point.members) is_target[static_cast<std::size_t>(v)] = 0;
      Search found =
          dijkstra(x, static_cast<int>(k), boundary_members(s, members), is_target, members);
      for (int v : x.rim[k]) {
        if (!is_target[static_cast<std::size_t>(v)] ||
            found.cost[static_cast<std::size_t>(v)] >= 1e300)
          continue;
        const double d = (s.complex.vertices.row(v).transpose() - m.target).norm();
        if (d < bd) {
          bd = d;
          sheet = static_cast<int>(k);
          target = v;
        }
      }
      if (sheet == static_cast<int>(k)) r = std::move(found);
    }
    if (target < 0)
      throw InputError(
          "targets: no rim vertex can be reached from the A1A3 point nearest the source");
    std::vector<int> edges;
    Cut cut = trace(x, r, target, sheet, best, edges);
    cut.manual = true;
    accept(x, out, std::move(cut), edges);
    manual_sheet[static_cast<std::size_t>(sheet)] = 1;
  }
  for (std::size_t k = 0; k < s.sheets.size(); ++k)
    if (!manual_sheet[k] && s.sheets[k].area_mm2 >= params.min_sheet_area * total)
      automatic_cuts(x, out, static_cast<int>(k));
  make_disks(x, out);  // leaves out.pieces built for its cuts
  bool current = true;
  for (int level = 1; level <= params.recursive_levels; ++level) {
    const std::size_t cuts = out.cuts.size();
    recursive_cuts(x, out, level);
    if (out.cuts.size() == cuts) break;  // no piece could be cut again
    current = false;
  }
  if (!current) build_pieces(s, x.e, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rvmedial
