#include "surface/relax.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <cmath>
#include <deque>

#include <Eigen/Dense>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"
#include "core/mesh_vertices.hpp"
#include "core/union_find.hpp"

namespace rvmedial {

namespace {

// The trilinear interpolant of a grid and its gradient at physical points.
class Trilinear {
 public:
  explicit Trilinear(const ScalarGrid& g) : g_(g) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        to_index_(c, r) = g.dir(r, c) / g.spacing[static_cast<std::size_t>(c)];
    origin_ = Eigen::Vector3d(g.origin[0], g.origin[1], g.origin[2]);
  }

  double operator()(const Eigen::Vector3d& p, Eigen::Vector3d& gradient) const {
    const Eigen::Vector3d u = to_index_ * (p - origin_);
    int i[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      const int n = g_.size[static_cast<std::size_t>(a)];
      i[a] = std::clamp(static_cast<int>(std::floor(u[a])), 0, std::max(0, n - 2));
      f[a] = std::clamp(u[a] - i[a], 0.0, 1.0);
    }
    auto at = [&](int di, int dj, int dk) {
      return static_cast<double>(g_.values[g_.index(i[0] + di, i[1] + dj, i[2] + dk)]);
    };
    const double c000 = at(0, 0, 0), c100 = at(1, 0, 0), c010 = at(0, 1, 0), c110 = at(1, 1, 0),
                 c001 = at(0, 0, 1), c101 = at(1, 0, 1), c011 = at(0, 1, 1), c111 = at(1, 1, 1);
    const double x = f[0], y = f[1], z = f[2];
    // Along x first, then y, then z.
    const double c00 = c000 + x * (c100 - c000), c10 = c010 + x * (c110 - c010),
                 c01 = c001 + x * (c101 - c001), c11 = c011 + x * (c111 - c011);
    const double c0 = c00 + y * (c10 - c00), c1 = c01 + y * (c11 - c01);
    Eigen::Vector3d du;
    du[0] = (1 - y) * (1 - z) * (c100 - c000) + y * (1 - z) * (c110 - c010) +
            (1 - y) * z * (c101 - c001) + y * z * (c111 - c011);
    du[1] = (1 - z) * (c10 - c00) + z * (c11 - c01);
    du[2] = c1 - c0;
    gradient = to_index_.transpose() * du;
    return c0 + z * (c1 - c0);
  }

 private:
  const ScalarGrid& g_;
  Eigen::Matrix3d to_index_;  // physical offset -> grid coordinates
  Eigen::Vector3d origin_;
};

Eigen::Vector3d face_normal(const RowMatrix3d& v, const RowMatrix3i& t, Eigen::Index f) {
  const Eigen::Vector3d a = v.row(t(f, 0)).transpose(), b = v.row(t(f, 1)).transpose(),
                        c = v.row(t(f, 2)).transpose();
  return (b - a).cross(c - a);  // twice the area, along the normal
}

}  // namespace

TriangleMesh relax_on_level(const TriangleMesh& mesh, const ScalarGrid& phi, double level,
                            const RelaxParams& params) {
  if (params.iterations < 0) throw ParameterError("relaxation rounds must be >= 0");
  if (!(params.step > 0 && params.step <= 1))
    throw ParameterError("relaxation step must be in (0, 1]");
  const Eigen::Index nv = mesh.vertices.rows(), nt = mesh.triangles.rows();
  std::vector<int> offsets, around;
  vertex_triangles(mesh.triangles, nv, offsets, around);
  const Trilinear field(phi);
  const double max_step = *std::min_element(phi.spacing.begin(), phi.spacing.end());
  TriangleMesh out = mesh;
  RowMatrix3d next(nv, 3);
  std::vector<char> undo(static_cast<std::size_t>(nv));
  std::vector<double> area(static_cast<std::size_t>(nt));
  std::vector<Eigen::Vector3d> normal(static_cast<std::size_t>(nt));  // of `cur`, for the undo
  for (int round = 0; round < params.iterations; ++round) {
    const RowMatrix3d& cur = out.vertices;
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nt), [&](const auto& r) {
      for (Eigen::Index t = r.begin(); t < r.end(); ++t) {
        normal[static_cast<std::size_t>(t)] = face_normal(cur, mesh.triangles, t);
        area[static_cast<std::size_t>(t)] = normal[static_cast<std::size_t>(t)].norm();
      }
    });
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nv), [&](const auto& r) {
      for (Eigen::Index v = r.begin(); v < r.end(); ++v) {
        const Eigen::Vector3d p = cur.row(v).transpose();
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        double weight = 0;
        for (int b = offsets[static_cast<std::size_t>(v)];
             b < offsets[static_cast<std::size_t>(v) + 1]; ++b) {
          const int t = around[static_cast<std::size_t>(b)];
          const double a = area[static_cast<std::size_t>(t)];
          for (int k = 0; k < 3; ++k) centre += (a / 3) * cur.row(mesh.triangles(t, k)).transpose();
          weight += a;
        }
        Eigen::Vector3d q = p;
        Eigen::Vector3d g;
        field(p, g);
        if (weight > 0 && g.norm() > 1e-12) {
          const Eigen::Vector3d n = g.normalized();
          centre /= weight;
          const Eigen::Vector3d target = centre + (p - centre).dot(n) * n;
          q = p + params.step * (target - p);
        }
        // Newton steps onto the level, each at most a grid spacing (where the field is
        // nearly flat a full step would throw the vertex far off).
        for (int s = 0; s < params.newton_steps; ++s) {
          const double value = field(q, g) - level;
          const double g2 = g.squaredNorm();
          if (g2 < 1e-12) break;
          Eigen::Vector3d step = (value / g2) * g;
          if (step.norm() > max_step) step *= max_step / step.norm();
          q -= step;
        }
        next.row(v) = q.transpose();
      }
    });
    // Undo the moves of any triangle that turned over, until none does.
    for (int pass = 0; pass < 10; ++pass) {
      std::fill(undo.begin(), undo.end(), 0);
      bool any = false;
      for (Eigen::Index t = 0; t < nt; ++t)
        if (face_normal(next, mesh.triangles, t).dot(normal[static_cast<std::size_t>(t)]) <= 0) {
          any = true;
          for (int k = 0; k < 3; ++k) undo[static_cast<std::size_t>(mesh.triangles(t, k))] = 1;
        }
      if (!any) break;
      for (Eigen::Index v = 0; v < nv; ++v)
        if (undo[static_cast<std::size_t>(v)]) next.row(v) = cur.row(v);
    }
    out.vertices.swap(next);
  }
  return out;
}

ScalarGrid keep_off_level(const ScalarGrid& phi, double level, double gap) {
  ScalarGrid out = phi;
  const auto lo = static_cast<float>(level - gap), hi = static_cast<float>(level + gap);
  for (float& v : out.values)
    if (v > lo && v < hi) v = v < static_cast<float>(level) ? lo : hi;
  return out;
}

TriangleMesh largest_component(const TriangleMesh& mesh) {
  const Eigen::Index nv = mesh.vertices.rows(), nt = mesh.triangles.rows();
  std::vector<int> parent(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) parent[static_cast<std::size_t>(v)] = static_cast<int>(v);
  for (Eigen::Index t = 0; t < nt; ++t) {
    const int a = find_root(parent, mesh.triangles(t, 0));
    for (int k = 1; k < 3; ++k) {
      const int b = find_root(parent, mesh.triangles(t, k));
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  }
  std::vector<int> size(static_cast<std::size_t>(nv), 0);
  for (Eigen::Index t = 0; t < nt; ++t)
    ++size[static_cast<std::size_t>(find_root(parent, mesh.triangles(t, 0)))];
  const int keep = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<int> id(static_cast<std::size_t>(nv), -1);
  int kept = 0;
  for (Eigen::Index v = 0; v < nv; ++v)
    if (find_root(parent, static_cast<int>(v)) == keep) id[static_cast<std::size_t>(v)] = kept++;
  TriangleMesh out;
  out.vertices.resize(kept, 3);
  for (Eigen::Index v = 0; v < nv; ++v)
    if (id[static_cast<std::size_t>(v)] >= 0)
      out.vertices.row(id[static_cast<std::size_t>(v)]) = mesh.vertices.row(v);
  out.triangles.resize(size[static_cast<std::size_t>(keep)], 3);
  Eigen::Index n = 0;
  for (Eigen::Index t = 0; t < nt; ++t)
    if (find_root(parent, mesh.triangles(t, 0)) == keep) {
      for (int k = 0; k < 3; ++k)
        out.triangles(n, k) = id[static_cast<std::size_t>(mesh.triangles(t, k))];
      ++n;
    }
  return out;
}

TriangleMesh delaunay_flips(const TriangleMesh& mesh) {
  using detail::SurfaceMesh;
  SurfaceMesh sm = detail::to_surface_mesh(mesh);
  auto vec = [&](SurfaceMesh::Vertex_index v) {
    const detail::Point3& p = sm.point(v);
    return Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  // Whether the angles at c and d opposite edge ab sum to more than pi + 1e-9: with
  // (cos, sin) of each angle up to a positive factor, the sum's are C and S, and the sum
  // exceeds pi by more than e exactly when S < 0 and (C >= 0 or -S > tan(e) (-C)). Two
  // square roots where two atan2 were (tan(1e-9) = 1e-9 in double).
  auto obtuse_pair = [](const Eigen::Vector3d& pa, const Eigen::Vector3d& pb,
                        const Eigen::Vector3d& pc, const Eigen::Vector3d& pd) {
    const Eigen::Vector3d u1 = pa - pc, w1 = pb - pc, u2 = pa - pd, w2 = pb - pd;
    const double s1 = u1.cross(w1).norm(), c1 = u1.dot(w1);
    const double s2 = u2.cross(w2).norm(), c2 = u2.dot(w2);
    const double S = s1 * c2 + c1 * s2, C = c1 * c2 - s1 * s2;
    return S < 0 && (C >= 0 || -S > 1e-9 * -C);
  };
  std::deque<SurfaceMesh::Edge_index> queue(sm.edges().begin(), sm.edges().end());
  std::vector<char> queued(sm.number_of_edges(), 1);
  // Flips on a surface need not terminate in theory; the cap only guards against a cycle.
  std::size_t budget = 10 * sm.number_of_edges();
  while (!queue.empty() && budget > 0) {
    const SurfaceMesh::Edge_index e = queue.front();
    queue.pop_front();
    queued[e.idx()] = 0;
    const SurfaceMesh::Halfedge_index h = sm.halfedge(e), o = sm.opposite(h);
    const auto a = sm.source(h), b = sm.target(h), c = sm.target(sm.next(h)),
               d = sm.target(sm.next(o));
    const Eigen::Vector3d pa = vec(a), pb = vec(b), pc = vec(c), pd = vec(d);
    if (!obtuse_pair(pa, pb, pc, pd)) continue;
    if (c == d || sm.halfedge(c, d).is_valid()) continue;
    // Triangles (a, b, c) and (b, a, d) become (a, d, c) and (b, c, d): both must keep
    // facing the way the pair did.
    const Eigen::Vector3d n = (pb - pa).cross(pc - pa) + (pa - pb).cross(pd - pb);
    if ((pd - pa).cross(pc - pa).dot(n) <= 0 || (pc - pb).cross(pd - pb).dot(n) <= 0) continue;
    CGAL::Euler::flip_edge(h, sm);
    --budget;
    for (const auto g : {sm.next(h), sm.next(sm.next(h)), sm.next(o), sm.next(sm.next(o))}) {
      const SurfaceMesh::Edge_index f = sm.edge(g);
      if (!queued[f.idx()]) {
        queued[f.idx()] = 1;
        queue.push_back(f);
      }
    }
  }
  return detail::from_surface_mesh(std::move(sm));
}

}  // namespace rvmedial
