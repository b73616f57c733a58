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

namespace rvmedial {

namespace {

// The pieces of `faces` only (all faces when null), `edges` being every edge on them (all
// edges when null); other faces get piece -1. A trial cut needs only its sheet's pieces.
void build_pieces_of(const Scaffold& s, const detail::ComplexEdges& e, Partition& p,
                     const std::vector<int>* faces, const std::vector<int>* edges);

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
  std::vector<std::vector<int>> sheet_faces, sheet_edges;  // per sheet: faces, interior edges
  std::vector<std::vector<int>> sheet_touch_edges;         // per sheet: every edge on its faces
  std::vector<int> face_local;                             // a face's index in its sheet's list
  std::vector<double> edge_cost;  // per interior edge: its Dijkstra cost (PartitionParams)
};

bool passable(const Context& x, int v) {
  return x.s.vertex_kind[static_cast<std::size_t>(v)] == PointKind::Interior &&
         x.s.vertex_point[static_cast<std::size_t>(v)] < 0 &&
         !x.on_cut[static_cast<std::size_t>(v)];
}

Context make_context(const Scaffold& s, const CurvatureField& c, const PartitionParams& p) {
  Context x{s,
            c,
            p,
            detail::complex_edges(s.complex.face_offsets, s.complex.face_vertices),
            face_areas(s.complex),
            {},
            {},
            {},
            {},
            {},
            {},
            {},
            {},
            {},
            {},
            {}};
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
  std::vector<std::vector<std::pair<int, int>>> adj(nv);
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
      x.sheet_edges[static_cast<std::size_t>(a)].push_back(static_cast<int>(i));
      adj[static_cast<std::size_t>(x.e.ends[i][0])].emplace_back(x.e.ends[i][1],
                                                                 static_cast<int>(i));
      adj[static_cast<std::size_t>(x.e.ends[i][1])].emplace_back(x.e.ends[i][0],
                                                                 static_cast<int>(i));
    } else if (x.e.face_count[i] == 1) {
      for (int v : x.e.ends[i])
        x.rim[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(*faces.begin())])]
            .push_back(v);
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

// Areas of the parts of `sheet` with the current cuts plus `extra` edges cut (marked in
// is_cut for the count, then unmarked: cheaper than a lookup per edge).
std::vector<double> part_areas(Context& x, int sheet, const std::vector<int>& extra) {
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  std::vector<int> parent(faces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto local = [&](int f) { return x.face_local[static_cast<std::size_t>(f)]; };
  std::vector<int> marked;
  for (int i : extra)
    if (!x.is_cut[static_cast<std::size_t>(i)]) {
      x.is_cut[static_cast<std::size_t>(i)] = 1;
      marked.push_back(i);
    }
  for (int i : x.sheet_edges[static_cast<std::size_t>(sheet)]) {
    if (x.is_cut[static_cast<std::size_t>(i)]) continue;
    const auto fs = x.e.faces_of(i);
    parent[static_cast<std::size_t>(find_root(parent, local(*fs.begin())))] =
        find_root(parent, local(*(fs.begin() + 1)));
  }
  for (int i : marked) x.is_cut[static_cast<std::size_t>(i)] = 0;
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

// Dijkstra from the source vertices within `sheet`; targets end paths. Returns per target
// reached its cost, and the predecessor map.
struct Search {
  std::vector<double> cost;
  std::vector<int> previous;  // vertex
  std::vector<int> via;       // edge
};

// Within one piece only (recursive subdivision): its interior edges; closer than `reach` to a
// cut, a path may only move away from it.
struct PieceLimit {
  const std::vector<int>* face_piece = nullptr;
  int piece = -1;
  const std::vector<double>* cut_distance = nullptr;  // per vertex, up to reach
  double reach = 0;
};

Search dijkstra(const Context& x, int sheet, const std::vector<int>& sources,
                const std::vector<char>& is_target, const std::vector<int>& also_passable = {},
                const PieceLimit& limit = {}) {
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
  while (!queue.empty()) {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > r.cost[static_cast<std::size_t>(v)]) continue;
    if (!is_source[static_cast<std::size_t>(v)] &&
        (is_target[static_cast<std::size_t>(v)] || !can_pass(v)))
      continue;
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

int non_disks(const Partition& p, int sheet) {
  int n = 0;
  for (const Piece& piece : p.pieces) n += piece.sheet == sheet && !piece.disk();
  return n;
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
    const Search r = dijkstra(x, sheet, sources, is_target, members);
    std::vector<std::pair<double, int>> candidates;
    for (std::size_t v = 0; v < is_target.size(); ++v)
      if (is_target[v] && r.cost[v] < 1e300 &&
          (s.complex.vertices.row(static_cast<Eigen::Index>(v)).transpose() - point.position)
                  .norm() >= x.p.min_target_distance * extent)
        candidates.emplace_back(r.cost[v], static_cast<int>(v));
    std::sort(candidates.begin(), candidates.end());
    if (candidates.size() > static_cast<std::size_t>(x.p.max_candidates))
      candidates.resize(static_cast<std::size_t>(x.p.max_candidates));
    const std::size_t parts_before = part_areas(x, sheet, {}).size();
    // Non-disk pieces of this sheet, with the accepted cuts plus `extra` (a trial).
    auto sheet_non_disks = [&](const Cut* extra) {
      Partition q;
      q.cuts = out.cuts;
      if (extra) q.cuts.push_back(*extra);
      build_pieces_of(s, x.e, q, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                      &x.sheet_touch_edges[static_cast<std::size_t>(sheet)]);
      return non_disks(q, sheet);
    };
    int non_disks_before = -1;              // computed when a candidate first gets that far
    std::vector<Eigen::Vector3d> rejected;  // targets tried: their neighbours end alike
    for (const auto& [cost, target] : candidates) {
      const Eigen::Vector3d at = s.complex.vertices.row(target).transpose();
      if (std::any_of(rejected.begin(), rejected.end(),
                      [&](const Eigen::Vector3d& r) { return (r - at).norm() < 0.05 * extent; }))
        continue;
      rejected.push_back(at);
      std::vector<int> edges;
      Cut cut = trace(x, r, target, sheet, static_cast<int>(pi), edges);
      if (cut.mean_abs_curvature < x.p.ridge_ratio * k_sheet) continue;
      const std::vector<double> parts = part_areas(x, sheet, edges);
      if (parts.size() <= parts_before) continue;  // does not divide the sheet
      if (*std::min_element(parts.begin(), parts.end()) < x.p.min_piece_area * sh.area_mm2)
        continue;
      // Nor may a cut leave more of the sheet's pieces that are not disks.
      if (non_disks_before < 0) non_disks_before = sheet_non_disks(nullptr);
      if (sheet_non_disks(&cut) > non_disks_before) continue;
      accept(x, out, std::move(cut), edges);
      break;
    }
  }
}

}  // namespace

void build_pieces(const Scaffold& s, Partition& p) {
  build_pieces(s, detail::complex_edges(s.complex.face_offsets, s.complex.face_vertices), p);
}

void build_pieces(const Scaffold& s, const detail::ComplexEdges& e, Partition& p) {
  build_pieces_of(s, e, p, nullptr, nullptr);
}

namespace {

void build_pieces_of(const Scaffold& s, const detail::ComplexEdges& e, Partition& p,
                     const std::vector<int>* faces, const std::vector<int>* edges) {
  const int nf = s.complex.face_count();
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  std::vector<char> on_cut(nv, 0);
  std::set<std::pair<int, int>> cut_edges;
  for (const Cut& c : p.cuts)
    for (std::size_t i = 0; i < c.vertices.size(); ++i) {
      on_cut[static_cast<std::size_t>(c.vertices[i])] = 1;
      if (i > 0) cut_edges.insert(std::minmax(c.vertices[i - 1], c.vertices[i]));
    }
  std::vector<char> is_cut(e.ends.size(), 0);
  for (std::size_t i = 0; i < e.ends.size(); ++i)
    is_cut[i] = on_cut[static_cast<std::size_t>(e.ends[i][0])] &&
                on_cut[static_cast<std::size_t>(e.ends[i][1])] &&
                cut_edges.count({e.ends[i][0], e.ends[i][1]}) > 0;
  // Iterates over the subset, or everything.
  auto each_face = [&](auto&& fn) {
    if (faces)
      for (int f : *faces) fn(f);
    else
      for (int f = 0; f < nf; ++f) fn(f);
  };
  auto each_edge = [&](auto&& fn) {
    if (edges)
      for (int i : *edges) fn(static_cast<std::size_t>(i));
    else
      for (std::size_t i = 0; i < e.ends.size(); ++i) fn(i);
  };
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  each_edge([&](std::size_t i) {
    if (e.face_count[i] != 2 || is_cut[i]) return;
    const auto fs = e.faces_of(static_cast<int>(i));
    const int a = find_root(parent, *fs.begin()), b = find_root(parent, *(fs.begin() + 1));
    if (s.face_sheet[static_cast<std::size_t>(*fs.begin())] !=
        s.face_sheet[static_cast<std::size_t>(*(fs.begin() + 1))])
      return;
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  });
  std::vector<int> id(static_cast<std::size_t>(nf), -1);
  p.face_piece.assign(static_cast<std::size_t>(nf), -1);
  p.pieces.clear();
  const std::vector<double> area = face_areas(s.complex);
  each_face([&](int f) {
    int& r = id[static_cast<std::size_t>(find_root(parent, f))];
    if (r < 0) {
      r = static_cast<int>(p.pieces.size());
      p.pieces.emplace_back();
      p.pieces.back().sheet = s.face_sheet[static_cast<std::size_t>(f)];
    }
    p.face_piece[static_cast<std::size_t>(f)] = r;
    ++p.pieces[static_cast<std::size_t>(r)].faces;
    p.pieces[static_cast<std::size_t>(r)].area_mm2 += area[static_cast<std::size_t>(f)];
  });
  // Topology of each piece cut open along the cuts: a vertex counts once per piece, and on a
  // cut once per fan of its faces in the piece that no cut separates (a pinch where a rim
  // touches itself does not change the homotopy type); a cut edge with the piece on both
  // sides counts twice. Boundary loops: components of the boundary edges (one face in the
  // piece, or cut).
  const std::size_t np = p.pieces.size();
  auto key = [](int piece, int v) {
    return (static_cast<std::uint64_t>(piece) << 32) | static_cast<std::uint32_t>(v);
  };
  // Vertices per piece: faces grouped by piece (a counting sort), a stamp per vertex.
  std::vector<std::pair<std::uint64_t, int>> cut_corners;  // (piece, vertex) on a cut -> face
  std::vector<int> piece_offsets(np + 1, 0), by_piece;
  each_face([&](int f) {
    ++piece_offsets[static_cast<std::size_t>(p.face_piece[static_cast<std::size_t>(f)]) + 1];
  });
  std::partial_sum(piece_offsets.begin(), piece_offsets.end(), piece_offsets.begin());
  by_piece.resize(static_cast<std::size_t>(piece_offsets[np]));
  {
    std::vector<int> fill(piece_offsets.begin(), piece_offsets.end() - 1);
    each_face([&](int f) {
      by_piece[static_cast<std::size_t>(
          fill[static_cast<std::size_t>(p.face_piece[static_cast<std::size_t>(f)])]++)] = f;
    });
  }
  std::vector<long long> V(np, 0), E(np, 0);
  std::vector<int> stamp(nv, -1);
  for (std::size_t k = 0; k < np; ++k)
    for (int j = piece_offsets[k]; j < piece_offsets[k + 1]; ++j) {
      const int f = by_piece[static_cast<std::size_t>(j)];
      for (int c = s.complex.face_offsets[static_cast<std::size_t>(f)];
           c < s.complex.face_offsets[static_cast<std::size_t>(f) + 1]; ++c) {
        const int v = s.complex.face_vertices[static_cast<std::size_t>(c)];
        if (on_cut[static_cast<std::size_t>(v)])
          cut_corners.emplace_back(key(static_cast<int>(k), v), f);
        if (stamp[static_cast<std::size_t>(v)] == static_cast<int>(k)) continue;
        stamp[static_cast<std::size_t>(v)] = static_cast<int>(k);
        ++V[k];
      }
    }
  std::vector<std::pair<std::uint64_t, std::uint64_t>> boundary;    // per piece, as corner keys
  std::map<std::uint64_t, std::vector<std::pair<int, int>>> joins;  // cut corner -> joined faces
  std::vector<std::pair<int, int>> in_piece;                        // per edge: (piece, face)
  each_edge([&](std::size_t i) {
    in_piece.clear();
    for (int f : e.faces_of(static_cast<int>(i)))
      if (p.face_piece[static_cast<std::size_t>(f)] >= 0)
        in_piece.emplace_back(p.face_piece[static_cast<std::size_t>(f)], f);
    std::sort(in_piece.begin(), in_piece.end());
    for (std::size_t j = 0; j < in_piece.size();) {
      std::size_t k = j;
      while (k < in_piece.size() && in_piece[k].first == in_piece[j].first) ++k;
      const int piece = in_piece[j].first;
      const bool two = k - j == 2, joined = two && !is_cut[i];
      E[static_cast<std::size_t>(piece)] += two && is_cut[i] ? 2 : 1;
      if (joined) {
        for (int v : e.ends[i])
          if (on_cut[static_cast<std::size_t>(v)])
            joins[key(piece, v)].emplace_back(in_piece[j].second, in_piece[j + 1].second);
      } else {
        boundary.emplace_back(key(piece, e.ends[i][0]), key(piece, e.ends[i][1]));
      }
      j = k;
    }
  });
  // Extra copies at cut vertices: fans of the piece's faces there.
  std::sort(cut_corners.begin(), cut_corners.end());
  for (std::size_t j = 0; j < cut_corners.size();) {
    std::size_t k = j;
    while (k < cut_corners.size() && cut_corners[k].first == cut_corners[j].first) ++k;
    std::map<int, int> index;
    for (std::size_t i = j; i < k; ++i)
      index.emplace(cut_corners[i].second, static_cast<int>(index.size()));
    std::vector<int> up(index.size());
    std::iota(up.begin(), up.end(), 0);
    const auto it = joins.find(cut_corners[j].first);
    if (it != joins.end())
      for (const auto& [a, b] : it->second)
        up[static_cast<std::size_t>(find_root(up, index[a]))] = find_root(up, index[b]);
    int fans = 0;
    for (std::size_t i = 0; i < up.size(); ++i)
      fans += find_root(up, static_cast<int>(i)) == static_cast<int>(i);
    V[static_cast<std::size_t>(cut_corners[j].first >> 32)] += fans - 1;
    j = k;
  }
  // Boundary loops per piece.
  std::vector<std::uint64_t> bv;
  for (const auto& [a, b] : boundary) {
    bv.push_back(a);
    bv.push_back(b);
  }
  std::sort(bv.begin(), bv.end());
  bv.erase(std::unique(bv.begin(), bv.end()), bv.end());
  std::vector<int> up(bv.size());
  std::iota(up.begin(), up.end(), 0);
  auto at = [&](std::uint64_t k) {
    return static_cast<int>(std::lower_bound(bv.begin(), bv.end(), k) - bv.begin());
  };
  for (const auto& [a, b] : boundary)
    up[static_cast<std::size_t>(find_root(up, at(a)))] = find_root(up, at(b));
  std::vector<int> loops(np, 0);
  for (std::size_t i = 0; i < bv.size(); ++i)
    if (find_root(up, static_cast<int>(i)) == static_cast<int>(i))
      ++loops[static_cast<std::size_t>(bv[i] >> 32)];
  for (std::size_t k = 0; k < np; ++k) {
    p.pieces[k].euler_characteristic = static_cast<int>(V[k] - E[k] + p.pieces[k].faces);
    p.pieces[k].boundary_loops = loops[k];
  }
}

// A piece that is not a disk (a sheet with holes, or one whose boundary comes in several
// loops) gets the cheapest ridge path joining two of its boundary loops, until it is one
// (or no such path exists).
void disk_cuts(Context& x, Partition& out, int max_cuts) {
  const Scaffold& s = x.s;
  for (int round = 0; round < max_cuts; ++round) {
    build_pieces(s, x.e, out);
    int piece = -1;
    for (std::size_t k = 0; k < out.pieces.size() && piece < 0; ++k)
      if (!out.pieces[k].disk() && out.pieces[k].boundary_loops >= 2) piece = static_cast<int>(k);
    if (piece < 0) return;
    const int sheet = out.pieces[static_cast<std::size_t>(piece)].sheet;
    // The piece's boundary vertices by loop.
    std::map<int, int> index;
    std::vector<std::array<int, 2>> bedges;
    for (std::size_t i = 0; i < x.e.ends.size(); ++i) {
      int n = 0;
      for (int f : x.e.faces_of(static_cast<int>(i)))
        n += out.face_piece[static_cast<std::size_t>(f)] == piece;
      if (n == 1 || (n == 2 && x.is_cut[i])) {
        bedges.push_back(x.e.ends[i]);
        for (int v : x.e.ends[i]) index.emplace(v, static_cast<int>(index.size()));
      }
    }
    std::vector<int> up(index.size());
    std::iota(up.begin(), up.end(), 0);
    for (const auto& b : bedges)
      up[static_cast<std::size_t>(find_root(up, index[b[0]]))] = find_root(up, index[b[1]]);
    std::vector<int> sources;
    std::vector<char> is_target(static_cast<std::size_t>(s.complex.vertex_count()), 0);
    const int first = find_root(up, index.begin()->second);
    for (const auto& [v, i] : index) {
      if (find_root(up, i) == first)
        sources.push_back(v);
      else
        is_target[static_cast<std::size_t>(v)] = 1;
    }
    const Search r = dijkstra(x, sheet, sources, is_target);
    int best = -1;
    for (const auto& [v, i] : index)
      if (is_target[static_cast<std::size_t>(v)] && r.cost[static_cast<std::size_t>(v)] < 1e300 &&
          (best < 0 ||
           r.cost[static_cast<std::size_t>(v)] < r.cost[static_cast<std::size_t>(best)]))
        best = v;
    if (best < 0) return;
    std::vector<int> edges;
    Cut cut = trace(x, r, best, sheet, -1, edges);
    if (edges.empty()) return;
    accept(x, out, std::move(cut), edges);
  }
  build_pieces(s, x.e, out);
}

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
                              {&before.face_piece, static_cast<int>(piece), &cut_distance, reach});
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
      build_pieces_of(s, x.e, trial, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                      &x.sheet_touch_edges[static_cast<std::size_t>(sheet)]);
      std::map<int, double> sides;
      for (int f : x.sheet_faces[static_cast<std::size_t>(sheet)])
        if (before.face_piece[static_cast<std::size_t>(f)] == static_cast<int>(piece))
          sides[trial.face_piece[static_cast<std::size_t>(f)]] +=
              x.face_area[static_cast<std::size_t>(f)];
      if (sides.size() < 2) continue;
      double smallest = 1e300;
      for (const auto& [k, a] : sides) smallest = std::min(smallest, a);
      if (smallest < p.min_piece_area * info.area_mm2) continue;
      if (non_disks_before < 0) {
        Partition now;
        now.cuts = out.cuts;
        build_pieces_of(s, x.e, now, &x.sheet_faces[static_cast<std::size_t>(sheet)],
                        &x.sheet_touch_edges[static_cast<std::size_t>(sheet)]);
        non_disks_before = non_disks(now, sheet);
      }
      if (non_disks(trial, sheet) > non_disks_before) continue;
      accept(x, out, std::move(cut), edges);
      break;
    }
  }
}

}  // namespace

Partition partition(const Scaffold& s, const CurvatureField& c, const PartitionParams& params,
                    const std::vector<ManualTarget>& manual) {
  if (!(params.flat_cost > 0) || !(params.min_target_distance >= 0) ||
      !(params.min_piece_area >= 0 && params.min_piece_area < 0.5) || !(params.ridge_ratio >= 0) ||
      params.max_candidates < 1 || !(params.min_sheet_area >= 0) || params.recursive_levels < 0 ||
      !(params.recursive_min_area >= 0) || !(params.recursive_min_curvature >= 0))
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
  disk_cuts(x, out, 16);  // leaves out.pieces built for its cuts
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
