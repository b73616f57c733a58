#include "io/mesh_io.hpp"

#include <vtkAbstractPolyDataReader.h>
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCleanPolyData.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericDataObjectReader.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkTypeInt32Array.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/file_names.hpp"
#include "io/mesh_checks.hpp"
#include "io/modules.hpp"
#include "io/vtk_detail.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;
using detail::VtkErrorTrap;

namespace {

// Runs `reader` on `path`; InputError with VTK's message when it reports an error.
template <typename Reader>
vtkSmartPointer<vtkDataObject> run_reader(Reader* reader, const fs::path& path) {
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.string().c_str());
  reader->Update();
  if (trap.failed) {
    throw InputError(path.string() + ": unreadable or truncated mesh file (VTK: " + trap.text() +
                     ")");
  }
  return reader->GetOutputDataObject(0);
}

// PLY through our own reader (io/mesh_checks.hpp), as VTK PolyData for the steps after it.
vtkSmartPointer<vtkDataObject> ply_polydata(const fs::path& path) {
  const detail::PlyMesh m = detail::read_ply(path);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(static_cast<vtkIdType>(m.points.size()));
  for (std::size_t i = 0; i < m.points.size(); ++i)
    points->SetPoint(static_cast<vtkIdType>(i), m.points[i].data());
  vtkNew<vtkCellArray> polys;
  for (const auto& f : m.faces) {
    const std::vector<vtkIdType> ids(f.begin(), f.end());
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(points);
  poly->SetPolys(polys);
  return poly;
}

template <typename Reader>
vtkSmartPointer<vtkDataObject> run_reader(const fs::path& path) {
  vtkNew<Reader> reader;
  return run_reader(reader.Get(), path);
}

// VTK's STL or OBJ reader, from the module that holds them (src/io/mesh_module.cpp).
vtkSmartPointer<vtkDataObject> run_module_reader(const char* format, const fs::path& path) {
  static auto* const new_reader = reinterpret_cast<vtkAbstractPolyDataReader* (*)(const char*)>(
      module_symbol(Module::kMeshIo, "rvmedial_new_mesh_reader"));
  if (!new_reader)
    throw InputError(path.string() +
                     ": cannot read STL or OBJ files, librvmedial_meshio.so is missing (rebuild, "
                     "or keep it next to the rvmedial executable)");
  vtkSmartPointer<vtkAbstractPolyDataReader> reader;
  reader.TakeReference(new_reader(format));
  return run_reader(reader.Get(), path);
}

vtkSmartPointer<vtkDataObject> read_any(const fs::path& path, const std::string& name) {
  if (ends_with(name, ".stl")) return run_module_reader("stl", path);
  if (ends_with(name, ".obj")) return run_module_reader("obj", path);
  if (ends_with(name, ".ply")) return ply_polydata(path);
  if (ends_with(name, ".vtp")) return run_reader<vtkXMLPolyDataReader>(path);
  if (ends_with(name, ".vtk")) return run_reader<vtkGenericDataObjectReader>(path);
  throw InputError(path.string() + ": unknown mesh format (expected .stl, .obj, .ply, .vtk, .vtp)");
}

}  // namespace

void silence_vtk_output() {
  // Not GlobalWarningDisplayOff(): with it VTK's error macros skip the error events too, and
  // the readers' and writers' VtkErrorTraps would never fire. The output window drops the
  // text instead; the events still reach the traps.
  vtkOutputWindow::GetInstance()->SetDisplayMode(vtkOutputWindow::NEVER);
}

bool is_mesh_path(const fs::path& path) {
  const std::string name = lower_file_name(path);
  for (const char* ext : {".stl", ".obj", ".ply", ".vtk", ".vtp"})
    if (ends_with(name, ext)) return true;
  return false;
}

TriangleMesh read_mesh(const fs::path& path, const MeshReadParams& params,
                       std::vector<int>* cell_values) {
  if (!fs::exists(path)) throw InputError(path.string() + ": no such file");
  if (fs::is_directory(path)) throw InputError(path.string() + ": is a folder, not a mesh file");
  const std::string name = lower_file_name(path);

  if (ends_with(name, ".stl")) detail::check_stl(path);
  auto data = read_any(path, name);
  detail::check_cell_ids(path, data);
  vtkSmartPointer<vtkPolyData> poly = vtkPolyData::SafeDownCast(data);
  if (!poly) {
    auto ds = vtkDataSet::SafeDownCast(data);
    if (!ds) throw InputError(path.string() + ": holds no surface or volume mesh");
    vtkNew<vtkDataSetSurfaceFilter> surf;
    surf->SetInputData(ds);
    surf->Update();
    poly = surf->GetOutput();
  }
  for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
    double p[3];
    poly->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(path.string() + ": point " + std::to_string(i) +
                       " has a non-finite (NaN or infinite) coordinate; fix or re-export the mesh");
  }
  vtkNew<vtkTriangleFilter> tri;
  tri->SetInputData(poly);
  tri->PassLinesOff();
  tri->PassVertsOff();
  vtkNew<vtkCleanPolyData> clean;  // merges exactly coincident points (STL stores none shared)
  clean->SetInputConnection(tri->GetOutputPort());
  clean->SetTolerance(0.0);
  clean->PointMergingOn();
  clean->Update();
  vtkPolyData* out = clean->GetOutput();
  if (out->GetNumberOfPolys() == 0)
    throw InputError(path.string() + ": the file holds no triangles (is it a surface mesh?)");

  TriangleMesh mesh;
  mesh.vertices.resize(out->GetNumberOfPoints(), 3);
  const double sign = params.space == CoordinateSpace::RAS ? -1.0 : 1.0;
  for (vtkIdType i = 0; i < out->GetNumberOfPoints(); ++i) {
    double p[3];
    out->GetPoint(i, p);
    mesh.vertices.row(i) << sign * p[0], sign * p[1], p[2];
  }
  std::vector<std::array<int, 3>> tris;
  vtkCellArray* polys = out->GetPolys();
  vtkNew<vtkIdList> ids;
  // Cell data run over verts and lines before the polygons.
  vtkDataArray* values =
      params.cell_array.empty() ? nullptr : out->GetCellData()->GetArray(params.cell_array.c_str());
  vtkIdType cell = out->GetNumberOfVerts() + out->GetNumberOfLines() - 1;
  if (cell_values) cell_values->clear();
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    ++cell;
    if (ids->GetNumberOfIds() != 3) continue;
    const int a = static_cast<int>(ids->GetId(0)), b = static_cast<int>(ids->GetId(1)),
              c = static_cast<int>(ids->GetId(2));
    if (a == b || b == c || a == c) continue;  // collapsed by point merging
    tris.push_back({a, b, c});
    if (cell_values && values) {
      const double v = values->GetComponent(cell, 0);
      cell_values->push_back(std::isfinite(v) ? static_cast<int>(std::lround(v)) : -1);
    }
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t t = 0; t < tris.size(); ++t)
    mesh.triangles.row(static_cast<Eigen::Index>(t)) << tris[t][0], tris[t][1], tris[t][2];
  return mesh;
}

namespace {

// Doubles as they are (`values`, row-major tuples): the array reads them in place, with no
// copy (save = 1: VTK never frees them); for a writer that only reads them, while they live.
vtkSmartPointer<vtkDoubleArray> wrap_doubles(const double* values, vtkIdType tuples,
                                             int components) {
  auto arr = vtkSmartPointer<vtkDoubleArray>::New();
  arr->SetNumberOfComponents(components);
  if (tuples > 0) arr->SetArray(const_cast<double*>(values), tuples * components, 1);
  return arr;
}

vtkSmartPointer<vtkDataArray> to_vtk_array(const NamedArray& a) {
  const vtkIdType n = static_cast<vtkIdType>(a.values.size() / a.components);
  auto fill = [&](auto arr) {
    arr->SetName(a.name.c_str());
    arr->SetNumberOfComponents(a.components);
    arr->SetNumberOfTuples(n);
    std::copy(a.values.begin(), a.values.begin() + n * a.components, arr->GetPointer(0));
    return vtkSmartPointer<vtkDataArray>(arr);
  };
  if (a.integer) return fill(vtkSmartPointer<vtkIntArray>::New());
  if (a.single) return fill(vtkSmartPointer<vtkFloatArray>::New());
  // Not copied: a heart phase's medial.vtp holds 5 MB of doubles (points, radius,
  // curvature, smoothed positions), copied for the writer alone before.
  auto arr = wrap_doubles(a.values.data(), n, a.components);
  arr->SetName(a.name.c_str());
  return arr;
}

}  // namespace

void write_vtp(const PolyDataContent& content, const fs::path& path) {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  const RowMatrix3d& V = content.mesh.vertices;  // row-major x, y, z, as VTK's points
  points->SetData(wrap_doubles(V.data(), V.rows(), 3));
  // 32-bit cell storage: written as Int32 connectivity and offsets, a fifth fewer bytes to
  // compress than 64-bit ones (a heart phase's medial.vtp: 12.4 -> 9.8 MB before LZ4, about
  // 6.2 MB after either way); ParaView and Slicer read both.
  vtkNew<vtkCellArray> polys, verts, lines;
  for (vtkCellArray* cells : {polys.Get(), verts.Get(), lines.Get()}) cells->Use32BitStorage();
  // The triangles' connectivity is the row-major index array itself, wrapped in place (never
  // freed by VTK), and the offsets 0, 3, 6, ...: the same arrays InsertNextCell built one cell
  // at a time, for a heart phase's 162k cells of medial.vtp in 0.03 instead of 0.6 ms (1.5
  // instead of 3.9 ms where its memory is fresh, as in a run).
  static_assert(sizeof(int) == sizeof(vtkTypeInt32), "32-bit ints");
  const auto& T = content.mesh.triangles;
  {
    vtkNew<vtkTypeInt32Array> offsets, connectivity;
    if (T.rows() > 0) connectivity->SetArray(const_cast<int*>(T.data()), 3 * T.rows(), 1);
    offsets->SetNumberOfValues(T.rows() + 1);
    vtkTypeInt32* o = offsets->GetPointer(0);
    for (Eigen::Index t = 0; t <= T.rows(); ++t) o[t] = static_cast<vtkTypeInt32>(3 * t);
    polys->SetData(offsets, connectivity);
  }
  for (int v : content.verts) {
    const vtkIdType id = v;
    verts->InsertNextCell(1, &id);
  }
  for (const auto& line : content.lines) {
    const std::vector<vtkIdType> ids(line.begin(), line.end());
    lines->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  poly->SetPoints(points);
  poly->SetPolys(polys);
  if (!content.verts.empty()) poly->SetVerts(verts);
  if (!content.lines.empty()) poly->SetLines(lines);
  if (content.normals.rows() > 0) {
    auto n = wrap_doubles(content.normals.data(), content.normals.rows(), 3);
    n->SetName("Normals");
    poly->GetPointData()->SetNormals(n);
  }
  for (const auto& a : content.point_data) poly->GetPointData()->AddArray(to_vtk_array(a));
  for (const auto& a : content.cell_data) poly->GetCellData()->AddArray(to_vtk_array(a));

  detail::write_polydata(poly, path);
}

namespace {

std::vector<VtpArrayInfo> arrays_of(vtkFieldData* data) {
  std::vector<VtpArrayInfo> out;
  for (int i = 0; i < data->GetNumberOfArrays(); ++i) {
    vtkDataArray* a = data->GetArray(i);
    if (!a) continue;
    VtpArrayInfo info;
    info.name = a->GetName() ? a->GetName() : "";
    info.tuples = a->GetNumberOfTuples();
    double range[2] = {0, 0};
    if (info.tuples > 0) a->GetRange(range, 0);
    info.min = range[0];
    info.max = range[1];
    out.push_back(info);
  }
  return out;
}

const VtpArrayInfo* find_array(const std::vector<VtpArrayInfo>& v, const std::string& name) {
  for (const auto& a : v)
    if (a.name == name) return &a;
  return nullptr;
}

}  // namespace

const VtpArrayInfo* VtpInfo::point_array(const std::string& name) const {
  return find_array(point_data, name);
}
const VtpArrayInfo* VtpInfo::cell_array(const std::string& name) const {
  return find_array(cell_data, name);
}

VtpInfo inspect_vtp(const fs::path& path) {
  const vtkSmartPointer<vtkPolyData> poly = detail::read_polydata(path);
  VtpInfo info;
  info.points = poly->GetNumberOfPoints();
  info.verts = poly->GetNumberOfVerts();
  info.lines = poly->GetNumberOfLines();
  info.polys = poly->GetNumberOfPolys();
  info.point_data = arrays_of(poly->GetPointData());
  info.cell_data = arrays_of(poly->GetCellData());
  return info;
}

}  // namespace rvmedial::io
