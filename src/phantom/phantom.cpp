#include "phantom/phantom.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace rvmedial {

PhantomShape parse_phantom_shape(const std::string& name) {
  if (name == "ellipsoid") return PhantomShape::Ellipsoid;
  if (name == "rounded-box") return PhantomShape::RoundedBox;
  if (name == "torus") return PhantomShape::Torus;
  if (name == "rounded-prism") return PhantomShape::RoundedPrism;
  if (name == "twisted-slab") return PhantomShape::TwistedSlab;
  throw ParameterError("unknown phantom shape '" + name +
                       "' (expected ellipsoid, rounded-box, torus, rounded-prism or twisted-slab)");
}

namespace {

// Distance in the plane from q to the triangle (0 inside).
double distance_to_triangle(const std::array<Eigen::Vector2d, 3>& t, const Eigen::Vector2d& q) {
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a[0] * b[1] - a[1] * b[0];
  };
  const double orientation = cross(t[1] - t[0], t[2] - t[0]) > 0 ? 1.0 : -1.0;
  bool inside = true;
  double best = 1e300;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d& a = t[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& b = t[static_cast<std::size_t>((i + 1) % 3)];
    if (orientation * cross(b - a, q - a) < 0) inside = false;
    const double u = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    best = std::min(best, (q - (a + u * (b - a))).norm());
  }
  return inside ? 0.0 : best;
}

double triangle_area(const std::array<Eigen::Vector2d, 3>& t) {
  const Eigen::Vector2d u = t[1] - t[0], v = t[2] - t[0];
  return 0.5 * std::abs(u[0] * v[1] - u[1] * v[0]);
}

double triangle_perimeter(const std::array<Eigen::Vector2d, 3>& t) {
  return (t[1] - t[0]).norm() + (t[2] - t[1]).norm() + (t[0] - t[2]).norm();
}

}  // namespace

namespace {

bool has_lobe(const PhantomParams& p) {
  return (p.lobe_semi_axes.array() > 0).all();
}

bool shape_contains(const PhantomParams& p, const Eigen::Vector3d& x);

}  // namespace

bool phantom_contains(const PhantomParams& p, const Eigen::Vector3d& x) {
  if (has_lobe(p) &&
      (x - p.centre - p.lobe_centre).cwiseQuotient(p.lobe_semi_axes).squaredNorm() <= 1.0)
    return true;
  return shape_contains(p, x);
}

namespace {

bool shape_contains(const PhantomParams& p, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - p.centre;
  switch (p.shape) {
    case PhantomShape::Ellipsoid:
      return d.cwiseQuotient(p.semi_axes).squaredNorm() <= 1.0;
    case PhantomShape::RoundedBox: {
      const Eigen::Vector3d outside = (d.cwiseAbs() - p.box_half).cwiseMax(0.0);
      return outside.squaredNorm() <= p.box_radius * p.box_radius;
    }
    case PhantomShape::Torus: {
      const double q = std::hypot(d[0], d[1]) - p.torus_major;
      return q * q + d[2] * d[2] <= p.torus_minor * p.torus_minor;
    }
    case PhantomShape::TwistedSlab:
      return p.twisted.distance(d) <= p.twisted.radius;
    case PhantomShape::RoundedPrism: {
      const double along = std::max(std::abs(d[0]) - p.prism_half_length, 0.0);
      const double across = distance_to_triangle(p.prism_triangle, Eigen::Vector2d(d[1], d[2]));
      return along * along + across * across <= p.prism_radius * p.prism_radius;
    }
  }
  return false;
}

Eigen::Vector3d shape_half_extent(const PhantomParams& p);

}  // namespace

double phantom_volume_mm3(const PhantomParams& p) {
  if (has_lobe(p)) throw ParameterError("a phantom with a lobe has no closed-form volume");
  if (p.shape == PhantomShape::TwistedSlab)
    throw ParameterError("the twisted slab has no closed-form volume");
  switch (p.shape) {
    case PhantomShape::Ellipsoid:
      return 4.0 / 3.0 * M_PI * p.semi_axes.prod();
    case PhantomShape::RoundedBox: {
      const double a = 2 * p.box_half[0], b = 2 * p.box_half[1], c = 2 * p.box_half[2],
                   r = p.box_radius;
      return a * b * c + 2 * r * (a * b + b * c + c * a) + M_PI * r * r * (a + b + c) +
             4.0 / 3.0 * M_PI * r * r * r;
    }
    case PhantomShape::Torus:
      return 2 * M_PI * M_PI * p.torus_major * p.torus_minor * p.torus_minor;
    case PhantomShape::RoundedPrism: {
      // Steiner: V + S r + M r^2 + 4/3 pi r^3, M = sum over edges of length x exterior
      // angle / 2: the long edges' exterior angles sum to 2 pi, the cap edges' are pi / 2.
      const double L = p.prism_half_length, r = p.prism_radius, A = triangle_area(p.prism_triangle),
                   per = triangle_perimeter(p.prism_triangle);
      const double S = 2 * A + per * 2 * L, M = 2 * M_PI * L + M_PI * per / 2;
      return A * 2 * L + S * r + M * r * r + 4.0 / 3.0 * M_PI * r * r * r;
    }
  }
  return 0;
}

Eigen::Vector3d phantom_half_extent(const PhantomParams& p) {
  const Eigen::Vector3d h = shape_half_extent(p);
  if (!has_lobe(p)) return h;
  return h.cwiseMax(p.lobe_centre.cwiseAbs() + p.lobe_semi_axes);
}

namespace {

Eigen::Vector3d shape_half_extent(const PhantomParams& p) {
  switch (p.shape) {
    case PhantomShape::Ellipsoid:
      return p.semi_axes;
    case PhantomShape::RoundedBox:
      return p.box_half.array() + p.box_radius;
    case PhantomShape::Torus: {
      const double R = p.torus_major + p.torus_minor;
      return Eigen::Vector3d(R, R, p.torus_minor);
    }
    case PhantomShape::TwistedSlab: {
      const TwistedSlab& t = p.twisted;
      return Eigen::Vector3d(t.half_x, t.half_y, t.alpha * t.half_y).array() + t.radius;
    }
    case PhantomShape::RoundedPrism: {
      Eigen::Vector3d h(p.prism_half_length, 0, 0);
      for (const Eigen::Vector2d& v : p.prism_triangle)
        h.tail<2>() = h.tail<2>().cwiseMax(v.cwiseAbs());
      return h.array() + p.prism_radius;
    }
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace

LabelImage make_phantom(const PhantomParams& p) {
  if (!(p.spacing.array() > 0).all()) throw ParameterError("phantom spacing must be > 0 mm");
  if ((p.semi_axes.array() <= 0).any() || (p.box_half.array() <= 0).any() || p.box_radius < 0 ||
      p.torus_minor <= 0 || p.torus_major <= p.torus_minor || p.prism_half_length <= 0 ||
      p.prism_radius < 0 || triangle_area(p.prism_triangle) <= 0)
    throw ParameterError("phantom dimensions must be positive (and torus R > r)");
  const Eigen::Vector3d half = phantom_half_extent(p).array() + p.margin_mm;
  // Bounding box of the solid's box in grid coordinates (the grid may be oblique).
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  const Eigen::Matrix3d inv = p.direction.inverse();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d s((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
    const Eigen::Vector3d g = inv * half.cwiseProduct(s);
    lo = lo.cwiseMin(g);
    hi = hi.cwiseMax(g);
  }
  LabelImage img;
  img.spacing = to_vec3(p.spacing);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      img.direction[static_cast<std::size_t>(3 * r + c)] = p.direction(r, c);
  // An even number of voxels per axis, symmetric about the centre: the solid's symmetry
  // planes fall between voxel centres, so no flat face lies on a plane of centres (which
  // would count a whole face of boundary voxels and bias the voxel volume).
  Eigen::Vector3d first;
  for (int a = 0; a < 3; ++a) {
    const int half_count = static_cast<int>(std::ceil(std::max(-lo[a], hi[a]) / p.spacing[a]));
    img.size[a] = 2 * half_count;
    first[a] = -(half_count - 0.5) * p.spacing[a];
  }
  if (static_cast<double>(img.size[0]) * img.size[1] * img.size[2] > 4e8)
    throw ParameterError("the phantom would need over 400 million voxels");
  img.origin = to_vec3(p.centre + p.direction * first);
  img.voxels.assign(img.voxel_count(), 0);
  for (int k = 0; k < img.size[2]; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i)
        if (phantom_contains(p, to_eigen(img.point(i, j, k))))
          img.voxels[img.index(i, j, k)] = p.label;
  return img;
}

}  // namespace rvmedial
