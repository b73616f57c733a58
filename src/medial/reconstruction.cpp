#include "medial/reconstruction.hpp"

#include <CGAL/K_neighbor_search.h>
#include <CGAL/Kd_tree.h>
#include <CGAL/Search_traits.h>

#include <Eigen/Geometry>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/mesh_vertices.hpp"

namespace rvmedial {

namespace {

using detail::Kernel;
using detail::Point3;

// A ball as a point of R^4 (centre, radius), searched by its signed distance to a point,
// |q - c| - r, so that one kd-tree over centres and radii finds the nearest ball boundary.
using Ball = std::array<double, 4>;

struct BallCoordinates {
  using result_type = const double*;
  const double* operator()(const Ball& b) const { return b.data(); }
  const double* operator()(const Ball& b, int) const { return b.data() + 4; }
};
using BallTraits =
    CGAL::Search_traits<double, Ball, const double*, BallCoordinates, CGAL::Dimension_tag<4>>;

// Lower bounds over a kd-tree box: the nearest point of the box's centre range, less its
// largest radius. Rounding is monotone, so the bound holds in floating point too.
struct BallDistance {
  using D = CGAL::Dimension_tag<4>;
  using FT = double;
  using Point_d = Ball;
  using Query_item = Ball;  // the radius coordinate unused
  double transformed_distance(const Ball& q, const Ball& b) const {
    return std::sqrt(CGAL::squared_distance(Point3(q[0], q[1], q[2]), Point3(b[0], b[1], b[2]))) -
           b[3];
  }
  double min_distance_to_rectangle(const Ball& q,
                                   const CGAL::Kd_tree_rectangle<double, D>& r) const {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = q[static_cast<std::size_t>(a)] < r.min_coord(a)
                           ? r.min_coord(a) - q[static_cast<std::size_t>(a)]
                       : q[static_cast<std::size_t>(a)] > r.max_coord(a)
                           ? q[static_cast<std::size_t>(a)] - r.max_coord(a)
                           : 0.0;
      s += d * d;
    }
    return std::sqrt(s) - r.max_coord(3);
  }
  double max_distance_to_rectangle(const Ball& q,
                                   const CGAL::Kd_tree_rectangle<double, D>& r) const {
    double s = 0;
    for (int a = 0; a < 3; ++a) {
      const double d = std::max(std::abs(q[static_cast<std::size_t>(a)] - r.min_coord(a)),
                                std::abs(q[static_cast<std::size_t>(a)] - r.max_coord(a)));
      s += d * d;
    }
    return std::sqrt(s) - r.min_coord(3);
  }
  double transformed_distance(double d) const { return d; }
  double inverse_of_transformed_distance(double d) const { return d; }
};
using BallSearch = CGAL::K_neighbor_search<BallTraits, BallDistance>;
constexpr unsigned kBucket = 40;  // balls per kd-tree leaf: 10 (CGAL's default) to 160
                                  // measured, 40 fastest to build and search together

double ball_distance(const TriangleMesh& surface, Eigen::Index s, const Ball& b) {
  const double dx = surface.vertices(s, 0) - b[0], dy = surface.vertices(s, 1) - b[1],
               dz = surface.vertices(s, 2) - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz) - b[3];  // as BallDistance's, term by term
}

// The balls through each sample (on whose sphere it lies): balls[first[s] .. first[s+1]).
struct SampleBalls {
  std::vector<int> first, balls;
  SampleBalls(const MedialComplex& c, Eigen::Index samples)
      : first(static_cast<std::size_t>(samples) + 1, 0), balls(4 * c.vertex_samples.size()) {
    for (const auto& on : c.vertex_samples)
      for (int k : on) ++first[static_cast<std::size_t>(k) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    std::vector<int> fill(first.begin(), first.end() - 1);
    for (std::size_t b = 0; b < c.vertex_samples.size(); ++b)
      for (int k : c.vertex_samples[b])
        balls[static_cast<std::size_t>(fill[static_cast<std::size_t>(k)]++)] = static_cast<int>(b);
  }
  bool none(Eigen::Index s) const {
    return first[static_cast<std::size_t>(s)] == first[static_cast<std::size_t>(s) + 1];
  }
};

// Per untouched sample (`untouched[u]`): an upper bound of its distance to the union of the
// balls, its distance to one ball `best[u]` (-1: none found, the bound is infinite). The
// candidates are the balls through the sample's neighbours, then, in rounds, its
// neighbours' best ones: untouched samples come in patches, where the balls beside the patch
// reach in from its rim.
void ball_bounds(const TriangleMesh& surface, const SampleBalls& through,
                 const std::vector<Ball>& ball, const std::vector<Eigen::Index>& untouched,
                 const std::vector<int>& first, const std::vector<int>& around,
                 std::vector<double>& bound, std::vector<int>& best) {
  const auto ns = static_cast<std::size_t>(surface.vertices.rows());
  std::vector<int> slot(ns, -1);  // sample -> u
  for (std::size_t u = 0; u < untouched.size(); ++u)
    slot[static_cast<std::size_t>(untouched[u])] = static_cast<int>(u);
  bound.assign(untouched.size(), std::numeric_limits<double>::infinity());
  best.assign(untouched.size(), -1);
  // The corner after the sample in each of its triangles: on a closed surface every
  // neighbour once (on an open one a rim neighbour may be missed: a looser bound, no error).
  auto neighbours = [&](std::size_t u, auto&& f) {
    const Eigen::Index s = untouched[u];
    for (int a = first[static_cast<std::size_t>(s)]; a < first[static_cast<std::size_t>(s) + 1];
         ++a) {
      const Eigen::Index t = around[static_cast<std::size_t>(a)];
      const int k = surface.triangles(t, 0) == s ? 1 : surface.triangles(t, 1) == s ? 2 : 0;
      f(static_cast<std::size_t>(surface.triangles(t, k)));
    }
  };
  auto consider = [&](std::size_t u, int b) {
    const double d = ball_distance(surface, untouched[u], ball[static_cast<std::size_t>(b)]);
    if (d < bound[u] || (d == bound[u] && b < best[u])) {
      bound[u] = d;
      best[u] = b;
    }
  };
  tbb::parallel_for(std::size_t{0}, untouched.size(), [&](std::size_t u) {
    neighbours(u, [&](std::size_t n) {
      for (int j = through.first[n]; j < through.first[n + 1]; ++j)
        consider(u, through.balls[static_cast<std::size_t>(j)]);
    });
  });
  // Each round reads the last one's choices only: the same result on any thread count. On
  // heart phases it settles after 10-12 rounds (about 0.1 ms each).
  for (int round = 0; round < 16; ++round) {
    const std::vector<int> last = best;
    tbb::parallel_for(std::size_t{0}, untouched.size(), [&](std::size_t u) {
      neighbours(u, [&](std::size_t n) {
        const int v = slot[n];
        if (v >= 0 && last[static_cast<std::size_t>(v)] >= 0)
          consider(u, last[static_cast<std::size_t>(v)]);
      });
    });
    if (best == last) break;
  }
}

// Surface to balls: the largest distance from an untouched sample to the union of the balls.
// No sample lies inside a ball (their spheres are Delaunay circumspheres, empty of samples;
// balls to surface below rests on the same fact), so a sample's distance is its least
// distance to a ball and at most its bound. Samples in decreasing order of their bounds get
// an exact search until the bound falls to the worst distance found: the maximum is exact.
// On heart phases one sample in 2.8k needs a search; the first few scan all balls (0.2 ms
// each), later ones use a kd-tree of balls (7 ms to build, 6 us per search).
double surface_to_balls(const TriangleMesh& surface, const SampleBalls& through,
                        const std::vector<Ball>& ball, const std::vector<Eigen::Index>& untouched,
                        const std::vector<int>& first, const std::vector<int>& around) {
  std::vector<double> bound;
  std::vector<int> best;
  ball_bounds(surface, through, ball, untouched, first, around, bound, best);
  std::vector<std::size_t> order(untouched.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return bound[a] > bound[b] || (bound[a] == bound[b] && a < b);
  });
  constexpr int kScans = 16;  // exact searches by scanning, before the tree pays
  int searches = 0;
  std::unique_ptr<BallSearch::Tree> tree;
  double worst = 0;
  for (std::size_t u : order) {
    if (bound[u] <= worst) break;
    const Eigen::Index s = untouched[u];
    double d;
    if (searches++ < kScans) {
      d = tbb::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, ball.size()), std::numeric_limits<double>::infinity(),
          [&](const tbb::blocked_range<std::size_t>& r, double m) {
            for (std::size_t b = r.begin(); b != r.end(); ++b)
              m = std::min(m, ball_distance(surface, s, ball[b]));
            return m;
          },
          [](double a, double b) { return std::min(a, b); });
    } else {
      if (!tree) {
        tree = std::make_unique<BallSearch::Tree>(ball.begin(), ball.end(),
                                                  BallSearch::Tree::Splitter(kBucket));
        tree->build();
      }
      const Ball q{surface.vertices(s, 0), surface.vertices(s, 1), surface.vertices(s, 2), 0};
      d = BallSearch(*tree, q, 1).begin()->second;
    }
    worst = std::max(worst, std::abs(d));
  }
  return worst;
}

}  // namespace

ReconstructionError reconstruction_error(const MedialComplex& c, const TriangleMesh& surface) {
  ReconstructionError out;
  const int nv = c.vertex_count();
  if (nv == 0) {
    out.hausdorff_mm = out.surface_to_balls_mm = bbox_diagonal_mm(surface.vertices);
    out.relative = 1;
    return out;
  }
  // The samples on a ball's sphere (its Delaunay tetrahedron) touch the union exactly. Only
  // the others need a search.
  const SampleBalls through(c, surface.vertices.rows());
  std::vector<Eigen::Index> untouched;
  for (Eigen::Index s = 0; s < surface.vertices.rows(); ++s)
    if (through.none(s)) untouched.push_back(s);
  out.untouched_samples = static_cast<int>(untouched.size());
  std::vector<Ball> ball(static_cast<std::size_t>(nv));
  for (int i = 0; i < nv; ++i)
    ball[static_cast<std::size_t>(i)] = {c.vertices(i, 0), c.vertices(i, 1), c.vertices(i, 2),
                                         c.radius[static_cast<std::size_t>(i)]};
  std::vector<int> first, around;
  vertex_triangles(surface.triangles, surface.vertices.rows(), first, around);
  out.surface_to_balls_mm = surface_to_balls(surface, through, ball, untouched, first, around);
  // Balls to surface: a sphere leaves the surface, if at all, between the samples on it, so
  // the nearest surface point lies on the triangles at those four samples.
  // Each triangle's plane (unit normal, offset): a point's distance to the plane is a lower
  // bound of its distance to the triangle (0 for a degenerate one).
  std::vector<Eigen::Vector4d> planes;
  planes.reserve(static_cast<std::size_t>(surface.triangles.rows()));
  auto corner = [&](int t, int k) {
    const Eigen::Index i = surface.triangles(t, k);
    return Point3(surface.vertices(i, 0), surface.vertices(i, 1), surface.vertices(i, 2));
  };
  for (Eigen::Index t = 0; t < surface.triangles.rows(); ++t) {
    const Eigen::Vector3d p0 = surface.vertices.row(surface.triangles(t, 0)).transpose();
    Eigen::Vector3d n = (surface.vertices.row(surface.triangles(t, 1)).transpose() - p0)
                            .cross(surface.vertices.row(surface.triangles(t, 2)).transpose() - p0);
    const double len = n.norm();
    planes.emplace_back(
        len > 0 ? Eigen::Vector4d(n.x() / len, n.y() / len, n.z() / len, n.dot(p0) / len)
                : Eigen::Vector4d::Zero());
  }
  out.balls_to_surface_mm = tbb::parallel_reduce(
      tbb::blocked_range<int>(0, nv), 0.0,
      [&](const tbb::blocked_range<int>& range, double worst) {
        for (int i = range.begin(); i != range.end(); ++i) {
          // The four samples' triangles (neighbouring samples share most: repeats leave the
          // minima alone).
          auto each_triangle = [&](auto&& f) {
            for (int s : c.vertex_samples[static_cast<std::size_t>(i)])
              for (int b = first[static_cast<std::size_t>(s)];
                   b < first[static_cast<std::size_t>(s) + 1]; ++b)
                f(around[static_cast<std::size_t>(b)]);
          };
          // The samples lie on the sphere, so the nearest surface point is at most r away and
          // the ball's figure is r - d <= r - (the least plane distance): a ball that cannot
          // beat the worst so far needs no exact distances (the maximum stays exact).
          const double r = c.radius[static_cast<std::size_t>(i)];
          const Eigen::Vector4d x(c.vertices(i, 0), c.vertices(i, 1), c.vertices(i, 2), -1.0);
          double bound = r;
          each_triangle([&](int t) {
            bound = std::min(bound, std::abs(planes[static_cast<std::size_t>(t)].dot(x)));
          });
          if (r - bound <= worst) continue;
          double d2 = 1e300;
          each_triangle([&](int t) {
            d2 = std::min(d2, CGAL::squared_distance(
                                  Point3(c.vertices(i, 0), c.vertices(i, 1), c.vertices(i, 2)),
                                  Kernel::Triangle_3(corner(t, 0), corner(t, 1), corner(t, 2))));
          });
          worst = std::max(worst, std::abs(std::sqrt(d2) - c.radius[static_cast<std::size_t>(i)]));
        }
        return worst;
      },
      [](double a, double b) { return std::max(a, b); });
  out.hausdorff_mm = std::max(out.surface_to_balls_mm, out.balls_to_surface_mm);
  const double diag = bbox_diagonal_mm(surface.vertices);
  out.relative = diag > 0 ? out.hausdorff_mm / diag : 0;
  return out;
}

}  // namespace rvmedial
