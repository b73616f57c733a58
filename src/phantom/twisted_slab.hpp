// A test solid whose medial axis is a known curved sheet with a ridge of Gaussian curvature:
// the r-offset of the twisted patch S(u, v) = (u, v, alpha v tanh(u / w)) over the rectangle
// |u| <= half_x, |v| <= half_y without the disk u^2 + v^2 < hole^2. The two halves u >> w and
// u << -w are planes tilted by +-atan(alpha) about the u axis; the band |u| < w joins them
// with a twist, where K = -(alpha/w)^2 sech^4(u/w) / (1 + |grad f|^2)^2: a ridge along u = 0,
// from the hole to the outer rim. With r below the patch's focal radii (and the hole), the
// offset's medial axis is S itself, an annulus (a solid torus's Euler characteristic, 0).
#pragma once
#include <Eigen/Core>

namespace rvmedial {

struct TwistedSlab {
  double half_x = 25;  // mm
  double half_y = 12;  // mm
  double alpha = 0.3;  // tilt of the halves: slope of z along v, dimensionless
  double width = 6;    // w: width of the twisted band, mm
  double hole = 5;     // radius of the hole at the centre, mm
  double radius = 3;   // r: the offset (half the slab's thickness), mm

  Eigen::Vector3d point(double u, double v) const;  // S(u, v)
  double gaussian_curvature(double u, double v) const;
  // Distance from x (relative to the solid's centre) to the patch, mm.
  double distance(const Eigen::Vector3d& x) const;
};

}  // namespace rvmedial
