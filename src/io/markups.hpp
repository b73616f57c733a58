// 3D Slicer markups files (.mrk.json, Slicer's markups schema v1.0.3): point lists written
// for the viewer (a phase's junction points) and read as landmarks (valves, apex).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rvmedial::io {

struct MarkupPoint {
  std::string label;                                   // shown next to the point
  std::string description;                             // free text
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // mm, LPS
};

// One point list ("Fiducial" markup) named `name`, in LPS millimetres, written atomically.
void write_markups(const std::vector<MarkupPoint>& points, const std::string& name,
                   const std::filesystem::path& path);

// Every defined control point of every point list in the file, converted to LPS (a file in
// RAS has x and y negated). Throws InputError naming the file when it is not JSON, lacks the
// "markups" array, or holds a point without a three-number position, or uses a unit other
// than mm.
std::vector<MarkupPoint> read_markups(const std::filesystem::path& path);

}  // namespace rvmedial::io
