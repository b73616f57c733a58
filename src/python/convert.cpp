#include "python/convert.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace rvmedial::python {

namespace {

template <typename T, typename Source>
py::array_t<T> array(const Source* data, std::size_t tuples, int components) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(tuples)};
  if (components != 1) shape.push_back(components);
  py::array_t<T> out(shape);
  T* to = out.mutable_data();
  const std::size_t n = tuples * static_cast<std::size_t>(components);
  for (std::size_t i = 0; i < n; ++i) to[i] = static_cast<T>(data[i]);
  return out;
}

// An array as its file stores it: Int32, Float32 or Float64 (io::NamedArray's flags).
py::array typed(const std::vector<double>& values, int components, bool integer, bool single) {
  const std::size_t tuples = components > 0 ? values.size() / components : 0;
  if (integer) return array<std::int32_t>(values.data(), tuples, components);
  if (single) return array<float>(values.data(), tuples, components);
  return array<double>(values.data(), tuples, components);
}

py::array_t<double> points_of(const RowMatrix3d& p) {
  return array<double>(p.data(), static_cast<std::size_t>(p.rows()), 3);
}

py::list lines_of(const std::vector<std::vector<int>>& lines) {
  py::list out;
  for (const auto& l : lines) out.append(array<std::int32_t>(l.data(), l.size(), 1));
  return out;
}

}  // namespace

py::object to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::dict to_python(const io::PolyDataContent& c) {
  py::dict out, point_data, cell_data;
  out["points"] = points_of(c.mesh.vertices);
  out["triangles"] = array<std::int32_t>(c.mesh.triangles.data(),
                                         static_cast<std::size_t>(c.mesh.triangles.rows()), 3);
  out["verts"] = array<std::int32_t>(c.verts.data(), c.verts.size(), 1);
  out["lines"] = lines_of(c.lines);
  for (const auto& a : c.point_data)
    point_data[a.name.c_str()] = typed(a.values, a.components, a.integer, a.single);
  if (c.normals.rows() > 0) point_data["Normals"] = points_of(c.normals);
  for (const auto& a : c.cell_data)
    cell_data[a.name.c_str()] = typed(a.values, a.components, a.integer, a.single);
  out["point_data"] = point_data;
  out["cell_data"] = cell_data;
  return out;
}

py::dict to_python(const io::VtpData& d) {
  py::dict out, point_data, cell_data;
  out["points"] = points_of(d.points);
  std::vector<std::int32_t> tris;
  tris.reserve(3 * d.polys.size());
  for (const auto& p : d.polys) {
    if (p.size() != 3)
      throw InputError("a polygon of " + std::to_string(p.size()) +
                       " points: rvmedial's files hold triangles only");
    tris.insert(tris.end(), p.begin(), p.end());
  }
  out["triangles"] = array<std::int32_t>(tris.data(), d.polys.size(), 3);
  std::vector<int> verts;
  for (const auto& v : d.verts) verts.insert(verts.end(), v.begin(), v.end());
  out["verts"] = array<std::int32_t>(verts.data(), verts.size(), 1);
  out["lines"] = lines_of(d.lines);
  for (const auto& [name, a] : d.point_data)
    point_data[name.c_str()] = typed(a.values, a.components, a.integer, a.single);
  for (const auto& [name, a] : d.cell_data)
    cell_data[name.c_str()] = typed(a.values, a.components, a.integer, a.single);
  out["point_data"] = point_data;
  out["cell_data"] = cell_data;
  return out;
}

}  // namespace rvmedial::python
