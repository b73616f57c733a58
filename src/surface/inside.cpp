#include "surface/inside.hpp"

#include <CGAL/Side_of_triangle_mesh.h>

#include "core/cgal_bridge.hpp"
#include "core/error.hpp"

namespace rvmedial {

struct InsideTest::Impl {
  detail::SurfaceMesh mesh;
  std::unique_ptr<CGAL::Side_of_triangle_mesh<detail::SurfaceMesh, detail::Kernel>> side;
};

InsideTest::InsideTest(const TriangleMesh& closed_mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = detail::to_surface_mesh(closed_mesh);
  if (!CGAL::is_closed(impl_->mesh)) throw InputError("the inside test needs a closed surface");
  impl_->side = std::make_unique<CGAL::Side_of_triangle_mesh<detail::SurfaceMesh, detail::Kernel>>(
      impl_->mesh);
}

InsideTest::~InsideTest() = default;
InsideTest::InsideTest(InsideTest&&) noexcept = default;
InsideTest& InsideTest::operator=(InsideTest&&) noexcept = default;

bool InsideTest::inside(const Eigen::Vector3d& p) const {
  return (*impl_->side)(detail::Point3(p[0], p[1], p[2])) == CGAL::ON_BOUNDED_SIDE;
}

std::vector<char> InsideTest::inside(
    const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points) const {
  std::vector<char> out(static_cast<std::size_t>(points.rows()));
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    out[static_cast<std::size_t>(i)] = inside(Eigen::Vector3d(points.row(i).transpose()));
  return out;
}

}  // namespace rvmedial
