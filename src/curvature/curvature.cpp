#include "curvature/curvature.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/angle_sum.hpp"
#include "core/error.hpp"
#include "core/mesh_vertices.hpp"

namespace rvmedial {

namespace {

double total_area(const TriangleMesh& m) {
  double a = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d p = m.vertices.row(m.triangles(t, 0)).transpose();
    a += 0.5 * (m.vertices.row(m.triangles(t, 1)).transpose() - p)
                   .cross(m.vertices.row(m.triangles(t, 2)).transpose() - p)
                   .norm();
  }
  return a;
}

// The sum of x[index[0]] .. x[index[n - 1]], in that order. A function of its own: inlined
// in the smoothing loop, gcc kept the sum in memory (a store and a load per term).
__attribute__((noinline)) double sum_at(const double* x, const int* index, int n) {
  double sum = 0;
  for (int k = 0; k < n; ++k) sum += x[index[k]];
  return sum;
}

// Twice the areas of n triangles (n even), given as corner offsets into a row-major vertex
// array (3 per triangle): each is sqrt of |(b - a) x (c - a)|^2, the squared norm summed as
// (x^2 + y^2) + z^2, the very operations (and so the very bits) of Eigen's
// (b - a).cross(c - a).squaredNorm() on 3-vectors, two triangles per SSE2 register (SSE2 is
// part of x86-64). Returns their sum, added in order as each pair leaves the square root (the
// same sum as a second pass over `out`, which made the move's test wait on the stores: the
// curvature stage 3 % faster on a heart phase).
double star_area2(const double* x, const int* corner, int n, std::vector<double>& out) {
#if defined(__SSE2__)
  double sum = 0;
  for (int k = 0; k < n; k += 2, corner += 6) {
    const double *a0 = x + corner[0], *b0 = x + corner[1], *c0 = x + corner[2];
    const double *a1 = x + corner[3], *b1 = x + corner[4], *c1 = x + corner[5];
    auto lanes = [](const double* lo, const double* hi) {
      return _mm_loadh_pd(_mm_load_sd(lo), hi);
    };
    const __m128d ax = lanes(a0, a1), ay = lanes(a0 + 1, a1 + 1), az = lanes(a0 + 2, a1 + 2);
    const __m128d ux = _mm_sub_pd(lanes(b0, b1), ax), uy = _mm_sub_pd(lanes(b0 + 1, b1 + 1), ay),
                  uz = _mm_sub_pd(lanes(b0 + 2, b1 + 2), az);
    const __m128d wx = _mm_sub_pd(lanes(c0, c1), ax), wy = _mm_sub_pd(lanes(c0 + 1, c1 + 1), ay),
                  wz = _mm_sub_pd(lanes(c0 + 2, c1 + 2), az);
    const __m128d cx = _mm_sub_pd(_mm_mul_pd(uy, wz), _mm_mul_pd(uz, wy));
    const __m128d cy = _mm_sub_pd(_mm_mul_pd(uz, wx), _mm_mul_pd(ux, wz));
    const __m128d cz = _mm_sub_pd(_mm_mul_pd(ux, wy), _mm_mul_pd(uy, wx));
    const __m128d sq =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(cx, cx), _mm_mul_pd(cy, cy)), _mm_mul_pd(cz, cz));
    const __m128d r = _mm_sqrt_pd(sq);
    _mm_storeu_pd(out.data() + k, r);
    sum = (sum + _mm_cvtsd_f64(r)) + _mm_cvtsd_f64(_mm_unpackhi_pd(r, r));
  }
  return sum;
#else  // the same operations one triangle at a time
  for (int k = 0; k < n; ++k, corner += 3) {
    const double *a = x + corner[0], *b = x + corner[1], *c = x + corner[2];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double wx = c[0] - a[0], wy = c[1] - a[1], wz = c[2] - a[2];
    const double cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
    out[static_cast<std::size_t>(k)] = std::sqrt((cx * cx + cy * cy) + cz * cz);
  }
  double sum = 0;
  for (int k = 0; k < n; ++k) sum += out[static_cast<std::size_t>(k)];
  return sum;
#endif
}

}  // namespace

void angle_deficits(const TriangleMesh& m, std::vector<double>& deficit,
                    std::vector<double>& third_area) {
  const auto nv = static_cast<std::size_t>(m.vertices.rows());
  third_area.assign(nv, 0.0);
  // Each vertex's angle sum in one atan2 (AngleSum), not one per corner: 450k per heart phase.
  std::vector<AngleSum> sum(nv);
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    Eigen::Vector3d p[3];
    for (int c = 0; c < 3; ++c) p[c] = m.vertices.row(m.triangles(t, c)).transpose();
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = p[(c + 1) % 3] - p[c], w = p[(c + 2) % 3] - p[c];
      const auto v = static_cast<std::size_t>(m.triangles(t, c));
      third_area[v] += area / 3;
      sum[v].add(u.dot(w), u.cross(w).norm());
    }
  }
  deficit.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) deficit[v] = 2 * M_PI - sum[v].total();
}

int smooth_mesh(TriangleMesh& m, const std::vector<char>& fixed,
                const std::vector<int>& triangle_group, const CurvatureParams& p) {
  if (p.iterations < 0) throw ParameterError("smoothing iterations must be >= 0");
  if (!(p.lambda > 0 && p.lambda <= 1))
    throw ParameterError("the smoothing weight lambda must be in (0, 1]");
  std::vector<int> offsets, list;
  vertex_neighbours(m, triangle_group, offsets, list);
  const auto nv = static_cast<std::size_t>(m.vertices.rows());
  const auto nt = static_cast<std::size_t>(m.triangles.rows());
  // Triangles at each vertex, for the area of its star, and every triangle's (twice) area as
  // last computed: a star's area before a move is the sum of its triangles' areas, which only
  // change when a corner moves (and are stored then), so only the moved star is computed.
  // Each area is the same expression of the same corners as a fresh one: same sums, same
  // result; 23 % faster on a heart phase.
  // Each star is padded to an even length with a triangle of zero area (slot nt, all three
  // corners vertex 0), and its corners are stored with it, so its areas are computed two at
  // a time with no remainder (star_area2): the zero adds nothing to the star's sums.
  std::vector<int> star_offsets, star;
  vertex_triangles(m.triangles, m.vertices.rows(), star_offsets, star);
  std::vector<int> pad_offsets(nv + 1, 0), pad_triangle, pad_corner;
  int longest = 0;
  pad_triangle.reserve(star.size() + nv);
  pad_corner.reserve(3 * (star.size() + nv));
  for (std::size_t v = 0; v < nv; ++v) {
    for (int k = star_offsets[v]; k < star_offsets[v + 1]; ++k) {
      const int t = star[static_cast<std::size_t>(k)];
      pad_triangle.push_back(t);
      for (int c = 0; c < 3; ++c) pad_corner.push_back(3 * m.triangles(t, c));
    }
    if ((star_offsets[v + 1] - star_offsets[v]) % 2) {
      pad_triangle.push_back(static_cast<int>(nt));
      pad_corner.insert(pad_corner.end(), 3, 0);
    }
    pad_offsets[v + 1] = static_cast<int>(pad_triangle.size());
    longest = std::max(longest, pad_offsets[v + 1] - pad_offsets[v]);
  }
  std::vector<double> area(nt + 1, 0.0), moved_area(static_cast<std::size_t>(longest));
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::RowVector3d q = m.vertices.row(m.triangles(t, 0));
    area[t] = std::sqrt((m.vertices.row(m.triangles(t, 1)) - q)
                            .cross(m.vertices.row(m.triangles(t, 2)) - q)
                            .squaredNorm());
  }
  // Vertex by vertex in index order (Gauss-Seidel, deterministic), each vertex moving only if
  // the area of its triangles does not grow: so the area never does. (Moving all vertices at
  // once and undoing rounds that enlarge the total left four times more curvature noise on
  // the ellipsoid's flat medial sheet.)
  auto mean_of = [&](const RowMatrix3d& x, std::size_t v) {
    Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
    for (int k = offsets[v]; k < offsets[v + 1]; ++k)
      mean += x.row(list[static_cast<std::size_t>(k)]);
    return Eigen::RowVector3d(mean / (offsets[v + 1] - offsets[v]));
  };
  auto free_vertex = [&](std::size_t v) { return !fixed[v] && offsets[v + 1] > offsets[v]; };
  int rounds = 0;
  for (; rounds < p.iterations; ++rounds) {
    bool moved = false;
    for (std::size_t v = 0; v < nv; ++v) {
      if (!free_vertex(v)) continue;
      const Eigen::RowVector3d old = m.vertices.row(static_cast<Eigen::Index>(v));
      const Eigen::RowVector3d target = old + p.lambda * (mean_of(m.vertices, v) - old);
      const int first = pad_offsets[v], n = pad_offsets[v + 1] - first;
      const double before = sum_at(area.data(), pad_triangle.data() + first, n);
      m.vertices.row(static_cast<Eigen::Index>(v)) = target;
      const double after =
          star_area2(m.vertices.data(), pad_corner.data() + 3 * first, n, moved_area);
      if (after > before) {
        m.vertices.row(static_cast<Eigen::Index>(v)) = old;
      } else {
        for (int k = 0; k < n; ++k)
          area[static_cast<std::size_t>(pad_triangle[static_cast<std::size_t>(first + k)])] =
              moved_area[static_cast<std::size_t>(k)];
        moved = moved || target != old;
      }
    }
    if (!moved) break;
  }
  return rounds;
}

CurvatureField curvature(const Scaffold& s, const CurvatureParams& params) {
  const auto start = std::chrono::steady_clock::now();
  CurvatureField out;
  out.mesh = triangulate(s.complex, &out.triangle_face);
  const auto nv = static_cast<std::size_t>(out.mesh.vertices.rows());
  out.fixed.assign(nv, 1);
  std::vector<char> on_triangle(nv, 0);
  for (Eigen::Index t = 0; t < out.mesh.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) on_triangle[static_cast<std::size_t>(out.mesh.triangles(t, c))] = 1;
  for (std::size_t v = 0; v < nv; ++v)
    out.fixed[v] =
        !(on_triangle[v] && s.vertex_kind[v] == PointKind::Interior && s.vertex_point[v] < 0);
  for (const auto& e : s.complex.bare_edges)
    out.fixed[static_cast<std::size_t>(e[0])] = out.fixed[static_cast<std::size_t>(e[1])] = 1;
  std::vector<int> group(out.triangle_face.size());
  for (std::size_t t = 0; t < group.size(); ++t)
    group[t] = s.face_sheet[static_cast<std::size_t>(out.triangle_face[t])];
  out.area_before_mm2 = total_area(out.mesh);
  out.rounds = smooth_mesh(out.mesh, out.fixed, group, params);
  out.area_after_mm2 = total_area(out.mesh);

  std::vector<double> deficit;
  angle_deficits(out.mesh, deficit, out.vertex_area);
  out.gaussian.assign(nv, 0.0);
  out.sheet_total.assign(s.sheets.size(), 0.0);
  std::vector<double> sheet_area(s.sheets.size(), 0.0), sheet_abs(s.sheets.size(), 0.0);
  for (std::size_t v = 0; v < nv; ++v) {
    if (out.fixed[v] || out.vertex_area[v] <= 0) continue;
    out.gaussian[v] = deficit[v] / out.vertex_area[v];
    const int sheet = s.vertex_sheet(static_cast<int>(v));
    if (sheet < 0) continue;
    out.sheet_total[static_cast<std::size_t>(sheet)] += deficit[v];
    sheet_area[static_cast<std::size_t>(sheet)] += out.vertex_area[v];
    sheet_abs[static_cast<std::size_t>(sheet)] += std::abs(deficit[v]);
  }
  out.sheet_mean_abs.assign(s.sheets.size(), 0.0);
  for (std::size_t k = 0; k < s.sheets.size(); ++k)
    if (sheet_area[k] > 0) out.sheet_mean_abs[k] = sheet_abs[k] / sheet_area[k];
  // Boundary vertices: the area-weighted mean of their interior neighbours.
  std::vector<double> sum(nv, 0.0), weight(nv, 0.0);
  for (Eigen::Index t = 0; t < out.mesh.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<std::size_t>(out.mesh.triangles(t, c));
      if (!out.fixed[v]) continue;
      for (int d = 1; d < 3; ++d) {
        const auto w = static_cast<std::size_t>(out.mesh.triangles(t, (c + d) % 3));
        if (out.fixed[w]) continue;
        sum[v] += out.gaussian[w] * out.vertex_area[w];
        weight[v] += out.vertex_area[w];
      }
    }
  for (std::size_t v = 0; v < nv; ++v)
    if (out.fixed[v] && weight[v] > 0) out.gaussian[v] = sum[v] / weight[v];
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace rvmedial
