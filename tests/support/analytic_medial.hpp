// Analytic medial axes for tests (DESIGN.md, "Shapes whose medial axis is known").
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace rvmedial::testing {

// Ellipsoid with semi-axes a > b > c centred at `centre`: the medial axis is the planar
// region z = 0, x^2/alpha^2 + y^2/beta^2 <= 1 with alpha = (a^2 - c^2)/a, beta = (b^2 - c^2)/b,
// and radius c * sqrt(1 - x^2/(a^2 - c^2) - y^2/(b^2 - c^2)).
class EllipsoidSheet {
 public:
  EllipsoidSheet(Eigen::Vector3d semi_axes, Eigen::Vector3d centre)
      : abc_(semi_axes), centre_(centre) {
    alpha_ = (a() * a() - c() * c()) / a();
    beta_ = (b() * b() - c() * c()) / b();
    const int n = 4000;  // boundary polygon, spacing far below the tolerances used
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      rim_.emplace_back(alpha_ * std::cos(t), beta_ * std::sin(t));
    }
  }
  double a() const { return abc_[0]; }
  double b() const { return abc_[1]; }
  double c() const { return abc_[2]; }

  // Distance from a physical point to the sheet.
  double distance(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d d = x - centre_;
    const double e = d[0] * d[0] / (alpha_ * alpha_) + d[1] * d[1] / (beta_ * beta_);
    if (e <= 1) return std::abs(d[2]);
    double best = 1e300;
    for (const auto& r : rim_)
      best = std::min(best, (Eigen::Vector2d(d[0], d[1]) - r).squaredNorm());
    return std::sqrt(best + d[2] * d[2]);
  }

  // Analytic radius at the sheet point below/above x (clamped into the sheet).
  double radius_at(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d d = x - centre_;
    const double s =
        1 - d[0] * d[0] / (a() * a() - c() * c()) - d[1] * d[1] / (b() * b() - c() * c());
    return c() * std::sqrt(std::max(0.0, s));
  }

  // Points on the sheet on a polar grid (physical coordinates).
  std::vector<Eigen::Vector3d> samples(int rings = 30, int per_ring = 120) const {
    std::vector<Eigen::Vector3d> out{centre_};
    for (int r = 1; r <= rings; ++r)
      for (int k = 0; k < per_ring; ++k) {
        const double s = static_cast<double>(r) / rings, t = 2 * M_PI * k / per_ring;
        out.push_back(centre_ +
                      Eigen::Vector3d(s * alpha_ * std::cos(t), s * beta_ * std::sin(t), 0));
      }
    return out;
  }

 private:
  Eigen::Vector3d abc_, centre_;
  double alpha_ = 0, beta_ = 0;
  std::vector<Eigen::Vector2d> rim_;
};

// Solid torus around the z axis through `centre`: the medial axis is the core circle.
inline double distance_to_circle(const Eigen::Vector3d& x, const Eigen::Vector3d& centre,
                                 double R) {
  const Eigen::Vector3d d = x - centre;
  return std::hypot(std::hypot(d[0], d[1]) - R, d[2]);
}

// Distance from x to a planar convex polygon (vertices in order).
inline double distance_to_polygon(const Eigen::Vector3d& x,
                                  const std::vector<Eigen::Vector3d>& poly) {
  const Eigen::Vector3d n = (poly[1] - poly[0]).cross(poly[2] - poly[0]).normalized();
  const Eigen::Vector3d y = x - n * n.dot(x - poly[0]);  // projection onto the plane
  bool inside = true;
  double best = 1e300;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector3d& a = poly[i];
    const Eigen::Vector3d& b = poly[(i + 1) % poly.size()];
    if ((b - a).cross(y - a).dot(n) < 0) inside = false;
    const double t = std::clamp((x - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (x - (a + t * (b - a))).norm());
  }
  return inside ? std::abs(n.dot(x - poly[0])) : best;
}

// A medial axis made of planar convex polygons (sheets): the r-offset of a convex polytope
// has the polytope's own medial axis, where its inner distance is reached at two faces or
// more.
class PolygonalAxis {
 public:
  explicit PolygonalAxis(std::vector<std::vector<Eigen::Vector3d>> sheets)
      : sheets_(std::move(sheets)) {}
  const std::vector<std::vector<Eigen::Vector3d>>& sheets() const { return sheets_; }

  double distance(const Eigen::Vector3d& x) const {
    double best = 1e300;
    for (const auto& poly : sheets_) best = std::min(best, distance_to_polygon(x, poly));
    return best;
  }

  // Points on every sheet (a fan of each polygon, `n` steps per side).
  std::vector<Eigen::Vector3d> samples(int n = 20) const {
    std::vector<Eigen::Vector3d> out;
    for (const auto& poly : sheets_)
      for (std::size_t k = 1; k + 1 < poly.size(); ++k)
        for (int i = 0; i <= n; ++i)
          for (int j = 0; i + j <= n; ++j)
            out.push_back(poly[0] + (poly[k] - poly[0]) * (static_cast<double>(i) / n) +
                          (poly[k + 1] - poly[0]) * (static_cast<double>(j) / n));
    return out;
  }

 private:
  std::vector<std::vector<Eigen::Vector3d>> sheets_;
};

// The r-offset of the box [-L,L] x [-W,W] x [-H,H] (L > W > H) around `centre`. Its inner
// distance is min(L-|x|, W-|y|, H-|z|); the medial axis is where two faces or more tie:
//  - Faces z = +-H tie on the central rectangle z = 0, |x| <= L-H, |y| <= W-H (1 sheet).
//  - Each box edge's two faces tie on the plane bisecting its dihedral angle, out to where a
//    third face ties too (12 sheets): the 4 edges along z give triangles (the edge and the
//    point (+-(L-H), +-(W-H), 0)), the 8 edges along x or y give trapezoids (the edge and the
//    central rectangle's side below it).
//  - Three faces tie on seams: the 4 sides of the central rectangle (z = +H, z = -H and a
//    side face) and the 8 segments from each box corner, direction (-1,-1,-1) up to sign, to
//    the rectangle's nearest corner (the corner's three faces): 12 seams.
//  - Four faces tie at the rectangle's corners (x, y and both z faces): 4 A1^4 points, where
//    2 rectangle sides and 2 corner seams meet.
//  - Rims: the ball radius falls to r along the 12 box edges, which bound the 12 edge sheets:
//    12 rim curves, cut at the 8 box corners, where one seam ends on them: 8 A1A3 points.
// Euler characteristic of that complex: 12 points - 24 curves + 13 sheets = 1 (contractible).
inline PolygonalAxis box_axis(const Eigen::Vector3d& half, const Eigen::Vector3d& centre) {
  const double L = half[0], W = half[1], H = half[2], l = L - H, w = W - H;
  auto P = [&](double x, double y, double z) -> Eigen::Vector3d {
    return centre + Eigen::Vector3d(x, y, z);
  };
  std::vector<std::vector<Eigen::Vector3d>> sheets;
  sheets.push_back({P(-l, -w, 0), P(l, -w, 0), P(l, w, 0), P(-l, w, 0)});
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      sheets.push_back({P(sx * L, sy * W, -H), P(sx * L, sy * W, H), P(sx * l, sy * w, 0)});
  for (double sz : {-1.0, 1.0}) {
    for (double sx : {-1.0, 1.0})
      sheets.push_back(
          {P(sx * L, -W, sz * H), P(sx * L, W, sz * H), P(sx * l, w, 0), P(sx * l, -w, 0)});
    for (double sy : {-1.0, 1.0})
      sheets.push_back(
          {P(-L, sy * W, sz * H), P(L, sy * W, sz * H), P(l, sy * w, 0), P(-l, sy * w, 0)});
  }
  return PolygonalAxis(std::move(sheets));
}

// The r-offset of the prism T x [-L, L]: triangle T = (A, B, C) in the y-z plane, extruded
// along x, around `centre`. Inner distance: min(distance to the three side planes, L-|x|).
// With I the incentre of T and rho its inradius (L > rho):
//  - Two side faces tie on the bisector of T's angle at their common vertex, from the long
//    edge there to the incentre line: 3 long sheets, quadrilaterals (x=-L, A), (x=L, A),
//    (x=L-rho, I), (x=-(L-rho), I).
//  - A cap and a side tie on their 45-degree bisector: 6 cap sheets, triangles (x=L, B),
//    (x=L, C), (x=L-rho, I) and their mirror images.
//  - Seams: the three sides tie on the incentre line |x| <= L-rho, where the 3 long sheets
//    meet; a cap and two sides tie on the segment from each of the 6 prism corners to the
//    incentre line's end on that side: 7 seams.
//  - A1^4: the incentre line's ends, where the three sides and a cap tie: 2 points,
//    where the incentre seam and 3 corner seams meet.
//  - Rims: the 9 prism edges (3 long, 6 cap edges), cut at the 6 corners, where a corner
//    seam ends on three rims: 6 A1A3 points.
// Euler characteristic: 8 points - 16 curves + 9 sheets = 1.
inline PolygonalAxis prism_axis(const std::array<Eigen::Vector2d, 3>& t, double L,
                                const Eigen::Vector3d& centre) {
  const double a = (t[1] - t[2]).norm(), b = (t[2] - t[0]).norm(), c = (t[0] - t[1]).norm();
  const Eigen::Vector2d I = (a * t[0] + b * t[1] + c * t[2]) / (a + b + c);
  const Eigen::Vector2d u = t[1] - t[0], v = t[2] - t[0];
  const double rho = std::abs(u[0] * v[1] - u[1] * v[0]) / (a + b + c);
  auto P = [&](double x, const Eigen::Vector2d& q) -> Eigen::Vector3d {
    return centre + Eigen::Vector3d(x, q[0], q[1]);
  };
  std::vector<std::vector<Eigen::Vector3d>> sheets;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& corner = t[static_cast<std::size_t>(i)];
    sheets.push_back({P(-L, corner), P(L, corner), P(L - rho, I), P(-(L - rho), I)});
  }
  for (double sx : {-1.0, 1.0})
    for (int i = 0; i < 3; ++i)
      sheets.push_back({P(sx * L, t[static_cast<std::size_t>(i)]),
                        P(sx * L, t[static_cast<std::size_t>((i + 1) % 3)]), P(sx * (L - rho), I)});
  return PolygonalAxis(std::move(sheets));
}

}  // namespace rvmedial::testing
