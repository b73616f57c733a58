#include "sequence/nearest_grid.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rvmedial {

NearestGrid::NearestGrid(const RowMatrix3d& points) {
  const Eigen::Index n = points.rows();
  if (n == 0) {
    start_.assign(2, 0);
    return;
  }
  lo_ = points.colwise().minCoeff().transpose();
  const Eigen::Vector3d extent = points.colwise().maxCoeff().transpose() - lo_;
  // Flat or collinear sets: a floor on each side keeps the cube from vanishing, and cubes
  // grow until there are at most 4 per point, which bounds the memory.
  const double floor = std::max(extent.maxCoeff() * 1e-3, 1e-9);
  // Rounded up to a power of two, so that dividing by it is multiplying by its exact
  // inverse (15.5 -> 13.7 ms for both directions between two heart phases).
  h_ = std::exp2(
      std::ceil(std::log2(std::cbrt(extent.cwiseMax(floor).prod() / static_cast<double>(n)))));
  auto cubes = [&] {
    double c = 1;
    for (int k = 0; k < 3; ++k) c *= std::floor(extent[k] / h_) + 1;
    return c;
  };
  while (cubes() > 4.0 * static_cast<double>(n) + 8) h_ *= 2;
  inverse_h_ = 1 / h_;
  for (int k = 0; k < 3; ++k) n_[k] = static_cast<int>(std::floor(extent[k] / h_)) + 1;
  start_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2] + 1, 0);
  std::vector<int> cube_of(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto c = static_cast<std::size_t>(cube(
        cube_coord(points(i, 0), 0), cube_coord(points(i, 1), 1), cube_coord(points(i, 2), 2)));
    cube_of[static_cast<std::size_t>(i)] = static_cast<int>(c);
    ++start_[c + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  index_.resize(static_cast<std::size_t>(n));
  for (std::vector<double>* axis : {&x_, &y_, &z_}) axis->resize(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {  // in index order: each cube's entries ascend
    const auto e = static_cast<std::size_t>(
        fill[static_cast<std::size_t>(cube_of[static_cast<std::size_t>(i)])]++);
    index_[e] = static_cast<int>(i);
    x_[e] = points(i, 0);
    y_[e] = points(i, 1);
    z_[e] = points(i, 2);
  }
}

int NearestGrid::cube_coord(double x, int axis) const {
  const double c = (x - lo_[axis]) * inverse_h_;
  if (!(c >= 1)) return 0;  // below the grid, in its first cube, or NaN
  return c >= n_[axis] - 1 ? n_[axis] - 1 : static_cast<int>(c);
}

int NearestGrid::nearest(const Eigen::RowVector3d& q, double max_distance) const {
  if (index_.empty()) return -1;
  double best = max_distance * max_distance;
  int found = -1;
  // A cube's squared distances over packets into a buffer, its nearest as their minimum
  // (exact in any order), and the first entry that near: the lowest index, as the entries
  // ascend. Against one comparison per entry as it is computed: match_samples of two heart
  // phases 16.5 -> 11.1 ms (one thread), the same matches.
  thread_local std::vector<double> buffer;
  auto scan = [&](int x, int y, int z) {
    const int c = cube(x, y, z);
    const int first = start_[static_cast<std::size_t>(c)];
    const int n = start_[static_cast<std::size_t>(c) + 1] - first;
    if (n == 0) return;
    using Column = Eigen::Map<const Eigen::ArrayXd>;
    const Column px(&x_[static_cast<std::size_t>(first)], n),
        py(&y_[static_cast<std::size_t>(first)], n), pz(&z_[static_cast<std::size_t>(first)], n);
    if (buffer.size() < static_cast<std::size_t>(n)) buffer.resize(static_cast<std::size_t>(n));
    Eigen::Map<Eigen::ArrayXd> squared(buffer.data(), n);
    squared = (px - q[0]).square() + (py - q[1]).square() + (pz - q[2]).square();
    const double nearest = squared.minCoeff();
    if (nearest > best) return;
    int k = 0;
    while (squared[k] != nearest) ++k;
    const int i = index_[static_cast<std::size_t>(first + k)];
    if (nearest < best || found < 0 || i < found) found = i;
    best = nearest;
  };
  // The squared distance from q to cube (x, y, z): no point in it can be nearer.
  auto reach = [&](int x, int y, int z) {
    const int c[3] = {x, y, z};
    double s = 0;
    for (int k = 0; k < 3; ++k) {
      const double a = lo_[k] + c[k] * h_, b = a + h_;
      const double d = q[k] < a ? a - q[k] : q[k] > b ? q[k] - b : 0.0;
      s += d * d;
    }
    return s;
  };
  const int cx = cube_coord(q[0], 0), cy = cube_coord(q[1], 1), cz = cube_coord(q[2], 2);
  // Rings of cubes around q's own until something is found: a point in ring r is at least
  // (r - 1) cubes away.
  scan(cx, cy, cz);
  for (int r = 1; found < 0 && (r - 1) * h_ <= max_distance; ++r) {
    if (cx - r < 0 && cy - r < 0 && cz - r < 0 && cx + r >= n_[0] && cy + r >= n_[1] &&
        cz + r >= n_[2])
      break;  // the ring lies wholly outside the grid, and so do all later ones
    for (int z = std::max(cz - r, 0); z <= std::min(cz + r, n_[2] - 1); ++z)
      for (int y = std::max(cy - r, 0); y <= std::min(cy + r, n_[1] - 1); ++y)
        for (int x = std::max(cx - r, 0); x <= std::min(cx + r, n_[0] - 1); ++x)
          if (std::max({std::abs(x - cx), std::abs(y - cy), std::abs(z - cz)}) == r) scan(x, y, z);
  }
  if (found < 0) return -1;
  // Then every cube the best distance reaches, nearer than it (or as near: ties). The slack
  // only opens a cube more when rounding could tell a tie apart.
  const double slack = best * (1 + 1e-9);
  const double d = std::sqrt(slack);
  const int x0 = cube_coord(q[0] - d, 0), x1 = cube_coord(q[0] + d, 0);
  const int y0 = cube_coord(q[1] - d, 1), y1 = cube_coord(q[1] + d, 1);
  const int z0 = cube_coord(q[2] - d, 2), z1 = cube_coord(q[2] + d, 2);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (!(x == cx && y == cy && z == cz) && reach(x, y, z) <= slack) scan(x, y, z);
  return found;
}

void NearestGrid::within(const Eigen::RowVector3d& q, double radius, std::vector<int>& out) const {
  if (index_.empty() || !(radius >= 0)) return;
  const double r2 = radius * radius;
  const int x0 = cube_coord(q[0] - radius, 0), x1 = cube_coord(q[0] + radius, 0);
  const int y0 = cube_coord(q[1] - radius, 1), y1 = cube_coord(q[1] + radius, 1);
  const int z0 = cube_coord(q[2] - radius, 2), z1 = cube_coord(q[2] + radius, 2);
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const int c = cube(x, y, z);
        for (int e = start_[static_cast<std::size_t>(c)];
             e < start_[static_cast<std::size_t>(c) + 1]; ++e) {
          const auto k = static_cast<std::size_t>(e);
          const double dx = x_[k] - q[0], dy = y_[k] - q[1], dz = z_[k] - q[2];
          if (dx * dx + dy * dy + dz * dz <= r2) out.push_back(index_[k]);
        }
      }
}

std::vector<int> nearest_points(const RowMatrix3d& queries, const RowMatrix3d& points,
                                double max_distance) {
  std::vector<int> out(static_cast<std::size_t>(queries.rows()), -1);
  if (points.rows() == 0) return out;
  const NearestGrid grid(points);
  tbb::parallel_for(Eigen::Index{0}, queries.rows(), [&](Eigen::Index i) {
    out[static_cast<std::size_t>(i)] = grid.nearest(queries.row(i), max_distance);
  });
  return out;
}

}  // namespace rvmedial
