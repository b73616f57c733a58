#include "io/image_io.hpp"

#include <itkImageFileReader.h>
#include <itkImageFileWriter.h>
#include <itkImageIOFactory.h>
#include <itkMetaDataObject.h>
#include <itkMultiThreaderBase.h>
#include <itkVectorImage.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <regex>
#include <shared_mutex>
#include <type_traits>

#include "core/error.hpp"
#include "core/itk_bridge.hpp"
#include "io/atomic_file.hpp"
#include "io/file_names.hpp"
#include "io/header_checks.hpp"
#include "io/modules.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

namespace {

// ITK's image IO factories: looked up under a shared lock, and the DICOM one registered
// (once, on first need) under an exclusive one, since ITK's factory list is not safe to change
// while another thread reads it.
std::shared_mutex factories;

// The DICOM module (src/io/dicom_module.cpp), registered under the factories' exclusive lock.
bool load_dicom_io() {
  auto* register_io =
      reinterpret_cast<void (*)()>(module_symbol(Module::kDicom, "rvmedial_register_dicom_io"));
  if (!register_io) return false;
  std::unique_lock lock(factories);
  register_io();
  return true;
}

// Every use of ITK's image IO starts with this: ITK's globals made on one thread
// (detail::initialize_itk_globals, core/itk_bridge.hpp, which says why), and so is the first
// image IO lookup, which constructs every image IO once. A run reads its inputs' headers in
// parallel as its first use of ITK: the likely cause (not proven: neither recurred) of the two
// runs in several hundred seen to die at their start with nothing said (once SIGABRT).
void initialize_itk() {
  static std::once_flag once;
  std::call_once(once, [] {
    detail::initialize_itk_globals();
    {
      std::shared_lock lock(factories);
      itk::ImageIOFactory::CreateImageIO("rvmedial-first-use.nii.gz",
                                         itk::ImageIOFactory::FileModeEnum::ReadMode);
    }
  });
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// ITK 5.2 reads a truncated .gz image without complaint (the missing voxels stay zero), so
// gzip-compressed files are decompressed once to the end to prove they are complete.
void check_gzip_complete(const fs::path& path) {
  gzFile f = gzopen(path.string().c_str(), "rb");
  if (!f) throw InputError(path.string() + ": cannot open the file");
  std::vector<char> buf(1 << 16);
  int n = 0;
  while ((n = gzread(f, buf.data(), static_cast<unsigned>(buf.size()))) > 0) {
  }
  int err = Z_OK;
  const std::string msg = n < 0 ? gzerror(f, &err) : "";
  const int close = gzclose_r(f);
  if (n < 0 || close != Z_OK)
    throw InputError(path.string() + ": the compressed file is truncated or corrupt (" +
                     (msg.empty() ? "unexpected end of file" : msg) + "); copy or export it again");
}

// `from` gzip-compressed into `to` at zlib level `level` (1: fastest). Throws OutputError,
// naming `target` (the file the caller is writing), when a read or a write fails.
void gzip_file(const fs::path& from, const fs::path& to, int level, const fs::path& target) {
  auto fail = [&](const std::string& why) {
    throw OutputError(target.string() + ": cannot write the compressed image (" + why +
                      "; disk full?)");
  };
  std::ifstream in(from, std::ios::binary);
  if (!in) fail("cannot read back " + from.filename().string());
  gzFile out = gzopen(to.string().c_str(), ("wb" + std::to_string(level)).c_str());
  if (!out) fail("cannot create the file");
  std::unique_ptr<gzFile_s, int (*)(gzFile)> file(out, gzclose_w);
  std::vector<char> buf(1 << 18);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const auto n = static_cast<unsigned>(in.gcount());
    if (n > 0 && gzwrite(out, buf.data(), n) != static_cast<int>(n)) fail("a write failed");
  }
  if (in.bad()) fail("cannot read back " + from.filename().string());
  if (gzclose_w(file.release()) != Z_OK) fail("closing the file failed");
}

// An ITK exception's text for our message: without its "ITK ERROR: Class(0x55...): " prefix
// (an address means nothing to a user) and on one line.
std::string itk_text(const itk::ExceptionObject& e) {
  std::string t = e.GetDescription();
  static const std::regex prefix("ITK ERROR: [A-Za-z0-9_:]+\\(0x[0-9a-fA-F]+\\): ");
  t = std::regex_replace(t, prefix, "");
  std::replace(t.begin(), t.end(), '\n', ' ');
  while (!t.empty() && (t.back() == ' ' || t.back() == '.')) t.pop_back();
  return t;
}

itk::ImageIOBase::Pointer open_image_io(const fs::path& path) {
  initialize_itk();
  if (!fs::exists(path)) throw InputError(path.string() + ": no such file");
  if (fs::is_directory(path)) throw InputError(path.string() + ": is a folder, not an image file");
  checks::check_nifti_header(path, false);
  auto create = [&] {
    std::shared_lock lock(factories);
    return itk::ImageIOFactory::CreateImageIO(path.string().c_str(),
                                              itk::ImageIOFactory::FileModeEnum::ReadMode);
  };
  auto imageio = create();
  if (!imageio && dicom_io()) imageio = create();
  if (!imageio && lower(path.extension().string()) == ".dcm" && !dicom_io())
    throw InputError(path.string() + ": cannot read DICOM, librvmedial_dicom.so is missing " +
                     "(rebuild, or keep it next to the rvmedial executable)");
  if (!imageio)
    throw InputError(path.string() +
                     ": not an image ITK can read (expected .nii, .nii.gz, .nrrd, .mha, .mhd, "
                     ".dcm)");
  imageio->SetFileName(path.string());
  try {
    imageio->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(path.string() + ": unreadable image header (" + itk_text(e) + ")");
  }
  return imageio;
}

void read_segment_names(const itk::ImageIOBase& io, ImageInfo& info) {
  const auto& dict = io.GetMetaDataDictionary();
  const std::regex key("Segment([0-9]+)_LabelValue");
  for (const auto& k : dict.GetKeys()) {
    std::smatch m;
    if (!std::regex_match(k, m, key)) continue;
    std::string value, name;
    itk::ExposeMetaData<std::string>(dict, k, value);
    itk::ExposeMetaData<std::string>(dict, "Segment" + m[1].str() + "_Name", name);
    try {
      info.segment_names[std::stoi(value)] = name;
    } catch (const std::exception&) {
    }
  }
}

template <typename Pixel, unsigned Dim>
auto read_itk(const fs::path& path, itk::ImageIOBase* io) {
  using Image = itk::VectorImage<Pixel, Dim>;
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetFileName(path.string());
  reader->SetImageIO(io);
  try {
    reader->Update();
  } catch (const itk::ExceptionObject& e) {
    throw InputError(path.string() +
                     ": cannot read the voxels, the file may be truncated or corrupt (" +
                     itk_text(e) + ")");
  }
  return typename Image::Pointer(reader->GetOutput());
}

// A voxel's label from its components (Slicer layers: the first non-zero one). Integer pixels
// of up to 16 bits are labels as they stand; others are checked to be integers.
template <typename Pixel>
std::int32_t label_of(const fs::path& path, const Pixel* px, unsigned comps) {
  std::int32_t label = 0;
  for (unsigned c = 0; c < comps && label == 0; ++c) {
    const Pixel raw = px[c];
    if constexpr (std::is_integral_v<Pixel> && sizeof(Pixel) <= 2) {
      label = static_cast<std::int32_t>(raw);
    } else {
      const double v = static_cast<double>(raw);
      if (!std::isfinite(v) || v != std::round(v) || std::abs(v) > 2e9)
        throw InputError(path.string() + ": voxel values are not integer labels (found " +
                         std::to_string(v) + "); threshold the image into a label map first");
      label = static_cast<std::int32_t>(v);
    }
  }
  return label;
}

// The first and last voxel of a row of `nx` voxels (`comps` values each) with a value that is
// not zero (NaN counts: label_of refuses it later); -1, -1 for none.
template <typename Pixel>
std::pair<int, int> nonzero_span(const Pixel* row, std::size_t nx, unsigned comps) {
  int first = -1, last = -1;
  for (std::size_t i = 0; i < nx * comps; ++i)
    if (row[i] != Pixel(0) || row[i] != row[i]) {
      if (first < 0) first = static_cast<int>(i / comps);
      last = static_cast<int>(i / comps);
    }
  return {first, last};
}

// The box of a volume's non-zero voxels plus one voxel of background on each side (clamped to
// the grid); one voxel at the origin when there is none. `row(j, k)` gives the first and last
// non-zero i of a row (nonzero_span).
template <typename Row>
std::array<int, 6> label_box(const GridGeometry& full, Row row) {
  int lo[3] = {full.size[0], full.size[1], full.size[2]}, hi[3] = {-1, -1, -1};
  for (int k = 0; k < full.size[2]; ++k)
    for (int j = 0; j < full.size[1]; ++j) {
      const auto [first, last] = row(j, k);
      if (first < 0) continue;
      lo[0] = std::min(lo[0], first);
      hi[0] = std::max(hi[0], last);
      lo[1] = std::min(lo[1], j);
      hi[1] = std::max(hi[1], j);
      lo[2] = std::min(lo[2], k);
      hi[2] = std::max(hi[2], k);
    }
  if (hi[0] < 0) return {0, 0, 0, 0, 0, 0};
  for (int a = 0; a < 3; ++a) {
    lo[a] = std::max(0, lo[a] - 1);
    hi[a] = std::min(full.size[static_cast<std::size_t>(a)] - 1, hi[a] + 1);
  }
  return {lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]};
}

// The sub-grid of `box` (label_box) with each voxel's label(i, j, k) of the full grid.
template <typename Label>
LabelImage crop_to(const GridGeometry& full, const std::array<int, 6>& box, Label label) {
  LabelImage out;
  static_cast<GridGeometry&>(out) = full;
  for (std::size_t a = 0; a < 3; ++a) out.size[a] = box[a + 3] - box[a] + 1;
  out.origin = full.point(box[0], box[1], box[2]);
  out.voxels.resize(out.voxel_count());
  std::size_t o = 0;
  for (int k = box[2]; k <= box[5]; ++k)
    for (int j = box[1]; j <= box[4]; ++j)
      for (int i = box[0]; i <= box[3]; ++i) out.voxels[o++] = label(i, j, k);
  return out;
}

// Converts one time point (or the only one) of a vector image to a LabelImage, cropped to the
// box of its non-zero voxels plus one voxel of background on each side (clamped to the
// image): what lies beyond is background, which the surface stage pads back as its margin
// needs, so the result is the same while a large, mostly empty volume costs only the box.
// (A volume without any label gives one background voxel: the surface stage says "empty".)
template <typename Pixel, unsigned Dim>
LabelImage extract_phase(const fs::path& path, const itk::VectorImage<Pixel, Dim>& img,
                         std::size_t t) {
  GridGeometry full = detail::geometry_of(img);
  const std::size_t n = full.voxel_count();
  const unsigned comps = img.GetNumberOfComponentsPerPixel();
  const Pixel* buf = img.GetBufferPointer() + t * n * comps;
  const std::size_t nx = static_cast<std::size_t>(full.size[0]),
                    ny = static_cast<std::size_t>(full.size[1]);
  const std::array<int, 6> box = label_box(full, [&](int j, int k) {
    return nonzero_span(
        buf + (static_cast<std::size_t>(k) * ny + static_cast<std::size_t>(j)) * nx * comps, nx,
        comps);
  });
  return crop_to(full, box, [&](int i, int j, int k) {
    return label_of(path, buf + full.index(i, j, k) * comps, comps);
  });
}

template <typename Pixel>
std::vector<LabelImage> read_phases_as(const fs::path& path, itk::ImageIOBase* io, int dim) {
  std::vector<LabelImage> phases;
  if (dim == 3) {
    auto img = read_itk<Pixel, 3>(path, io);
    phases.push_back(extract_phase<Pixel, 3>(path, *img, 0));
  } else {
    auto img = read_itk<Pixel, 4>(path, io);
    const std::size_t nt = img->GetLargestPossibleRegion().GetSize(3);
    for (std::size_t t = 0; t < nt; ++t) phases.push_back(extract_phase<Pixel, 4>(path, *img, t));
  }
  return phases;
}

}  // namespace

LabelImage crop_to_labels(const LabelImage& full) {
  for (int a = 0; a < 3; ++a)
    if (full.size[static_cast<std::size_t>(a)] < 1)
      throw InputError("a label volume with no voxels along axis " + std::to_string(a));
  if (full.voxels.size() != full.voxel_count())
    throw InputError("a label volume of " + std::to_string(full.voxels.size()) +
                     " voxels for a grid of " + std::to_string(full.voxel_count()));
  const std::size_t nx = static_cast<std::size_t>(full.size[0]);
  const std::array<int, 6> box = label_box(full, [&](int j, int k) {
    return nonzero_span(full.voxels.data() + full.index(0, j, k), nx, 1u);
  });
  return crop_to(full, box, [&](int i, int j, int k) { return full.voxels[full.index(i, j, k)]; });
}

bool is_image_path(const fs::path& path) {
  const std::string name = lower(path.filename().string());
  for (const char* ext : {".nii", ".nii.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".dcm", ".hdr"})
    if (ends_with(name, ext)) return true;
  return false;
}

ImageInfo read_image_info(const fs::path& path, const ImageReadParams& params) {
  auto io = open_image_io(path);
  ImageInfo info;
  info.format = io->GetNameOfClass();
  info.dimension = static_cast<int>(io->GetNumberOfDimensions());
  info.components = static_cast<int>(io->GetNumberOfComponents());
  info.pixel_type = itk::ImageIOBase::GetComponentTypeAsString(io->GetComponentType());
  if (info.dimension < 2 || info.dimension > 4)
    throw InputError(path.string() + ": a " + std::to_string(info.dimension) +
                     "D image; rvmedial reads 3D label volumes or 4D series of them");
  std::size_t total = 1;
  for (int a = 0; a < info.dimension; ++a) {
    info.size.push_back(io->GetDimensions(a));
    total *= std::max<std::size_t>(1, io->GetDimensions(a));
    if (total > params.max_voxels * std::max(1, info.components) ||
        io->GetDimensions(a) > (1u << 24))
      throw InputError(path.string() + ": the header declares an image too large to read (over " +
                       std::to_string(params.max_voxels) + " voxels); the file is likely corrupt");
  }
  if (info.dimension == 2) info.size.push_back(1);
  for (int a = 0; a < std::min(3, info.dimension); ++a) {
    info.spacing[a] = io->GetSpacing(a);
    info.origin[a] = io->GetOrigin(a);
    const auto d = io->GetDirection(a);
    for (int b = 0; b < std::min(3, info.dimension); ++b)
      info.direction[static_cast<std::size_t>(3 * b + a)] = d[b];
  }
  if (info.dimension == 4) {
    info.time_spacing = io->GetSpacing(3);
    info.time_origin = io->GetOrigin(3);
  }
  if (!std::all_of(info.spacing.begin(), info.spacing.end(),
                   [](double v) { return v > 0 && std::isfinite(v); }))
    throw InputError(path.string() + ": voxel spacing must be positive and finite");
  if (!std::all_of(info.origin.begin(), info.origin.end(),
                   [](double v) { return std::isfinite(v); }))
    throw InputError(path.string() + ": the image origin is not finite; fix its header");
  checks::check_direction(path, info.direction, info.dimension);
  read_segment_names(*io, info);
  return info;
}

std::vector<LabelImage> read_label_phases(const fs::path& path, const ImageReadParams& params) {
  const ImageInfo info = read_image_info(path, params);
  const std::string name = lower(path.filename().string());
  // A .nii.gz is decompressed to its end by check_nifti_header: once is enough.
  if (ends_with(name, ".gz") && !ends_with(name, ".nii.gz")) check_gzip_complete(path);
  checks::check_nifti_header(path, true);
  checks::check_metaimage_data(path);
  if (info.dimension == 2)
    throw InputError(path.string() + ": a 2D image; rvmedial needs a 3D label volume");
  auto io = open_image_io(path);
  using CT = itk::IOComponentEnum;
  switch (io->GetComponentType()) {
    case CT::UCHAR:
      return read_phases_as<unsigned char>(path, io, info.dimension);
    case CT::CHAR:
      return read_phases_as<signed char>(path, io, info.dimension);
    case CT::USHORT:
      return read_phases_as<unsigned short>(path, io, info.dimension);
    case CT::SHORT:
      return read_phases_as<short>(path, io, info.dimension);
    case CT::UINT:
      return read_phases_as<unsigned int>(path, io, info.dimension);
    case CT::INT:
      return read_phases_as<int>(path, io, info.dimension);
    case CT::ULONG:
    case CT::ULONGLONG:
    case CT::LONG:
    case CT::LONGLONG:
      return read_phases_as<long long>(path, io, info.dimension);
    case CT::FLOAT:
      return read_phases_as<float>(path, io, info.dimension);
    default:
      return read_phases_as<double>(path, io, info.dimension);
  }
}

bool dicom_io() {
  static const bool loaded = load_dicom_io();
  return loaded;
}

namespace {

// 3D Slicer's segmentation fields (vtkMRMLSegmentationStorageNode) for one labelmap layer.
void add_segment_fields(itk::MetaDataDictionary& dict, const LabelImage& image,
                        const std::map<int, std::string>& segments) {
  auto put = [&](const std::string& key, const std::string& value) {
    itk::EncapsulateMetaData<std::string>(dict, key, value);
  };
  const std::string extent = "0 " + std::to_string(image.size[0] - 1) + " 0 " +
                             std::to_string(image.size[1] - 1) + " 0 " +
                             std::to_string(image.size[2] - 1);
  put("Segmentation_MasterRepresentation", "Binary labelmap");
  put("Segmentation_ContainedRepresentationNames", "Binary labelmap|");
  put("Segmentation_ReferenceImageExtentOffset", "0 0 0");
  int i = 0;
  for (const auto& [value, name] : segments) {
    const std::string k = "Segment" + std::to_string(i++) + "_";
    const double h = std::fmod(value * 0.618033988749895, 1.0);  // hues by the golden angle
    char color[64];
    std::snprintf(color, sizeof color, "%.3f %.3f %.3f", 0.5 + 0.5 * std::cos(6.2832 * h),
                  0.5 + 0.5 * std::cos(6.2832 * (h - 1.0 / 3)),
                  0.5 + 0.5 * std::cos(6.2832 * (h - 2.0 / 3)));
    put(k + "ID", "Segment_" + std::to_string(value));
    put(k + "Name", name);
    put(k + "NameAutoGenerated", "0");
    put(k + "LabelValue", std::to_string(value));
    put(k + "Layer", "0");
    put(k + "Color", color);
    put(k + "ColorAutoGenerated", "0");
    put(k + "Extent", extent);
    put(k + "Tags", "|");
  }
}

}  // namespace

void write_label_image(const LabelImage& image, const fs::path& path,
                       const std::map<int, std::string>& segments) {
  if (lower(path.extension().string()) == ".dcm" && !dicom_io())
    throw OutputError(path.string() + ": cannot write DICOM, librvmedial_dicom.so is missing " +
                      "(rebuild, or keep it next to the rvmedial executable)");
  const auto [lo, hi] = std::minmax_element(image.voxels.begin(), image.voxels.end());
  const bool small = image.voxels.empty() || (*lo >= 0 && *hi <= 255);
  initialize_itk();
  const std::string name = lower(path.filename().string());
  // ITK 5.2's NIfTI writer deflates at zlib's default level (6) whatever compression level it
  // is given: 10 ms for a heart phase's region image (1.3 million voxels, 1 % of a run's CPU).
  // Written uncompressed and deflated here at level 1 it takes 3.5 ms, for a file of 22 KB
  // instead of 12 KB.
  const bool gzip_here = ends_with(name, ".nii.gz");
  write_files_atomically(path, [&](const fs::path& tmp) {
    // Beside `tmp` in write_files_atomically's folder, and removed before it renames what the
    // folder holds into place.
    const fs::path itk_file =
        gzip_here ? tmp.parent_path() / ("uncompressed-" + tmp.stem().string()) : tmp;
    struct Remove {
      fs::path file;
      ~Remove() {
        std::error_code ec;
        if (!file.empty()) fs::remove(file, ec);
      }
    } remove_uncompressed{gzip_here ? itk_file : fs::path()};
    auto write = [&](auto itk_image) {
      using Image = typename decltype(itk_image)::ObjectType;
      if (!segments.empty() && ends_with(name, ".seg.nrrd"))
        add_segment_fields(itk_image->GetMetaDataDictionary(), image, segments);
      auto writer = itk::ImageFileWriter<Image>::New();
      writer->SetFileName(itk_file.string());
      writer->SetInput(itk_image);
      writer->SetUseCompression(true);
      try {
        std::shared_lock lock(factories);
        writer->Update();
      } catch (const itk::ExceptionObject& e) {
        throw OutputError(path.string() + ": cannot write image (" + itk_text(e) + ")");
      }
    };
    if (small)
      write(detail::to_itk<unsigned char>(
          image, [](std::int32_t v) { return static_cast<unsigned char>(v); }));
    else
      write(detail::to_itk<std::int32_t>(image, [](std::int32_t v) { return v; }));
    // ITK's writers do not all report a short write (a full disk: NIfTI and MetaImage write a
    // truncated file and succeed), so the file is checked before it is renamed into place.
    // NIfTI: the header read back and the file's size must hold every voxel (the check an
    // input gets), in a third of the time that reading it back took (1.5 % of a whole run). A
    // .nii.gz is checked so uncompressed, before gzip_file compresses it, whose zlib writes
    // report a failure themselves: it is not decompressed again.
    if (ends_with(name, ".nii") || gzip_here) {
      try {
        checks::check_nifti_header(itk_file, true);
      } catch (const InputError& e) {
        throw OutputError(path.string() +
                          ": the written file is incomplete (disk full?): " + e.what());
      }
      if (gzip_here) gzip_file(itk_file, tmp, 1, path);
      return;
    }
    // Other formats are read back as a user's run would read them and must hold every label
    // voxel.
    std::map<int, std::size_t> written;
    try {
      for (const LabelImage& back : read_label_phases(tmp)) {
        const auto h = label_histogram(back);
        written.insert(h.begin(), h.end());
      }
    } catch (const InputError& e) {
      throw OutputError(path.string() +
                        ": the written file is incomplete (disk full?): " + e.what());
    }
    std::map<int, std::size_t> expected = label_histogram(image);
    expected.erase(0);
    written.erase(0);
    if (written != expected)
      throw OutputError(path.string() +
                        ": the written file does not hold the image's labels (disk full?)");
  });
}

void set_itk_threads(int threads) {
  initialize_itk();
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(std::max(1, threads));
}

void silence_itk_output() {
  initialize_itk();
  itk::Object::GlobalWarningDisplayOff();
}

std::map<int, std::size_t> label_histogram(const LabelImage& image) {
  std::map<int, std::size_t> counts;
  if (image.voxels.empty()) return counts;
  // Counted in an array over the values' range when that is small: a map lookup per voxel
  // took 5 ms per million voxels, half the time of writing a phase's region image.
  const auto [lo, hi] = std::minmax_element(image.voxels.begin(), image.voxels.end());
  const std::int64_t low = *lo, range = std::int64_t{*hi} - low + 1;
  if (range > (1 << 20)) {
    for (std::int32_t v : image.voxels) ++counts[v];
    return counts;
  }
  std::vector<std::size_t> dense(static_cast<std::size_t>(range), 0);
  for (std::int32_t v : image.voxels) ++dense[static_cast<std::size_t>(v - low)];
  for (std::size_t k = 0; k < dense.size(); ++k)
    if (dense[k] > 0) counts[static_cast<int>(low + static_cast<std::int64_t>(k))] = dense[k];
  return counts;
}

}  // namespace rvmedial::io
