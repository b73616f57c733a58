// Shared by the nearest-sample tests (the grid's and the walk's): the brute-force answer and
// random point sets.
#pragma once
#include <random>
#include <vector>

#include "core/types.hpp"

namespace rvmedial::nearest_fixtures {

// The index of the point of p nearest q within max_distance (mm), the lowest among equally
// near ones, -1 if none is that near; squared distances as the searches compute them.
inline int brute_nearest(const RowMatrix3d& p, const Eigen::RowVector3d& q, double max_distance) {
  int found = -1;
  double best = max_distance * max_distance;
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    const Eigen::RowVector3d d = p.row(i) - q;
    const double e = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (e < best || (e == best && found < 0)) {  // ascending i: the first is the lowest
      best = e;
      found = static_cast<int>(i);
    }
  }
  return found;
}

// n points uniformly in the box [lo, hi].
inline RowMatrix3d uniform(int n, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                           unsigned seed) {
  std::mt19937 rng(seed);
  RowMatrix3d p(n, 3);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) p(i, k) = std::uniform_real_distribution<double>(lo[k], hi[k])(rng);
  return p;
}

// n points uniformly on the sphere of the given radius about the origin.
inline RowMatrix3d sphere(std::mt19937& rng, int n, double radius) {
  RowMatrix3d p(n, 3);
  std::normal_distribution<double> g;
  for (int i = 0; i < n; ++i) {
    const Eigen::RowVector3d u(g(rng), g(rng), g(rng));
    p.row(i) = radius * u.normalized();
  }
  return p;
}

// The searches' common cases: a random cloud with queries inside and up to 15 mm beyond its
// box on every side (with a limit, and with none in effect), and a sphere's samples queried
// from a sphere a little larger (the next phase) and from one near the limit (hits and misses).
struct Case {
  const char* name;
  RowMatrix3d points, queries;
  double max_distance;
};
inline std::vector<Case> common_cases() {
  std::vector<Case> out;
  const RowMatrix3d cloud = uniform(2000, {0, 0, 0}, {30, 20, 10}, 1);
  out.push_back({"cloud", cloud, uniform(1500, {-15, -15, -15}, {45, 35, 25}, 2), 5.0});
  out.push_back({"cloud, no limit", cloud, uniform(300, {-15, -15, -15}, {45, 35, 25}, 3), 1e3});
  std::mt19937 rng(4);
  const RowMatrix3d s = sphere(rng, 3000, 30);
  out.push_back({"next phase", s, sphere(rng, 2000, 31.5), 5.0});
  out.push_back({"near the limit", s, sphere(rng, 2000, 34.98), 5.0});
  return out;
}

}  // namespace rvmedial::nearest_fixtures
