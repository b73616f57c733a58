// Writes the fuzzers' seed inputs into OUTDIR/mesh and OUTDIR/image: one small valid file of
// every format, prefixed by the byte that picks its extension in the fuzz targets.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "io/image_io.hpp"
#include "phantom/phantom.hpp"
#include "support/hostile_files.hpp"

namespace fs = std::filesystem;

static void seed(const fs::path& dir, const std::string& name, char pick, const std::string& b) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << pick << b;
}

static std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUTDIR\n";
    return 2;
  }
  using namespace rvmedial::testing;
  const fs::path out = argv[1];
  const SmallMesh m = small_ellipsoid(1);
  seed(out / "mesh", "a.stl", 0, stl_binary(m));
  seed(out / "mesh", "a.obj", 1, obj(m));
  seed(out / "mesh", "a.ply", 2, ply_binary(m));
  seed(out / "mesh", "b.ply", 2, ply_ascii(m));
  seed(out / "mesh", "a.vtk", 3, legacy_vtk(m));
  const std::string nii = nifti_ball(8, 1.0f);
  seed(out / "image", "a.nii", 0, nii);
  seed(out / "image", "a.mha", 2, metaimage(nii, 8, "1 0 0 0 1 0 0 0 1", "1 1 1"));
  // Compressed formats through the library's own writer.
  rvmedial::PhantomParams p;
  p.semi_axes = Eigen::Vector3d(3, 2.5, 2);
  p.spacing = Eigen::Vector3d(1, 1, 1);
  const rvmedial::LabelImage img = rvmedial::make_phantom(p);
  const fs::path tmp = fs::temp_directory_path() / "rvmedial-fuzz-seeds";
  fs::create_directories(tmp);
  for (const auto& [name, pick] : {std::pair<const char*, char>{"b.nii.gz", 1}, {"b.nrrd", 3}}) {
    rvmedial::io::write_label_image(img, tmp / name);
    seed(out / "image", name, pick, slurp(tmp / name));
  }
  fs::remove_all(tmp);
  return 0;
}
