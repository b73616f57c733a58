#include "scaffold/scaffold.hpp"
#include "core/union_find.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>

#include "core/error.hpp"
#include "medial/complex_edges.hpp"
#include "scaffold/curves.hpp"

namespace rvmedial {

namespace {

// Edges with their kinds, by the number of faces on them.
void classify_edges(Scaffold& s, const detail::ComplexEdges& e) {
  s.edges = e.ends;
  s.edge_faces = e.face_count;
  for (auto b : s.complex.bare_edges) {
    if (b[0] > b[1]) std::swap(b[0], b[1]);
    s.edges.push_back(b);
    s.edge_faces.push_back(0);
  }
  s.edge_kind.resize(s.edges.size());
  for (std::size_t i = 0; i < s.edges.size(); ++i)
    s.edge_kind[i] = static_cast<EdgeKind>(std::min(s.edge_faces[i], 3));
}

// Sheets: faces joined across interior edges, except inside junctions. A part that lies
// wholly inside junctions then joins one neighbouring sheet (the first in edge order), never
// two, so a junction cannot merge the sheets that meet in it.
void build_sheets(Scaffold& s, const detail::ComplexEdges& e) {
  const MedialComplex& c = s.complex;
  const int nf = c.face_count();
  std::vector<int> parent(static_cast<std::size_t>(nf));
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<char> in_junction(static_cast<std::size_t>(nf), 1);  // every vertex in one
  for (int f = 0; f < nf; ++f)
    for (int k = c.face_offsets[static_cast<std::size_t>(f)];
         k < c.face_offsets[static_cast<std::size_t>(f) + 1]; ++k)
      if (s.vertex_point[static_cast<std::size_t>(c.face_vertices[static_cast<std::size_t>(k)])] <
          0)
        in_junction[static_cast<std::size_t>(f)] = 0;
  auto join = [&](int a, int b) {
    a = find_root(parent, a);
    b = find_root(parent, b);
    if (a == b) return;
    const char both =
        in_junction[static_cast<std::size_t>(a)] && in_junction[static_cast<std::size_t>(b)];
    parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    in_junction[static_cast<std::size_t>(std::min(a, b))] = both;
  };
  auto faces_of = [&](std::size_t i) {
    const auto faces = e.faces_of(static_cast<int>(i));
    return std::make_pair(*faces.begin(), *(faces.begin() + 1));
  };
  for (std::size_t i = 0; i < e.ends.size(); ++i)
    if (s.edge_kind[i] == EdgeKind::Interior && !detail::inside_junction(s, static_cast<int>(i))) {
      const auto [a, b] = faces_of(i);
      join(a, b);
    }
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < e.ends.size(); ++i) {
      if (s.edge_kind[i] != EdgeKind::Interior || !detail::inside_junction(s, static_cast<int>(i)))
        continue;
      const auto [a, b] = faces_of(i);
      const int ra = find_root(parent, a), rb = find_root(parent, b);
      if (ra != rb && (in_junction[static_cast<std::size_t>(ra)] ||
                       in_junction[static_cast<std::size_t>(rb)])) {
        join(ra, rb);
        changed = true;
      }
    }
  }
  // Sheet ids in order of their first face.
  std::vector<int> id(static_cast<std::size_t>(nf), -1);
  s.face_sheet.resize(static_cast<std::size_t>(nf));
  int sheets = 0;
  for (int f = 0; f < nf; ++f) {
    int& r = id[static_cast<std::size_t>(find_root(parent, f))];
    if (r < 0) r = sheets++;
    s.face_sheet[static_cast<std::size_t>(f)] = r;
  }
  s.sheets.assign(static_cast<std::size_t>(sheets), {});
}

// Vertex kinds from the rim and seam edges at each vertex.
void vertex_kinds(Scaffold& s) {
  const auto nv = static_cast<std::size_t>(s.complex.vertex_count());
  std::vector<int> rim(nv, 0), seam(nv, 0);
  for (std::size_t i = 0; i < s.edges.size(); ++i)
    for (int v : s.edges[i]) {
      if (s.edge_kind[i] == EdgeKind::Rim) ++rim[static_cast<std::size_t>(v)];
      if (s.edge_kind[i] == EdgeKind::Seam) ++seam[static_cast<std::size_t>(v)];
    }
  s.vertex_kind.assign(nv, PointKind::Interior);
  for (std::size_t v = 0; v < nv; ++v) {
    if (seam[v] >= 3)
      s.vertex_kind[v] = PointKind::A14;  // seams meet
    else if (seam[v] >= 1 && (rim[v] >= 1 || seam[v] == 1))
      s.vertex_kind[v] = PointKind::A1A3;  // a seam ends (on a rim, or, rarely, off any)
    else if (seam[v] == 2)
      s.vertex_kind[v] = PointKind::Seam;
    else if (rim[v] >= 1)
      s.vertex_kind[v] = PointKind::Rim;
  }
}

}  // namespace

namespace detail {

void vertex_sheet_lists(Scaffold& s) {
  const MedialComplex& c = s.complex;
  const int nf = c.face_count();
  // Sheets per vertex: the sheets of its face corners, bucketed by vertex, then each small
  // bucket sorted and deduplicated.
  const auto nv = static_cast<std::size_t>(c.vertex_count());
  std::vector<int> offsets(nv + 1, 0);
  for (int v : c.face_vertices) ++offsets[static_cast<std::size_t>(v) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> corner_sheet(c.face_vertices.size());
  {
    std::vector<int> fill(offsets.begin(), offsets.end() - 1);
    for (int f = 0; f < nf; ++f)
      for (int k = c.face_offsets[static_cast<std::size_t>(f)];
           k < c.face_offsets[static_cast<std::size_t>(f) + 1]; ++k)
        corner_sheet[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(c.face_vertices[static_cast<std::size_t>(k)])]++)] =
            s.face_sheet[static_cast<std::size_t>(f)];
  }
  s.vertex_sheet_offsets.assign(nv + 1, 0);
  s.vertex_sheets.clear();
  for (std::size_t v = 0; v < nv; ++v) {
    const auto b = corner_sheet.begin() + offsets[v], e = corner_sheet.begin() + offsets[v + 1];
    std::sort(b, e);
    const auto end = std::unique(b, e);
    s.vertex_sheets.insert(s.vertex_sheets.end(), b, end);
    s.vertex_sheet_offsets[v + 1] = static_cast<int>(s.vertex_sheets.size());
  }
}

void sheet_figures(Scaffold& s, const detail::ComplexEdges& e) {
  const MedialComplex& c = s.complex;
  for (ScaffoldCurve& curve : s.curves) curve.sheets.clear();
  const std::vector<double>& area = s.face_area;
  std::vector<double> weighted(s.sheets.size(), 0.0);
  for (int f = 0; f < c.face_count(); ++f) {
    ScaffoldSheet& sheet =
        s.sheets[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(f)])];
    const int b = c.face_offsets[static_cast<std::size_t>(f)],
              en = c.face_offsets[static_cast<std::size_t>(f) + 1];
    double r = 0;
    for (int k = b; k < en; ++k)
      r += c.radius[static_cast<std::size_t>(c.face_vertices[static_cast<std::size_t>(k)])];
    ++sheet.faces;
    sheet.area_mm2 += area[static_cast<std::size_t>(f)];
    weighted[static_cast<std::size_t>(s.face_sheet[static_cast<std::size_t>(f)])] +=
        area[static_cast<std::size_t>(f)] * r / (en - b);
  }
  for (std::size_t i = 0; i < s.sheets.size(); ++i)
    s.sheets[i].mean_radius_mm = s.sheets[i].area_mm2 > 0 ? weighted[i] / s.sheets[i].area_mm2 : 0;
  for (std::size_t i = 0; i < e.ends.size(); ++i) {
    const int curve = s.edge_curve[i];
    if (curve < 0) continue;
    for (int f : e.faces_of(static_cast<int>(i)))
      s.curves[static_cast<std::size_t>(curve)].sheets.push_back(
          s.face_sheet[static_cast<std::size_t>(f)]);
  }
  for (std::size_t k = 0; k < s.curves.size(); ++k) {
    std::vector<int>& sh = s.curves[k].sheets;
    std::sort(sh.begin(), sh.end());
    sh.erase(std::unique(sh.begin(), sh.end()), sh.end());
    for (int a : sh) {
      s.sheets[static_cast<std::size_t>(a)].curves.push_back(static_cast<int>(k));
      for (int b : sh)
        if (b != a) s.sheets[static_cast<std::size_t>(a)].neighbours.push_back(b);
    }
  }
  for (ScaffoldSheet& sheet : s.sheets) {
    std::sort(sheet.neighbours.begin(), sheet.neighbours.end());
    sheet.neighbours.erase(std::unique(sheet.neighbours.begin(), sheet.neighbours.end()),
                           sheet.neighbours.end());
  }
}

void classify(Scaffold& s, const TriangleMesh& surface, const ScaffoldParams& params) {
  s.face_edges = complex_edges(s.complex.face_offsets, s.complex.face_vertices);
  s.face_area = face_areas(s.complex);
  s.points.clear();
  s.curves.clear();
  classify_edges(s, s.face_edges);
  vertex_kinds(s);
  s.stats.junction_radius_mm = params.junction_radius * sample_spacing(surface);
  find_junctions(s, s.stats.junction_radius_mm);
  s.stats.seam_ends_off_rim = 0;
  {
    std::vector<char> on_rim(s.points.size(), 0);
    for (std::size_t i = 0; i < s.edges.size(); ++i)
      if (s.edge_kind[i] == EdgeKind::Rim)
        for (int v : s.edges[i])
          if (s.vertex_point[static_cast<std::size_t>(v)] >= 0)
            on_rim[static_cast<std::size_t>(s.vertex_point[static_cast<std::size_t>(v)])] = 1;
    for (std::size_t p = 0; p < s.points.size(); ++p)
      s.stats.seam_ends_off_rim += s.points[p].kind == PointKind::A1A3 && !on_rim[p];
  }
  build_sheets(s, s.face_edges);
  vertex_sheet_lists(s);
  trace_curves(s);
  sheet_figures(s, s.face_edges);
}

}  // namespace detail

ScaffoldCounts Scaffold::counts() const {
  ScaffoldCounts n;
  n.sheets = static_cast<int>(sheets.size());
  for (const ScaffoldCurve& c : curves) (c.kind == EdgeKind::Rim ? n.rim_curves : n.seam_curves)++;
  for (const ScaffoldPoint& p : points) (p.kind == PointKind::A14 ? n.a14_points : n.a1a3_points)++;
  return n;
}

int Scaffold::vertex_sheet(int v) const {
  const int b = vertex_sheet_offsets[static_cast<std::size_t>(v)];
  return b < vertex_sheet_offsets[static_cast<std::size_t>(v) + 1]
             ? vertex_sheets[static_cast<std::size_t>(b)]
             : -1;
}

Scaffold scaffold(const MedialComplex& medial_axis, const TriangleMesh& surface,
                  const ScaffoldParams& params) {
  const auto start = std::chrono::steady_clock::now();
  Scaffold s;
  s.complex = prune(medial_axis, surface, params, &s.stats);
  if (!(params.junction_radius >= 0)) throw ParameterError("the junction radius must be >= 0");
  detail::classify(s, surface, params);
  s.stats.raw = s.counts();
  significant_sheets(s, surface, params);
  s.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace rvmedial
