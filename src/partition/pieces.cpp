#include <algorithm>
#include <cstdint>
#include <map>
#include <numeric>
#include <set>

#include "core/union_find.hpp"
#include "partition/partition.hpp"
#include "partition/pieces_detail.hpp"

namespace rvmedial {

void build_pieces(const Scaffold& s, Partition& p) {
  detail::ComplexEdges own;
  build_pieces(s, face_edges(s, own), p);
}

void build_pieces(const Scaffold& s, const detail::ComplexEdges& e, Partition& p) {
  detail::build_pieces_of(s, e, p, nullptr, nullptr);
}

namespace detail {

void build_pieces_of(const Scaffold& s, const detail::ComplexEdges& e, Partition& p,
                     const std::vector<int>* faces, const std::vector<int>* edges,
                     const std::vector<double>* face_area) {
  const int nf = s.complex.face_count();
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  std::vector<char> on_cut(nv, 0);
  std::set<std::pair<int, int>> cut_edges;
  for (const Cut& c : p.cuts)
    for (std::size_t i = 0; i < c.vertices.size(); ++i) {
      on_cut[static_cast<std::size_t>(c.vertices[i])] = 1;
      if (i > 0) cut_edges.insert(std::minmax(c.vertices[i - 1], c.vertices[i]));
    }
  // Asked of the subset's edges only (each call is for one sheet among many).
  auto is_cut = [&](std::size_t i) {
    return on_cut[static_cast<std::size_t>(e.ends[i][0])] &&
           on_cut[static_cast<std::size_t>(e.ends[i][1])] &&
           cut_edges.count({e.ends[i][0], e.ends[i][1]}) > 0;
  };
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
  // Vertices where pieces are cut open: on a cut, or on an edge that holds three or more faces
  // of one sheet (the sheet folds onto itself there; such an edge joins none of them).
  std::vector<char> split(on_cut);
  each_edge([&](std::size_t i) {
    if (e.face_count[i] < 3) return;
    for (int f : e.faces_of(static_cast<int>(i)))
      if (detail::sheet_faces_on(s, e, static_cast<int>(i),
                                 s.face_sheet[static_cast<std::size_t>(f)]) == 3) {
        for (int v : e.ends[i]) split[static_cast<std::size_t>(v)] = 1;
        return;
      }
  });
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  // Faces join across an uncut edge that holds exactly two faces of their sheet: an interior
  // edge, or a seam where a sheet absorbed by its neighbour (ScaffoldParams::min_sheet_share)
  // meets it with a third sheet on the seam.
  auto join = [&](int f0, int f1) {
    const int a = find_root(parent, f0), b = find_root(parent, f1);
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  };
  std::vector<std::pair<int, int>> by_sheet;
  each_edge([&](std::size_t i) {
    if (e.face_count[i] < 2 || is_cut(i)) return;
    const auto fs = e.faces_of(static_cast<int>(i));
    if (e.face_count[i] == 2) {
      if (s.face_sheet[static_cast<std::size_t>(*fs.begin())] ==
          s.face_sheet[static_cast<std::size_t>(*(fs.begin() + 1))])
        join(*fs.begin(), *(fs.begin() + 1));
      return;
    }
    by_sheet.clear();
    for (int f : fs) by_sheet.emplace_back(s.face_sheet[static_cast<std::size_t>(f)], f);
    std::sort(by_sheet.begin(), by_sheet.end());
    for (std::size_t j = 0; j + 1 < by_sheet.size(); ++j)
      if (by_sheet[j].first == by_sheet[j + 1].first &&
          (j == 0 || by_sheet[j - 1].first != by_sheet[j].first) &&
          (j + 2 == by_sheet.size() || by_sheet[j + 2].first != by_sheet[j].first))
        join(by_sheet[j].second, by_sheet[j + 1].second);
  });
  std::vector<int> id(static_cast<std::size_t>(nf), -1);
  p.face_piece.assign(static_cast<std::size_t>(nf), -1);
  p.pieces.clear();
  // The scaffold's own areas where it holds them (face_areas(s) would copy them each call).
  std::vector<double> own_area;
  const bool held = s.face_area.size() == static_cast<std::size_t>(nf);
  if (!face_area && !held) own_area = face_areas(s.complex);
  const std::vector<double>& area = face_area ? *face_area : held ? s.face_area : own_area;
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
        if (split[static_cast<std::size_t>(v)])
          cut_corners.emplace_back(key(static_cast<int>(k), v), f);
        if (stamp[static_cast<std::size_t>(v)] == static_cast<int>(k)) continue;
        stamp[static_cast<std::size_t>(v)] = static_cast<int>(k);
        ++V[k];
      }
    }
  std::vector<std::pair<std::uint64_t, std::uint64_t>> boundary;    // per piece, as corner keys
  std::map<std::uint64_t, std::vector<std::pair<int, int>>> joins;  // cut corner -> joined faces
  std::vector<std::pair<int, int>> in_piece;                        // per edge: (piece, face)
  // An edge's faces in each piece: two join there when the union-find above joined them (not
  // across a cut, the only two of their sheet on the edge); otherwise the piece is cut open
  // along the edge, one copy per face, and the edge bounds it.
  auto count_edge = [&](std::size_t i, int piece, int faces, int f0, int f1, bool cut) {
    const bool joined =
        faces == 2 && !cut &&
        (e.face_count[i] == 2 ||
         detail::sheet_faces_on(s, e, static_cast<int>(i),
                                p.pieces[static_cast<std::size_t>(piece)].sheet) == 2);
    E[static_cast<std::size_t>(piece)] += joined ? 1 : faces;
    if (joined) {
      for (int v : e.ends[i])
        if (split[static_cast<std::size_t>(v)]) joins[key(piece, v)].emplace_back(f0, f1);
    } else {
      boundary.emplace_back(key(piece, e.ends[i][0]), key(piece, e.ends[i][1]));
    }
  };
  each_edge([&](std::size_t i) {
    const bool cut = is_cut(i);
    const auto fs = e.faces_of(static_cast<int>(i));
    if (fs.end() - fs.begin() == 2) {  // most edges: no sorting
      int f0 = *fs.begin(), f1 = *(fs.begin() + 1);
      if (f1 < f0) std::swap(f0, f1);
      const int p0 = p.face_piece[static_cast<std::size_t>(f0)],
                p1 = p.face_piece[static_cast<std::size_t>(f1)];
      if (p0 >= 0 && p0 == p1) {
        count_edge(i, p0, 2, f0, f1, cut);
      } else {
        if (p0 >= 0) count_edge(i, p0, 1, f0, -1, cut);
        if (p1 >= 0) count_edge(i, p1, 1, f1, -1, cut);
      }
      return;
    }
    in_piece.clear();
    for (int f : fs)
      if (p.face_piece[static_cast<std::size_t>(f)] >= 0)
        in_piece.emplace_back(p.face_piece[static_cast<std::size_t>(f)], f);
    std::sort(in_piece.begin(), in_piece.end());
    for (std::size_t j = 0; j < in_piece.size();) {
      std::size_t k = j;
      while (k < in_piece.size() && in_piece[k].first == in_piece[j].first) ++k;
      count_edge(i, in_piece[j].first, static_cast<int>(k - j), in_piece[j].second,
                 k - j == 2 ? in_piece[j + 1].second : -1, cut);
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

}  // namespace detail

}  // namespace rvmedial
