// Test files made with ITK directly (4D series, Slicer segmentations, float images).
// Eigen-free on purpose: see core/label_image.hpp.
#pragma once
#include <filesystem>
#include <vector>

#include "core/label_image.hpp"

namespace rvmedial::testing {

// A 4D image whose time point t holds phases[t] (all with the geometry of phases[0]).
void write_4d(const std::vector<LabelImage>& phases, const std::filesystem::path& path);

// A Slicer-style .seg.nrrd: the labels of `image` plus Segment<i>_Name/_LabelValue keys.
void write_seg_nrrd(const LabelImage& image,
                    const std::vector<std::pair<int, std::string>>& segments,
                    const std::filesystem::path& path);

// A float image with the geometry of `image` and values label + offset.
void write_float(const LabelImage& image, float offset, const std::filesystem::path& path);

}  // namespace rvmedial::testing
