// Fuzz driver: io::read_label_phases on NIfTI (plain and gzip), MetaImage, NRRD and Analyze.
#include <filesystem>

#include "core/error.hpp"
#include "fuzz/fuzz_input.hpp"
#include "io/image_io.hpp"

int main(int argc, char** argv) {
  rvmedial::io::silence_itk_output();
  const std::string bytes = rvmedial::fuzz::read_input(argc, argv);
  const auto path = rvmedial::fuzz::as_file(bytes, {".nii", ".nii.gz", ".mha", ".nrrd", ".hdr"});
  rvmedial::io::ImageReadParams params;
  params.max_voxels = std::size_t{16} << 20;  // keeps each run small
  try {
    rvmedial::io::read_label_phases(path, params);
  } catch (const rvmedial::Error&) {
    // a clear refusal is a right answer
  }
  std::filesystem::remove_all(path.parent_path());
  return 0;
}
