// Landmarks to sample tags, and tags to region names.
#include <gtest/gtest.h>

#include "regions/anatomy.hpp"

namespace rvmedial {
namespace {

AnatomyAreas areas(double free_wall, double septum, double tricuspid, double pulmonary,
                   double apex = 0) {
  return {0, free_wall, septum, tricuspid, pulmonary, apex};
}

TEST(Anatomy, ParsesTheNamesPeopleUse) {
  EXPECT_EQ(parse_anatomy("Tricuspid valve"), Anatomy::Tricuspid);
  EXPECT_EQ(parse_anatomy("TV"), Anatomy::Tricuspid);
  EXPECT_EQ(parse_anatomy("pulmonic-valve"), Anatomy::Pulmonary);
  EXPECT_EQ(parse_anatomy("RVOT"), Anatomy::Pulmonary);
  EXPECT_EQ(parse_anatomy("Apex"), Anatomy::Apex);
  EXPECT_EQ(parse_anatomy("free_wall"), Anatomy::FreeWall);
  EXPECT_EQ(parse_anatomy("Septal"), Anatomy::Septum);
  EXPECT_EQ(parse_anatomy("F-1"), Anatomy::None);
}

TEST(Anatomy, ValvesNameInflowAndOutflow) {
  // Region 0 touches the pulmonary cap, 1 the tricuspid one, 2 and 3 neither.
  const auto n = region_names(
      {areas(50, 0, 0, 30), areas(10, 40, 60, 0), areas(80, 5, 0, 0), areas(5, 70, 0, 0)});
  EXPECT_EQ(n,
            (std::vector<std::string>{"outflow", "inflow", "apical free wall", "apical septal"}));
}

TEST(Anatomy, OneRegionTouchingBothValvesTakesTheOneItHoldsMoreOf) {
  // Region 0 holds all the pulmonary area and half the tricuspid: outflow; inflow goes to
  // region 1, the other one touching the tricuspid cap.
  const auto n = region_names({areas(10, 0, 30, 40), areas(10, 0, 30, 0), areas(10, 0, 0, 0)});
  EXPECT_EQ(n, (std::vector<std::string>{"outflow", "inflow", "apical free wall"}));
}

TEST(Anatomy, RepeatedNamesAreNumberedByArea) {
  const auto n = region_names({areas(0, 0, 0, 10), areas(20, 0, 0, 0), areas(50, 0, 0, 0)});
  EXPECT_EQ(n, (std::vector<std::string>{"outflow", "apical free wall 2", "apical free wall"}));
}

TEST(Anatomy, NothingKnownNamesNothing) {
  const auto n = region_names({areas(0, 0, 0, 0), areas(0, 0, 0, 0)});
  EXPECT_EQ(n, (std::vector<std::string>{"", ""}));
  const auto walls = region_names({areas(10, 2, 0, 0), areas(1, 9, 0, 0)});
  EXPECT_EQ(walls, (std::vector<std::string>{"free wall", "septal"}));
}

TEST(Anatomy, SamplesTakeTagsFromPatchesPointsAndTheSeptum) {
  TriangleMesh s;  // four samples on a line (only vertices matter)
  s.vertices.resize(4, 3);
  s.vertices << 0, 0, 0, 10, 0, 0, 20, 0, 0, 30, 0, 0;
  Landmarks lm;
  lm.patches.vertices.resize(3, 3);
  lm.patches.vertices << 9, -1, 1, 12, -1, 1, 10, 2, 1;  // 1 mm above sample 1
  lm.patches.triangles.resize(1, 3);
  lm.patches.triangles << 0, 1, 2;
  lm.patch_tag = {Anatomy::Tricuspid};
  lm.points = {{Anatomy::Apex, Eigen::Vector3d(31, 0, 0)}};
  lm.septum_points.resize(1, 3);
  lm.septum_points << 0, 0, 11;  // 11 mm from sample 0, beyond 12 mm from the others
  const std::vector<Anatomy> tag = sample_anatomy(s, lm);
  EXPECT_EQ(tag, (std::vector<Anatomy>{Anatomy::Septum, Anatomy::Tricuspid, Anatomy::None,
                                       Anatomy::Apex}));
  std::vector<AnatomyAreas> per_region;
  add_anatomy_areas({0, 0, 1, 1}, {1, 2, 3, 4}, tag, per_region);
  ASSERT_EQ(per_region.size(), 2u);
  EXPECT_EQ(per_region[0][static_cast<int>(Anatomy::Septum)], 1);
  EXPECT_EQ(per_region[0][static_cast<int>(Anatomy::Tricuspid)], 2);
  EXPECT_EQ(per_region[1][static_cast<int>(Anatomy::None)], 3);
  EXPECT_EQ(touched(per_region[0]), (std::vector<std::string>{"septum", "tricuspid"}));
}

}  // namespace
}  // namespace rvmedial
