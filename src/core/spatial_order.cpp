#include "core/spatial_order.hpp"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rvmedial {

namespace {

std::uint64_t spread(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

}  // namespace

std::uint64_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  return spread(x) | spread(y) << 1 | spread(z) << 2;
}

std::vector<int> spatial_ranks(const std::vector<Vec3>& points) {
  const std::size_t n = points.size();
  std::vector<int> rank(n);
  if (n == 0) return rank;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points)
    for (std::size_t d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], p[d]);
      hi[d] = std::max(hi[d], p[d]);
    }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  // Cube side 2^e >= extent / (2^21 - 1): a power of two, so that points on an integer
  // lattice are ordered exactly as their own Morton codes.
  constexpr double kCells = (1 << 21) - 1;
  int e = 0;
  std::frexp(extent / kCells, &e);
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t q[3];
    for (std::size_t d = 0; d < 3; ++d)
      q[d] = static_cast<std::uint32_t>(std::min(kCells, std::ldexp(points[i][d] - lo[d], -e)));
    key[i] = morton_code(q[0], q[1], q[2]);
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  tbb::parallel_sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (key[ua] != key[ub]) return key[ua] < key[ub];
    if (points[ua] != points[ub]) return points[ua] < points[ub];
    return a < b;
  });
  for (std::size_t r = 0; r < n; ++r)
    rank[static_cast<std::size_t>(order[r])] = static_cast<int>(r);
  return rank;
}

}  // namespace rvmedial
