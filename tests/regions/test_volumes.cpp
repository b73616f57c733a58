// The solid split between surface regions by the spoke rule (nearest surface sample), against
// a box whose split by face is known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <limits>
#include <map>
#include <random>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "regions/volumes.hpp"
#include "sequence/nearest_grid.hpp"

namespace rvmedial {
namespace {

// The surface of the box [0,a] x [0,b] x [0,c] sampled on a lattice of about h, each sample
// labelled by its face (0: x=0, 1: x=a, 2: y=0, 3: y=b, 4: z=0, 5: z=c; edge samples by the
// first of their faces), then turned and moved so that no face lines up with a grid.
struct BoxSurface {
  TriangleMesh mesh;
  std::vector<int> face;
};
BoxSurface box_surface(const Eigen::Vector3d& size, double h, const Eigen::Matrix3d& turn,
                       const Eigen::Vector3d& shift) {
  const Eigen::Vector3i n = (size / h).array().round().cast<int>();
  std::map<std::array<int, 3>, int> index;
  std::vector<Eigen::Vector3d> points;
  BoxSurface out;
  auto vertex = [&](std::array<int, 3> g, int face) {
    auto [it, fresh] = index.emplace(g, static_cast<int>(points.size()));
    if (fresh) {
      points.emplace_back(size.x() * g[0] / n.x(), size.y() * g[1] / n.y(),
                          size.z() * g[2] / n.z());
      out.face.push_back(face);
    }
    return it->second;
  };
  std::vector<std::array<int, 3>> tris;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3, face = 2 * axis + side;
      for (int i = 0; i < n[u]; ++i)
        for (int j = 0; j < n[v]; ++j) {
          auto at = [&](int di, int dj) {
            std::array<int, 3> g{};
            g[static_cast<std::size_t>(axis)] = side * n[axis];
            g[static_cast<std::size_t>(u)] = i + di;
            g[static_cast<std::size_t>(v)] = j + dj;
            return vertex(g, face);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p01 = at(0, 1), p11 = at(1, 1);
          if (side == 1) {  // outward: (u, v, axis) is right-handed
            tris.push_back({p00, p10, p11});
            tris.push_back({p00, p11, p01});
          } else {
            tris.push_back({p00, p11, p10});
            tris.push_back({p00, p01, p11});
          }
        }
    }
  out.mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    out.mesh.vertices.row(static_cast<Eigen::Index>(i)) = (turn * points[i] + shift).transpose();
  out.mesh.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int c = 0; c < 3; ++c)
      out.mesh.triangles(static_cast<Eigen::Index>(t), c) = tris[t][static_cast<std::size_t>(c)];
  return out;
}

// Truth: the points of the box nearest its face z = 0 are those with z <= min(x, a-x, y, b-y,
// c-z), so that region's volume is the integral over the face of min(dx, dy, c/2), with dx and
// dy the distances to the face's edges. Midpoint rule on a fine lattice (the integrand is
// piecewise linear: error far below 1e-4 relative).
double nearest_face_volume(double a, double b, double c) {
  const int n = 2000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = (i + 0.5) * a / n, dx = std::min(x, a - x);
    for (int j = 0; j < n; ++j) {
      const double y = (j + 0.5) * b / n, dy = std::min(y, b - y);
      sum += std::min({dx, dy, c / 2});
    }
  }
  return sum * (a / n) * (b / n);
}

TEST(RegionVolumes, BoxSplitsByNearestFace) {
  const Eigen::Vector3d size(40, 30, 20);
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const BoxSurface box = box_surface(size, 0.5, turn, Eigen::Vector3d(3.1, -2.3, 7.7));
  const RegionVolumes v = region_volumes(box.mesh, box.face, 6);  // a 0.5 mm grid
  const double a = size.x(), b = size.y(), c = size.z();
  const double truth[6] = {nearest_face_volume(b, c, a), nearest_face_volume(b, c, a),
                           nearest_face_volume(c, a, b), nearest_face_volume(c, a, b),
                           nearest_face_volume(a, b, c), nearest_face_volume(a, b, c)};
  double sum_truth = 0, sum = 0, worst = 0;
  for (int k = 0; k < 6; ++k) {
    worst =
        std::max(worst, std::abs(v.volume_ml[static_cast<std::size_t>(k)] * 1000 / truth[k] - 1));
    EXPECT_NEAR(v.volume_ml[static_cast<std::size_t>(k)], truth[k] / 1000, 0.01 * truth[k] / 1000)
        << "face " << k;
    sum_truth += truth[k];
    sum += v.volume_ml[static_cast<std::size_t>(k)];
  }
  std::printf("box 40 x 30 x 20 mm: regions within %.3f %% of the truth, total within %.3f %%\n",
              100 * worst, 100 * std::abs(sum * 1000 / (a * b * c) - 1));
  EXPECT_NEAR(sum_truth, a * b * c, 1e-3 * a * b * c);  // the truth itself adds up
  EXPECT_NEAR(sum, a * b * c / 1000, 0.005 * a * b * c / 1000);
  EXPECT_DOUBLE_EQ(sum, v.total_ml);  // every inside point labelled once
  EXPECT_NEAR(v.total_ml, measure_mesh(box.mesh).volume_mm3 / 1000, 0.005 * v.total_ml);
}

TEST(RegionVolumes, NearestSampleLabelsFollowTheMask) {
  GridGeometry g;
  g.size = {4, 3, 2};
  std::vector<std::uint8_t> mask(g.voxel_count(), 0);
  mask[g.index(0, 0, 0)] = 1;
  mask[g.index(3, 2, 1)] = 7;
  RowMatrix3d samples(5, 3);  // the two corners, and three more beyond the grid
  samples << 0, 0, 0, 3, 2, 1, -9, 0, 0, 0, -9, 0, 0, 0, -9;
  const DelaunayGraph graph = delaunay_graph(samples);
  const std::vector<int> l = nearest_sample_labels(g, mask, samples, graph, {5, 9, 1, 1, 1});
  EXPECT_EQ(l[g.index(0, 0, 0)], 5);
  EXPECT_EQ(l[g.index(3, 2, 1)], 9);
  int labelled = 0;
  for (int x : l) labelled += x >= 0;
  EXPECT_EQ(labelled, 2);
  EXPECT_THROW(nearest_sample_labels(g, mask, samples, graph, {5}), ParameterError);
  EXPECT_THROW(nearest_sample_labels(g, mask, samples, DelaunayGraph{}, {5, 9, 1, 1, 1}),
               ParameterError);
  // Kept as runs and back: the same voxels, the labels mapped.
  const LabelRuns runs = encode_runs(g, l);
  EXPECT_EQ(run_counts(runs, 10)[5], 1);
  const LabelImage back = decode_runs(runs, {0, 0, 0, 0, 0, 12, 0, 0, 0, 0});
  EXPECT_EQ(back.voxels[g.index(0, 0, 0)], 12);
  EXPECT_EQ(back.voxels[g.index(3, 2, 1)], 0);  // value_of[9] is 0
  EXPECT_EQ(back.size, g.size);
}

// The walk along the Delaunay graph against a nearest-point query per voxel: the same label
// for every voxel of an oblique, anisotropic grid with random samples and labels.
TEST(RegionVolumes, NearestSampleLabelsEqualBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  RowMatrix3d samples(400, 3);
  std::vector<int> label(400);
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    samples.row(i) << u(rng), u(rng), 0.3 * u(rng);
    label[static_cast<std::size_t>(i)] = static_cast<int>(i % 5);
  }
  GridGeometry g;
  g.size = {41, 37, 9};
  g.spacing = {0.5, 0.6, 2.5};
  g.origin = {-10, -11, -9};
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) g.direction[static_cast<std::size_t>(3 * r + c)] = turn(r, c);
  std::vector<std::uint8_t> mask(g.voxel_count());
  for (std::size_t v = 0; v < mask.size(); ++v) mask[v] = rng() % 4 != 0;
  const std::vector<int> fast =
      nearest_sample_labels(g, mask, samples, delaunay_graph(samples), label);
  const NearestGrid brute(samples);
  int checked = 0;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const std::size_t v = g.index(i, j, k);
        if (!mask[v]) {
          EXPECT_EQ(fast[v], -1);
          continue;
        }
        const Vec3 p = g.point(i, j, k);
        const int s = brute.nearest(Eigen::RowVector3d(p[0], p[1], p[2]),
                                    std::numeric_limits<double>::infinity());
        ASSERT_EQ(fast[v], label[static_cast<std::size_t>(s)]) << i << " " << j << " " << k;
        ++checked;
      }
  EXPECT_GT(checked, 10000);
}

TEST(RegionVolumes, RefusesABadGrid) {
  const BoxSurface box = box_surface({4, 3, 2}, 0.5, Eigen::Matrix3d::Identity(), {0, 0, 0});
  RegionVolumeParams p;
  p.grid_mm = 0;
  EXPECT_THROW(region_volumes(box.mesh, box.face, 6, p), ParameterError);
}

}  // namespace
}  // namespace rvmedial
