#include "sequence/nearest_walk.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/spatial_order.hpp"

namespace rvmedial {

namespace {

// The squared distance as NearestGrid computes it ((dx^2 + dy^2) + dz^2, each difference
// point minus query), so that both give the same bits and so the same nearest and ties.
inline double distance2(const double* p, const double* q) {
  const double dx = p[0] - q[0], dy = p[1] - q[1], dz = p[2] - q[2];
  return dx * dx + dy * dy + dz * dz;
}

// Relative slack of the tie search: far above the rounding of a squared distance (a few
// units in 1e-16), far below any real difference between samples.
constexpr double kTieSlack = 1e-9;

class Walker {
 public:
  Walker(const RowMatrix3d& points, const DelaunayGraph& g) : xyz_(points.data()), g_(g) {}

  // From s, to the point nearest q: each step to the nearest neighbour if it is clearly
  // nearer. On the Delaunay graph, any point p but the nearest has a strictly nearer
  // neighbour: grow the ball tangent at p towards q until its boundary meets other points;
  // they are all nearer to q than p, and p is joined to one of them (the points on an empty
  // sphere span a face of the Delaunay subdivision, whose edges every triangulation of it
  // keeps, CGAL's symbolically perturbed one too). So where no neighbour is nearer the walk is
  // at the nearest point, up to rounding; and the points about as near (a tie, or one the
  // rounding of a squared distance puts ahead) are joined to it through points about as
  // near, by the same argument. Those are searched (among_ties), and the nearest of them by
  // the computed distance, lowest index among equals, is the answer: the grid's, exactly.
  int nearest(int s, const double* q, double& d2) {
    double d = distance2(xyz_ + 3 * static_cast<std::size_t>(s), q);
    for (;;) {
      int best = -1;
      double best_d = d;
      bool tie = false;
      const double bound = d * (1 + kTieSlack);
      for (int k = g_.offsets[static_cast<std::size_t>(s)];
           k < g_.offsets[static_cast<std::size_t>(s) + 1]; ++k) {
        const int n = g_.neighbours[static_cast<std::size_t>(k)];
        const double e = distance2(xyz_ + 3 * static_cast<std::size_t>(n), q);
        if (e < best_d) {
          best_d = e;
          best = n;
        }
        tie = tie || e <= bound;
      }
      if (best >= 0 && best_d < d * (1 - kTieSlack)) {  // clearly nearer: go on
        s = best;
        d = best_d;
        continue;
      }
      if (!tie) {
        d2 = d;
        return s;
      }
      return among_ties(s, q, d2);
    }
  }

 private:
  // Every point reachable from s through points within the slack of s's distance (at the
  // end of a walk: the nearest and those about as near); the nearest of them, lowest index
  // among equals.
  int among_ties(int s, const double* q, double& d2) {
    const double bound = distance2(xyz_ + 3 * static_cast<std::size_t>(s), q) * (1 + kTieSlack);
    seen_.assign(1, s);
    int best = s;
    double best_d = distance2(xyz_ + 3 * static_cast<std::size_t>(s), q);
    for (std::size_t next = 0; next < seen_.size(); ++next) {
      const int u = seen_[next];
      for (int k = g_.offsets[static_cast<std::size_t>(u)];
           k < g_.offsets[static_cast<std::size_t>(u) + 1]; ++k) {
        const int n = g_.neighbours[static_cast<std::size_t>(k)];
        const double e = distance2(xyz_ + 3 * static_cast<std::size_t>(n), q);
        if (e > bound || std::find(seen_.begin(), seen_.end(), n) != seen_.end()) continue;
        seen_.push_back(n);
        if (e < best_d || (e == best_d && n < best)) {
          best_d = e;
          best = n;
        }
      }
    }
    d2 = best_d;
    return best;
  }

  const double* xyz_;
  const DelaunayGraph& g_;
  std::vector<int> seen_;
};

// The queries in the Morton order of a lattice of cubes about a sample spacing wide (their
// bounding box's area over the number of points, at most 1024 cubes a side), ties in index
// order: each query is then next to the one before it, and its walk a step or two (on a heart
// phase 1.6 steps on average; in the samples' own order, two contour vertices of a grid row
// lie across the cavity from each other, 16). Sorted by two passes of 15 bits (a counting
// sort each): 0.1 instead of 1.1 ms of std::sort for a heart phase.
std::vector<int> morton_order(const RowMatrix3d& q, Eigen::Index points) {
  const Eigen::Index n = q.rows();
  std::vector<int> order(static_cast<std::size_t>(n));
  if (n == 0) return order;
  const Eigen::RowVector3d lo = q.colwise().minCoeff();
  const Eigen::RowVector3d extent = (q.colwise().maxCoeff() - lo).cwiseMax(1e-9);
  const double area = 2 * (extent[0] * extent[1] + extent[1] * extent[2] + extent[0] * extent[2]);
  const double h =
      std::max(extent.maxCoeff() / 1023,
               std::sqrt(area / static_cast<double>(std::max<Eigen::Index>(points, 1))));
  std::vector<std::uint32_t> key(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint32_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double u = (q(i, a) - lo[a]) / h;  // NaN and beyond the box: clamped
      c[a] = u >= 1023 ? 1023u : u >= 0 ? static_cast<std::uint32_t>(u) : 0u;
    }
    key[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(morton_code(c[0], c[1], c[2]));
  }
  std::vector<int> from(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) from[static_cast<std::size_t>(i)] = static_cast<int>(i);
  std::vector<int> count(std::size_t{1} << 15);
  for (int shift : {0, 15}) {  // least significant digit first: stable, so ties keep index order
    std::fill(count.begin(), count.end(), 0);
    for (int i : from) ++count[(key[static_cast<std::size_t>(i)] >> shift) & 0x7fffu];
    int sum = 0;
    for (int& c : count) sum += std::exchange(c, sum);
    for (int i : from)
      order[static_cast<std::size_t>(
          count[(key[static_cast<std::size_t>(i)] >> shift) & 0x7fffu]++)] = i;
    from.swap(order);
  }
  return from;
}

}  // namespace

std::vector<int> nearest_points(const RowMatrix3d& queries, const RowMatrix3d& points,
                                const DelaunayGraph& graph, double max_distance) {
  if (graph.point_count() != points.rows())
    throw ParameterError("nearest_points: the graph is of " + std::to_string(graph.point_count()) +
                         " points, not of the " + std::to_string(points.rows()) + " given");
  std::vector<int> out(static_cast<std::size_t>(queries.rows()), -1);
  if (points.rows() == 0) return out;
  const double limit = max_distance * max_distance;
  const std::vector<int> order = morton_order(queries, points.rows());
  // Blocks of a fixed size, each walking from the point of its first query's relative index
  // (any start gives the same answers; only the blocks' first walks are long).
  const std::size_t block = 2048;
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, order.size(), block),
      [&](const tbb::blocked_range<std::size_t>& r) {
        Walker walker(points, graph);
        int s =
            static_cast<int>(static_cast<double>(r.begin()) * static_cast<double>(points.rows()) /
                             static_cast<double>(order.size()));
        for (std::size_t k = r.begin(); k < r.end(); ++k) {
          const auto i = static_cast<Eigen::Index>(order[k]);
          const double q[3] = {queries(i, 0), queries(i, 1), queries(i, 2)};
          double d2 = 0;
          s = walker.nearest(s, q, d2);
          if (d2 <= limit) out[static_cast<std::size_t>(i)] = s;
        }
      },
      tbb::simple_partitioner());
  return out;
}

}  // namespace rvmedial
