// Reading rvmedial's .vtp files back as a user's program would (VTK's reader alone) and
// checking that they say what report.json and scaffold.json say.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <string>

#include "io/vtp_edit.hpp"
#include "sequence/nearest_grid.hpp"

namespace rvmedial::testing {

struct FileTopology {
  int vertices = 0, edges = 0, faces = 0, euler_characteristic = 0, components = 0;
};

// V - E + F and connected components of the cells of a file: V the points some cell uses, E
// the distinct edges of polygons and lines, F the polygons (a fan-triangulated polygon has
// the polygon's Euler characteristic); components through shared points.
inline FileTopology file_topology(const io::VtpData& d) {
  const int n = static_cast<int>(d.points.rows());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x)
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    return x;
  };
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  std::set<std::pair<int, int>> edges;
  auto cell = [&](const std::vector<int>& c, bool closed) {
    for (std::size_t k = 0; k < c.size(); ++k) {
      used[static_cast<std::size_t>(c[k])] = 1;
      parent[static_cast<std::size_t>(find(c[k]))] = find(c[0]);
      if (k + 1 < c.size() || (closed && c.size() > 2)) {
        const int a = c[k], b = c[(k + 1) % c.size()];
        if (a != b) edges.insert({std::min(a, b), std::max(a, b)});
      }
    }
  };
  for (const auto& c : d.verts) cell(c, false);
  for (const auto& c : d.lines) cell(c, false);
  for (const auto& c : d.polys) cell(c, true);
  FileTopology t;
  t.faces = static_cast<int>(d.polys.size());
  t.edges = static_cast<int>(edges.size());
  for (int i = 0; i < n; ++i) {
    t.vertices += used[static_cast<std::size_t>(i)];
    t.components += used[static_cast<std::size_t>(i)] && find(i) == i;
  }
  t.euler_characteristic = t.vertices - t.edges + t.faces;
  return t;
}

// The largest |distance from a medial point to its nearest surface sample - its radius|, mm:
// 0 when the file's points and radii are the medial axis transform of the samples.
inline double worst_ball_error(const io::VtpData& medial, const RowMatrix3d& samples) {
  const NearestGrid grid(samples);
  const std::vector<double>& radius = medial.point_data.at("radius").values;
  double worst = 0;
  for (Eigen::Index v = 0; v < medial.points.rows(); ++v) {
    const double r = radius[static_cast<std::size_t>(v)];
    const int s = grid.nearest(medial.points.row(v), r + 1.0);
    const double d = s < 0 ? INFINITY : (samples.row(s) - medial.points.row(v)).norm();
    worst = std::max(worst, std::abs(d - r));
  }
  return worst;
}

// medial.vtp against report.json's medial figures; `samples` the surface it was built from.
inline void expect_faithful_medial(const std::filesystem::path& medial_vtp,
                                   const nlohmann::json& medial_report,
                                   const RowMatrix3d& samples) {
  const io::VtpData d = io::read_vtp(medial_vtp);
  const FileTopology t = file_topology(d);
  EXPECT_EQ(t.euler_characteristic, medial_report["euler_characteristic"].get<int>());
  EXPECT_EQ(t.components, medial_report["components"].get<int>());
  EXPECT_EQ(static_cast<int>(d.lines.size()), medial_report["bare_edges"].get<int>());
  EXPECT_LT(worst_ball_error(d, samples), 1e-3) << medial_vtp;
  ASSERT_EQ(d.point_data.count("smoothed_position"), 1u);
  EXPECT_EQ(d.point_data.at("smoothed_position").components, 3);
}

// scaffold.vtp's cell kinds (points 3 A1A3 / 4 A1^4, curves 1 rim / 2 seam, cuts 5) against
// scaffold.json.
inline void expect_scaffold_kinds(const std::filesystem::path& scaffold_vtp,
                                  const nlohmann::json& graph) {
  const io::VtpData d = io::read_vtp(scaffold_vtp);
  const std::vector<double>& kind = d.cell_data.at("kind").values;
  ASSERT_EQ(kind.size(), d.verts.size() + d.lines.size());
  std::map<int, int> n;
  for (std::size_t c = 0; c < kind.size(); ++c) {
    const int k = static_cast<int>(kind[c]);
    if (c < d.verts.size())
      EXPECT_TRUE(k == 3 || k == 4) << "vertex cell " << c << " kind " << k;
    else
      EXPECT_TRUE(k == 1 || k == 2 || k == 5) << "line cell " << c << " kind " << k;
    ++n[k];
  }
  const auto& counts = graph["counts"];
  EXPECT_EQ(n[1], counts["rim_curves"].get<int>());
  EXPECT_EQ(n[2], counts["seam_curves"].get<int>());
  EXPECT_EQ(n[3], counts["a1a3_points"].get<int>());
  EXPECT_EQ(n[4], counts["a14_points"].get<int>());
  EXPECT_EQ(n[5], graph.contains("cuts") ? static_cast<int>(graph["cuts"].size()) : 0);
}

}  // namespace rvmedial::testing
