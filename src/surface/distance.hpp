// Shape-based interpolation: a binary mask becomes a smooth signed distance on an
// isotropic grid, whose zero level is the surface to contour.
#pragma once
#include "core/label_image.hpp"

namespace rvmedial {

struct SignedDistanceParams {
  double grid_spacing_mm = 1.0;     // spacing of the isotropic output grid, mm
  double smoothing_sigma_mm = 1.0;  // Gaussian sigma, mm; 0 = none (linear interpolation)
  bool shape_based_slices = true;   // for a stack of slices (see slice_anisotropy), distances
                                    // within each slice, linearly interpolated between slices:
                                    // oblique walls without terraces, domed caps
  double slice_anisotropy = 3.0;    // an axis is the slice axis when its spacing exceeds this
                                    // times the smallest spacing
  double slice_sigma_ratio = 0.5;   // along each image axis, sigma is at least this times the
                                    // input voxel spacing on that axis: linear interpolation
                                    // between coarse slices leaves a crease at every slice,
                                    // which a Gaussian of half the slice spacing attenuates
                                    // to under 1 % (exp(-2 pi^2 ratio^2)); 0 = off
  double max_voxels = 64.0 * 1024 * 1024;  // refuse output grids of more points than this
};

// Signed distance in mm, negative inside. Each voxel gets the distance to the nearest voxel
// centre of the other class (inside or outside), with the sign of its own class; linear
// interpolation between two neighbours of opposite class then crosses zero on the face
// between them, so the zero level bounds exactly the voxelised volume, whatever the
// (anisotropic) spacing. The output grid has the mask's origin and orientation; its values
// are those of the Gaussian-smoothed linear interpolant of the distances
// (gaussian_resample), as if resampled onto a fine grid and smoothed there.
ScalarGrid smooth_signed_distance(const LabelImage& mask, const SignedDistanceParams& params = {});

}  // namespace rvmedial
