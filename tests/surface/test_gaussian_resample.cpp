// gaussian_resample against closed forms: the Gaussian smoothing of the linear interpolant of
// a quadratic sampled at spacing s is the quadratic plus the kernel's variance, sigma^2 plus
// s^2 / 6 (the hat's), up to aliasing terms of order exp(-2 pi^2 sigma^2 / s^2).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "core/error.hpp"
#include "surface/gaussian_resample.hpp"

namespace rvmedial {
namespace {

ScalarGrid sampled(const Size3& size, const Vec3& spacing, double (*f)(double, double, double)) {
  ScalarGrid g;
  g.size = size;
  g.spacing = spacing;
  g.origin = {3, -2, 7};
  g.values.resize(g.voxel_count());
  for (int k = 0; k < size[2]; ++k)
    for (int j = 0; j < size[1]; ++j)
      for (int i = 0; i < size[0]; ++i)
        g.values[g.index(i, j, k)] =
            static_cast<float>(f(i * spacing[0], j * spacing[1], k * spacing[2]));
  return g;
}

double quadratic(double x, double y, double z) {
  return 0.05 * (x - 10) * (x - 10) + 0.1 * (z - 20) * (z - 20) + y;
}

TEST(GaussianResample, QuadraticGainsTheKernelsVariance) {
  const Vec3 s{0.4, 0.4, 2.0};
  const ScalarGrid in = sampled({51, 41, 21}, s, quadratic);  // 20 x 16 x 40 mm
  const std::array<double, 3> sigma{1.0, 1.0, 2.0};
  const ScalarGrid out = gaussian_resample(in, 1.0, sigma);
  EXPECT_EQ(out.size, (Size3{21, 17, 41}));
  EXPECT_EQ(out.origin, in.origin);
  EXPECT_EQ(out.spacing, (Vec3{1, 1, 1}));
  // Second derivatives 0.1 along x, 0.2 along z: add half of each times the variance.
  const double vx = sigma[0] * sigma[0] + s[0] * s[0] / 6,
               vz = sigma[2] * sigma[2] + s[2] * s[2] / 6;
  double worst = 0;
  int checked = 0;
  for (int k = 0; k < out.size[2]; ++k)
    for (int j = 0; j < out.size[1]; ++j)
      for (int i = 0; i < out.size[0]; ++i) {
        const double x = i, y = j, z = k;
        // Away from the borders by the kernel's reach (4 sigma plus a spacing).
        if (x < 4.4 || x > 15.6 || y < 4.4 || y > 11.6 || z < 10 || z > 30) continue;
        const double want = quadratic(x, y, z) + 0.05 * vx + 0.1 * vz;
        worst = std::max(worst, std::abs(out.values[out.index(i, j, k)] - want));
        ++checked;
      }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst, 2e-3);  // of values up to 50
}

TEST(GaussianResample, ConstantStaysConstantUpToTheBorder) {
  const ScalarGrid in =
      sampled({30, 20, 9}, {0.5, 0.5, 3.0}, [](double, double, double) { return 7.0; });
  const ScalarGrid out = gaussian_resample(in, 0.7, {1.5, 1.5, 2.5});
  for (float v : out.values) EXPECT_NEAR(v, 7.0, 1e-5);
}

TEST(GaussianResample, WithoutSigmaItInterpolatesLinearly) {
  auto linear = [](double x, double y, double z) { return 2 * x - y + 0.5 * z; };
  const ScalarGrid in = sampled({11, 12, 5}, {0.5, 0.5, 2.5}, linear);
  const ScalarGrid out = gaussian_resample(in, 0.3, {0, 0, 0});
  for (int k = 0; k < out.size[2]; ++k)
    for (int j = 0; j < out.size[1]; ++j)
      for (int i = 0; i < out.size[0]; ++i)
        ASSERT_NEAR(out.values[out.index(i, j, k)], linear(0.3 * i, 0.3 * j, 0.3 * k), 1e-4);
}

TEST(GaussianResample, SameValuesOnAnyThreadCount) {
  const ScalarGrid in = sampled({60, 50, 12}, {0.39, 0.39, 5.0}, quadratic);
  ScalarGrid one, two;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = gaussian_resample(in, 1.0, {1, 1, 2.5});
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    two = gaussian_resample(in, 1.0, {1, 1, 2.5});
  }
  EXPECT_EQ(one.values, two.values);
}

TEST(GaussianResample, RejectsBadParameters) {
  const ScalarGrid in = sampled({4, 4, 4}, {1, 1, 1}, quadratic);
  EXPECT_THROW(gaussian_resample(in, 0, {1, 1, 1}), ParameterError);
  EXPECT_THROW(gaussian_resample(in, 1, {1, -1, 1}), ParameterError);
}

}  // namespace
}  // namespace rvmedial
