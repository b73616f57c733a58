// Analytic medial axes for tests (DESIGN.md, "Shapes whose medial axis is known").
#pragma once
#include <Eigen/Core>
#include <algorithm>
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

}  // namespace rvmedial::testing
