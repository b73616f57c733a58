// Checks of mesh files that VTK's readers do not make: made before (or right after) VTK
// reads a file, so that a damaged file gets our message instead of a crash or a wrong mesh.
#pragma once
#include <array>
#include <filesystem>
#include <vector>

class vtkDataObject;

namespace rvmedial::io::detail {

// A PLY mesh as it is in the file: the vertices' x, y, z and the faces' vertex indices.
struct PlyMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::vector<int>> faces;
};

// Reads a PLY file (ASCII, binary little- or big-endian) of our own: the header must be well
// formed (known lines only, a 'vertex' element with x, y, z), the body must hold every element
// it declares, lists must be sane and face indices must lie among the vertices. VTK's PLY
// reader is not used: it reads past the end of a truncated file and crashes on headers a
// fuzzer makes in seconds (a misspelt element, a NUL in a line). Throws InputError.
PlyMesh read_ply(const std::filesystem::path& path);

// Binary STL: the file holds the 50 bytes of every triangle its count declares (ASCII STL,
// which starts with "solid" and has no count, is left to VTK). Throws InputError.
void check_stl(const std::filesystem::path& path);

// Every cell of what a reader returned uses point ids within its points (a legacy .vtk or a
// .vtp may say otherwise; OBJ's 1-based index 0 becomes -1). Throws InputError.
void check_cell_ids(const std::filesystem::path& path, vtkDataObject* data);

}  // namespace rvmedial::io::detail
