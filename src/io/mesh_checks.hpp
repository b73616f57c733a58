// Checks of mesh files that VTK's readers do not make: made before (or right after) VTK
// reads a file, so that a damaged file gets our message instead of a crash or a wrong mesh.
#pragma once
#include <filesystem>

class vtkDataObject;

namespace rvmedial::io::detail {

// PLY (ASCII and binary): the header is well formed and the body holds every element it
// declares, list lengths are sane, and face indices lie among the declared vertices. VTK's
// PLY reader reads past the end of a truncated file (a crash). Throws InputError.
void check_ply(const std::filesystem::path& path);

// Binary STL: the file holds the 50 bytes of every triangle its count declares (ASCII STL,
// which starts with "solid" and has no count, is left to VTK). Throws InputError.
void check_stl(const std::filesystem::path& path);

// Every cell of what a reader returned uses point ids within its points (a legacy .vtk or a
// .vtp may say otherwise; OBJ's 1-based index 0 becomes -1). Throws InputError.
void check_cell_ids(const std::filesystem::path& path, vtkDataObject* data);

}  // namespace rvmedial::io::detail
