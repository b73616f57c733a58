// Cycle figures (ED, ES, EF) against a breathing ellipsoid whose volume curve is known, and
// regional function against hand-made series.
#include <gtest/gtest.h>

#include <cmath>

#include "phantom/phantom.hpp"
#include "regions/function.hpp"
#include "surface/surface.hpp"

namespace rvmedial {
namespace {

// Eight phases of an ellipsoid whose semi-axes scale by s(k) = 1 - 0.2 sin^2(pi k / 8): the
// volume 4/3 pi abc s^3 is largest at phase 0 and smallest at phase 4, and the analytic EF is
// 1 - 0.8^3 = 0.488. Each phase goes through voxelisation and the surface stage, as a label
// volume would.
TEST(CycleFigures, BreathingEllipsoid) {
  std::vector<double> volume;
  for (int k = 0; k < 8; ++k) {
    const double s = 1 - 0.2 * std::pow(std::sin(M_PI * k / 8), 2);
    PhantomParams p;
    p.semi_axes = Eigen::Vector3d(22, 15, 11) * s;
    p.centre = Eigen::Vector3d(0.13, -0.21, 0.07);  // off the lattice
    volume.push_back(surface(make_phantom(p)).measures.volume_ml());
  }
  const CycleFigures c = cycle_figures(volume);
  EXPECT_EQ(c.ed, 0);
  EXPECT_EQ(c.es, 4);
  const double v0 = 4.0 / 3.0 * M_PI * 22 * 15 * 11 / 1000;
  EXPECT_NEAR(c.edv_ml, v0, 0.01 * v0);
  EXPECT_NEAR(c.esv_ml, v0 * 0.512, 0.01 * v0 * 0.512);
  EXPECT_NEAR(c.sv_ml, c.edv_ml - c.esv_ml, 1e-12);
  EXPECT_NEAR(c.ef, 1 - 0.512, 0.005);
}

TEST(CycleFigures, TiesGoToTheEarliestPhaseAndFailedPhasesAreSkipped) {
  const double nan = std::nan("");
  const CycleFigures c = cycle_figures({nan, 100, 60, 100, 60, nan});
  EXPECT_EQ(c.ed, 1);
  EXPECT_EQ(c.es, 2);
  EXPECT_DOUBLE_EQ(c.ef, 0.4);
  const CycleFigures none = cycle_figures({nan, nan});
  EXPECT_EQ(none.ed, -1);
  EXPECT_TRUE(std::isnan(none.ef));
}

TEST(RegionFunction, RelativeToEndDiastole) {
  const double nan = std::nan("");
  const RegionFunction f = region_function({{10, 8, nan, 5}, {100, 90, 80, 121}}, 0);
  EXPECT_DOUBLE_EQ(f.ejection_fraction[0], 0);
  EXPECT_DOUBLE_EQ(f.ejection_fraction[1], 0.2);
  EXPECT_TRUE(std::isnan(f.ejection_fraction[2]));
  EXPECT_DOUBLE_EQ(f.ejection_fraction[3], 0.5);
  EXPECT_DOUBLE_EQ(f.area_strain[1], -0.1);
  EXPECT_DOUBLE_EQ(f.area_strain[3], 0.21);
  const RegionFunction absent = region_function({{nan, 8}, {nan, 90}}, 0);
  EXPECT_TRUE(std::isnan(absent.ejection_fraction[1]));
  EXPECT_TRUE(std::isnan(absent.area_strain[1]));
}

}  // namespace
}  // namespace rvmedial
