// Label choice and clean-up before contouring: which label, its largest connected
// component, internal cavities filled, cropped to the object with a margin.
#pragma once
#include <vector>

#include "core/label_image.hpp"

namespace rvmedial {

struct LabelSelectionParams {
  int label = 0;         // label value to keep; 0 = the only non-zero label present
  double margin_mm = 5;  // background margin around the object's bounding box, mm; the
                         // image is padded with background where the margin leaves it, so
                         // an object touching the border still gets a closed surface
  double max_voxels = 64.0 * 1024 * 1024;  // the cropped, padded mask may hold at most this
                                           // many voxels (see SurfaceParams::max_grid_voxels)
};

struct LabelSelection {
  LabelImage mask;                              // 1 inside, 0 outside; cropped and padded
  int label = 0;                                // the label value used
  std::size_t voxels = 0;                       // voxels of the kept component (after filling)
  std::vector<double> discarded_components_ml;  // volumes of the other components, largest first
  double filled_cavities_ml = 0;                // background enclosed by the object, now filled
  bool touches_border = false;                  // the object reached the image border
};

// Throws InputError when the image holds no non-zero label, when `label` is absent, when
// several labels are present and none was chosen (the message lists labels and counts), or
// when the object alone needs more than max_voxels; ParameterError when the margin makes the
// mask exceed max_voxels.
LabelSelection select_label(const LabelImage& image, const LabelSelectionParams& params = {});

}  // namespace rvmedial
