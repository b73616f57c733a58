#include "partition/search.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>

#include "core/union_find.hpp"

namespace rvmedial::partition_detail {

bool passable(const Context& x, int v) {
  return x.s.vertex_kind[static_cast<std::size_t>(v)] == PointKind::Interior &&
         x.s.vertex_point[static_cast<std::size_t>(v)] < 0 &&
         !x.on_cut[static_cast<std::size_t>(v)];
}

Context make_context(const Scaffold& s, const CurvatureField& c, const PartitionParams& p) {
  auto own = std::make_unique<detail::ComplexEdges>();  // stays empty when s has its edges
  const detail::ComplexEdges& e = face_edges(s, *own);
  Context x{s,  c,  p, std::move(own), e, face_areas(s), 0, {}, {}, {}, {}, {}, {}, {}, {},
            {}, {}, {}};
  for (double a : x.face_area) x.total_area += a;
  x.sheet_faces.assign(s.sheets.size(), {});
  x.sheet_edges.assign(s.sheets.size(), {});
  x.face_local.resize(static_cast<std::size_t>(s.complex.face_count()));
  for (int f = 0; f < s.complex.face_count(); ++f) {
    auto& list = x.sheet_faces[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(f)])];
    x.face_local[static_cast<std::size_t>(f)] = static_cast<int>(list.size());
    list.push_back(f);
  }
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  x.edge_sheet.assign(x.e.ends.size(), -1);
  x.rim.assign(s.sheets.size(), {});
  std::vector<int> inner;  // edges inside one sheet, ascending: the adjacency below
  x.sheet_touch_edges.assign(s.sheets.size(), {});
  for (std::size_t i = 0; i < x.e.ends.size(); ++i) {
    const auto faces = x.e.faces_of(static_cast<int>(i));
    for (auto f = faces.begin(); f != faces.end(); ++f) {
      auto& list =
          x.sheet_touch_edges[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(*f)])];
      if (list.empty() || list.back() != static_cast<int>(i)) list.push_back(static_cast<int>(i));
    }
    if (x.e.face_count[i] == 2) {
      const int a = s.face_sheet[static_cast<std::size_t>(*faces.begin())],
                b = s.face_sheet[static_cast<std::size_t>(*(faces.begin() + 1))];
      if (a != b) continue;
      x.edge_sheet[i] = a;
      x.sheet_edges[static_cast<std::size_t>(a)].push_back(
          {static_cast<int>(i), x.face_local[static_cast<std::size_t>(*faces.begin())],
           x.face_local[static_cast<std::size_t>(*(faces.begin() + 1))]});
      inner.push_back(static_cast<int>(i));
    } else if (x.e.face_count[i] == 1) {
      for (int v : x.e.ends[i])
        x.rim[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(*faces.begin())])]
            .push_back(v);
    } else {
      // A seam where exactly two faces are of one sheet (it runs across the sheet: a fin, or
      // an absorbed sheet, meets it there) joins those two as pieces do (build_pieces), so the
      // sheet's parts join there too; paths still do not run along it (not in `inner`).
      for (auto f = faces.begin(); f != faces.end(); ++f) {
        const int a = s.face_sheet[static_cast<std::size_t>(*f)];
        int same = 0, other = -1;
        for (auto g = faces.begin(); g != faces.end(); ++g)
          if (s.face_sheet[static_cast<std::size_t>(*g)] == a) {
            ++same;
            if (g != f) other = *g;
          }
        if (same == 2 && *f < other)
          x.sheet_edges[static_cast<std::size_t>(a)].push_back(
              {static_cast<int>(i), x.face_local[static_cast<std::size_t>(*f)],
               x.face_local[static_cast<std::size_t>(other)]});
      }
    }
  }
  for (auto& r : x.rim) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  // Per vertex, its inner edges in ascending order (CSR: a count, then a fill).
  x.offsets.assign(nv + 1, 0);
  for (int i : inner)
    for (int v : x.e.ends[static_cast<std::size_t>(i)])
      ++x.offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(x.offsets.begin(), x.offsets.end(), x.offsets.begin());
  x.adjacent.resize(static_cast<std::size_t>(x.offsets[nv]));
  {
    std::vector<int> fill(x.offsets.begin(), x.offsets.end() - 1);
    for (int i : inner) {
      const auto& [a, b] = x.e.ends[static_cast<std::size_t>(i)];
      x.adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = {b, i};
      x.adjacent[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = {a, i};
    }
  }
  x.is_cut.assign(x.e.ends.size(), 0);
  x.on_cut.assign(nv, 0);
  // Edge costs, once: length / (flat_cost + min(mean |K| of its ends / K_sheet, max_ridge)).
  x.edge_cost.assign(x.e.ends.size(), 0.0);
  for (std::size_t i = 0; i < x.e.ends.size(); ++i) {
    const int sheet = x.edge_sheet[i];
    if (sheet < 0) continue;
    const int v = x.e.ends[i][0], w = x.e.ends[i][1];
    const double k_sheet = std::max(c.sheet_mean_abs[static_cast<std::size_t>(sheet)], 1e-12);
    const double len = (s.complex.vertices.row(v) - s.complex.vertices.row(w)).norm();
    const double k_mean = 0.5 * (std::abs(c.gaussian[static_cast<std::size_t>(v)]) +
                                 std::abs(c.gaussian[static_cast<std::size_t>(w)]));
    x.edge_cost[i] = len / (p.flat_cost + std::min(k_mean / k_sheet, p.max_ridge));
  }
  return x;
}

namespace {

// Union-find over the faces of `sheet` (by their index in its list) joined across its edges,
// except those cut and the `extra` ones (marked in is_cut for the pass, then unmarked:
// cheaper than a lookup per edge).
std::vector<int> sheet_parts(Context& x, int sheet, const std::vector<int>& extra) {
  std::vector<int> parent(x.sheet_faces[static_cast<std::size_t>(sheet)].size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> marked;
  for (int i : extra)
    if (!x.is_cut[static_cast<std::size_t>(i)]) {
      x.is_cut[static_cast<std::size_t>(i)] = 1;
      marked.push_back(i);
    }
  for (const auto& [i, a, b] : x.sheet_edges[static_cast<std::size_t>(sheet)]) {
    if (x.is_cut[static_cast<std::size_t>(i)]) continue;
    const int ra = find_root(parent, a), rb = find_root(parent, b);
    // Towards the smaller index: the roots stay near the front, the trees shallow.
    parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  for (int i : marked) x.is_cut[static_cast<std::size_t>(i)] = 0;
  return parent;
}

}  // namespace

// The parts' areas, summed in face order.
std::vector<double> part_areas(Context& x, int sheet, const std::vector<int>& extra) {
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  std::vector<int> parent = sheet_parts(x, sheet, extra);
  std::vector<double> area(faces.size(), -1);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    double& a = area[static_cast<std::size_t>(find_root(parent, static_cast<int>(k)))];
    a = std::max(a, 0.0) + x.face_area[static_cast<std::size_t>(faces[k])];
  }
  std::vector<double> out;
  for (double a : area)
    if (a >= 0) out.push_back(a);
  return out;
}

TrialParts::TrialParts(Context& x, int sheet, std::vector<int> pool) {
  std::sort(pool.begin(), pool.end());
  pool.erase(std::unique(pool.begin(), pool.end()), pool.end());
  for (int i : pool)
    if (x.edge_sheet[static_cast<std::size_t>(i)] == sheet &&
        !x.is_cut[static_cast<std::size_t>(i)])
      pool_.push_back(i);
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  std::vector<int> parent = sheet_parts(x, sheet, pool_);
  std::vector<int> part(faces.size(), -1);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    int& p = part[static_cast<std::size_t>(find_root(parent, static_cast<int>(k)))];
    if (p < 0) {
      p = static_cast<int>(area_.size());
      area_.push_back(0);
    }
    area_[static_cast<std::size_t>(p)] += x.face_area[static_cast<std::size_t>(faces[k])];
  }
  for (int i : pool_) {
    const auto f = x.e.faces_of(i);
    auto side = [&](int face) {
      return part[static_cast<std::size_t>(
          find_root(parent, x.face_local[static_cast<std::size_t>(face)]))];
    };
    sides_.push_back({side(*f.begin()), side(*(f.begin() + 1))});
  }
}

std::vector<double> TrialParts::operator()(const std::vector<int>& cut) const {
  std::vector<char> is_cut(pool_.size(), 0);
  for (int i : cut) {
    const auto at = std::lower_bound(pool_.begin(), pool_.end(), i);
    if (at != pool_.end() && *at == i) is_cut[static_cast<std::size_t>(at - pool_.begin())] = 1;
  }
  std::vector<int> parent(area_.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t k = 0; k < pool_.size(); ++k) {
    if (is_cut[k]) continue;
    const int ra = find_root(parent, sides_[k][0]), rb = find_root(parent, sides_[k][1]);
    parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
  }
  std::vector<double> sum(area_.size(), -1);
  for (std::size_t p = 0; p < area_.size(); ++p) {
    double& s = sum[static_cast<std::size_t>(find_root(parent, static_cast<int>(p)))];
    s = std::max(s, 0.0) + area_[p];
  }
  std::vector<double> out;
  for (double s : sum)
    if (s >= 0) out.push_back(s);
  return out;
}

Search dijkstra(const Context& x, int sheet, const std::vector<int>& sources,
                const std::vector<char>& is_target, const std::vector<int>& also_passable,
                const PieceLimit& limit, int stop_after, const std::vector<char>* counts) {
  const auto nv = static_cast<std::size_t>(x.s.complex.vertex_count());
  Search r{std::vector<double>(nv, 1e300), std::vector<int>(nv, -1), std::vector<int>(nv, -1)};
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int v : sources) {
    r.cost[static_cast<std::size_t>(v)] = 0;
    queue.emplace(0.0, v);
  }
  std::vector<char> is_source(nv, 0), extra(nv, 0);
  for (int v : sources) is_source[static_cast<std::size_t>(v)] = 1;
  for (int v : also_passable) extra[static_cast<std::size_t>(v)] = 1;
  auto can_pass = [&](int v) { return passable(x, v) || extra[static_cast<std::size_t>(v)]; };
  int settled = 0;
  double stop_cost = -1;  // the cost of the stop_after-th counted target, once settled
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    if (stop_cost >= 0 && d > stop_cost) break;
    queue.pop();
    if (d > r.cost[static_cast<std::size_t>(v)]) continue;
    if (!is_source[static_cast<std::size_t>(v)] && is_target[static_cast<std::size_t>(v)]) {
      if (stop_after > 0 && stop_cost < 0 && (!counts || (*counts)[static_cast<std::size_t>(v)]) &&
          ++settled == stop_after)
        stop_cost = d;
      continue;
    }
    if (!is_source[static_cast<std::size_t>(v)] && !can_pass(v)) continue;
    for (int k = x.offsets[static_cast<std::size_t>(v)];
         k < x.offsets[static_cast<std::size_t>(v) + 1]; ++k) {
      const auto [w, edge] = x.adjacent[static_cast<std::size_t>(k)];
      if (x.edge_sheet[static_cast<std::size_t>(edge)] != sheet ||
          x.is_cut[static_cast<std::size_t>(edge)])
        continue;
      if (limit.face_piece) {
        bool inside = true;
        for (int f : x.e.faces_of(edge))
          inside = inside && (*limit.face_piece)[static_cast<std::size_t>(f)] == limit.piece;
        if (!inside) continue;
        const double dw = (*limit.cut_distance)[static_cast<std::size_t>(w)];
        if (dw < limit.reach && dw <= (*limit.cut_distance)[static_cast<std::size_t>(v)] &&
            !is_target[static_cast<std::size_t>(w)])
          continue;
      }
      if (!can_pass(w) && !is_target[static_cast<std::size_t>(w)]) continue;
      if (limit.corridor && !(*limit.corridor)[static_cast<std::size_t>(w)] &&
          !is_target[static_cast<std::size_t>(w)])
        continue;
      const double nd = d + x.edge_cost[static_cast<std::size_t>(edge)];
      if (nd < r.cost[static_cast<std::size_t>(w)]) {
        r.cost[static_cast<std::size_t>(w)] = nd;
        r.previous[static_cast<std::size_t>(w)] = v;
        r.via[static_cast<std::size_t>(w)] = edge;
        queue.emplace(nd, w);
      }
    }
  }
  return r;
}

Cut trace(const Context& x, const Search& r, int target, int sheet, int point,
          std::vector<int>& edges) {
  Cut cut;
  cut.sheet = sheet;
  cut.source_point = point;
  edges.clear();
  for (int v = target; v >= 0; v = r.previous[static_cast<std::size_t>(v)]) {
    cut.vertices.push_back(v);
    if (r.via[static_cast<std::size_t>(v)] >= 0)
      edges.push_back(r.via[static_cast<std::size_t>(v)]);
  }
  std::reverse(cut.vertices.begin(), cut.vertices.end());
  measure(x, cut);
  return cut;
}

void measure(const Context& x, Cut& cut) {
  // Mean |K| over the cut's vertices inside the sheet (not its ends on the boundary, nor
  // the junction it starts from, whose curvature is borrowed from their neighbours).
  double k = 0;
  int inner = 0;
  for (std::size_t i = 0; i < cut.vertices.size(); ++i) {
    const int v = cut.vertices[i];
    if (i > 0)
      cut.length_mm +=
          (x.s.complex.vertices.row(v) - x.s.complex.vertices.row(cut.vertices[i - 1])).norm();
    if (x.c.fixed[static_cast<std::size_t>(v)]) continue;
    k += std::abs(x.c.gaussian[static_cast<std::size_t>(v)]);
    ++inner;
  }
  cut.mean_abs_curvature = inner ? k / inner : 0;
}

void accept(Context& x, Partition& out, Cut cut, const std::vector<int>& edges) {
  for (int e : edges) x.is_cut[static_cast<std::size_t>(e)] = 1;
  for (int v : cut.vertices) x.on_cut[static_cast<std::size_t>(v)] = 1;
  out.cuts.push_back(std::move(cut));
}

// The source vertices of a point within a sheet: its members on the sheet's faces.
std::vector<int> members_in(const Scaffold& s, const ScaffoldPoint& p, int sheet) {
  std::vector<int> out;
  for (int v : p.members)
    for (int k = s.vertex_sheet_offsets[static_cast<std::size_t>(v)];
         k < s.vertex_sheet_offsets[static_cast<std::size_t>(v) + 1]; ++k)
      if (s.vertex_sheets[static_cast<std::size_t>(k)] == sheet) out.push_back(v);
  return out;
}

// The members of a junction on rims or seams: where a cut from it starts (a cut must start
// on the sheet's boundary to divide it).
std::vector<int> boundary_members(const Scaffold& s, const std::vector<int>& members) {
  std::vector<int> out;
  for (int v : members)
    if (s.vertex_kind[static_cast<std::size_t>(v)] != PointKind::Interior) out.push_back(v);
  return out.empty() ? members : out;
}

void cut_along(Context& x, Partition& out, int sheet, const std::vector<int>& edges,
               const std::vector<char>& is_node) {
  std::map<int, std::vector<int>> at;  // vertex -> its edges among `edges`
  for (int i : edges)
    for (int v : x.e.ends[static_cast<std::size_t>(i)]) at[v].push_back(i);
  auto node = [&](int v) { return is_node[static_cast<std::size_t>(v)] || at[v].size() != 2; };
  std::map<int, char> used;
  auto walk = [&](int from, int first) {
    Cut cut;
    cut.sheet = sheet;
    std::vector<int> path;
    cut.vertices.push_back(from);
    for (int v = from, i = first; i >= 0;) {
      used[i] = 1;
      path.push_back(i);
      const auto& ends = x.e.ends[static_cast<std::size_t>(i)];
      v = ends[0] == v ? ends[1] : ends[0];
      cut.vertices.push_back(v);
      if (v == from || node(v)) break;
      i = -1;
      for (int j : at[v])
        if (!used[j]) i = j;
    }
    measure(x, cut);
    accept(x, out, std::move(cut), path);
  };
  for (int i : edges)
    for (int v : x.e.ends[static_cast<std::size_t>(i)])
      if (!used[i] && node(v)) walk(v, i);
  for (int i : edges)  // loops with no node on them
    if (!used[i]) walk(x.e.ends[static_cast<std::size_t>(i)][0], i);
}

int non_disks(const Partition& p, int sheet) {
  int n = 0;
  for (const Piece& piece : p.pieces) n += piece.sheet == sheet && !piece.disk();
  return n;
}

}  // namespace rvmedial::partition_detail
