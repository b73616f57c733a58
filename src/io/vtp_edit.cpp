#include "io/vtp_edit.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkErrorCode.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_detail.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

namespace {

void map_array(vtkDataSetAttributes* data, const std::string& from, const std::string& to,
               const std::vector<int>& lookup) {
  vtkDataArray* source = data->GetArray(from.c_str());
  if (!source) return;
  vtkNew<vtkIntArray> out;
  out->SetName(to.c_str());
  out->SetNumberOfTuples(source->GetNumberOfTuples());
  for (vtkIdType i = 0; i < source->GetNumberOfTuples(); ++i) {
    const auto k = static_cast<long long>(source->GetComponent(i, 0));
    out->SetValue(i, k >= 0 && k < static_cast<long long>(lookup.size())
                         ? lookup[static_cast<std::size_t>(k)]
                         : -1);
  }
  data->RemoveArray(to.c_str());
  data->AddArray(out);
}

}  // namespace

VtpMesh read_vtp_mesh(const fs::path& path, const std::string& point_array) {
  vtkSmartPointer<vtkPolyData> poly = detail::read_polydata(path);
  vtkDataArray* array = poly->GetPointData()->GetArray(point_array.c_str());
  if (!array)
    throw InputError(path.string() + ": has no point array '" + point_array +
                     "'; delete the phase folder to compute it again");
  VtpMesh out;
  const vtkIdType n = poly->GetNumberOfPoints();
  out.mesh.vertices.resize(n, 3);
  out.values.resize(static_cast<std::size_t>(n));
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    out.mesh.vertices.row(i) << p[0], p[1], p[2];
    out.values[static_cast<std::size_t>(i)] = array->GetComponent(i, 0);
  }
  vtkCellArray* polys = poly->GetPolys();
  out.mesh.triangles.resize(polys->GetNumberOfCells(), 3);
  vtkNew<vtkIdList> ids;
  polys->InitTraversal();
  for (Eigen::Index t = 0; polys->GetNextCell(ids); ++t) {
    if (ids->GetNumberOfIds() != 3)
      throw InputError(path.string() + ": a polygon that is not a triangle");
    for (int k = 0; k < 3; ++k) out.mesh.triangles(t, k) = static_cast<int>(ids->GetId(k));
  }
  return out;
}

VtpData read_vtp(const fs::path& path) {
  vtkSmartPointer<vtkPolyData> poly = detail::read_polydata(path);
  VtpData out;
  const vtkIdType n = poly->GetNumberOfPoints();
  out.points.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    out.points.row(i) << p[0], p[1], p[2];
  }
  auto cells = [](vtkCellArray* a, std::vector<std::vector<int>>& to) {
    if (!a) return;
    vtkNew<vtkIdList> ids;
    for (a->InitTraversal(); a->GetNextCell(ids);) {
      std::vector<int> c(static_cast<std::size_t>(ids->GetNumberOfIds()));
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
        c[static_cast<std::size_t>(k)] = static_cast<int>(ids->GetId(k));
      to.push_back(std::move(c));
    }
  };
  cells(poly->GetVerts(), out.verts);
  cells(poly->GetLines(), out.lines);
  cells(poly->GetPolys(), out.polys);
  cells(poly->GetStrips(), out.strips);
  auto arrays = [](vtkFieldData* data, std::map<std::string, VtpData::Array>& to) {
    for (int i = 0; i < data->GetNumberOfArrays(); ++i) {
      vtkDataArray* a = data->GetArray(i);
      if (!a || !a->GetName()) continue;
      VtpData::Array& v = to[a->GetName()];
      v.components = a->GetNumberOfComponents();
      const int type = a->GetDataType();
      v.integer = type != VTK_FLOAT && type != VTK_DOUBLE;
      v.single = type == VTK_FLOAT;
      v.values.resize(static_cast<std::size_t>(a->GetNumberOfTuples() * v.components));
      for (vtkIdType t = 0; t < a->GetNumberOfTuples(); ++t)
        for (int c = 0; c < v.components; ++c)
          v.values[static_cast<std::size_t>(t * v.components + c)] = a->GetComponent(t, c);
    }
  };
  arrays(poly->GetPointData(), out.point_data);
  arrays(poly->GetCellData(), out.cell_data);
  return out;
}

void map_vtp_array(const fs::path& path, const std::string& from, const std::string& to,
                   const std::vector<int>& lookup) {
  vtkSmartPointer<vtkPolyData> poly = detail::read_polydata(path);
  map_array(poly->GetPointData(), from, to, lookup);
  map_array(poly->GetCellData(), from, to, lookup);
  detail::write_polydata(poly, path);
}

namespace detail {

vtkSmartPointer<vtkPolyData> read_polydata(const fs::path& path) {
  if (!fs::exists(path)) throw InputError(path.string() + ": no such file");
  vtkNew<vtkXMLPolyDataReader> reader;
  VtkErrorTrap trap(reader);
  reader->SetFileName(path.string().c_str());
  reader->Update();
  if (trap.failed)
    throw InputError(path.string() + ": cannot read VTK PolyData (" + trap.text() + ")");
  return reader->GetOutput();
}

void write_polydata(vtkPolyData* poly, const fs::path& path) {
  write_atomically(path, [&](const fs::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    VtkErrorTrap trap(writer);
    writer->SetFileName(tmp.string().c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    // LZ4 (VTK's, read by ParaView and Slicer alike): zlib even at its fastest level took
    // 8 % of a heart phase's CPU time. Raw (not base64) LZ4 files are as small as base64
    // zlib ones were.
    writer->SetCompressorTypeToLZ4();
    writer->EncodeAppendedDataOff();  // raw bytes: base64 would add a third, and its time
    // Compressed in 256 KiB blocks, not VTK's 32 KiB: each block is its own write to the
    // file, and a heart phase's medial.vtp took 19 ms to write in small ones, 10 in these
    // (with 32-bit cells), at the same size.
    writer->SetBlockSize(std::size_t{1} << 18);
    // The error code too: a full disk is vtkErrorCode::OutOfDiskSpaceError, which some
    // writer paths set without an error event.
    if (writer->Write() != 1 || trap.failed || writer->GetErrorCode() != 0)
      throw OutputError(path.string() + ": cannot write VTK PolyData (" +
                        (!trap.failed ? std::string(vtkErrorCode::GetStringFromErrorCode(
                                            static_cast<unsigned long>(writer->GetErrorCode())))
                                      : trap.text()) +
                        "; disk full or no permission?)");
  });
}

}  // namespace detail

}  // namespace rvmedial::io
