// Checks of image headers that ITK's readers let through: they are made before ITK reads the
// file, so that a damaged header gets our message, not a library's text on stderr or a
// silently substituted value.
#pragma once
#include <array>
#include <filesystem>

namespace rvmedial::io::checks {

// NIfTI-1 and NIfTI-2 (.nii, .nii.gz, .hdr with its .img), read straight from the header:
// dimensions (1 to 7 axes, each at least 1 voxel), a known data type, spatial spacings
// (pixdim) finite and non-zero (niftilib would silently make a 0 or NaN spacing 1 mm), and
// with `data`, a file that holds every voxel the header declares (ITK reads a short file as
// if the missing voxels were background): a .nii.gz is decompressed to its end for it, which
// also checks its length and CRC there (no check_gzip_complete needed); a .hdr's .img.gz is
// left to the caller. Throws InputError naming the file. Files with other names are not
// looked at.
void check_nifti_header(const std::filesystem::path& path, bool data);

// MetaImage (.mha, .mhd): uncompressed data must hold every voxel the header declares, in
// the file itself (ElementDataFile = LOCAL) or in the one file it names (ITK reads a short
// file as if the missing voxels were background). Throws InputError naming the file. Other
// names, compressed data and file lists are left to ITK.
void check_metaimage_data(const std::filesystem::path& path);

// A direction matrix (row-major, columns the image axes) must be orthonormal: rvmedial's
// grids are rectangular. Throws InputError naming the file otherwise.
void check_direction(const std::filesystem::path& path, const std::array<double, 9>& direction,
                     int dimension);

}  // namespace rvmedial::io::checks
