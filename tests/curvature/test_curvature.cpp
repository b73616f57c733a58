// The curvature stage on meshes whose curvature is known: a sphere (K = 1/R^2), a torus and
// a sphere for Gauss-Bonnet (the deficits add up to 2 pi chi), a saddle z = (x^2 - y^2)/(2a)
// (K = -1/a^2 / (1 + r^2/a^2)^2), noisy and smoothed; and the ellipsoid's flat medial sheet.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include <Eigen/Geometry>

#include "core/error.hpp"
#include "curvature/curvature.hpp"
#include "phantom/phantom.hpp"
#include "scaffold/scaffold.hpp"
#include "support/pipeline.hpp"

namespace rvmedial {
namespace {

// Icosahedron subdivided `levels` times, projected on the sphere of radius r.
TriangleMesh icosphere(double r, int levels) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v{{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                 {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                 {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> f{{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]) / 2);
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& t : f) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.insert(next.end(), {{t[0], a, c}, {t[1], b, a}, {t[2], c, b}, {a, b, c}});
    }
    f.swap(next);
  }
  TriangleMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    m.vertices.row(static_cast<Eigen::Index>(i)) = r * v[i].normalized().transpose();
  m.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i)
    m.triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return m;
}

// A grid of n x n quads over [-h, h]^2, two triangles each, heights z(x, y).
template <typename Height>
TriangleMesh grid(int n, double h, Height z) {
  TriangleMesh m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -h + 2 * h * i / n, y = -h + 2 * h * j / n;
      m.vertices.row(j * (n + 1) + i) << x, y, z(x, y);
    }
  m.triangles.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.row(2 * (j * n + i)) << a, b, d;
      m.triangles.row(2 * (j * n + i) + 1) << a, d, c;
    }
  return m;
}

double deficit_sum(const TriangleMesh& m) {
  std::vector<double> d, a;
  angle_deficits(m, d, a);
  return std::accumulate(d.begin(), d.end(), 0.0);
}

TEST(Curvature, GaussBonnetOnClosedMeshes) {
  EXPECT_NEAR(deficit_sum(icosphere(10, 3)), 4 * M_PI, 1e-9);  // chi = 2
  // A torus: the grid with its opposite sides identified (vertices (i mod n, j mod n)).
  const int n = 40;
  TriangleMesh t;
  t.vertices.resize(n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, w = 2 * M_PI * j / n;
      t.vertices.row(j * n + i) << (30 + 10 * std::cos(w)) * std::cos(u),
          (30 + 10 * std::cos(w)) * std::sin(u), 10 * std::sin(w);
    }
  t.triangles.resize(2 * n * n, 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * n + i, b = j * n + (i + 1) % n, c = ((j + 1) % n) * n + i,
                d = ((j + 1) % n) * n + (i + 1) % n;
      t.triangles.row(2 * (j * n + i)) << a, b, d;
      t.triangles.row(2 * (j * n + i) + 1) << a, d, c;
    }
  EXPECT_NEAR(deficit_sum(t), 0, 1e-9);  // chi = 0
}

// A sphere of radius 10 (icosphere, 2562 vertices, edges about 0.8 mm): K within a few
// percent of 1/R^2. Also smoothed with a band around its equator fixed (as
// the medial axis's rims are): the caps flatten towards the band, but a cap stays a surface
// of revolution whose integrated curvature the deficits still add up.
TEST(Curvature, Sphere) {
  TriangleMesh m = icosphere(10, 4);
  std::vector<double> d, a;
  angle_deficits(m, d, a);
  // The icosahedron's 12 vertices keep 5 triangles (the others have 6): the deficit there
  // is off by about 15 %, the known limit of the estimator at irregular vertices.
  std::vector<int> valence(d.size(), 0);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) ++valence[static_cast<std::size_t>(m.triangles(t, c))];
  double worst6 = 0, worst5 = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    const double e = std::abs(d[v] / a[v] * 100 - 1);
    (valence[v] == 6 ? worst6 : worst5) = std::max(valence[v] == 6 ? worst6 : worst5, e);
  }
  EXPECT_LT(worst6, 0.03);
  EXPECT_LT(worst5, 0.20);
  std::printf("sphere: K error at most %.2f %% (6 triangles), %.2f %% (5 triangles)\n",
              100 * worst6, 100 * worst5);
  // Smoothing with the band |z| < 1 fixed never raises the area, keeps the band, and keeps
  // the deficits' total (Gauss-Bonnet: 4 pi on the closed mesh, whatever the smoothing).
  std::vector<char> fixed(static_cast<std::size_t>(m.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    fixed[static_cast<std::size_t>(v)] = std::abs(m.vertices(v, 2)) < 1;
  const TriangleMesh before = m;
  smooth_mesh(m, fixed, {}, {});
  std::vector<double> d2, a2;
  angle_deficits(m, d2, a2);
  EXPECT_LE(std::accumulate(a2.begin(), a2.end(), 0.0), std::accumulate(a.begin(), a.end(), 0.0));
  EXPECT_NEAR(std::accumulate(d2.begin(), d2.end(), 0.0), 4 * M_PI, 1e-9);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    if (fixed[static_cast<std::size_t>(v)]) EXPECT_EQ(m.vertices.row(v), before.vertices.row(v));
}

// A cap of the sphere of radius R = 20 (height field over a grid, 0.25 mm), noisy, smoothed
// with its border fixed (as the medial axis's rims are): away from the border K within a few
// percent of 1/R^2. (A closed sphere has no border to hold it: Laplacian smoothing shrinks it
// unevenly, see docs/curvature.md.)
TEST(Curvature, SmoothedNoisySphericalCap) {
  const double R = 20, h = 10;
  const int n = 80;
  TriangleMesh m = grid(n, h, [&](double x, double y) { return std::sqrt(R * R - x * x - y * y); });
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<char> fixed(static_cast<std::size_t>(m.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    if (std::max(std::abs(m.vertices(v, 0)), std::abs(m.vertices(v, 1))) > h - 1e-9)
      fixed[static_cast<std::size_t>(v)] = 1;
    else
      m.vertices(v, 2) += jitter(rng);
  }
  std::vector<double> d, area;
  double bias = 0;  // signed mean error: the smoothing flattens the cap a little
  auto error = [&](double& mean, double& worst) {
    angle_deficits(m, d, area);
    mean = worst = bias = 0;
    int count = 0;
    for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
      if (std::hypot(m.vertices(v, 0), m.vertices(v, 1)) > 6) continue;
      const double signed_e =
          d[static_cast<std::size_t>(v)] / area[static_cast<std::size_t>(v)] * R * R - 1;
      const double e = std::abs(signed_e);
      bias += signed_e;
      mean += e;
      worst = std::max(worst, e);
      ++count;
    }
    mean /= count;
    bias /= count;
  };
  double noisy_mean, noisy_worst, mean, worst;
  error(noisy_mean, noisy_worst);
  smooth_mesh(m, fixed, {}, {});
  error(mean, worst);
  std::printf(
      "spherical cap: K error mean %.1f %% before smoothing, %.2f %% after (signed mean "
      "%+.2f %%, worst %.1f %%) within r < 6\n",
      100 * noisy_mean, 100 * mean, 100 * bias, 100 * worst);
  EXPECT_GT(noisy_mean, 0.2);
  EXPECT_LT(mean, 0.04);
  EXPECT_LT(std::abs(bias), 0.04);
  EXPECT_LT(worst, 0.15);
}

// smooth_mesh keeps every triangle's area from its last move and computes a moved star's
// areas two at a time; the plain definition recomputes every area afresh, one triangle at a
// time, with Eigen. Both must give the same positions, bit for bit, also with groups (a mesh
// in two groups, whose shared row is then nobody's neighbour across it) and odd stars.
TEST(Curvature, SmoothingMatchesItsPlainDefinition) {
  TriangleMesh m = grid(40, 10, [](double x, double y) { return 0.02 * x * y; });
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<char> fixed(static_cast<std::size_t>(m.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    for (int c = 0; c < 3; ++c) m.vertices(v, c) += jitter(rng);
    fixed[static_cast<std::size_t>(v)] = std::abs(m.vertices(v, 0)) > 9.9 || v % 17 == 0;
  }
  std::vector<int> group(static_cast<std::size_t>(m.triangles.rows()));
  for (std::size_t t = 0; t < group.size(); ++t) group[t] = t < group.size() / 2 ? 0 : 1;
  CurvatureParams params;
  params.iterations = 12;
  params.lambda = 0.7;  // big steps: some moves enlarge their star and are refused

  TriangleMesh ref = m;
  const auto nv = static_cast<std::size_t>(ref.vertices.rows());
  std::vector<std::vector<int>> star(nv), near(nv);
  for (Eigen::Index t = 0; t < ref.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      star[static_cast<std::size_t>(ref.triangles(t, c))].push_back(int(t));
  std::vector<int> own(nv, -1);
  for (Eigen::Index t = 0; t < ref.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c)
      if (own[static_cast<std::size_t>(ref.triangles(t, c))] < 0)
        own[static_cast<std::size_t>(ref.triangles(t, c))] = group[static_cast<std::size_t>(t)];
  for (Eigen::Index t = 0; t < ref.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(ref.triangles(t, c));
      if (own[v] != group[static_cast<std::size_t>(t)]) continue;
      for (int d = 1; d < 3; ++d) near[v].push_back(ref.triangles(t, (c + d) % 3));
    }
  for (auto& n : near) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  auto star_area = [&](std::size_t v) {
    double sum = 0;
    for (const int t : star[v]) {
      const Eigen::RowVector3d q = ref.vertices.row(ref.triangles(t, 0));
      sum += std::sqrt((ref.vertices.row(ref.triangles(t, 1)) - q)
                           .cross(ref.vertices.row(ref.triangles(t, 2)) - q)
                           .squaredNorm());
    }
    return sum;
  };
  int refused = 0;
  for (int round = 0; round < params.iterations; ++round)
    for (std::size_t v = 0; v < nv; ++v) {
      if (fixed[v] || near[v].empty()) continue;
      const Eigen::RowVector3d old = ref.vertices.row(Eigen::Index(v));
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (const int w : near[v]) mean += ref.vertices.row(w);
      mean = Eigen::RowVector3d(mean / static_cast<int>(near[v].size()));
      const double before = star_area(v);
      ref.vertices.row(Eigen::Index(v)) = old + params.lambda * (mean - old);
      if (star_area(v) > before) {
        ref.vertices.row(Eigen::Index(v)) = old;
        ++refused;
      }
    }
  EXPECT_GT(refused, 0);
  smooth_mesh(m, fixed, group, params);
  Eigen::Index differ = 0;
  for (Eigen::Index i = 0; i < m.vertices.size(); ++i)
    differ += m.vertices.data()[i] != ref.vertices.data()[i];
  EXPECT_EQ(differ, 0) << "coordinates differing from the plain definition";
}

// The saddle z = (x^2 - y^2)/(2a), noisy, smoothed with its border fixed: away from the
// border K within a few percent of -1/a^2 / (1 + r^2/a^2)^2.
TEST(Curvature, SmoothedNoisySaddle) {
  const double a = 12, h = 10;
  const int n = 80;
  TriangleMesh m = grid(n, h, [&](double x, double y) { return (x * x - y * y) / (2 * a); });
  const TriangleMesh clean = m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::vector<char> fixed(static_cast<std::size_t>(m.vertices.rows()), 0);
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    const double x = m.vertices(v, 0), y = m.vertices(v, 1);
    if (std::max(std::abs(x), std::abs(y)) > h - 1e-9)
      fixed[static_cast<std::size_t>(v)] = 1;
    else
      m.vertices(v, 2) += jitter(rng);
  }
  const TriangleMesh noisy = m;
  smooth_mesh(m, fixed, {}, {});
  double worst_fixed_move = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v)
    if (fixed[static_cast<std::size_t>(v)])
      worst_fixed_move =
          std::max(worst_fixed_move, (m.vertices.row(v) - noisy.vertices.row(v)).norm());
  EXPECT_EQ(worst_fixed_move, 0);
  std::vector<double> d, area;
  angle_deficits(m, d, area);
  double worst = 0, sum = 0;
  int count = 0;
  for (Eigen::Index v = 0; v < m.vertices.rows(); ++v) {
    const double x = m.vertices(v, 0), y = m.vertices(v, 1);
    if (std::hypot(x, y) > 6) continue;
    const double exact = -1 / (a * a) / std::pow(1 + (x * x + y * y) / (a * a), 2);
    const double e =
        std::abs(d[static_cast<std::size_t>(v)] / area[static_cast<std::size_t>(v)] / exact - 1);
    worst = std::max(worst, e);
    sum += e;
    ++count;
  }
  EXPECT_LT(sum / count, 0.03);
  EXPECT_LT(worst, 0.15);
  std::printf("saddle: K error mean %.2f %%, worst %.2f %% within r < 6\n", 100 * sum / count,
              100 * worst);
}

// Angle sums through products of the corners' (cos, sin) vectors, turns counted: against
// the sum of each corner's atan2 at fans whose angle sums are under, near and well over
// 2 pi (saddles of up to 3.5 turns' worth of wedges), with a degenerate corner.
TEST(Curvature, AngleSumsCountTheirTurns) {
  for (const int k : {3, 5, 6, 8, 12, 24}) {
    for (const double height : {0.0, 0.4, 1.5, 4.0}) {
      TriangleMesh m;
      m.vertices.resize(k + 2, 3);
      m.vertices.row(0) << 0, 0, 0;
      for (int j = 0; j < k; ++j) {
        const double a = 2 * M_PI * j / k;
        m.vertices.row(j + 1) << std::cos(a), std::sin(a), (j % 2 ? 1 : -1) * height;
      }
      m.vertices.row(k + 1) = m.vertices.row(1);  // a corner with a zero-length edge
      m.triangles.resize(k + 1, 3);
      for (int j = 0; j < k; ++j) m.triangles.row(j) << 0, j + 1, (j + 1) % k + 1;
      m.triangles.row(k) << 0, 1, k + 1;
      std::vector<double> d, area;
      angle_deficits(m, d, area);
      double sum = 0;  // at the centre, corner by corner
      for (int j = 0; j <= k; ++j) {
        const Eigen::Vector3d u = m.vertices.row(m.triangles(j, 1)).transpose(),
                              w = m.vertices.row(m.triangles(j, 2)).transpose();
        sum += std::atan2(u.cross(w).norm(), u.dot(w));
      }
      EXPECT_NEAR(d[0], 2 * M_PI - sum, 1e-12) << k << " wedges, height " << height;
    }
  }
}

TEST(Curvature, RejectsBadParameters) {
  TriangleMesh m = icosphere(1, 1);
  std::vector<char> fixed(static_cast<std::size_t>(m.vertices.rows()), 0);
  CurvatureParams p;
  p.lambda = 1.5;
  EXPECT_THROW(smooth_mesh(m, fixed, {}, p), ParameterError);
  p = {};
  p.lambda = 0;
  EXPECT_THROW(smooth_mesh(m, fixed, {}, p), ParameterError);
  p = {};
  p.iterations = -1;
  EXPECT_THROW(smooth_mesh(m, fixed, {}, p), ParameterError);
}

// The ellipsoid's medial axis is a flat sheet: after smoothing, rim vertices stay where they
// were, the area does not grow, and the curvature is near 0 (it is 1/R^2 = 0.04 on a 5 mm
// sphere).
TEST(Curvature, EllipsoidSheetIsFlat) {
  PhantomParams p;
  p.semi_axes = {40, 25, 15};
  const testing::MedialRun r = testing::run_medial(make_phantom(p));
  const Scaffold s = scaffold(r.complex, r.surface);
  const CurvatureField c = curvature(s);
  EXPECT_GT(c.rounds, 0);
  EXPECT_LE(c.area_after_mm2, c.area_before_mm2);
  for (Eigen::Index v = 0; v < c.mesh.vertices.rows(); ++v)
    if (c.fixed[static_cast<std::size_t>(v)])
      EXPECT_EQ((c.mesh.vertices.row(v) - s.complex.vertices.row(v)).norm(), 0);
  ASSERT_EQ(c.sheet_mean_abs.size(), 1u);
  EXPECT_LT(c.sheet_mean_abs[0], 0.002);
  std::printf("ellipsoid sheet: mean |K| %.5f /mm^2 after %d rounds, area %.0f -> %.0f mm^2\n",
              c.sheet_mean_abs[0], c.rounds, c.area_before_mm2, c.area_after_mm2);
}

}  // namespace
}  // namespace rvmedial
