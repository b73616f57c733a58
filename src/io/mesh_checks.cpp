#include "io/mesh_checks.hpp"

#include <vtkCellArray.h>
#include <vtkDataSet.h>
#include <vtkPolyData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace rvmedial::io::detail {

namespace fs = std::filesystem;

namespace {

// Bytes of a PLY scalar type; 0 for an unknown name.
int ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool ply_type_signed(const std::string& t) {
  return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
}

bool ply_type_float(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

struct PlyProperty {
  std::string name, type;  // scalar type, or the item type of a list
  std::string count_type;  // a list's count type; empty for a scalar
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

// A binary value of a PLY type as a double (integers exactly up to 2^53).
double binary_value(const unsigned char* p, const std::string& type, bool big_endian) {
  const int n = ply_type_size(type);
  unsigned char b[8];
  std::memcpy(b, p, static_cast<std::size_t>(n));
  const bool host_little = [] {
    const std::uint16_t one = 1;
    unsigned char c;
    std::memcpy(&c, &one, 1);
    return c == 1;
  }();
  if (big_endian == host_little) std::reverse(b, b + n);
  if (ply_type_float(type)) {
    if (n == 4) {
      float f;
      std::memcpy(&f, b, 4);
      return f;
    }
    double d;
    std::memcpy(&d, b, 8);
    return d;
  }
  if (ply_type_signed(type)) {
    if (n == 1) return static_cast<std::int8_t>(b[0]);
    if (n == 2) {
      std::int16_t v;
      std::memcpy(&v, b, 2);
      return v;
    }
    std::int32_t v;
    std::memcpy(&v, b, 4);
    return v;
  }
  if (n == 1) return b[0];
  if (n == 2) {
    std::uint16_t v;
    std::memcpy(&v, b, 2);
    return v;
  }
  std::uint32_t v;
  std::memcpy(&v, b, 4);
  return v;
}

bool is_index_list(const PlyElement& e, const PlyProperty& p) {
  return e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index");
}

}  // namespace

PlyMesh read_ply(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string where = path.string() + ": ";
  auto bad = [&](const std::string& what) {
    throw InputError(where + what + "; the PLY file is damaged or truncated: export it again");
  };
  if (bytes.compare(0, 4, "ply\n") != 0 && bytes.compare(0, 5, "ply\r\n") != 0)
    bad("it does not start with a 'ply' line");
  const std::size_t end = bytes.find("\nend_header");
  if (end == std::string::npos || end > (1u << 20)) bad("no 'end_header' line");
  std::size_t body = bytes.find('\n', end + 1);
  if (body == std::string::npos) bad("nothing after the header");
  ++body;
  const std::string head = bytes.substr(0, end);
  for (unsigned char c : head)
    if (c < 32 && c != '\n' && c != '\r' && c != '\t') bad("a control character in the header");
  std::istringstream header(head);
  std::string line, format;
  std::vector<PlyElement> elements;
  std::getline(header, line);  // "ply"
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      words >> format;
    } else if (key == "element") {
      PlyElement e;
      words >> e.name >> e.count;
      if (!words || e.count < 0 || e.count > (1LL << 31)) bad("a bad 'element' line");
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) bad("a property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        words >> p.count_type >> p.type >> p.name;
        if (ply_type_size(p.count_type) == 0 || ply_type_float(p.count_type)) bad("a bad list");
      } else {
        p.type = type;
        words >> p.name;
      }
      if (!words || ply_type_size(p.type) == 0)
        bad("a property of unknown type '" + type.substr(0, 20) + "'");
      elements.back().properties.push_back(p);
    } else if (!key.empty() && key != "comment" && key != "obj_info") {
      bad("an unknown header line '" + line.substr(0, 30) + "'");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    bad("an unknown format '" + format.substr(0, 30) + "'");
  // Where the coordinates and the faces are.
  long long vertices = -1;
  int xyz[3] = {-1, -1, -1};
  for (const PlyElement& e : elements)
    if (e.name == "vertex") {
      if (vertices >= 0) bad("two 'vertex' elements");
      vertices = e.count;
      for (std::size_t k = 0; k < e.properties.size(); ++k)
        for (int a = 0; a < 3; ++a)
          if (e.properties[k].count_type.empty() &&
              e.properties[k].name == "xyz"[a] + std::string())
            xyz[a] = static_cast<int>(k);
    }
  if (vertices < 0 || xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    bad("no 'vertex' element with x, y and z");
  // The body: every element, every property, within the file; face indices among the vertices.
  const bool ascii = format == "ascii";
  std::size_t pos = body;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::istringstream text(ascii ? bytes.substr(body) : std::string());
  auto next = [&](const std::string& type) -> double {
    if (ascii) {
      std::string token;
      if (!(text >> token)) bad("it ends before the data its header declares");
      char* stop = nullptr;
      const double v = std::strtod(token.c_str(), &stop);
      if (*stop != '\0') bad("a value '" + token.substr(0, 20) + "' that is not a number");
      return v;
    }
    const auto n = static_cast<std::size_t>(ply_type_size(type));
    if (pos + n > bytes.size()) bad("it ends before the data its header declares");
    const double v = binary_value(data + pos, type, format == "binary_big_endian");
    pos += n;
    return v;
  };
  PlyMesh mesh;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    for (long long i = 0; i < e.count; ++i) {
      std::array<double, 3> point{};
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (p.count_type.empty()) {
          const double v = next(p.type);
          for (int a = 0; a < 3; ++a)
            if (is_vertex && static_cast<int>(k) == xyz[a]) point[static_cast<std::size_t>(a)] = v;
          continue;
        }
        const double n = next(p.count_type);
        if (!(n >= 0) || n > 1e6) bad("a list of " + std::to_string(n) + " items");
        const bool indices = is_index_list(e, p);
        std::vector<int> face;
        for (long long j = 0; j < static_cast<long long>(n); ++j) {
          const double v = next(p.type);
          if (!indices) continue;
          if (!(v >= 0 && v < static_cast<double>(vertices)) || v != std::floor(v))
            bad("face " + std::to_string(i) + " uses vertex " + std::to_string(v) + " of " +
                std::to_string(vertices));
          face.push_back(static_cast<int>(v));
        }
        if (indices) mesh.faces.push_back(std::move(face));
      }
      if (is_vertex) mesh.points.push_back(point);
    }
  }
  return mesh;
}

void check_stl(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  char head[84] = {};
  in.read(head, sizeof head);
  const std::streamsize got = in.gcount();
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) throw InputError(path.string() + ": cannot tell the file's size (" + ec.message() + ")");
  // ASCII STL begins with "solid" and holds "facet"; binary files may begin with "solid" too
  // (a common exporter bug), so the word alone does not decide.
  std::string start(head, static_cast<std::size_t>(got));
  std::size_t first = start.find_first_not_of(" \t\r\n");
  const bool says_solid = first != std::string::npos && start.compare(first, 5, "solid") == 0;
  std::uint32_t count = 0;
  if (got == 84) std::memcpy(&count, head + 80, 4);
  const bool fits_binary = got == 84 && size == 84 + 50ull * count;
  if (says_solid && !fits_binary) return;  // ASCII: VTK parses it and reports what it cannot
  if (got < 84)
    throw InputError(path.string() + ": too short for an STL file (" + std::to_string(size) +
                     " bytes)");
  if (size < 84 + 50ull * count)
    throw InputError(path.string() + ": the binary STL declares " + std::to_string(count) +
                     " triangles (" + std::to_string(84 + 50ull * count) + " bytes) but holds " +
                     std::to_string(size) + " bytes: it is truncated or not an STL file");
}

void check_cell_ids(const fs::path& path, vtkDataObject* data) {
  auto check = [&](vtkCellArray* cells, vtkIdType points) {
    if (!cells) return;
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    vtkIdType cell = 0;
    for (cells->InitTraversal(); cells->GetNextCell(n, ids); ++cell)
      for (vtkIdType k = 0; k < n; ++k)
        if (ids[k] < 0 || ids[k] >= points)
          throw InputError(path.string() + ": cell " + std::to_string(cell) + " uses point " +
                           std::to_string(ids[k]) + " but the file has " + std::to_string(points) +
                           " points (indices are 0-based in VTK files, 1-based in OBJ); the file "
                           "is damaged: export it again");
  };
  if (auto* poly = vtkPolyData::SafeDownCast(data)) {
    const vtkIdType n = poly->GetNumberOfPoints();
    check(poly->GetVerts(), n);
    check(poly->GetLines(), n);
    check(poly->GetPolys(), n);
    check(poly->GetStrips(), n);
  } else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) {
    check(grid->GetCells(), grid->GetNumberOfPoints());
  }
}

}  // namespace rvmedial::io::detail
