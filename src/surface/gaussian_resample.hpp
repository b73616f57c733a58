// Gaussian smoothing and resampling in one step: the smoothed linear interpolant of a grid,
// evaluated only where it is needed (an isotropic, usually coarser grid).
#pragma once
#include <array>

#include "core/label_image.hpp"

namespace rvmedial {

// Output grid: origin and direction of `in`, isotropic `spacing_mm`, as many points along
// each axis as fit in the input's extent. Its values are, per axis a, the continuous
// convolution of the input's piecewise-linear interpolant with a Gaussian of sigma_mm[a]
// (0 = plain linear interpolation), applied axis after axis (the kernel is separable).
// Each output point is a weighted sum of the input samples within 4 sigma plus one input
// spacing, the weights integrated exactly (erf) over each sample's hat function and
// normalised over the input's extent, so a constant field stays constant up to the border.
// Equivalent to linear resampling onto a fine grid and smoothing it there, without
// computing the fine grid. Deterministic for any thread count.
ScalarGrid gaussian_resample(const ScalarGrid& in, double spacing_mm,
                             const std::array<double, 3>& sigma_mm);

}  // namespace rvmedial
