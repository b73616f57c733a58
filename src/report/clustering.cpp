#include "report/clustering.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace rvmedial::report_detail {

namespace {

// The set of sorted cell triples already made a triangle: open addressing on a triple's
// cells, smallest first, as two numbers ((smallest, middle) in one, the largest the other:
// exact below 4 billion cells, where VTK's one 64-bit number overflows beyond 2 million).
class TripleSet {
 public:
  explicit TripleSet(std::size_t expected) {
    std::size_t n = 16;
    while (n < 2 * expected) n *= 2;
    slots_.assign(n, {kEmpty, 0});
  }
  bool insert(std::uint64_t low, std::uint64_t high) {  // false if it was there
    const std::size_t mask = slots_.size() - 1;
    std::size_t i = static_cast<std::size_t>(
                        ((low ^ (high * 0xC2B2AE3D27D4EB4Full)) * 0x9E3779B97F4A7C15ull) >> 20) &
                    mask;
    for (;; i = (i + 1) & mask) {
      if (slots_[i][0] == low && slots_[i][1] == high) return false;
      if (slots_[i][0] == kEmpty) {
        slots_[i] = {low, high};
        return true;
      }
    }
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  std::vector<std::array<std::uint64_t, 2>> slots_;
};

}  // namespace

Part cluster_vertices(const TriangleMesh& mesh,
                      const std::vector<std::pair<std::string, std::vector<double>>>& arrays,
                      double cell_mm) {
  Part out;
  const Eigen::Index nv = mesh.vertices.rows(), nt = mesh.triangles.rows();
  if (nt == 0 || nv == 0) return out;
  // The grid over the bounds of the vertices the triangles use, as VTK takes them.
  std::vector<char> used(static_cast<std::size_t>(nv), 0);
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int c = 0; c < 3; ++c) used[static_cast<std::size_t>(mesh.triangles(t, c))] = 1;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (Eigen::Index v = 0; v < nv; ++v)
    if (used[static_cast<std::size_t>(v)])
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], mesh.vertices(v, k));
        hi[k] = std::max(hi[k], mesh.vertices(v, k));
      }
  // Counted in doubles (whole numbers, exact below 2^53), so that a tiny cell cannot overflow
  // before the adjustment brings the grid back to about twice the vertex count.
  double d[3];
  for (int k = 0; k < 3; ++k) d[k] = std::max(1.0, std::ceil((hi[k] - lo[k]) / cell_mm));
  const double half = std::floor(d[0] * d[1] * d[2] / 2);
  if (half > static_cast<double>(nv)) {  // AutoAdjustNumberOfDivisions
    const double factor = std::pow(half / static_cast<double>(nv), 0.33333);
    for (double& x : d) x = std::max(1.0, std::floor(0.5 + x / factor));
  }
  std::int64_t n[3];
  for (int k = 0; k < 3; ++k) n[k] = static_cast<std::int64_t>(d[k]);
  double step[3];
  for (int k = 0; k < 3; ++k) {
    const double size = (hi[k] - lo[k]) / static_cast<double>(n[k]);
    step[k] = size > 0 ? 1 / size : 0;
  }
  const std::int64_t bins = n[0] * n[1] * n[2];
  auto bin_of = [&](Eigen::Index v) {
    std::int64_t c[3];
    for (int k = 0; k < 3; ++k) {
      c[k] = static_cast<std::int64_t>((mesh.vertices(v, k) - lo[k]) * step[k]);
      c[k] = std::clamp<std::int64_t>(c[k], 0, n[k] - 1);
    }
    return c[0] + c[1] * n[0] + c[2] * n[0] * n[1];
  };
  std::vector<std::int64_t> bin(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) bin[static_cast<std::size_t>(v)] = bin_of(v);
  // Output vertices: the cells in the order a crossing triangle first reaches them.
  std::vector<int> vertex_of_bin(static_cast<std::size_t>(bins), -1);
  std::vector<std::array<double, 9>> quadric;
  std::vector<std::size_t> source;               // per output triangle, its input triangle
  TripleSet made(static_cast<std::size_t>(nt));  // a triple per triangle at most: half full
  for (Eigen::Index t = 0; t < nt; ++t) {
    const std::int64_t b[3] = {bin[static_cast<std::size_t>(mesh.triangles(t, 0))],
                               bin[static_cast<std::size_t>(mesh.triangles(t, 1))],
                               bin[static_cast<std::size_t>(mesh.triangles(t, 2))]};
    if (b[0] == b[1] || b[0] == b[2] || b[1] == b[2]) continue;
    // vtkTriangle::ComputeQuadric: the plane n . x + d = 0 with n the sum of the corners'
    // cross products (twice the area along the normal) and d minus their determinant.
    double x[3][3];
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) x[c][k] = mesh.vertices(mesh.triangles(t, c), k);
    auto cross = [](const double* a, const double* b, double* r) {
      r[0] = a[1] * b[2] - a[2] * b[1];
      r[1] = a[2] * b[0] - a[0] * b[2];
      r[2] = a[0] * b[1] - a[1] * b[0];
    };
    double c01[3], c12[3], c20[3];
    cross(x[0], x[1], c01);
    cross(x[1], x[2], c12);
    cross(x[2], x[0], c20);
    // vtkMath::Determinant3x3 of the matrix whose rows are the corners, term by term.
    const double det = x[0][0] * x[1][1] * x[2][2] + x[1][0] * x[2][1] * x[0][2] +
                       x[2][0] * x[0][1] * x[1][2] - x[0][0] * x[2][1] * x[1][2] -
                       x[1][0] * x[0][1] * x[2][2] - x[2][0] * x[1][1] * x[0][2];
    const double p[4] = {c01[0] + c12[0] + c20[0], c01[1] + c12[1] + c20[1],
                         c01[2] + c12[2] + c20[2], -det};
    const std::array<double, 9> q = {p[0] * p[0], p[0] * p[1], p[0] * p[2],
                                     p[0] * p[3], p[1] * p[1], p[1] * p[2],
                                     p[1] * p[3], p[2] * p[2], p[2] * p[3]};
    std::uint32_t corner[3];
    for (int c = 0; c < 3; ++c) {
      int& id = vertex_of_bin[static_cast<std::size_t>(b[c])];
      if (id < 0) {
        id = static_cast<int>(quadric.size());
        quadric.push_back({});
      }
      for (int i = 0; i < 9; ++i) quadric[static_cast<std::size_t>(id)][i] += q[i] * 100000000.0;
      corner[c] = static_cast<std::uint32_t>(id);
    }
    const std::int64_t s0 = std::min({b[0], b[1], b[2]}), s2 = std::max({b[0], b[1], b[2]});
    const std::int64_t s1 = b[0] + b[1] + b[2] - s0 - s2;
    if (!made.insert(static_cast<std::uint64_t>(s0) +
                         static_cast<std::uint64_t>(bins) * static_cast<std::uint64_t>(s1),
                     static_cast<std::uint64_t>(s2)))
      continue;
    out.triangles.insert(out.triangles.end(), corner, corner + 3);
    source.push_back(static_cast<std::size_t>(t));
  }
  // Each output vertex: the input vertex of its cell of least error (the first of equals).
  out.positions.assign(3 * quadric.size(), 0.0f);
  std::vector<double> least(quadric.size(), std::numeric_limits<double>::max());
  for (Eigen::Index v = 0; v < nv; ++v) {
    const int id = vertex_of_bin[static_cast<std::size_t>(bin[static_cast<std::size_t>(v)])];
    if (id < 0) continue;
    const auto& q = quadric[static_cast<std::size_t>(id)];
    const double x = mesh.vertices(v, 0), y = mesh.vertices(v, 1), z = mesh.vertices(v, 2);
    const double e = q[0] * x * x + 2.0 * q[1] * x * y + 2.0 * q[2] * x * z + 2.0 * q[3] * x +
                     q[4] * y * y + 2.0 * q[5] * y * z + 2.0 * q[6] * y + q[7] * z * z +
                     2.0 * q[8] * z;
    if (e < least[static_cast<std::size_t>(id)]) {
      least[static_cast<std::size_t>(id)] = e;
      for (int k = 0; k < 3; ++k)
        out.positions[3 * static_cast<std::size_t>(id) + static_cast<std::size_t>(k)] =
            static_cast<float>(mesh.vertices(v, k));
    }
  }
  for (const auto& [name, values] : arrays) {
    std::vector<float>& v = out.values[name];
    v.reserve(source.size());
    for (std::size_t t : source)
      v.push_back(t < values.size() ? static_cast<float>(values[t]) : 0.0f);
  }
  return out;
}

}  // namespace rvmedial::report_detail
