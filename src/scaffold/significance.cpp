// The significance step of the scaffold stage: sheets below a share of the medial axis's area
// are collapsed from their free rims, or else absorbed into a neighbour (docs/scaffold.md).
#include <algorithm>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/merge_small.hpp"
#include "core/union_find.hpp"
#include "medial/collapse.hpp"
#include "scaffold/curves.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial {

namespace {

double total_area(const Scaffold& s) {
  double total = 0;
  for (const ScaffoldSheet& sh : s.sheets) total += sh.area_mm2;
  return total;
}

// One round: every face of an insignificant sheet that can go by an elementary collapse
// from a free rim goes (smallest sheets first). Returns whether anything was removed.
bool collapse_round(Scaffold& s, double min_area) {
  const int nf = s.complex.face_count();
  std::vector<char> removable(static_cast<std::size_t>(nf), 0);
  std::vector<double> priority(static_cast<std::size_t>(nf), 0.0);
  bool any = false;
  for (int f = 0; f < nf; ++f) {
    const double a =
        s.sheets[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(f)])].area_mm2;
    removable[static_cast<std::size_t>(f)] = a < min_area;
    priority[static_cast<std::size_t>(f)] = a;
    any = any || a < min_area;
  }
  if (!any) return false;
  std::vector<std::array<int, 2>> bare = s.complex.bare_edges;
  for (auto& e : bare)
    if (e[0] > e[1]) std::swap(e[0], e[1]);
  std::sort(bare.begin(), bare.end());
  const MedialComplex& m = s.complex;
  const detail::CollapseResult kept =
      detail::collapse({&m.face_offsets, &m.face_vertices, &bare, m.vertex_count(), &s.face_edges},
                       removable, &priority);
  if (kept.removed_faces == 0 && kept.removed_edges == 0) return false;
  s.stats.collapsed_faces += kept.removed_faces;
  for (int f = 0; f < nf; ++f)
    if (!kept.face_alive[static_cast<std::size_t>(f)])
      s.stats.collapsed_area_mm2 += s.face_area[static_cast<std::size_t>(f)];
  MedialComplex out = detail::extract({&m.vertices, &m.radius, &m.vertex_samples, &m.face_offsets,
                                       &m.face_vertices, &m.generators, &m.chosen},
                                      kept);
  out.stats = m.stats;
  s.complex = std::move(out);
  return true;
}

// Insignificant sheets left (bounded by seams, or not collapsible) join the neighbour they
// share the longest run of edges with, smallest first, until none is left that has a
// neighbour. Then the sheets are numbered again by their first face.
void absorb(Scaffold& s, double min_area) {
  const std::size_t ns = s.sheets.size();
  std::vector<double> area(ns);
  for (std::size_t k = 0; k < ns; ++k) area[k] = s.sheets[k].area_mm2;
  if (std::none_of(area.begin(), area.end(), [&](double a) { return a < min_area; })) return;
  // Shared edge length between pairs of sheets (an edge with faces of both).
  std::map<std::pair<int, int>, double> shared;
  const detail::ComplexEdges& e = s.face_edges;
  std::vector<int> on;
  for (std::size_t i = 0; i < e.ends.size(); ++i) {
    if (e.face_count[i] < 2) continue;
    on.clear();
    for (int f : e.faces_of(static_cast<int>(i)))
      on.push_back(s.face_sheet[static_cast<std::size_t>(f)]);
    std::sort(on.begin(), on.end());
    on.erase(std::unique(on.begin(), on.end()), on.end());
    const double len =
        (s.complex.vertices.row(e.ends[i][0]) - s.complex.vertices.row(e.ends[i][1])).norm();
    for (std::size_t a = 0; a < on.size(); ++a)
      for (std::size_t b = a + 1; b < on.size(); ++b) shared[{on[a], on[b]}] += len;
  }
  std::vector<int> parent = merge_small(area, shared, min_area, nullptr, &s.stats.absorbed_sheets);
  if (s.stats.absorbed_sheets == 0) return;
  std::vector<int> id(ns, -1);
  int sheets = 0;
  for (int& sheet : s.face_sheet) {
    int& r = id[static_cast<std::size_t>(find_root(parent, sheet))];
    if (r < 0) r = sheets++;
    sheet = r;
  }
  s.sheets.assign(static_cast<std::size_t>(sheets), {});
  detail::vertex_sheet_lists(s);
  detail::sheet_figures(s, s.face_edges);
}

}  // namespace

void significant_sheets(Scaffold& s, const TriangleMesh& surface, const ScaffoldParams& params) {
  if (!(params.min_sheet_share >= 0 && params.min_sheet_share < 0.5))
    throw ParameterError("the minimum sheet share must be in [0, 0.5)");
  if (params.min_sheet_share == 0) return;
  // A collapse can leave a sheet that was joined to a fin's seam split no longer (the seam is
  // interior now), so the scaffold is classified again after each round; a few rounds reach
  // a fixed point (a fin on a fin needs two).
  for (int round = 0; round < 8; ++round) {
    if (!collapse_round(s, params.min_sheet_share * total_area(s))) break;
    detail::classify(s, surface, params);
  }
  absorb(s, params.min_sheet_share * total_area(s));
}

}  // namespace rvmedial
