// Invariants every scaffold must satisfy, checked independently of how it was built.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "scaffold/scaffold.hpp"

namespace rvmedial::testing {

inline void expect_consistent(const Scaffold& s) {
  const MedialComplex& c = s.complex;
  const std::size_t ne = s.edges.size();
  ASSERT_EQ(s.edge_kind.size(), ne);
  ASSERT_EQ(s.edge_faces.size(), ne);
  ASSERT_EQ(s.edge_curve.size(), ne);
  // Faces per edge, recounted: every polygon side, a face counted once per edge.
  std::map<std::pair<int, int>, std::set<int>> faces_of;
  for (int f = 0; f < c.face_count(); ++f)
    for (int k = c.face_offsets[static_cast<std::size_t>(f)];
         k < c.face_offsets[static_cast<std::size_t>(f) + 1]; ++k) {
      const int a = c.face_vertices[static_cast<std::size_t>(k)];
      const int b = c.face_vertices[static_cast<std::size_t>(
          k + 1 < c.face_offsets[static_cast<std::size_t>(f) + 1]
              ? k + 1
              : c.face_offsets[static_cast<std::size_t>(f)])];
      faces_of[{std::min(a, b), std::max(a, b)}].insert(f);
    }
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < ne; ++i) {
    const std::pair<int, int> key{s.edges[i][0], s.edges[i][1]};
    EXPECT_LT(key.first, key.second);
    EXPECT_TRUE(seen.insert(key).second) << "edge listed twice";
    const int n = faces_of.count(key) ? static_cast<int>(faces_of[key].size()) : 0;
    EXPECT_EQ(s.edge_faces[i], n);
    // Exactly one class, from the face count.
    const EdgeKind want = n == 0   ? EdgeKind::Bare
                          : n == 1 ? EdgeKind::Rim
                          : n == 2 ? EdgeKind::Interior
                                   : EdgeKind::Seam;
    EXPECT_EQ(s.edge_kind[i], want);
    if (s.edge_curve[i] >= 0)
      EXPECT_EQ(s.curves[static_cast<std::size_t>(s.edge_curve[i])].kind, s.edge_kind[i]);
    else if (s.edge_kind[i] == EdgeKind::Rim || s.edge_kind[i] == EdgeKind::Seam) {
      const int p = s.vertex_point[static_cast<std::size_t>(s.edges[i][0])];
      EXPECT_TRUE(p >= 0 && p == s.vertex_point[static_cast<std::size_t>(s.edges[i][1])])
          << "a rim or seam edge outside junctions belongs to no curve";
    }
  }
  EXPECT_EQ(seen.size(), faces_of.size() + c.bare_edges.size()) << "every face edge listed";
  // Every face in exactly one sheet; sheet figures add up.
  ASSERT_EQ(s.face_sheet.size(), static_cast<std::size_t>(c.face_count()));
  std::vector<int> faces(s.sheets.size(), 0);
  for (int sheet : s.face_sheet) {
    ASSERT_GE(sheet, 0);
    ASSERT_LT(sheet, static_cast<int>(s.sheets.size()));
    ++faces[static_cast<std::size_t>(sheet)];
  }
  for (std::size_t k = 0; k < s.sheets.size(); ++k) {
    EXPECT_EQ(s.sheets[k].faces, faces[k]);
    EXPECT_GT(faces[k], 0);
  }
  // Curves are chains of their edges; loops close.
  std::map<std::pair<int, int>, std::size_t> edge_index;
  for (std::size_t i = 0; i < ne; ++i) edge_index[{s.edges[i][0], s.edges[i][1]}] = i;
  for (std::size_t k = 0; k < s.curves.size(); ++k) {
    const ScaffoldCurve& curve = s.curves[k];
    const std::size_t nv = curve.vertices.size();
    ASSERT_GE(nv, curve.closed ? 1u : 2u);
    for (std::size_t i = 0; i + (curve.closed ? 0 : 1) < nv; ++i) {
      const int a = curve.vertices[i], b = curve.vertices[(i + 1) % nv];
      const auto it = edge_index.find({std::min(a, b), std::max(a, b)});
      ASSERT_NE(it, edge_index.end());
      EXPECT_EQ(s.edge_curve[it->second], static_cast<int>(k));
    }
    if (!curve.closed)
      for (int e = 0; e < 2; ++e)
        EXPECT_EQ(curve.end_points[static_cast<std::size_t>(e)],
                  s.vertex_point[static_cast<std::size_t>(e == 0 ? curve.vertices.front()
                                                                 : curve.vertices.back())]);
  }
  for (const ScaffoldPoint& p : s.points)
    EXPECT_TRUE(p.kind == PointKind::A1A3 || p.kind == PointKind::A14);
}

}  // namespace rvmedial::testing
