#include "partition/partition.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "core/error.hpp"
#include "medial/complex_edges.hpp"

namespace rvmedial {

namespace {

int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x)
    x = parent[static_cast<std::size_t>(x)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
  return x;
}

// What the search needs, built once.
struct Context {
  const Scaffold& s;
  const CurvatureField& c;
  const PartitionParams& p;
  detail::ComplexEdges e;
  std::vector<double> face_area;
  // Interior edges inside one sheet, per vertex: (neighbour, edge).
  std::vector<int> offsets;
  std::vector<std::pair<int, int>> adjacent;
  std::vector<char> is_cut;           // per edge
  std::vector<char> on_cut;           // per vertex
  std::vector<int> edge_sheet;        // sheet of an interior edge's faces, -1 otherwise
  std::vector<std::vector<int>> rim;  // per sheet: its rim vertices
};

bool passable(const Context& x, int v) {
  return x.s.vertex_kind[static_cast<std::size_t>(v)] == PointKind::Interior &&
         x.s.vertex_point[static_cast<std::size_t>(v)] < 0 && !x.on_cut[static_cast<std::size_t>(v)];
}

Context make_context(const Scaffold& s, const CurvatureField& c, const PartitionParams& p) {
  Context x{s, c, p, detail::complex_edges(s.complex.face_offsets, s.complex.face_vertices), face_areas(s.complex),
            {}, {}, {}, {}, {}, {}};
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  x.edge_sheet.assign(x.e.ends.size(), -1);
  x.rim.assign(s.sheets.size(), {});
  std::vector<std::vector<std::pair<int, int>>> adj(nv);
  for (std::size_t i = 0; i < x.e.ends.size(); ++i) {
    const auto faces = x.e.faces_of(static_cast<int>(i));
    if (x.e.face_count[i] == 2) {
      const int a = s.face_sheet[static_cast<std::size_t>(*faces.begin())],
                b = s.face_sheet[static_cast<std::size_t>(*(faces.begin() + 1))];
      if (a != b) continue;
      x.edge_sheet[i] = a;
      adj[static_cast<std::size_t>(x.e.ends[i][0])].emplace_back(x.e.ends[i][1], static_cast<int>(i));
      adj[static_cast<std::size_t>(x.e.ends[i][1])].emplace_back(x.e.ends[i][0], static_cast<int>(i));
    } else if (x.e.face_count[i] == 1) {
      for (int v : x.e.ends[i]) x.rim[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(*faces.begin())])].push_back(v);
    }
  }
  for (auto& r : x.rim) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  x.offsets.assign(nv + 1, 0);
  for (std::size_t v = 0; v < nv; ++v) {
    x.adjacent.insert(x.adjacent.end(), adj[v].begin(), adj[v].end());
    x.offsets[v + 1] = static_cast<int>(x.adjacent.size());
  }
  x.is_cut.assign(x.e.ends.size(), 0);
  x.on_cut.assign(nv, 0);
  return x;
}

// Areas of the parts of `sheet` with the current cuts plus `extra` edges cut.
std::vector<double> part_areas(const Context& x, int sheet, const std::vector<int>& extra) {
  const int nf = x.s.complex.face_count();
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  std::set<int> cut(extra.begin(), extra.end());
  for (std::size_t i = 0; i < x.e.ends.size(); ++i) {
    if (x.edge_sheet[i] != sheet || x.is_cut[i] || cut.count(static_cast<int>(i))) continue;
    const auto faces = x.e.faces_of(static_cast<int>(i));
    parent[static_cast<std::size_t>(find_root(parent, *faces.begin()))] = find_root(parent, *(faces.begin() + 1));
  }
  std::map<int, double> area;
  for (int f = 0; f < nf; ++f)
    if (x.s.face_sheet[static_cast<std::size_t>(f)] == sheet) area[find_root(parent, f)] += x.face_area[static_cast<std::size_t>(f)];
  std::vector<double> out;
  for (const auto& [root, a] : area) out.push_back(a);
  return out;
}

// Dijkstra from the source vertices within `sheet`; targets end paths. Returns per target
// reached its cost, and the predecessor map.
struct Search {
  std::vector<double> cost;
  std::vector<int> previous;  // vertex
  std::vector<int> via;       // edge
};

Search dijkstra(const Context& x, int sheet, const std::vector<int>& sources,
                const std::vector<char>& is_target) {
  const auto nv = static_cast<std::size_t>(x.s.complex.vertex_count());
  Search r{std::vector<double>(nv, 1e300), std::vector<int>(nv, -1), std::vector<int>(nv, -1)};
  const double k_sheet = std::max(x.c.sheet_mean_abs[static_cast<std::size_t>(sheet)], 1e-12);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int v : sources) {
    r.cost[static_cast<std::size_t>(v)] = 0;
    queue.emplace(0.0, v);
  }
  std::vector<char> is_source(nv, 0);
  for (int v : sources) is_source[static_cast<std::size_t>(v)] = 1;
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > r.cost[static_cast<std::size_t>(v)]) continue;
    if (!is_source[static_cast<std::size_t>(v)] && (is_target[static_cast<std::size_t>(v)] || !passable(x, v))) continue;
    for (int k = x.offsets[static_cast<std::size_t>(v)]; k < x.offsets[static_cast<std::size_t>(v) + 1]; ++k) {
      const auto [w, edge] = x.adjacent[static_cast<std::size_t>(k)];
      if (x.edge_sheet[static_cast<std::size_t>(edge)] != sheet || x.is_cut[static_cast<std::size_t>(edge)]) continue;
      if (!passable(x, w) && !is_target[static_cast<std::size_t>(w)]) continue;
      const double len = (x.s.complex.vertices.row(v) - x.s.complex.vertices.row(w)).norm();
      const double k_mean = 0.5 * (std::abs(x.c.gaussian[static_cast<std::size_t>(v)]) +
                                   std::abs(x.c.gaussian[static_cast<std::size_t>(w)]));
      const double nd = d + len / (x.p.flat_cost + k_mean / k_sheet);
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

Cut trace(const Context& x, const Search& r, int target, int sheet, int point, std::vector<int>& edges) {
  Cut cut;
  cut.sheet = sheet;
  cut.source_point = point;
  edges.clear();
  for (int v = target; v >= 0; v = r.previous[static_cast<std::size_t>(v)]) {
    cut.vertices.push_back(v);
    if (r.via[static_cast<std::size_t>(v)] >= 0) edges.push_back(r.via[static_cast<std::size_t>(v)]);
  }
  std::reverse(cut.vertices.begin(), cut.vertices.end());
  double k = 0;
  for (std::size_t i = 0; i < cut.vertices.size(); ++i) {
    k += std::abs(x.c.gaussian[static_cast<std::size_t>(cut.vertices[i])]);
    if (i > 0) cut.length_mm += (x.s.complex.vertices.row(cut.vertices[i]) - x.s.complex.vertices.row(cut.vertices[i - 1])).norm();
  }
  cut.mean_abs_curvature = cut.vertices.empty() ? 0 : k / static_cast<double>(cut.vertices.size());
  return cut;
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
    for (int k = s.vertex_sheet_offsets[static_cast<std::size_t>(v)]; k < s.vertex_sheet_offsets[static_cast<std::size_t>(v) + 1]; ++k)
      if (s.vertex_sheets[static_cast<std::size_t>(k)] == sheet) out.push_back(v);
  return out;
}

void automatic_cuts(Context& x, Partition& out, int sheet) {
  const Scaffold& s = x.s;
  const ScaffoldSheet& sh = s.sheets[static_cast<std::size_t>(sheet)];
  double perimeter = 0;
  for (int c : sh.curves) perimeter += s.curves[static_cast<std::size_t>(c)].length_mm;
  const double k_sheet = x.c.sheet_mean_abs[static_cast<std::size_t>(sheet)];
  if (perimeter <= 0 || k_sheet <= 0) return;
  for (std::size_t pi = 0; pi < s.points.size(); ++pi) {
    const ScaffoldPoint& point = s.points[pi];
    if (point.kind != PointKind::A1A3) continue;
    const std::vector<int> sources = members_in(s, point, sheet);
    if (sources.empty()) continue;
    // Targets: the sheet's rim vertices, other points' members, vertices of earlier cuts.
    std::vector<char> is_target(static_cast<std::size_t>(s.complex.vertex_count()), 0);
    for (int v : x.rim[static_cast<std::size_t>(sheet)]) is_target[static_cast<std::size_t>(v)] = 1;
    for (std::size_t q = 0; q < s.points.size(); ++q)
      if (q != pi)
        for (int v : members_in(s, s.points[q], sheet)) is_target[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < is_target.size(); ++v)
      if (x.on_cut[v]) is_target[v] = 1;
    for (int v : point.members) is_target[static_cast<std::size_t>(v)] = 0;
    const Search r = dijkstra(x, sheet, sources, is_target);
    std::vector<std::pair<double, int>> candidates;
    for (std::size_t v = 0; v < is_target.size(); ++v)
      if (is_target[v] && r.cost[v] < 1e300 &&
          (s.complex.vertices.row(static_cast<Eigen::Index>(v)).transpose() - point.position).norm() >=
              x.p.min_target_distance * perimeter)
        candidates.emplace_back(r.cost[v], static_cast<int>(v));
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > static_cast<std::size_t>(x.p.max_candidates)) candidates.resize(static_cast<std::size_t>(x.p.max_candidates));
    const std::size_t parts_before = part_areas(x, sheet, {}).size();
    for (const auto& [cost, target] : candidates) {
      std::vector<int> edges;
      Cut cut = trace(x, r, target, sheet, static_cast<int>(pi), edges);
      if (cut.mean_abs_curvature < x.p.ridge_ratio * k_sheet) continue;
      const std::vector<double> parts = part_areas(x, sheet, edges);
      if (parts.size() <= parts_before) continue;  // does not divide the sheet
      if (*std::min_element(parts.begin(), parts.end()) < x.p.min_piece_area * sh.area_mm2) continue;
      accept(x, out, std::move(cut), edges);
      break;
    }
  }
}

}  // namespace

void build_pieces(const Scaffold& s, Partition& p) {
  const detail::ComplexEdges e = detail::complex_edges(s.complex.face_offsets, s.complex.face_vertices);
  std::set<std::pair<int, int>> cut_edges;
  for (const Cut& c : p.cuts)
    for (std::size_t i = 1; i < c.vertices.size(); ++i)
      cut_edges.insert(std::minmax(c.vertices[i - 1], c.vertices[i]));
  const int nf = s.complex.face_count();
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  for (std::size_t i = 0; i < e.ends.size(); ++i) {
    if (e.face_count[i] != 2 || cut_edges.count({e.ends[i][0], e.ends[i][1]})) continue;
    const auto faces = e.faces_of(static_cast<int>(i));
    const int a = *faces.begin(), b = *(faces.begin() + 1);
    if (s.face_sheet[static_cast<std::size_t>(a)] != s.face_sheet[static_cast<std::size_t>(b)]) continue;
    parent[static_cast<std::size_t>(std::max(find_root(parent, a), find_root(parent, b)))] =
        std::min(find_root(parent, a), find_root(parent, b));
  }
  std::vector<int> id(static_cast<std::size_t>(nf), -1);
  p.face_piece.assign(static_cast<std::size_t>(nf), -1);
  p.pieces.clear();
  const std::vector<double> area = face_areas(s.complex);
  for (int f = 0; f < nf; ++f) {
    int& r = id[static_cast<std::size_t>(find_root(parent, f))];
    if (r < 0) {
      r = static_cast<int>(p.pieces.size());
      p.pieces.emplace_back();
      p.pieces.back().sheet = s.face_sheet[static_cast<std::size_t>(f)];
    }
    p.face_piece[static_cast<std::size_t>(f)] = r;
    ++p.pieces[static_cast<std::size_t>(r)].faces;
    p.pieces[static_cast<std::size_t>(r)].area_mm2 += area[static_cast<std::size_t>(f)];
  }
  // Topology of each piece: V - E + F of its polygons, and its boundary's loops.
  std::vector<std::set<int>> vertices(p.pieces.size());
  for (int f = 0; f < nf; ++f)
    for (int k = s.complex.face_offsets[static_cast<std::size_t>(f)]; k < s.complex.face_offsets[static_cast<std::size_t>(f) + 1]; ++k)
      vertices[static_cast<std::size_t>(p.face_piece[static_cast<std::size_t>(f)])].insert(s.complex.face_vertices[static_cast<std::size_t>(k)]);
  std::vector<int> edges(p.pieces.size(), 0);
  std::vector<std::vector<std::array<int, 2>>> boundary(p.pieces.size());
  for (std::size_t i = 0; i < e.ends.size(); ++i) {
    std::map<int, int> count;
    for (int f : e.faces_of(static_cast<int>(i))) ++count[p.face_piece[static_cast<std::size_t>(f)]];
    for (const auto& [piece, n] : count) {
      ++edges[static_cast<std::size_t>(piece)];
      if (n == 1) boundary[static_cast<std::size_t>(piece)].push_back(e.ends[i]);
    }
  }
  for (std::size_t k = 0; k < p.pieces.size(); ++k) {
    p.pieces[k].euler_characteristic =
        static_cast<int>(vertices[k].size()) - edges[k] + p.pieces[k].faces;
    std::map<int, int> index;
    for (const auto& b : boundary[k])
      for (int v : b) index.emplace(v, static_cast<int>(index.size()));
    std::vector<int> bp(index.size());
    std::iota(bp.begin(), bp.end(), 0);
    for (const auto& b : boundary[k]) bp[static_cast<std::size_t>(find_root(bp, index[b[0]]))] = find_root(bp, index[b[1]]);
    int loops = 0;
    for (std::size_t i = 0; i < bp.size(); ++i) loops += find_root(bp, static_cast<int>(i)) == static_cast<int>(i);
    p.pieces[k].boundary_loops = loops;
  }
}

Partition partition(const Scaffold& s, const CurvatureField& c, const PartitionParams& params,
                    const std::vector<ManualTarget>& manual) {
  if (!(params.flat_cost > 0) || !(params.min_target_distance >= 0) ||
      !(params.min_piece_area >= 0 && params.min_piece_area < 0.5) || !(params.ridge_ratio >= 0) ||
      params.max_candidates < 1 || !(params.min_sheet_area >= 0))
    throw ParameterError("partition parameters out of range");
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
    if (best < 0) throw InputError("targets: the medial axis has no A1A3 point to start a cut from");
    const ScaffoldPoint& point = s.points[static_cast<std::size_t>(best)];
    int sheet = -1, target = -1;
    bd = 1e300;
    for (std::size_t k = 0; k < s.sheets.size(); ++k) {
      if (members_in(s, point, static_cast<int>(k)).empty()) continue;
      for (int v : x.rim[k]) {
        const double d = (s.complex.vertices.row(v).transpose() - m.target).norm();
        if (d < bd && std::find(point.members.begin(), point.members.end(), v) == point.members.end()) {
          bd = d;
          sheet = static_cast<int>(k);
          target = v;
        }
      }
    }
    if (target < 0) throw InputError("targets: no rim vertex on a sheet of the A1A3 point nearest the source");
    std::vector<char> is_target(static_cast<std::size_t>(s.complex.vertex_count()), 0);
    is_target[static_cast<std::size_t>(target)] = 1;
    const Search r = dijkstra(x, sheet, members_in(s, point, sheet), is_target);
    if (r.cost[static_cast<std::size_t>(target)] >= 1e300)
      throw InputError("targets: the rim vertex nearest the target cannot be reached within its sheet");
    std::vector<int> edges;
    Cut cut = trace(x, r, target, sheet, best, edges);
    cut.manual = true;
    accept(x, out, std::move(cut), edges);
    manual_sheet[static_cast<std::size_t>(sheet)] = 1;
  }
  for (std::size_t k = 0; k < s.sheets.size(); ++k)
    if (!manual_sheet[k] && s.sheets[k].area_mm2 >= params.min_sheet_area * total)
      automatic_cuts(x, out, static_cast<int>(k));
  build_pieces(s, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rvmedial
