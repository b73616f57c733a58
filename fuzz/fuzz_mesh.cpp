// Fuzz driver: io::read_mesh on STL, OBJ, PLY, legacy VTK and VTK XML files.
#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "fuzz/fuzz_input.hpp"
#include "io/mesh_io.hpp"

int main(int argc, char** argv) {
  rvmedial::io::silence_vtk_output();
  const std::string bytes = rvmedial::fuzz::read_input(argc, argv);
  const auto path = rvmedial::fuzz::as_file(bytes, {".stl", ".obj", ".ply", ".vtk", ".vtp"});
  try {
    rvmedial::io::read_mesh(path);
  } catch (const rvmedial::Error&) {
    // a clear refusal is a right answer
  }
  std::filesystem::remove_all(path.parent_path());
  return 0;
}
