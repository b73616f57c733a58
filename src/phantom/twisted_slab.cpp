#include "phantom/twisted_slab.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace rvmedial {

namespace {

double sech2(double t) {
  const double c = std::cosh(t);
  return 1 / (c * c);
}

}  // namespace

Eigen::Vector3d TwistedSlab::point(double u, double v) const {
  return {u, v, alpha * v * std::tanh(u / width)};
}

double TwistedSlab::gaussian_curvature(double u, double v) const {
  const double fu = alpha * v * sech2(u / width) / width, fv = alpha * std::tanh(u / width);
  const double fuv = alpha * sech2(u / width) / width;  // and f_vv = 0
  const double g = 1 + fu * fu + fv * fv;
  return -fuv * fuv / (g * g);  // (f_uu f_vv - f_uv^2) / (1 + |grad f|^2)^2
}

double TwistedSlab::distance(const Eigen::Vector3d& x) const {
  // Projected Gauss-Newton on |S(u, v) - x|^2 over the domain, from x's own (u, v): the patch
  // is a graph with slopes below 2, so the nearest point lies close above or below x.
  auto project = [&](Eigen::Vector2d q) {
    q.x() = std::clamp(q.x(), -half_x, half_x);
    q.y() = std::clamp(q.y(), -half_y, half_y);
    const double n = q.norm();
    if (n < hole) q = n > 0 ? Eigen::Vector2d(q * (hole / n)) : Eigen::Vector2d(hole, 0);
    return q;
  };
  Eigen::Vector2d q = project(x.head<2>());
  for (int it = 0; it < 20; ++it) {
    const double u = q.x(), v = q.y();
    const Eigen::Vector3d r = point(u, v) - x;
    Eigen::Matrix<double, 3, 2> J;
    J.col(0) << 1, 0, alpha * v * sech2(u / width) / width;
    J.col(1) << 0, 1, alpha * std::tanh(u / width);
    const Eigen::Vector2d step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    const Eigen::Vector2d next = project(q + step);
    if ((next - q).norm() < 1e-9) break;
    q = next;
  }
  return (point(q.x(), q.y()) - x).norm();
}

}  // namespace rvmedial
