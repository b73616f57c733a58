// Inner poles and umbrellas (Dey & Zhao): per sample p, the farthest inside Voronoi vertex,
// and the Delaunay facets at p whose dual Voronoi edge crosses the plane through p
// perpendicular to the pole vector (the cocone surface at p).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Geometry>

#include "voronoi/delaunay_detail.hpp"

namespace rvmedial::detail {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Eigen::Vector3d vec(const Vec3& p) {
  return {p[0], p[1], p[2]};
}

// Unit pole direction per sample (from the sample towards its inner pole), and the poles.
std::vector<Eigen::Vector3d> inner_poles(const Triangulation& t, const std::vector<char>& inside,
                                         InnerVoronoi& out) {
  const int ns = t.sample_count();
  out.inner_pole.resize(ns, 3);
  std::vector<Eigen::Vector3d> axis(static_cast<std::size_t>(ns));
  tbb::parallel_for(0, ns, [&](int s) {
    const Eigen::Vector3d p = vec(t.point[static_cast<std::size_t>(s)]);
    double best = -1;
    int best_cell = -1;
    for (int k = t.vertex_cell_offsets[static_cast<std::size_t>(s)];
         k < t.vertex_cell_offsets[static_cast<std::size_t>(s) + 1]; ++k) {
      const int c = t.vertex_cells[static_cast<std::size_t>(k)];
      if (!inside[static_cast<std::size_t>(c)]) continue;
      const double d = (vec(t.centre[static_cast<std::size_t>(c)]) - p).squaredNorm();
      // Ties (cospherical cells) go to the smaller centre: independent of cell order.
      if (d > best || (d == best && t.centre[static_cast<std::size_t>(c)] <
                                        t.centre[static_cast<std::size_t>(best_cell)])) {
        best = d;
        best_cell = c;
      }
    }
    if (best_cell < 0) {  // no inside cell at p: cannot happen for a closed surface
      axis[static_cast<std::size_t>(s)] = Eigen::Vector3d::UnitZ();
      out.inner_pole.row(t.original[static_cast<std::size_t>(s)]) = p.transpose();
      return;
    }
    const Eigen::Vector3d pole = vec(t.centre[static_cast<std::size_t>(best_cell)]);
    out.inner_pole.row(t.original[static_cast<std::size_t>(s)]) = pole.transpose();
    axis[static_cast<std::size_t>(s)] = (pole - p).normalized();
  });
  return axis;
}

// Facet f of cell c: its three samples in rank order (order-independent rounding).
std::array<int, 3> facet_samples(const Triangulation& t, int c, int f) {
  const auto& v = t.cell_vertex[static_cast<std::size_t>(c)];
  std::array<int, 3> s{v[static_cast<std::size_t>((f + 1) % 4)],
                       v[static_cast<std::size_t>((f + 2) % 4)],
                       v[static_cast<std::size_t>((f + 3) % 4)]};
  std::sort(s.begin(), s.end(), [&](int a, int b) {
    return t.rank[static_cast<std::size_t>(a)] < t.rank[static_cast<std::size_t>(b)];
  });
  return s;
}

Eigen::Vector3d unit_normal(const Triangulation& t, const std::array<int, 3>& s) {
  const Eigen::Vector3d a = vec(t.point[static_cast<std::size_t>(s[0])]);
  const Eigen::Vector3d n = (vec(t.point[static_cast<std::size_t>(s[1])]) - a)
                                .cross(vec(t.point[static_cast<std::size_t>(s[2])]) - a);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

}  // namespace

void poles_and_umbrellas(const Triangulation& t, const std::vector<char>& inside,
                         InnerVoronoi& out) {
  const std::vector<Eigen::Vector3d> axis = inner_poles(t, inside, out);
  const int nc = t.cell_count();
  // Per cell, bit 3 f + k: facet f (taken from the cell with the smaller index, or the only
  // finite one on the hull) is in the umbrella of its k-th sample (local order f+1+k).
  std::vector<std::uint16_t> in_umbrella(static_cast<std::size_t>(nc), 0);
  tbb::parallel_for(0, nc, [&](int c) {
    const auto& v = t.cell_vertex[static_cast<std::size_t>(c)];
    const Eigen::Vector3d c1 = vec(t.centre[static_cast<std::size_t>(c)]);
    std::uint16_t bits = 0;
    for (int f = 0; f < 4; ++f) {
      const int m = t.cell_neighbor[static_cast<std::size_t>(c)][static_cast<std::size_t>(f)];
      if (m >= 0 && m < c) continue;
      // Voronoi edge: segment to the neighbour's circumcentre, or a ray away from c's apex.
      const bool ray = m < 0;
      Eigen::Vector3d ray_dir = Eigen::Vector3d::Zero(), c2 = Eigen::Vector3d::Zero();
      if (ray) {
        ray_dir = unit_normal(t, facet_samples(t, c, f));
        const Vec3& apex = t.point[static_cast<std::size_t>(v[static_cast<std::size_t>(f)])];
        const Vec3& a = t.point[static_cast<std::size_t>(v[static_cast<std::size_t>((f + 1) % 4)])];
        if (ray_dir.dot(vec(apex) - vec(a)) > 0) ray_dir = -ray_dir;
      } else {
        c2 = vec(t.centre[static_cast<std::size_t>(m)]);
      }
      for (int k = 0; k < 3; ++k) {
        const int s = v[static_cast<std::size_t>((f + 1 + k) % 4)];
        const Eigen::Vector3d p = vec(t.point[static_cast<std::size_t>(s)]);
        const Eigen::Vector3d& n = axis[static_cast<std::size_t>(s)];
        const double s1 = (c1 - p).dot(n);
        const bool crosses =
            ray ? (s1 == 0 || (s1 > 0) != (ray_dir.dot(n) > 0)) : (s1 * (c2 - p).dot(n) <= 0);
        if (crosses) bits |= static_cast<std::uint16_t>(1u << (3 * f + k));
      }
    }
    in_umbrella[static_cast<std::size_t>(c)] = bits;
  });
  // Normal and circumradius once per umbrella facet (any of its samples), in cell order.
  auto has_facet = [&](int c, int f) {
    return ((in_umbrella[static_cast<std::size_t>(c)] >> (3 * f)) & 7u) != 0;
  };
  // Per cell, its umbrella facets' slots and its (sample, facet) memberships' slots.
  std::vector<int> first_facet(static_cast<std::size_t>(nc) + 1, 0),
      first_member(static_cast<std::size_t>(nc) + 1, 0);
  for (int c = 0; c < nc; ++c) {
    int n = 0;
    for (int f = 0; f < 4; ++f) n += has_facet(c, f);
    first_facet[static_cast<std::size_t>(c) + 1] = first_facet[static_cast<std::size_t>(c)] + n;
    first_member[static_cast<std::size_t>(c) + 1] =
        first_member[static_cast<std::size_t>(c)] +
        __builtin_popcount(in_umbrella[static_cast<std::size_t>(c)]);
  }
  std::vector<Eigen::Vector3d> facet_normal(static_cast<std::size_t>(first_facet.back()));
  std::vector<double> facet_radius(facet_normal.size());
  // (sample in the surface's numbering, facet slot) per membership, in cell order; sample -1
  // for a flat facet
  // (numerically zero area), which has no plane to measure against and is left out.
  std::vector<std::pair<int, int>> member(static_cast<std::size_t>(first_member.back()));
  tbb::parallel_for(0, nc, [&](int c) {
    const std::uint16_t bits = in_umbrella[static_cast<std::size_t>(c)];
    int slot = first_facet[static_cast<std::size_t>(c)];
    int m = first_member[static_cast<std::size_t>(c)];
    for (int f = 0; f < 4; ++f) {
      if (!has_facet(c, f)) continue;
      const std::array<int, 3> tri = facet_samples(t, c, f);
      const auto P = [&](int i) {
        const Vec3& p = t.point[static_cast<std::size_t>(tri[static_cast<std::size_t>(i)])];
        return K::Point_3(p[0], p[1], p[2]);
      };
      const Eigen::Vector3d normal = unit_normal(t, tri);
      facet_normal[static_cast<std::size_t>(slot)] = normal;
      facet_radius[static_cast<std::size_t>(slot)] =
          std::sqrt(CGAL::squared_radius(P(0), P(1), P(2)));
      for (int k = 0; k < 3; ++k)
        if (bits & (1u << (3 * f + k)))
          member[static_cast<std::size_t>(m++)] = {
              normal.squaredNorm() > 0
                  ? t.original[static_cast<std::size_t>(t.cell_vertex[static_cast<std::size_t>(
                        c)][static_cast<std::size_t>((f + 1 + k) % 4)])]
                  : -1,
              slot};
      ++slot;
    }
  });
  // Scattered to the samples in cell order, by one task per range of samples, each streaming
  // through every membership and writing only its own samples.
  const int ns = t.sample_count();
  const int chunks = std::max(1, tbb::this_task_arena::max_concurrency());
  auto in_parallel = [&](auto&& body) {
    tbb::parallel_for(0, chunks, [&](int k) {
      body(static_cast<int>(static_cast<long long>(ns) * k / chunks),
           static_cast<int>(static_cast<long long>(ns) * (k + 1) / chunks));
    });
  };
  auto for_each_umbrella_facet = [&](int lo, int hi, auto&& visit) {
    for (const auto& [s, slot] : member)
      if (s >= lo && s < hi) visit(s, slot);
  };
  out.umbrella_offsets.assign(static_cast<std::size_t>(ns) + 1, 0);
  in_parallel([&](int lo, int hi) {
    for_each_umbrella_facet(
        lo, hi, [&](int s, int) { ++out.umbrella_offsets[static_cast<std::size_t>(s) + 1]; });
  });
  std::partial_sum(out.umbrella_offsets.begin(), out.umbrella_offsets.end(),
                   out.umbrella_offsets.begin());
  out.umbrella_normals.resize(out.umbrella_offsets.back(), 3);
  out.umbrella_radius.assign(static_cast<std::size_t>(ns), 0.0);
  std::vector<int> fill(out.umbrella_offsets.begin(), out.umbrella_offsets.end() - 1);
  in_parallel([&](int lo, int hi) {
    for_each_umbrella_facet(lo, hi, [&](int s, int slot) {
      out.umbrella_normals.row(fill[static_cast<std::size_t>(s)]++) =
          facet_normal[static_cast<std::size_t>(slot)].transpose();
      double& radius = out.umbrella_radius[static_cast<std::size_t>(s)];
      radius = std::max(radius, facet_radius[static_cast<std::size_t>(slot)]);
    });
  });
}

}  // namespace rvmedial::detail
