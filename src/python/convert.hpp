// The Python module's conversions: the library's plain structs to numpy arrays and dicts,
// copied (the library frees its own), with the dtypes the .vtp files store (Int32, Float32,
// Float64), so that a result computed in Python equals the same file read back to the bit.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include "io/mesh_io.hpp"
#include "io/vtp_edit.hpp"

namespace rvmedial::python {

namespace py = pybind11;

// A JSON value as Python objects (through Python's json module, so that numbers come back as
// Python's own reading of report.json would give them).
py::object to_python(const nlohmann::json& j);

// A mesh as a dict: points (n, 3) float64, triangles (m, 3) int32, verts (k,) int32, lines
// (list of int32 arrays), point_data and cell_data (name -> array, (n,) or (n, components);
// the point normals as point_data["Normals"], as VTK reads them).
py::dict to_python(const io::PolyDataContent& content);
py::dict to_python(const io::VtpData& data);

}  // namespace rvmedial::python
