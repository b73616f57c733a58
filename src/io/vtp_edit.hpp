// Reading back and amending the VTK XML PolyData files rvmedial wrote (for --resume).
#pragma once
#include <filesystem>
#include <map>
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

// Everything a .vtp file holds, as plain arrays: points, the four cell kinds, and every point
// and cell array (all components, as doubles). Cell data run over verts, lines, polys,
// strips (VTK's order). Throws InputError naming the file when it is unreadable.
struct VtpData {
  RowMatrix3d points;
  std::vector<std::vector<int>> verts, lines, polys, strips;
  struct Array {
    int components = 1;
    std::vector<double> values;  // tuple-major
    bool integer = false;        // stored as an integer type (rvmedial writes Int32)
    bool single = false;         // stored as Float32
  };
  std::map<std::string, Array> point_data, cell_data;
};
VtpData read_vtp(const std::filesystem::path& path);

// Adds (or replaces) the integer array `to` wherever the file has an array `from`, in point
// data and in cell data: to = lookup[from], -1 where `from` is negative or beyond the lookup.
// Rewrites the file atomically.
void map_vtp_array(const std::filesystem::path& path, const std::string& from,
                   const std::string& to, const std::vector<int>& lookup);

}  // namespace rvmedial::io
