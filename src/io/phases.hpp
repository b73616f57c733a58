// Reading the phases of a cardiac cycle: each label volume (or each time point of a 4D
// volume) or mesh file is one phase.
#pragma once
#include <filesystem>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "core/types.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

namespace rvmedial::io {

struct PhaseData {
  std::string source;                           // file, plus "[t=N]" for a 4D time point
  std::variant<LabelImage, TriangleMesh> data;  // label volume or surface mesh
  // The time point's time as the file states it (a 4D image's 4th axis: origin + t x
  // spacing, in the file's unit); NaN when the file states none.
  double time = std::numeric_limits<double>::quiet_NaN();
  // Mesh input: PhaseReadParams::mesh.cell_array per triangle, empty when the file lacks it.
  std::vector<int> triangle_values;
  // Label input: the file's own grid. The volume read is cropped to the box of its labels
  // (plus a voxel), a sub-block of this grid; outputs meant to overlay the scan (the region
  // image) are written on this one, as ITK-SNAP needs the same dimensions.
  GridGeometry file_grid;
};

struct PhaseReadParams {
  ImageReadParams image;
  MeshReadParams mesh;
};

// All phases held by one file, in order. Throws InputError naming the file.
std::vector<PhaseData> read_phases(const std::filesystem::path& path,
                                   const PhaseReadParams& params = {});

// A phase from a label volume in memory, as read_phases makes one from a file holding it:
// cropped to its labels (crop_to_labels), with `full` as its file grid. Throws InputError
// (prefixed with `source`) when the voxels do not fill the grid, the grid has no voxels, a
// spacing is not positive and finite, or the direction is not orthonormal (as for a file).
PhaseData label_phase(const LabelImage& full, const std::string& source);

}  // namespace rvmedial::io
