// Label choice, component and cavity handling, and the messages users see.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "phantom/phantom.hpp"
#include "surface/labels.hpp"
#include "surface/surface.hpp"

namespace rvmedial {
namespace {

PhantomParams small_sphere(double radius, Eigen::Vector3d centre = Eigen::Vector3d::Zero()) {
  PhantomParams p;
  p.semi_axes = Eigen::Vector3d::Constant(radius);
  p.spacing = {1, 1, 1};
  p.centre = centre;
  return p;
}

// Two labelled blobs in one image: label 1 a sphere of radius 10 mm, label 2 of radius 5 mm.
LabelImage two_labels() {
  PhantomParams big = small_sphere(10), small = small_sphere(5, {30, 0, 0});
  PhantomParams frame = small_sphere(50);  // a grid large enough for both
  frame.spacing = {1, 1, 1};
  LabelImage img = make_phantom(frame);
  for (std::size_t n = 0; n < img.voxels.size(); ++n) img.voxels[n] = 0;
  for (int k = 0; k < img.size[2]; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i) {
        const Eigen::Vector3d x = to_eigen(img.point(i, j, k));
        if (phantom_contains(big, x)) img.voxels[img.index(i, j, k)] = 1;
        if (phantom_contains(small, x)) img.voxels[img.index(i, j, k)] = 2;
      }
  return img;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Labels, SeveralLabelsWithoutChoiceListsThem) {
  const LabelImage img = two_labels();
  const std::string msg = message_of([&] { select_label(img); });
  EXPECT_NE(msg.find("several labels"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 ("), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 ("), std::string::npos) << msg;
  EXPECT_NE(msg.find("voxels"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--label"), std::string::npos) << msg;
}

TEST(Labels, ChosenLabelIsUsed) {
  const LabelImage img = two_labels();
  LabelSelectionParams p;
  p.label = 2;
  const LabelSelection sel = select_label(img, p);
  EXPECT_EQ(sel.label, 2);
  const double ml = sel.voxels * sel.mask.voxel_volume_mm3() / 1000.0;
  EXPECT_NEAR(ml, 4.0 / 3.0 * M_PI * 125 / 1000.0, 0.05);
}

TEST(Labels, AbsentLabelNamesThePresentOnes) {
  const LabelImage img = two_labels();
  LabelSelectionParams p;
  p.label = 7;
  const std::string msg = message_of([&] { select_label(img, p); });
  EXPECT_NE(msg.find("label 7 is absent"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1 ("), std::string::npos) << msg;
}

TEST(Labels, EmptySegmentationIsAnError) {
  LabelImage img = make_phantom(small_sphere(5));
  std::fill(img.voxels.begin(), img.voxels.end(), 0);
  const std::string msg = message_of([&] { select_label(img); });
  EXPECT_NE(msg.find("empty"), std::string::npos) << msg;
}

TEST(Labels, LargestComponentKeptOthersReported) {
  LabelImage img = two_labels();
  for (auto& v : img.voxels) v = v ? 1 : 0;  // both blobs label 1, apart from each other
  const LabelSelection sel = select_label(img);
  ASSERT_EQ(sel.discarded_components_ml.size(), 1u);
  EXPECT_NEAR(sel.discarded_components_ml[0], 4.0 / 3.0 * M_PI * 125 / 1000.0, 0.05);
  const Surface s = surface(img);
  EXPECT_NEAR(measure_mesh(s.mesh).volume_ml(), 4.0 / 3.0 * M_PI * 1000 / 1000.0, 0.1);
  ASSERT_FALSE(s.notes.empty());
}

TEST(Labels, InternalCavityIsFilled) {
  LabelImage img = make_phantom(small_sphere(15));
  const PhantomParams hole = small_sphere(6);
  std::size_t removed = 0;
  for (int k = 0; k < img.size[2]; ++k)
    for (int j = 0; j < img.size[1]; ++j)
      for (int i = 0; i < img.size[0]; ++i)
        if (phantom_contains(hole, to_eigen(img.point(i, j, k)))) {
          img.voxels[img.index(i, j, k)] = 0;
          ++removed;
        }
  const LabelSelection sel = select_label(img);
  EXPECT_NEAR(sel.filled_cavities_ml, removed / 1000.0, 1e-9);
  const MeshMeasures m = measure_mesh(surface(img).mesh);
  EXPECT_EQ(m.components, 1);
  EXPECT_EQ(m.euler_characteristic, 2);
  // The surface keeps the filled label's voxel volume, which is the whole ball's.
  EXPECT_NEAR(m.volume_ml(), sel.voxels / 1000.0, 0.01 * sel.voxels / 1000.0);
  EXPECT_NEAR(sel.voxels / 1000.0, 4.0 / 3.0 * M_PI * 15 * 15 * 15 / 1000.0, 0.2);
}

// A solid cube with a closed cavity and a second one that reaches the outside through a
// winding channel (its turns run against every sweep direction at least once): only the
// closed one is filled. A voxel meeting the outside at a corner only is enclosed too (the
// background is 6-connected).
TEST(Labels, OnlyEnclosedCavitiesAreFilled) {
  LabelImage img;
  img.size = {30, 30, 30};
  img.voxels.assign(img.voxel_count(), 0);
  auto set = [&](int i0, int i1, int j0, int j1, int k0, int k1, int value) {
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) img.voxels[img.index(i, j, k)] = value;
  };
  set(3, 26, 3, 26, 3, 26, 1);
  set(6, 9, 6, 9, 6, 9, 0);        // closed: 64 voxels
  set(15, 20, 15, 20, 15, 20, 0);  // open, through the channel:
  set(3, 10, 12, 12, 17, 17, 0);   // in from the x = 3 face along +x,
  set(10, 10, 12, 23, 17, 17, 0);  // +y,
  set(10, 13, 23, 23, 17, 17, 0);  // +x,
  set(13, 13, 18, 23, 17, 17, 0);  // -y,
  set(13, 14, 18, 18, 17, 17, 0);  // +x into the cavity
  set(24, 24, 24, 24, 26, 26, 0);  // a pit at the top face, open to the outside
  set(25, 25, 25, 25, 25, 25, 0);  // diagonal to that pit and to the outside corner only
  const LabelSelection sel = select_label(img);
  EXPECT_NEAR(sel.filled_cavities_ml, 65 / 1000.0, 1e-12);
  EXPECT_TRUE(sel.discarded_components_ml.empty());
  std::size_t inside = 0;
  for (auto v : sel.mask.voxels) inside += v;
  EXPECT_EQ(inside, sel.voxels);
  // The cube less the open cavity, its channel (8 + 11 + 3 + 5 + 1 voxels, corners shared)
  // and the pit.
  EXPECT_EQ(sel.voxels, 24u * 24 * 24 - 6 * 6 * 6 - 28 - 1);
}

TEST(Labels, ObjectTouchingTheBorderIsClosed) {
  PhantomParams p = small_sphere(12);
  p.margin_mm = 0;
  LabelImage img = make_phantom(p);
  // Cut the image through the sphere's middle: the object now touches the k = 0 border.
  const int k0 = img.size[2] / 2;
  LabelImage half = img;
  half.size[2] = img.size[2] - k0;
  half.origin = img.point(0, 0, k0);
  half.voxels.assign(img.voxels.begin() + static_cast<std::ptrdiff_t>(img.index(0, 0, k0)),
                     img.voxels.end());
  const LabelSelection sel = select_label(half);
  EXPECT_TRUE(sel.touches_border);
  const Surface s = surface(half);
  const MeshMeasures m = measure_mesh(s.mesh);
  EXPECT_TRUE(m.closed());
  EXPECT_EQ(m.euler_characteristic, 2);
  EXPECT_TRUE(s.touched_border);
}

}  // namespace
}  // namespace rvmedial
