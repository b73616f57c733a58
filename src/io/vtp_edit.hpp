// Reading back and amending the VTK XML PolyData files rvmedial wrote (for --resume).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rvmedial::io {

// The triangles and one point array of a .vtp file, points in file order (nothing merged).
struct VtpMesh {
  TriangleMesh mesh;
  std::vector<double> values;  // the array's first component per point
};

// Throws InputError naming the file when it is unreadable or lacks the array.
VtpMesh read_vtp_mesh(const std::filesystem::path& path, const std::string& point_array);

// Adds (or replaces) the integer array `to` wherever the file has an array `from`, in point
// data and in cell data: to = lookup[from], -1 where `from` is negative or beyond the lookup.
// Rewrites the file atomically.
void map_vtp_array(const std::filesystem::path& path, const std::string& from,
                   const std::string& to, const std::vector<int>& lookup);

}  // namespace rvmedial::io
