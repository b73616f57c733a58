// Pieces that follow labels carried onto the faces (a cycle-consistent partition's phases
// other than its reference): fill, even, absorb small runs, cut the borders, make disks.
#include <algorithm>
#include <chrono>
#include <map>
#include <numeric>

#include "core/error.hpp"
#include "core/merge_small.hpp"
#include "core/union_find.hpp"
#include "partition/search.hpp"

namespace rvmedial {

using namespace partition_detail;

namespace {

// Per face of the sheet (by its index in the sheet's list), its neighbours across the edges
// that join them, in the order of the sheet's edges: face k's are list[offsets[k] ..
// offsets[k + 1]). One array, not a vector per face: building those was 3.4 ms of a heart
// phase's 27 ms walk step.
struct FaceNeighbours {
  std::vector<int> offsets, list;
  const int* begin(std::size_t k) const { return list.data() + offsets[k]; }
  const int* end(std::size_t k) const { return list.data() + offsets[k + 1]; }
};

FaceNeighbours face_neighbours(const Context& x, int sheet) {
  const auto& edges = x.sheet_edges[static_cast<std::size_t>(sheet)];
  FaceNeighbours out;
  out.offsets.assign(x.sheet_faces[static_cast<std::size_t>(sheet)].size() + 1, 0);
  for (const auto& [i, a, b] : edges) {
    ++out.offsets[static_cast<std::size_t>(a) + 1];
    ++out.offsets[static_cast<std::size_t>(b) + 1];
  }
  std::partial_sum(out.offsets.begin(), out.offsets.end(), out.offsets.begin());
  out.list.resize(static_cast<std::size_t>(out.offsets.back()));
  std::vector<int> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (const auto& [i, a, b] : edges) {
    out.list[static_cast<std::size_t>(fill[static_cast<std::size_t>(a)]++)] = b;
    out.list[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] = a;
  }
  return out;
}

// Faces with no label take the label of the labelled face that reaches them first, breadth
// first over the sheet's interior edges, in face order.
void fill_unlabelled(const Context& x, int sheet, const FaceNeighbours& next,
                     std::vector<int>& label) {
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  std::vector<int> queue;
  for (std::size_t k = 0; k < faces.size(); ++k)
    if (label[static_cast<std::size_t>(faces[k])] >= 0) queue.push_back(static_cast<int>(k));
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (const int* it = next.begin(static_cast<std::size_t>(queue[q]));
         it != next.end(static_cast<std::size_t>(queue[q])); ++it) {
      const int n = *it;
      int& l = label[static_cast<std::size_t>(faces[static_cast<std::size_t>(n)])];
      if (l >= 0) continue;
      l = label[static_cast<std::size_t>(faces[static_cast<std::size_t>(queue[q])])];
      queue.push_back(n);
    }
}

// Rounds of the majority filter over the sheet's faces (all faces updated at once).
void smooth(const Context& x, int sheet, const FaceNeighbours& next, int rounds,
            std::vector<int>& label) {
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  std::vector<int> out(faces.size()), seen;
  for (int r = 0; r < rounds; ++r) {
    for (std::size_t k = 0; k < faces.size(); ++k) {
      const int own = label[static_cast<std::size_t>(faces[k])];
      seen.assign(1, own);
      bool same = true;  // every neighbour has the own label (most faces): it stays
      for (const int* n = next.begin(k); n != next.end(k); ++n) {
        seen.push_back(label[static_cast<std::size_t>(faces[static_cast<std::size_t>(*n)])]);
        same = same && seen.back() == own;
      }
      if (same) {
        out[k] = own;
        continue;
      }
      std::sort(seen.begin(), seen.end());
      int best = own, best_n = static_cast<int>(std::count(seen.begin(), seen.end(), own));
      for (std::size_t j = 0; j < seen.size();) {
        std::size_t e = j;
        while (e < seen.size() && seen[e] == seen[j]) ++e;
        if (static_cast<int>(e - j) > best_n) {  // a strict majority over the own label
          best = seen[j];
          best_n = static_cast<int>(e - j);
        }
        j = e;
      }
      out[k] = best;
    }
    for (std::size_t k = 0; k < faces.size(); ++k)
      label[static_cast<std::size_t>(faces[k])] = out[k];
  }
}

// Runs of one label under `min_area` join the neighbouring run with the longest shared border,
// smallest first (ties: the lower run), until none is left that has a neighbour.
void absorb_runs(const Context& x, int sheet, double min_area, std::vector<int>& label) {
  const std::vector<int>& faces = x.sheet_faces[static_cast<std::size_t>(sheet)];
  const auto& edges = x.sheet_edges[static_cast<std::size_t>(sheet)];
  std::vector<int> run(faces.size());
  std::iota(run.begin(), run.end(), 0);
  for (const auto& [i, a, b] : edges)
    if (label[static_cast<std::size_t>(faces[static_cast<std::size_t>(a)])] ==
        label[static_cast<std::size_t>(faces[static_cast<std::size_t>(b)])]) {
      const int ra = find_root(run, a), rb = find_root(run, b);
      run[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  std::vector<double> area(faces.size(), 0.0);
  for (std::size_t k = 0; k < faces.size(); ++k)
    area[static_cast<std::size_t>(find_root(run, static_cast<int>(k)))] +=
        x.face_area[static_cast<std::size_t>(faces[k])];
  std::map<std::pair<int, int>, double> border;
  for (const auto& [i, a, b] : edges) {
    const int ra = find_root(run, a), rb = find_root(run, b);
    if (ra == rb) continue;
    const auto& ends = x.e.ends[static_cast<std::size_t>(i)];
    border[std::minmax(ra, rb)] +=
        (x.s.complex.vertices.row(ends[0]) - x.s.complex.vertices.row(ends[1])).norm();
  }
  std::vector<int> run_label(faces.size(), -1);
  std::vector<char> root(faces.size(), 0);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const int r = find_root(run, static_cast<int>(k));
    run_label[static_cast<std::size_t>(r)] = label[static_cast<std::size_t>(faces[k])];
    root[static_cast<std::size_t>(r)] = 1;
  }
  std::vector<int> into = merge_small(area, border, min_area, &root);
  for (std::size_t k = 0; k < faces.size(); ++k)
    label[static_cast<std::size_t>(faces[k])] =
        run_label[static_cast<std::size_t>(find_root(into, find_root(run, static_cast<int>(k))))];
}

// The interior edge of `sheet` between v and w, -1 if none (a seam the sheet runs across).
int inner_edge(const Context& x, int v, int w, int sheet) {
  for (int k = x.offsets[static_cast<std::size_t>(v)];
       k < x.offsets[static_cast<std::size_t>(v) + 1]; ++k) {
    const auto [n, e] = x.adjacent[static_cast<std::size_t>(k)];
    if (n == w && x.edge_sheet[static_cast<std::size_t>(e)] == sheet) return e;
  }
  return -1;
}

// The stretch vertices[from..to] of a cut moved onto the cheapest ridge path (the automatic
// cuts' edge cost) between its ends within `hops` rings of edges of where it ran, never
// across another cut. Returns the new stretch, or the old one if it runs across a seam or no
// such path exists. Keeps is_cut and on_cut up to date.
std::vector<int> snap_stretch(Context& x, const std::vector<int>& vertices, std::size_t from,
                              std::size_t to, int sheet, int hops) {
  const std::vector<int> old(vertices.begin() + static_cast<std::ptrdiff_t>(from),
                             vertices.begin() + static_cast<std::ptrdiff_t>(to) + 1);
  if (old.size() < 3) return old;
  std::vector<int> edges;  // to free and, if no path, to restore
  for (std::size_t j = 1; j < old.size(); ++j) {
    const int e = inner_edge(x, old[j - 1], old[j], sheet);
    if (e < 0) return old;
    edges.push_back(e);
  }
  for (int e : edges) x.is_cut[static_cast<std::size_t>(e)] = 0;
  for (std::size_t j = 1; j + 1 < old.size(); ++j) x.on_cut[static_cast<std::size_t>(old[j])] = 0;
  const auto nv = static_cast<std::size_t>(x.s.complex.vertex_count());
  std::vector<char> corridor(nv, 0), is_target(nv, 0);
  std::vector<int> frontier(old), next;
  for (int v : frontier) corridor[static_cast<std::size_t>(v)] = 1;
  for (int h = 0; h < hops; ++h) {
    next.clear();
    for (int v : frontier)
      for (int k = x.offsets[static_cast<std::size_t>(v)];
           k < x.offsets[static_cast<std::size_t>(v) + 1]; ++k) {
        const int w = x.adjacent[static_cast<std::size_t>(k)].first;
        if (corridor[static_cast<std::size_t>(w)]) continue;
        corridor[static_cast<std::size_t>(w)] = 1;
        next.push_back(w);
      }
    frontier.swap(next);
  }
  is_target[static_cast<std::size_t>(old.back())] = 1;
  PieceLimit limit;
  limit.corridor = &corridor;
  const Search r = dijkstra(x, sheet, {old.front()}, is_target, {}, limit);
  std::vector<int> stretch = old;
  if (r.cost[static_cast<std::size_t>(old.back())] < 1e300) {
    stretch = trace(x, r, old.back(), sheet, -1, edges).vertices;
  }
  for (int e : edges) x.is_cut[static_cast<std::size_t>(e)] = 1;
  for (int v : stretch) x.on_cut[static_cast<std::size_t>(v)] = 1;
  return stretch;
}

// Each cut, stretch by stretch between the vertices a path cannot pass
// (its ends, junction members, rim and seam vertices), is moved onto the phase's ridge
// (snap_stretch); loops are kept.
void snap_to_ridges(Context& x, Partition& out, int hops) {
  for (Cut& cut : out.cuts) {
    if (cut.vertices.front() == cut.vertices.back() || cut.vertices.size() < 3) continue;
    std::vector<int> snapped{cut.vertices.front()};
    std::size_t from = 0;
    for (std::size_t j = 1; j < cut.vertices.size(); ++j) {
      const auto v = static_cast<std::size_t>(cut.vertices[j]);
      const bool anchor = j + 1 == cut.vertices.size() ||
                          x.s.vertex_kind[v] != PointKind::Interior || x.s.vertex_point[v] >= 0;
      if (!anchor) continue;
      const std::vector<int> stretch = snap_stretch(x, cut.vertices, from, j, cut.sheet, hops);
      snapped.insert(snapped.end(), stretch.begin() + 1, stretch.end());
      from = j;
    }
    cut.vertices = std::move(snapped);
    measure(x, cut);
  }
}

// Each piece's label: the one holding most of its area (ties: the lower label).
std::vector<int> majority_labels(const Context& x, const Partition& out,
                                 const std::vector<int>& label) {
  std::vector<std::map<int, double>> held(out.pieces.size());
  for (std::size_t f = 0; f < out.face_piece.size(); ++f)
    held[static_cast<std::size_t>(out.face_piece[f])][label[f]] += x.face_area[f];
  std::vector<int> out_label(out.pieces.size(), -1);
  for (std::size_t k = 0; k < held.size(); ++k) {
    double most = -1;
    for (const auto& [l, a] : held[k])
      if (a > most) {
        most = a;
        out_label[k] = l;
      }
  }
  return out_label;
}

// Pieces under `min_area` give their faces the label of the neighbouring piece of their sheet
// they share most border with. Returns whether any did.
bool give_small_pieces_away(const Context& x, const Partition& out, double min_area,
                            std::vector<int>& label) {
  std::map<std::pair<int, int>, double> border;  // (small piece, neighbour) -> length
  for (std::size_t k = 0; k < x.sheet_edges.size(); ++k)
    for (const auto& [i, a, b] : x.sheet_edges[k]) {
      const int pa = out.face_piece[static_cast<std::size_t>(
                    x.sheet_faces[k][static_cast<std::size_t>(a)])],
                pb = out.face_piece[static_cast<std::size_t>(
                    x.sheet_faces[k][static_cast<std::size_t>(b)])];
      if (pa == pb) continue;
      const auto& ends = x.e.ends[static_cast<std::size_t>(i)];
      const double len =
          (x.s.complex.vertices.row(ends[0]) - x.s.complex.vertices.row(ends[1])).norm();
      if (out.pieces[static_cast<std::size_t>(pa)].area_mm2 < min_area) border[{pa, pb}] += len;
      if (out.pieces[static_cast<std::size_t>(pb)].area_mm2 < min_area) border[{pb, pa}] += len;
    }
  std::vector<int> to(out.pieces.size(), -1);
  std::vector<double> best(out.pieces.size(), 0.0);
  for (const auto& [pair, len] : border)
    if (len > best[static_cast<std::size_t>(pair.first)] &&
        out.pieces[static_cast<std::size_t>(pair.second)].area_mm2 >= min_area) {
      best[static_cast<std::size_t>(pair.first)] = len;
      to[static_cast<std::size_t>(pair.first)] = pair.second;
    }
  const std::vector<int> piece_label = majority_labels(x, out, label);
  bool any = false;
  for (std::size_t f = 0; f < out.face_piece.size(); ++f) {
    const int t = to[static_cast<std::size_t>(out.face_piece[f])];
    if (t < 0) continue;
    label[f] = piece_label[static_cast<std::size_t>(t)];
    any = true;
  }
  return any;
}

}  // namespace

Partition partition_from_labels(const Scaffold& s, const CurvatureField& c,
                                const std::vector<int>& face_label, const PartitionParams& params) {
  validate(params);
  if (face_label.size() != static_cast<std::size_t>(s.complex.face_count()))
    throw ParameterError("partition_from_labels: one label per medial-axis face is needed");
  const auto start = std::chrono::steady_clock::now();
  Context x = make_context(s, c, params);
  std::vector<int> label = face_label;
  int fresh = 0;
  for (int l : label) fresh = std::max(fresh, l + 1);
  double total = 0;
  for (const ScaffoldSheet& sh : s.sheets) total += sh.area_mm2;
  // A border's chains end where it does (on the sheet's boundary) and where three labels
  // meet: where other than two border edges meet. Through a junction's members or across a
  // seam the sheet runs over, a border goes on as one cut.
  const std::vector<char> is_node(static_cast<std::size_t>(s.complex.vertex_count()), 0);
  for (std::size_t k = 0; k < s.sheets.size(); ++k) {
    const int sheet = static_cast<int>(k);
    const std::vector<int>& faces = x.sheet_faces[k];
    if (std::none_of(faces.begin(), faces.end(),
                     [&](int f) { return label[static_cast<std::size_t>(f)] >= 0; })) {
      for (int f : faces) label[static_cast<std::size_t>(f)] = fresh;
      ++fresh;
      continue;
    }
    const FaceNeighbours next = face_neighbours(x, sheet);
    fill_unlabelled(x, sheet, next, label);
    smooth(x, sheet, next, params.label_smoothing, label);
    absorb_runs(x, sheet, params.min_part_share * total, label);
  }
  // Cut the borders and snap them; a piece the snapping left under min_part_share gives its
  // faces to the neighbour it shares most border with, and the borders are cut again (each
  // round removes a run, so this ends; a few rounds at most in practice).
  Partition out;
  for (int round = 0;; ++round) {
    out = {};
    std::fill(x.is_cut.begin(), x.is_cut.end(), 0);
    std::fill(x.on_cut.begin(), x.on_cut.end(), 0);
    for (std::size_t k = 0; k < s.sheets.size(); ++k) {
      std::vector<int> border;
      for (const auto& [i, a, b] : x.sheet_edges[k])
        if (label[static_cast<std::size_t>(x.sheet_faces[k][static_cast<std::size_t>(a)])] !=
            label[static_cast<std::size_t>(x.sheet_faces[k][static_cast<std::size_t>(b)])])
          border.push_back(i);
      cut_along(x, out, static_cast<int>(k), border, is_node);
    }
    snap_to_ridges(x, out, params.snap_hops);
    build_pieces(s, x.e, out);
    if (round == 8 || !give_small_pieces_away(x, out, params.min_part_share * total, label)) break;
  }
  make_disks(x, out, true);  // the last round built the pieces for its cuts
  out.piece_part = majority_labels(x, out, label);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rvmedial
