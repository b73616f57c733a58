// The inside test against the analytic solid.
#include <gtest/gtest.h>

#include <random>

#include "phantom/phantom.hpp"
#include "surface/inside.hpp"
#include "surface/surface.hpp"

namespace rvmedial {
namespace {

TEST(InsideTest, AgreesWithAnalyticEllipsoidAwayFromTheSurface) {
  PhantomParams p;
  p.semi_axes = {20, 12, 8};
  p.spacing = {0.5, 0.5, 0.5};
  p.centre = {5, -5, 10};
  const Surface s = surface(make_phantom(p));
  const InsideTest test(s.mesh);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  int checked = 0, wrong = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const double r = q.norm();
    if (std::abs(r - 1.0) < 0.08) continue;  // skip a shell of about 0.6 mm around the surface
    const Eigen::Vector3d x = p.centre + q.cwiseProduct(p.semi_axes);
    ++checked;
    wrong += test.inside(x) != (r < 1.0);
  }
  EXPECT_GT(checked, 15000);
  EXPECT_EQ(wrong, 0);
  RowMatrix3d pts(2, 3);
  pts.row(0) = p.centre.transpose();
  pts.row(1) = (p.centre + Eigen::Vector3d(30, 0, 0)).transpose();
  const auto batch = test.inside(pts);
  EXPECT_EQ(batch[0], 1);
  EXPECT_EQ(batch[1], 0);
}

}  // namespace
}  // namespace rvmedial
