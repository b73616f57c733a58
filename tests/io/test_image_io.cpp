// Label images through ITK: geometry kept, 4D series, Slicer segmentations, bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/itk_fixtures.hpp"
#include "io/phases.hpp"
#include "phantom/phantom.hpp"
#include "support/temp_dir.hpp"

#include <Eigen/Geometry>

namespace rvmedial {
namespace {

using testing::TempDir;

LabelImage oblique_phantom() {
  PhantomParams p;
  p.semi_axes = {10, 7, 5};
  p.spacing = {0.6, 0.7, 1.5};
  p.centre = {-20.5, 33.25, 101};
  p.direction = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  p.label = 3;
  return make_phantom(p);
}

std::string input_error(const std::filesystem::path& path) {
  try {
    io::read_label_phases(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_same_geometry(const LabelImage& a, const LabelImage& b, double tol) {
  EXPECT_EQ(a.size, b.size);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(a.spacing[i], b.spacing[i], tol);
    EXPECT_NEAR(a.origin[i], b.origin[i], tol);
  }
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(a.direction[i], b.direction[i], tol);
}

TEST(ImageIO, RoundTripKeepsVoxelsAndPhysicalSpace) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  for (const char* name : {"a.nii.gz", "a.nii", "a.nrrd", "a.mha", "a.mhd"}) {
    SCOPED_TRACE(name);
    io::write_label_image(img, dir / name);
    const auto phases = io::read_label_phases(dir / name);
    ASSERT_EQ(phases.size(), 1u);
    expect_same_geometry(phases[0], img, 1e-4);  // NIfTI stores float32
    EXPECT_EQ(phases[0].voxels, img.voxels);
  }
}

// DICOM goes through the module that is loaded on first need (GDCM is not linked into the
// program): a single-file volume keeps its voxels and physical space.
TEST(ImageIO, DicomFilesLoadTheirModuleOnDemand) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  io::write_label_image(img, dir / "a.dcm");
  ASSERT_TRUE(io::dicom_io());
  const auto phases = io::read_label_phases(dir / "a.dcm");
  ASSERT_EQ(phases.size(), 1u);
  expect_same_geometry(phases[0], img, 1e-4);
  EXPECT_EQ(phases[0].voxels, img.voxels);
}

TEST(ImageIO, NiftiIsReadInLps) {
  // NIfTI stores RAS; ITK converts to LPS. The example heart's meshes are LPS and lie
  // inside its label volume's bounding box, which proves the conversion end to end.
  const LabelImage heart =
      io::read_label_phases(RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz").front();
  EXPECT_NEAR(heart.origin[0], -75.797, 1e-3);  // RAS x = +75.797 in the file
  EXPECT_NEAR(heart.origin[1], -37.468, 1e-3);
  EXPECT_NEAR(heart.dir(0, 0), 1.0, 1e-9);
  EXPECT_NEAR(heart.spacing[2], 5.0, 1e-6);
  const auto counts = io::label_histogram(heart);
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_NEAR(counts.at(1) * heart.voxel_volume_mm3() / 1000.0, 170.10, 0.2);
}

TEST(ImageIO, FourDimensionalImageGivesOnePhasePerTimePoint) {
  TempDir dir;
  PhantomParams p;
  p.semi_axes = {6, 5, 4};
  p.spacing = {1, 1, 1};
  std::vector<LabelImage> phases;
  const LabelImage frame = make_phantom(p);
  for (double scale : {1.0, 0.8, 0.6}) {
    PhantomParams q = p;
    q.semi_axes *= scale;
    LabelImage img = frame;  // same grid for every phase
    for (int k = 0; k < img.size[2]; ++k)
      for (int j = 0; j < img.size[1]; ++j)
        for (int i = 0; i < img.size[0]; ++i)
          img.voxels[img.index(i, j, k)] = phantom_contains(q, to_eigen(img.point(i, j, k)));
    phases.push_back(img);
  }
  testing::write_4d(phases, dir / "cine.nii.gz");
  const io::ImageInfo info = io::read_image_info(dir / "cine.nii.gz");
  EXPECT_EQ(info.dimension, 4);
  EXPECT_EQ(info.size[3], 3u);
  const auto read = io::read_phases(dir / "cine.nii.gz");
  ASSERT_EQ(read.size(), 3u);
  for (std::size_t t = 0; t < 3; ++t) {
    EXPECT_EQ(std::get<LabelImage>(read[t].data).voxels, phases[t].voxels);
    EXPECT_NE(read[t].source.find("[t=" + std::to_string(t) + "]"), std::string::npos);
  }
}

TEST(ImageIO, SlicerSegmentationNamesAreRead) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  testing::write_seg_nrrd(img, {{3, "RV cavity"}}, dir / "rv.seg.nrrd");
  const io::ImageInfo info = io::read_image_info(dir / "rv.seg.nrrd");
  ASSERT_EQ(info.segment_names.count(3), 1u);
  EXPECT_EQ(info.segment_names.at(3), "RV cavity");
  EXPECT_EQ(io::read_label_phases(dir / "rv.seg.nrrd").front().voxels, img.voxels);
}

TEST(ImageIO, FloatImagesMustHoldIntegers) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  testing::write_float(img, 0.0f, dir / "int.nii.gz");
  EXPECT_EQ(io::read_label_phases(dir / "int.nii.gz").front().voxels, img.voxels);
  testing::write_float(img, 0.25f, dir / "prob.nii.gz");
  EXPECT_NE(input_error(dir / "prob.nii.gz").find("not integer labels"), std::string::npos);
}

TEST(ImageIO, BadFilesGiveClearErrors) {
  TempDir dir;
  EXPECT_NE(input_error(dir / "missing.nii.gz").find("no such file"), std::string::npos);

  std::ofstream(dir / "text.nii.gz") << "this is not an image\n";
  EXPECT_NE(input_error(dir / "text.nii.gz").find("text.nii.gz"), std::string::npos);
  EXPECT_FALSE(input_error(dir / "text.nii.gz").empty());

  io::write_label_image(oblique_phantom(), dir / "good.nii.gz");
  const auto bytes = std::filesystem::file_size(dir / "good.nii.gz");
  std::filesystem::copy_file(dir / "good.nii.gz", dir / "cut.nii.gz");
  std::filesystem::resize_file(dir / "cut.nii.gz", bytes / 2);
  EXPECT_NE(input_error(dir / "cut.nii.gz").find("cut.nii.gz"), std::string::npos);
  EXPECT_FALSE(input_error(dir / "cut.nii.gz").empty());
}

// A NIfTI-1 header that declares 60000^3 voxels: refused before any allocation.
TEST(ImageIO, AbsurdHeaderIsRefused) {
  TempDir dir;
  char hdr[352] = {};
  auto put_i32 = [&](int off, std::int32_t v) { std::memcpy(hdr + off, &v, 4); };
  auto put_i16 = [&](int off, std::int16_t v) { std::memcpy(hdr + off, &v, 2); };
  auto put_f32 = [&](int off, float v) { std::memcpy(hdr + off, &v, 4); };
  put_i32(0, 348);
  const std::int16_t dims[8] = {3, 30000, 30000, 30000, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put_i16(40 + 2 * i, dims[i]);
  put_i16(70, 2);  // DT_UNSIGNED_CHAR
  put_i16(72, 8);
  for (int i = 0; i < 8; ++i) put_f32(76 + 4 * i, 1.0f);
  put_f32(108, 352.0f);
  std::memcpy(hdr + 344, "n+1\0", 4);
  std::ofstream(dir / "huge.nii", std::ios::binary).write(hdr, sizeof hdr);
  const std::string msg = input_error(dir / "huge.nii");
  EXPECT_NE(msg.find("too large"), std::string::npos) << msg;
}

}  // namespace
}  // namespace rvmedial
