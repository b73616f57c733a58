#include "io/header_checks.hpp"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/file_names.hpp"

namespace rvmedial::io::checks {

namespace fs = std::filesystem;

namespace {

// Reads a value of type T at byte `offset` of the header, swapping bytes when asked.
template <typename T>
T field(const unsigned char* h, std::size_t offset, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, h + offset, sizeof(T));
  if (swap) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// Bytes per voxel of a NIfTI datatype code; 0 for an unknown code.
int datatype_bytes(int code) {
  switch (code) {
    case 2:
    case 256:
      return 1;  // uint8, int8
    case 4:
    case 512:
      return 2;  // int16, uint16
    case 8:
    case 16:
    case 768:
    case 2304:
      return 4;  // int32, float32, uint32, rgba
    case 32:
    case 64:
    case 1024:
    case 1280:
      return 8;  // complex64, float64, int64, uint64
    case 128:
      return 3;  // rgb
    case 1536:
    case 1792:
      return 16;  // float128, complex128
    case 2048:
      return 32;  // complex256
    default:
      return 0;
  }
}

}  // namespace

void check_nifti_header(const fs::path& path, bool data_too) {
  const std::string name = lower_file_name(path);
  const bool gz = ends_with(name, ".nii.gz") || ends_with(name, ".hdr.gz");
  if (!gz && !ends_with(name, ".nii") && !ends_with(name, ".hdr")) return;
  unsigned char h[540] = {};
  gzFile f = gzopen(path.string().c_str(), "rb");  // reads uncompressed files as they are
  if (!f) throw InputError(path.string() + ": cannot open the file");
  // Closed on every way out; a compressed file's data is read on before it is (below).
  std::unique_ptr<gzFile_s, int (*)(gzFile)> file(f, gzclose_r);
  const int got = gzread(f, h, sizeof h);
  const bool single_gz = gz && ends_with(name, ".nii.gz");
  if (!(single_gz && data_too)) file.reset();
  const std::string where = path.string() + ": ";
  if (got < 348)
    throw InputError(where + "too short for a NIfTI header (" + std::to_string(std::max(got, 0)) +
                     " bytes); the file is truncated or not NIfTI");
  const auto size1 = field<std::int32_t>(h, 0, false);
  const bool swap = size1 != 348 && size1 != 540;
  const std::int32_t sizeof_hdr = field<std::int32_t>(h, 0, swap);
  if (sizeof_hdr != 348 && sizeof_hdr != 540)
    throw InputError(where + "not a NIfTI file (header size field " + std::to_string(size1) +
                     ", expected 348 or 540)");
  const bool v2 = sizeof_hdr == 540;
  if (v2 && got < 540) throw InputError(where + "the NIfTI-2 header is truncated");
  std::int64_t dim[8];
  double pixdim[8];
  for (int i = 0; i < 8; ++i) {
    dim[i] = v2 ? field<std::int64_t>(h, 16 + 8 * static_cast<std::size_t>(i), swap)
                : field<std::int16_t>(h, 40 + 2 * static_cast<std::size_t>(i), swap);
    pixdim[i] = v2 ? field<double>(h, 104 + 8 * static_cast<std::size_t>(i), swap)
                   : field<float>(h, 76 + 4 * static_cast<std::size_t>(i), swap);
  }
  const int datatype = v2 ? field<std::int16_t>(h, 12, swap) : field<std::int16_t>(h, 70, swap);
  const double vox_offset =
      v2 ? static_cast<double>(field<std::int64_t>(h, 168, swap)) : field<float>(h, 108, swap);
  if (dim[0] < 1 || dim[0] > 7)
    throw InputError(where + "the NIfTI header's dim[0] is " + std::to_string(dim[0]) +
                     " (the number of axes must be 1 to 7); the header is damaged");
  double voxels = 1;
  for (int i = 1; i <= dim[0]; ++i) {
    if (dim[i] < 1)
      throw InputError(where + "the NIfTI header gives axis " + std::to_string(i) + " " +
                       std::to_string(dim[i]) + " voxels; the header is damaged");
    voxels *= static_cast<double>(dim[i]);
  }
  for (int i = 1; i <= std::min<std::int64_t>(3, dim[0]); ++i)
    if (!std::isfinite(pixdim[i]) || pixdim[i] == 0)
      throw InputError(where + "the voxel spacing along axis " + std::to_string(i) + " is " +
                       std::to_string(pixdim[i]) +
                       " (pixdim); it must be a finite, non-zero number of mm: fix the header "
                       "(e.g. in 3D Slicer's Volumes module) or export the image again");
  const int bytes = datatype_bytes(datatype);
  if (bytes == 0)
    throw InputError(where + "unknown NIfTI data type " + std::to_string(datatype) +
                     "; the header is damaged");
  if (!data_too || (gz && !single_gz)) return;  // .hdr.gz: check_gzip_complete, for the .img.gz
  if (single_gz) {
    // Decompressed to the end: zlib checks the stream's length and CRC there, so a truncated
    // or damaged file fails; and the data must hold every voxel (one pass, no image made).
    std::vector<unsigned char> buf(1 << 16);
    double total = std::max(got, 0);
    int n = 0;
    while ((n = gzread(f, buf.data(), static_cast<unsigned>(buf.size()))) > 0) total += n;
    int err = Z_OK;
    const std::string msg = n < 0 ? gzerror(f, &err) : "";
    const int close = gzclose_r(file.release());
    if (n < 0 || close != Z_OK)
      throw InputError(where + "the compressed file is truncated or corrupt (" +
                       (msg.empty() ? "unexpected end of file" : msg) +
                       "); copy or export it again");
    const double need = std::max(vox_offset, static_cast<double>(sizeof_hdr)) + voxels * bytes;
    if (total < need)
      throw InputError(where + "the file is truncated: its header declares " +
                       std::to_string(static_cast<long long>(voxels)) + " voxels (" +
                       std::to_string(static_cast<long long>(need)) + " bytes) but it holds " +
                       std::to_string(static_cast<long long>(total)) +
                       " bytes; copy or export it again");
    return;
  }
  // Uncompressed: the voxels follow the header (.nii) or sit in the .img beside the .hdr.
  const bool pair = ends_with(name, ".hdr");
  fs::path data = path;
  if (pair) data.replace_extension(path.extension().string() == ".HDR" ? ".IMG" : ".img");
  std::error_code ec;
  const auto have = fs::file_size(data, ec);
  if (ec) {
    if (pair) return;  // ITK says what is missing (or finds a compressed .img.gz)
    throw InputError(where + "cannot tell the file's size (" + ec.message() + ")");
  }
  const double need =
      (pair ? 0.0 : std::max(vox_offset, static_cast<double>(sizeof_hdr))) + voxels * bytes;
  if (static_cast<double>(have) < need)
    throw InputError(data.string() + ": the file is truncated: its header declares " +
                     std::to_string(static_cast<long long>(voxels)) + " voxels (" +
                     std::to_string(static_cast<long long>(need)) + " bytes) but it holds " +
                     std::to_string(have) + " bytes; copy or export it again");
}

void check_metaimage_data(const fs::path& path) {
  const std::string name = lower_file_name(path);
  if (!ends_with(name, ".mha") && !ends_with(name, ".mhd")) return;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  std::string line, data_file, type;
  std::vector<double> dims;
  double channels = 1;
  bool compressed = false, header_size = false;
  std::streamoff data_start = 0;
  for (int n = 0; n < 200 && std::getline(in, line); ++n) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    auto trim = [](std::string& t) {
      t.erase(0, t.find_first_not_of(" \t\r"));
      t.erase(t.find_last_not_of(" \t\r") + 1);
    };
    trim(key);
    trim(value);
    std::istringstream words(value);
    if (key == "DimSize") {
      for (double d; words >> d;) dims.push_back(d);
    } else if (key == "ElementType") {
      type = value;
    } else if (key == "ElementNumberOfChannels") {
      words >> channels;
    } else if (key == "CompressedData") {
      compressed = value == "True" || value == "true";
    } else if (key == "HeaderSize") {
      header_size = true;
    } else if (key == "ElementDataFile") {
      data_file = value;
      data_start = in.tellg();
      break;
    }
  }
  if (compressed || header_size || data_file.empty() || dims.empty()) return;
  static const std::pair<const char*, int> kBytes[] = {
      {"MET_CHAR", 1},      {"MET_UCHAR", 1},     {"MET_SHORT", 2}, {"MET_USHORT", 2},
      {"MET_INT", 4},       {"MET_UINT", 4},      {"MET_FLOAT", 4}, {"MET_DOUBLE", 8},
      {"MET_LONG_LONG", 8}, {"MET_ULONG_LONG", 8}};
  int bytes = 0;
  for (const auto& [t, b] : kBytes)
    if (type == t) bytes = b;
  if (bytes == 0 || data_file == "LIST" || data_file.find('%') != std::string::npos) return;
  double need = bytes * std::max(1.0, channels);
  for (double d : dims) need *= std::max(0.0, d);
  const bool local = data_file == "LOCAL";
  const fs::path data = local ? path : path.parent_path() / data_file;
  std::error_code ec;
  const auto size = fs::file_size(data, ec);
  if (ec) return;  // a missing data file: ITK's reader says so
  const double have = static_cast<double>(size) - (local ? static_cast<double>(data_start) : 0);
  if (have < need)
    throw InputError(data.string() + ": the file is truncated: its header declares " +
                     std::to_string(static_cast<long long>(need)) + " bytes of voxels but it " +
                     "holds " + std::to_string(static_cast<long long>(std::max(0.0, have))) +
                     "; copy or export it again");
}

void check_direction(const fs::path& path, const std::array<double, 9>& d, int dimension) {
  const int n = std::min(3, dimension);
  double worst = 0;
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      double dot = 0;
      for (int r = 0; r < n; ++r)
        dot += d[static_cast<std::size_t>(3 * r + a)] * d[static_cast<std::size_t>(3 * r + b)];
      const double err = std::abs(dot - (a == b ? 1.0 : 0.0));
      worst = std::isfinite(dot) ? std::max(worst, err) : INFINITY;
    }
  // Headers store directions in single precision (NIfTI) or as printed text (MetaImage,
  // NRRD): 1e-4 is far above their rounding and far below a real shear.
  if (worst > 1e-4)
    throw InputError(path.string() +
                     ": the image's direction matrix is not orthonormal (its axes are sheared or "
                     "scaled; largest error " +
                     std::to_string(worst) +
                     "): rvmedial needs a rectangular voxel grid; resample the image (e.g. 3D "
                     "Slicer's Resample Scalar Volume) or fix its header");
}

}  // namespace rvmedial::io::checks
