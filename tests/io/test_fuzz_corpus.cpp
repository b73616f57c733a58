// The fuzzers' minimised corpus (fuzz/corpus/, written by scripts/fuzz.sh) and the inputs
// that once crashed a reader (fuzz/regressions/) replayed as regression tests: every file read as
// the fuzz drivers read it ends in a result or an rvmedial::Error, never another exception (and,
// under make test-asan, no sanitizer report).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.hpp"
#include "fuzz/fuzz_input.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;

// The minimised corpus and the inputs that once crashed (fuzz/regressions/, kept by hand).
std::vector<fs::path> corpus(const char* kind) {
  std::vector<fs::path> files;
  for (const char* folder : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(RVMEDIAL_FUZZ_DIR) / folder / kind;
    if (fs::is_directory(dir))
      for (const auto& e : fs::directory_iterator(dir))
        if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Reads each file; counts the refusals. Any other exception fails the test with its file.
template <typename Read>
int replay(const char* kind, const std::vector<const char*>& extensions, Read read) {
  int refused = 0;
  for (const fs::path& f : corpus(kind)) {
    const fs::path input = fuzz::as_file(slurp(f), extensions);
    try {
      read(input);
    } catch (const Error&) {
      ++refused;
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  return refused;
}

TEST(FuzzCorpus, MeshReadersRefuseOrRead) {
  const auto files = corpus("mesh");
  if (files.empty()) GTEST_SKIP() << "no corpus yet (scripts/fuzz.sh writes it)";
  const int refused = replay("mesh", {".stl", ".obj", ".ply", ".vtk", ".vtp"},
                             [](const fs::path& p) { io::read_mesh(p); });
  std::printf("mesh corpus: %zu files, %d refused\n", files.size(), refused);
}

TEST(FuzzCorpus, ImageReadersRefuseOrRead) {
  const auto files = corpus("image");
  if (files.empty()) GTEST_SKIP() << "no corpus yet (scripts/fuzz.sh writes it)";
  io::ImageReadParams params;
  params.max_voxels = std::size_t{16} << 20;
  const int refused = replay("image", {".nii", ".nii.gz", ".mha", ".nrrd", ".hdr"},
                             [&](const fs::path& p) { io::read_label_phases(p, params); });
  std::printf("image corpus: %zu files, %d refused\n", files.size(), refused);
}

}  // namespace
}  // namespace rvmedial
