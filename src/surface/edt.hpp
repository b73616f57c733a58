// Exact Euclidean distance transform of a binary voxel mask, separable (Felzenszwalb and
// Huttenlocher, "Distance transforms of sampled functions", Theory of Computing 8, 2012).
#pragma once
#include <array>
#include <vector>

#include "core/label_image.hpp"

namespace rvmedial {

// For every voxel, the squared distance in mm^2 to the nearest voxel centre whose `seed` is
// non-zero, using the grid's spacing (anisotropic allowed). Only the axes with
// `axes[a] == true` count: leaving the slice axis of a stack out gives every slice its own
// 2D transform. +infinity where no seed is reachable (an empty slice). Exact up to
// rounding: each value is one squared distance summed axis by axis. Lines run in parallel;
// the result does not depend on the thread count. `seed` holds grid.voxel_count() values.
std::vector<double> squared_distances(const GridGeometry& grid,
                                      const std::vector<unsigned char>& seed,
                                      const std::array<bool, 3>& axes = {true, true, true});

// The same into `d2`, whose memory is reused when it is large enough (a map of a heart phase
// is about 10 MB: fresh pages cost more than the transform's first pass).
void squared_distances(const GridGeometry& grid, const std::vector<unsigned char>& seed,
                       const std::array<bool, 3>& axes, std::vector<double>& d2);

}  // namespace rvmedial
