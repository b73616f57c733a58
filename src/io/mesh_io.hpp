// Meshes through VTK: .stl, .obj, .ply, .vtk (legacy), .vtp (XML PolyData).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rvmedial::io {

enum class CoordinateSpace { LPS, RAS };

struct MeshReadParams {
  // The space the file's coordinates are in. rvmedial works in LPS (ITK's physical space);
  // RAS coordinates (older 3D Slicer exports) are converted by negating x and y.
  CoordinateSpace space = CoordinateSpace::LPS;
  // A cell array read along with the triangles, when the file has it (read_mesh's
  // `cell_values`): by default "surface", the parts of a ventricle mesh (the example heart's
  // meshes: 1 free wall, 2 septum, 3 tricuspid cap, 4 pulmonary cap). Empty: none.
  std::string cell_array = "surface";
};

// True when the name ends like a mesh file this module reads.
bool is_mesh_path(const std::filesystem::path& path);

// Reads a surface mesh, triangulating polygons and merging coincident points exactly.
// Throws InputError naming the file when it is missing, unreadable, holds no triangles or
// has non-finite coordinates.
// `cell_values`, if given, receives params.cell_array's first component per triangle (a
// polygon's value goes to each of its triangles), or is left empty when the file has no such
// cell array.
TriangleMesh read_mesh(const std::filesystem::path& path, const MeshReadParams& params = {},
                       std::vector<int>* cell_values = nullptr);

// Stops VTK printing warnings and errors on stderr; readers and writers here turn VTK
// errors into exceptions instead.
void silence_vtk_output();

// A named per-point or per-cell array for the VTK writer.
struct NamedArray {
  std::string name;
  std::vector<double> values;  // size = tuples * components
  int components = 1;
  bool integer = false;  // written as Int32 instead of Float64
  bool single = false;   // written as Float32 (directions and lengths to a few um)
};

// Points with triangles, polylines and vertex cells: what a .vtp holds, as plain arrays (the
// writers build it, the Python module hands it out as numpy arrays). Cell
// data run over the vertex cells first, then the polylines, then the triangles (VTK's order).
// io::read_vtp (vtp_edit.hpp) reads a file back.
struct PolyDataContent {
  TriangleMesh mesh;                    // the points (mm) and triangles (none: 0 rows)
  std::vector<int> verts;               // vertex cells (point ids)
  std::vector<std::vector<int>> lines;  // polylines (point ids)
  RowMatrix3d normals;                  // per point, unit; 0 rows: none
  std::vector<NamedArray> point_data;
  std::vector<NamedArray> cell_data;
};

// Writes VTK XML PolyData (raw appended binary, LZ4-compressed), atomically.
void write_vtp(const PolyDataContent& content, const std::filesystem::path& path);

// What a VTK XML PolyData file holds, read back with VTK's own reader (for checks).
struct VtpArrayInfo {
  std::string name;
  long long tuples = 0;
  double min = 0, max = 0;  // over the first component
};
struct VtpInfo {
  long long points = 0, verts = 0, lines = 0, polys = 0;
  std::vector<VtpArrayInfo> point_data, cell_data;
  const VtpArrayInfo* point_array(const std::string& name) const;
  const VtpArrayInfo* cell_array(const std::string& name) const;
};
VtpInfo inspect_vtp(const std::filesystem::path& path);

}  // namespace rvmedial::io
