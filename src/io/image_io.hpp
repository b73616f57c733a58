// Label images through ITK: NIfTI (.nii, .nii.gz), NRRD (.nrrd, Slicer's .seg.nrrd),
// MetaImage (.mha, .mhd), and whatever else ITK's factories read. Geometry is kept: every
// coordinate is in ITK's physical space (LPS, mm), so NIfTI's RAS is converted on reading.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/label_image.hpp"

namespace rvmedial::io {

struct ImageReadParams {
  // Refuse images with more voxels than this (all time points together), before reading
  // any voxel: a corrupt or absurd header must not exhaust memory. 512 Mi voxels = 2 GiB.
  std::size_t max_voxels = std::size_t{512} << 20;
};

// What a header says, without reading the voxels.
struct ImageInfo {
  std::string format;             // ITK ImageIO name, e.g. "NiftiImageIO"
  int dimension = 0;              // 3, or 4 for a time series
  std::vector<std::size_t> size;  // voxels per axis
  Vec3 spacing{1, 1, 1};          // mm
  Vec3 origin{0, 0, 0};           // mm, LPS
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
  int components = 1;                                          // > 1: Slicer segmentation layers
  std::string pixel_type;                                      // e.g. "unsigned char"
  double time_spacing = 1;                   // 4D only: spacing of the 4th axis (as stored)
  double time_origin = 0;                    // 4D only
  std::map<int, std::string> segment_names;  // Slicer .seg.nrrd: label value -> name
};

// True when the name ends like an image file this module reads.
bool is_image_path(const std::filesystem::path& path);

// Reads the header; throws InputError naming the file if it is missing or not an image.
ImageInfo read_image_info(const std::filesystem::path& path, const ImageReadParams& params = {});

// Reads every phase of a label image: one for a 3D file, one per time point for a 4D file,
// each cropped to the box of its non-zero voxels plus one voxel of background (clamped to the
// image; one background voxel when there is no label), in the same physical space.
// Multi-layer Slicer segmentations are merged (each voxel takes its first non-zero layer).
// Non-integer voxel values are an error (a probability map is not a label image).
std::vector<LabelImage> read_label_phases(const std::filesystem::path& path,
                                          const ImageReadParams& params = {});

// A label volume in memory cropped as read_label_phases crops a file's (the box of its labels
// plus one voxel of background). Throws InputError when the voxels do not fill the grid or
// it has no voxels.
LabelImage crop_to_labels(const LabelImage& full);

// DICOM files go through ITK's GDCM IO, which lives in its own module
// (librvmedial_dicom.so, next to the executable) so that GDCM loads only for them: its data
// dictionaries cost about 40 ms of start-up. Readers load it when no other IO takes a file;
// this loads it now (once) and says whether it could. (Series in a folder are not read.)
bool dicom_io();

// Writes a label volume (compressed where the format allows), atomically.
// `segments` (label value -> name), for a .seg.nrrd path: written as 3D Slicer's
// segmentation fields (Segment<i>_ID, _Name, _LabelValue, _Layer, _Color, _Extent...), so
// Slicer opens the file as a segmentation with those segments; ignored for other formats.
void write_label_image(const LabelImage& image, const std::filesystem::path& path,
                       const std::map<int, std::string>& segments = {});

// Stops ITK printing warnings on stderr; failures still raise exceptions.
void silence_itk_output();

// Threads each ITK filter may use (ITK keeps its own pool, apart from oneTBB's). At least 1.
void set_itk_threads(int threads);

// Voxel count per label value, background (0) included.
std::map<int, std::size_t> label_histogram(const LabelImage& image);

}  // namespace rvmedial::io
