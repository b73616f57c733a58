// Every piece a topological disk (docs/partition.md, "Disks, always"): paths joining boundary
// loops, then a cut graph from a spanning tree of the faces for what they leave.
#include <algorithm>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/union_find.hpp"
#include "partition/pieces_detail.hpp"
#include "partition/search.hpp"

namespace rvmedial::partition_detail {

namespace {

// A piece that is not a disk (a sheet with holes, or one whose boundary comes in several
// loops) gets the cheapest ridge path joining two of its boundary loops, until it is one
// (or no such path exists). Leaves out.pieces built (`built`: they are on entry).
void disk_cuts(Context& x, Partition& out, int max_cuts, bool built) {
  const Scaffold& s = x.s;
  for (int round = 0; round < max_cuts; ++round) {
    if (round > 0 || !built) build_pieces(s, x.e, out);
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
      // The piece's boundary as build_pieces counts it: edges with one face in the piece, or
      // three or more (a seam within it), or two not joined (across a cut, or with a third
      // face of the sheet on the edge).
      if (n == 1 || n >= 3 ||
          (n == 2 &&
           (x.is_cut[i] || detail::sheet_faces_on(s, x.e, static_cast<int>(i), sheet) != 2))) {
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
    const Search r = dijkstra(x, sheet, sources, is_target, {}, {}, 1);  // the cheapest target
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

// The tree-cotree cut of one piece: its faces joined by a maximum spanning tree over the
// edges inside it (weight: the ridge cost of the edge, so cheap ridge edges stay out of the
// tree), the edges left out are a cut graph whose cutting leaves a tree of faces (a disk);
// its branches that end inside the piece are pruned (gluing a slit back keeps a disk), and
// what remains is cut as chains between branch points and the boundary. Adds the cuts.
void tree_cotree_cuts(Context& x, Partition& out, int piece) {
  const Scaffold& s = x.s;
  const int sheet = out.pieces[static_cast<std::size_t>(piece)].sheet;
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  std::map<int, int> local;  // face -> index in the piece
  for (int f : x.sheet_faces[static_cast<std::size_t>(sheet)])
    if (out.face_piece[static_cast<std::size_t>(f)] == piece)
      local.emplace(f, static_cast<int>(local.size()));
  struct Joined {
    double weight;
    int edge, a, b;
  };
  std::vector<Joined> joined;
  std::vector<char> boundary(nv, 0);
  std::vector<int> in;
  for (int i : x.sheet_touch_edges[static_cast<std::size_t>(sheet)]) {
    in.clear();
    for (int f : x.e.faces_of(i))
      if (out.face_piece[static_cast<std::size_t>(f)] == piece) in.push_back(f);
    if (in.empty()) continue;
    // Joined as build_pieces joins: not cut, and the only two faces of the sheet on the edge.
    if (in.size() == 2 && detail::sheet_faces_on(s, x.e, i, sheet) == 2 &&
        !x.is_cut[static_cast<std::size_t>(i)]) {
      // Edges that are not interior (a seam an absorbed sheet meets) stay in the tree.
      const double w = x.edge_sheet[static_cast<std::size_t>(i)] >= 0
                           ? x.edge_cost[static_cast<std::size_t>(i)]
                           : 1e300;
      joined.push_back({w, i, local[in[0]], local[in[1]]});
    } else {
      for (int v : x.e.ends[static_cast<std::size_t>(i)]) boundary[static_cast<std::size_t>(v)] = 1;
    }
  }
  std::sort(joined.begin(), joined.end(), [](const Joined& p, const Joined& q) {
    return p.weight != q.weight ? p.weight > q.weight : p.edge < q.edge;
  });
  std::vector<int> parent(local.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> graph;  // the cut graph's edges
  for (const Joined& j : joined) {
    const int ra = find_root(parent, j.a), rb = find_root(parent, j.b);
    if (ra != rb)
      parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    else
      graph.push_back(j.edge);
  }
  // A closed piece (no boundary) is a disk once one edge is slit: its cheapest.
  const bool closed = std::none_of(boundary.begin(), boundary.end(), [](char b) { return b; });
  std::sort(graph.begin(), graph.end());
  std::map<int, std::vector<int>> at;  // vertex -> its cut-graph edges
  for (int i : graph)
    for (int v : x.e.ends[static_cast<std::size_t>(i)]) at[v].push_back(i);
  std::vector<char> gone(x.e.ends.size(), 0);
  auto degree = [&](int v) {
    int d = 0;
    for (int i : at[v]) d += !gone[static_cast<std::size_t>(i)];
    return d;
  };
  std::vector<int> leaves;
  for (const auto& [v, edges] : at)
    if (!boundary[static_cast<std::size_t>(v)] && degree(v) == 1) leaves.push_back(v);
  while (!leaves.empty()) {
    const int v = leaves.back();
    leaves.pop_back();
    if (degree(v) != 1) continue;
    for (int i : at[v])
      if (!gone[static_cast<std::size_t>(i)]) {
        gone[static_cast<std::size_t>(i)] = 1;
        const auto& ends = x.e.ends[static_cast<std::size_t>(i)];
        const int w = ends[0] == v ? ends[1] : ends[0];
        if (!boundary[static_cast<std::size_t>(w)] && degree(w) == 1) leaves.push_back(w);
      }
  }
  std::vector<int> left;
  for (int i : graph)
    if (!gone[static_cast<std::size_t>(i)]) left.push_back(i);
  if (left.empty() && closed && !joined.empty()) left.push_back(joined.back().edge);
  cut_along(x, out, sheet, left, boundary);  // a closed piece's slit is one chain too
}

}  // namespace

void make_disks(Context& x, Partition& out, bool built) {
  // build_pieces is a function of the cuts alone: where the pieces are built for the cuts
  // they are not built again (on a cycle's walk step, whose pieces are disks already, two
  // builds for nothing were a third of partition_from_labels: 9 of 27 ms).
  disk_cuts(x, out, 16, built);
  bool cut = false;
  for (std::size_t k = 0; k < out.pieces.size(); ++k)
    if (!out.pieces[k].disk()) {
      tree_cotree_cuts(x, out, static_cast<int>(k));
      cut = true;
    }
  if (cut) build_pieces(x.s, x.e, out);
  for (std::size_t k = 0; k < out.pieces.size(); ++k)
    if (!out.pieces[k].disk())
      throw InternalError("piece " + std::to_string(k) + " of sheet " +
                          std::to_string(out.pieces[k].sheet) +
                          " is not a disk after cutting (Euler characteristic " +
                          std::to_string(out.pieces[k].euler_characteristic) + ", " +
                          std::to_string(out.pieces[k].boundary_loops) +
                          " boundary loops): please report this with the input");
}

}  // namespace rvmedial::partition_detail
