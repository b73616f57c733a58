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

// `read` is `original` cropped as read_label_phases promises: the same spacing and
// orientation, voxels on the same lattice, every label where it was, and a box that holds the
// labels with at most one voxel of background around them (less at the image's border).
void expect_same_labels(const LabelImage& read, const LabelImage& original, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(read.spacing[i], original.spacing[i], tol);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(read.direction[i], original.direction[i], tol);
  // The read grid's first voxel as a voxel of the original: an integer offset.
  int offset[3];
  for (int a = 0; a < 3; ++a) {
    double g = 0;
    for (int r = 0; r < 3; ++r) g += original.dir(r, a) * (read.origin[r] - original.origin[r]);
    g /= original.spacing[a];
    offset[a] = static_cast<int>(std::lround(g));
    EXPECT_NEAR(g, offset[a], 1e-3) << "axis " << a;
  }
  int lo[3] = {original.size[0], original.size[1], original.size[2]}, hi[3] = {-1, -1, -1};
  for (int k = 0; k < original.size[2]; ++k)
    for (int j = 0; j < original.size[1]; ++j)
      for (int i = 0; i < original.size[0]; ++i) {
        const int v = original.voxels[original.index(i, j, k)];
        const int c[3] = {i - offset[0], j - offset[1], k - offset[2]};
        const bool inside = c[0] >= 0 && c[1] >= 0 && c[2] >= 0 && c[0] < read.size[0] &&
                            c[1] < read.size[1] && c[2] < read.size[2];
        const int got = inside ? read.voxels[read.index(c[0], c[1], c[2])] : 0;
        ASSERT_EQ(got, v) << "voxel " << i << " " << j << " " << k;
        if (v != 0) {
          const int p[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
          }
        }
      }
  for (int a = 0; a < 3; ++a) {
    if (hi[a] < 0) continue;
    EXPECT_EQ(offset[a], std::max(0, lo[a] - 1)) << "axis " << a;
    EXPECT_EQ(offset[a] + read.size[a] - 1, std::min(original.size[a] - 1, hi[a] + 1));
  }
}

TEST(ImageIO, RoundTripKeepsVoxelsAndPhysicalSpace) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  for (const char* name : {"a.nii.gz", "a.nii", "a.nrrd", "a.mha", "a.mhd"}) {
    SCOPED_TRACE(name);
    io::write_label_image(img, dir / name);
    const auto phases = io::read_label_phases(dir / name);
    ASSERT_EQ(phases.size(), 1u);
    expect_same_labels(phases[0], img, 1e-4);  // NIfTI stores float32
  }
}

// A volume in memory is cropped as a file of it is read (the Python module's arrays): the
// promise of expect_same_labels, and the same voxels and grid as the file's, exactly (MetaImage
// keeps doubles); a volume without labels keeps one voxel; voxels that do not fill the grid
// are refused.
TEST(ImageIO, VolumesInMemoryAreCroppedAsFilesAre) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  const LabelImage cropped = io::crop_to_labels(img);
  expect_same_labels(cropped, img, 1e-12);
  io::write_label_image(img, dir / "a.mha");
  const LabelImage read = io::read_label_phases(dir / "a.mha").front();
  EXPECT_EQ(cropped.size, read.size);
  EXPECT_EQ(cropped.voxels, read.voxels);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(cropped.origin[a], read.origin[a], 1e-9);
  const io::PhaseData phase = io::label_phase(img, "memory");
  EXPECT_EQ(phase.file_grid.size, img.size);
  EXPECT_EQ(std::get<LabelImage>(phase.data).voxels, cropped.voxels);
  LabelImage empty = img;
  std::fill(empty.voxels.begin(), empty.voxels.end(), 0);
  EXPECT_EQ(io::crop_to_labels(empty).voxel_count(), 1u);
  empty.voxels.pop_back();
  LabelImage flat = img, sheared = img, none;
  flat.spacing[2] = 0;
  sheared.direction[1] = 0.5;
  none.size = {4, 0, 4};
  for (const LabelImage* bad : {&empty, &flat, &sheared, &none}) {
    try {
      io::label_phase(*bad, "memory");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("memory: ", 0), 0u) << e.what();
    }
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
  expect_same_labels(phases[0], img, 1e-4);
}

TEST(ImageIO, NiftiIsReadInLps) {
  // NIfTI stores RAS; ITK converts to LPS. The example heart's meshes are LPS and lie
  // inside its label volume's bounding box, which proves the conversion end to end.
  const char* file = RVMEDIAL_EXAMPLE_DIR "/labels_0p39x0p39x5mm/phase_000.nii.gz";
  const io::ImageInfo info = io::read_image_info(file);
  EXPECT_NEAR(info.origin[0], -75.797, 1e-3);  // RAS x = +75.797 in the file
  EXPECT_NEAR(info.origin[1], -37.468, 1e-3);
  const LabelImage heart = io::read_label_phases(file).front();  // cropped to the labels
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
    expect_same_labels(std::get<LabelImage>(read[t].data), phases[t], 1e-4);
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
  expect_same_labels(io::read_label_phases(dir / "rv.seg.nrrd").front(), img, 1e-4);
}

TEST(ImageIO, FloatImagesMustHoldIntegers) {
  TempDir dir;
  const LabelImage img = oblique_phantom();
  testing::write_float(img, 0.0f, dir / "int.nii.gz");
  expect_same_labels(io::read_label_phases(dir / "int.nii.gz").front(), img, 1e-4);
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
