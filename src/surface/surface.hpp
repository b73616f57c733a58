// The surface stage: from a label volume or a mesh to a smooth, closed, evenly sampled
// surface in physical space (LPS, mm). See docs/surface.md.
#pragma once
#include <string>
#include <vector>

#include "core/mesh_measures.hpp"
#include "core/types.hpp"

namespace rvmedial {

struct SurfaceParams {
  int label = 0;                    // label value of the RV; 0 = the only non-zero label
  double grid_spacing_mm = 0.5;     // isotropic grid on which mesh input is voxelised, mm
                                    // (label input is contoured on a grid of target_edge_mm)
  double smoothing_sigma_mm = 1.0;  // Gaussian sigma on the signed distance, mm; 0 = none
  double slice_sigma_ratio = 0.5;   // per image axis, sigma >= this x the voxel spacing
                                    // there (smooths the creases between coarse slices)
  bool shape_based_slices = true;   // a stack of slices (an axis over slice_anisotropy times
                                    // the finest spacing) is interpolated from in-slice
                                    // distances: no terraces on oblique walls, domed caps
  double slice_anisotropy = 3.0;    // spacing ratio that makes an axis the slice axis; below
                                    // it the 3D distance is used (measured: better for mild
                                    // anisotropy such as 1 x 0.39 x 0.39 mm)
  double target_edge_mm = 1.0;      // sample spacing aimed for, mm: the contour grid's spacing
                                    // (at most 2 sigma); relaxed edges come out ~0.9 of it
  int relax_iterations = 5;         // tangential relaxation rounds on the level set; 0 keeps
                                    // the flying-edges vertices
  double snap_gap = 0.1;            // before contouring, field values within this fraction of
                                    // the grid spacing (mm of phi) of the level are moved off
                                    // it: no vertex clusters at grid points; 0 = off
  int remesh_iterations = 0;        // > 0: CGAL isotropic remeshing rounds instead of the
                                    // relaxation (slower: ~0.2 s per round on a heart phase)
  double margin_mm = 5.0;           // background kept around the object, mm (must exceed
                                    // about 3 sigma so smoothing is not clipped)
  double max_grid_voxels =
      64.0 * 1024 * 1024;       // the largest working grid (the cropped,
                                // padded label mask; the voxelised mesh; the contour
                                // grid), voxels: about 1.5 GB of peak memory. The heart
                                // of examples/ needs 2 million; a larger grid is refused
                                // with advice (coarser voxels, a smaller margin), so no
                                // input can exhaust memory or run for hours
  bool preserve_volume = true;  // contour at the level whose surface encloses the
                                // label's voxel volume, undoing the shrinkage that
                                // smoothing causes on convex shapes (about sigma^2/2
                                // times the mean curvature sum, ~1 % for the RV)
};

struct Surface {
  TriangleMesh mesh;      // closed, manifold, one component, triangles outward
  MeshMeasures measures;  // of `mesh` (computed once, for the stage's own check)
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> normals;  // unit, outward
  int label = 0;                                // label used (0 for mesh input)
  std::vector<double> discarded_components_ml;  // other components of the label, ml
  double filled_cavities_ml = 0;                // enclosed background filled in, ml
  int capped_holes = 0;                         // mesh input: holes closed by capping
  bool touched_border = false;                  // label input: the object met the image border
  double contour_level_mm = 0;                  // level of phi contoured (preserve_volume)
  std::vector<std::string> notes;               // what was done to the input, for the user
  // Mesh input: the input closed (mesh_repair.hpp), for the anatomy its triangles and caps
  // carry and for voxelising it again (the same params give the same grid); per triangle,
  // the hole it capped (-1: the input's own, in the input's order; 0: the largest cap).
  TriangleMesh input_mesh;
  std::vector<int> input_hole;
};

// Throws ParameterError naming the option when a field is out of its range: grid spacing,
// edge and sigma within (0, 50] mm (sigma may be 0), margin within [0, 500] mm, rounds within
// [0, 100]. The stages call it; front ends call it before reading any input.
void validate(const SurfaceParams& params);

// Label volume -> surface: label choice, largest component, cavities filled, signed
// distance smoothed onto an isotropic grid, contoured (flying edges), relaxed on the level.
Surface surface(const LabelImage& labels, const SurfaceParams& params = {});

// Mesh -> surface: checked (manifold, finite), holes capped, voxelised on the isotropic
// grid, then the same path as a label volume, so both inputs give comparable samples.
Surface surface(const TriangleMesh& mesh, const SurfaceParams& params = {});

}  // namespace rvmedial
