// A closed mesh as a binary label volume, so that mesh input takes the same smoothing and
// contouring path as label input.
#pragma once
#include "core/types.hpp"

namespace rvmedial {

struct VoxelizeParams {
  double spacing_mm = 0.5;                 // isotropic voxel size, mm
  double margin_mm = 5;                    // background margin around the mesh's bounding box, mm
  double max_voxels = 64.0 * 1024 * 1024;  // refuse grids of more voxels than this
};

// Voxels whose centre lies inside the closed mesh get 1, others 0 (VTK's scan-line
// polydata-to-stencil). The grid is axis-aligned in LPS. Throws InputError when the mesh
// alone spans more than max_voxels (coordinates not in mm, or a stray point far away),
// ParameterError when the margin makes the grid exceed it.
LabelImage voxelize(const TriangleMesh& closed_mesh, const VoxelizeParams& params = {});

}  // namespace rvmedial
