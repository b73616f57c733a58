// A phase's meshes for the report's viewer: read from the run's .vtp files, simplified by
// VTK's vertex clustering, quantised and base64-encoded.
#include "report/viewer_mesh.hpp"

#include <vtkBase64Utilities.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkQuadricClustering.h>
#include <vtkSmartPointer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "core/error.hpp"
#include "io/vtp_edit.hpp"

namespace rvmedial::report_detail {

namespace {

template <class T>
std::string base64(const std::vector<T>& v) {
  if (v.empty()) return {};
  const auto n = static_cast<unsigned long>(v.size() * sizeof(T));
  std::string out(4 * ((n + 2) / 3) + 4, '\0');
  const unsigned long written =
      vtkBase64Utilities::Encode(reinterpret_cast<const unsigned char*>(v.data()), n,
                                 reinterpret_cast<unsigned char*>(out.data()), 0);
  out.resize(written);
  return out;
}

std::vector<std::uint16_t> quantise(const std::vector<float>& xyz, const Bounds& b) {
  std::vector<std::uint16_t> q(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    const std::size_t k = i % 3;
    const double extent = b[k + 3] - b[k];
    const double t = extent > 0 ? (xyz[i] - b[k]) / extent : 0;
    q[i] = static_cast<std::uint16_t>(std::lround(std::clamp(t, 0.0, 1.0) * 65535));
  }
  return q;
}

// Triangles with one value per triangle for each of `arrays`, simplified by vertex clustering
// on cells of `cell_mm`; each output triangle keeps the values of one input triangle it
// comes from (vtkQuadricClustering's CopyCellData).
Part simplify(const RowMatrix3d& points, const std::vector<std::array<int, 3>>& triangles,
              const std::vector<std::pair<std::string, std::vector<double>>>& arrays,
              double cell_mm) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    pts->SetPoint(i, points(i, 0), points(i, 1), points(i, 2));
  vtkNew<vtkCellArray> polys;
  for (const auto& t : triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  vtkNew<vtkPolyData> in;
  in->SetPoints(pts);
  in->SetPolys(polys);
  for (const auto& [name, values] : arrays) {
    vtkNew<vtkFloatArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
    for (std::size_t k = 0; k < values.size(); ++k)
      a->SetValue(static_cast<vtkIdType>(k), static_cast<float>(values[k]));
    in->GetCellData()->AddArray(a);
  }
  Part out;
  if (triangles.empty()) return out;
  double b[6];
  in->GetBounds(b);
  vtkNew<vtkQuadricClustering> cluster;
  cluster->SetInputData(in);
  cluster->SetNumberOfDivisions(std::max(1, static_cast<int>(std::ceil((b[1] - b[0]) / cell_mm))),
                                std::max(1, static_cast<int>(std::ceil((b[3] - b[2]) / cell_mm))),
                                std::max(1, static_cast<int>(std::ceil((b[5] - b[4]) / cell_mm))));
  cluster->CopyCellDataOn();
  cluster->UseInputPointsOff();
  cluster->Update();
  vtkPolyData* o = cluster->GetOutput();
  out.positions.resize(3 * static_cast<std::size_t>(o->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < o->GetNumberOfPoints(); ++i) {
    double p[3];
    o->GetPoint(i, p);
    for (int k = 0; k < 3; ++k)
      out.positions[3 * static_cast<std::size_t>(i) + k] = static_cast<float>(p[k]);
  }
  vtkCellArray* cells = o->GetPolys();
  const vtkIdType first =
      o->GetNumberOfVerts() + o->GetNumberOfLines();  // cell data runs over all cells
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  vtkIdType c = 0;
  std::vector<vtkIdType> kept;
  for (cells->InitTraversal(); cells->GetNextCell(n, ids); ++c) {
    if (n != 3) continue;
    for (int k = 0; k < 3; ++k) out.triangles.push_back(static_cast<std::uint32_t>(ids[k]));
    kept.push_back(first + c);
  }
  for (const auto& [name, values] : arrays) {
    vtkDataArray* a = o->GetCellData()->GetArray(name.c_str());
    std::vector<float>& v = out.values[name];
    v.reserve(kept.size());
    for (vtkIdType cell : kept) v.push_back(a ? static_cast<float>(a->GetTuple1(cell)) : 0.0f);
  }
  return out;
}

// The file's cells all index its points; throws InputError naming the file otherwise (a
// damaged or foreign file must not be read out of bounds).
void check_cells(const io::VtpData& d, const std::filesystem::path& file) {
  const auto n = d.points.rows();
  for (const auto* kind : {&d.verts, &d.lines, &d.polys, &d.strips})
    for (const auto& cell : *kind)
      for (int v : cell)
        if (v < 0 || v >= n)
          throw InputError(file.string() + ": a cell refers to point " + std::to_string(v) +
                           " of " + std::to_string(n) + " (a damaged file? run again)");
}

std::size_t cell_count(const io::VtpData& d) {
  return d.verts.size() + d.lines.size() + d.polys.size() + d.strips.size();
}

// The polygons of a .vtp as triangles (fans), and which cell each came from.
std::vector<std::array<int, 3>> fan_triangles(const io::VtpData& d,
                                              std::vector<std::size_t>* cell) {
  std::vector<std::array<int, 3>> out;
  const std::size_t first = d.verts.size() + d.lines.size();
  for (std::size_t p = 0; p < d.polys.size(); ++p)
    for (std::size_t k = 2; k < d.polys[p].size(); ++k) {
      out.push_back({d.polys[p][0], d.polys[p][k - 1], d.polys[p][k]});
      if (cell) cell->push_back(first + p);
    }
  return out;
}

// One value per point or cell (`count` of them) of the array `name`.
const std::vector<double>& array_of(const std::map<std::string, io::VtpData::Array>& arrays,
                                    const std::string& name, std::size_t count,
                                    const std::filesystem::path& file) {
  const auto it = arrays.find(name);
  if (it == arrays.end())
    throw InputError(file.string() + ": has no array '" + name +
                     "' (not written by this version of rvmedial? run it again)");
  if (it->second.components != 1 || it->second.values.size() != count)
    throw InputError(file.string() + ": its array '" + name + "' has " +
                     std::to_string(it->second.values.size()) + " values for " +
                     std::to_string(count) + " (a damaged file? run again)");
  return it->second.values;
}

}  // namespace

ViewerPhase viewer_phase(const std::filesystem::path& dir, double surface_cell_mm,
                         double medial_cell_mm) {
  ViewerPhase out;
  {
    const std::filesystem::path file = dir / "surface.vtp";
    const io::VtpData d = io::read_vtp(file);
    check_cells(d, file);
    const std::vector<double>& region =
        array_of(d.point_data, "region", static_cast<std::size_t>(d.points.rows()), file);
    const auto triangles = fan_triangles(d, nullptr);
    // A triangle's region: the one most of its corners have (the first corner's on a tie).
    std::vector<double> value(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      const double a = region[static_cast<std::size_t>(triangles[t][0])],
                   b = region[static_cast<std::size_t>(triangles[t][1])],
                   c = region[static_cast<std::size_t>(triangles[t][2])];
      value[t] = (b == c && a != b) ? b : a;
    }
    out.surface = simplify(d.points, triangles, {{"region", value}}, surface_cell_mm);
    for (int k = 0; k < 3; ++k) {
      out.bounds[static_cast<std::size_t>(k)] = d.points.col(k).minCoeff();
      out.bounds[static_cast<std::size_t>(k) + 3] = d.points.col(k).maxCoeff();
    }
  }
  {
    const std::filesystem::path file = dir / "medial.vtp";
    const io::VtpData d = io::read_vtp(file);
    check_cells(d, file);
    std::vector<std::size_t> cell;
    const auto triangles = fan_triangles(d, &cell);
    const auto points = static_cast<std::size_t>(d.points.rows());
    const std::vector<double>& radius = array_of(d.point_data, "radius", points, file);
    const std::vector<double>& curvature =
        array_of(d.point_data, "gaussian_curvature", points, file);
    const std::vector<double>& piece = array_of(d.cell_data, "tracked_piece", cell_count(d), file);
    std::vector<double> r(triangles.size()), k(triangles.size()), id(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      for (int c = 0; c < 3; ++c) {
        r[t] += radius[static_cast<std::size_t>(triangles[t][static_cast<std::size_t>(c)])] / 3;
        k[t] += curvature[static_cast<std::size_t>(triangles[t][static_cast<std::size_t>(c)])] / 3;
      }
      id[t] = piece[cell[t]];
    }
    out.medial = simplify(d.points, triangles, {{"piece", id}, {"radius", r}, {"curvature", k}},
                          medial_cell_mm);
  }
  {
    const std::filesystem::path file = dir / "scaffold.vtp";
    const io::VtpData d = io::read_vtp(file);
    check_cells(d, file);
    const std::vector<double>& kind = array_of(d.cell_data, "kind", cell_count(d), file);
    for (std::size_t v = 0; v < d.verts.size(); ++v)
      for (int p : d.verts[v]) {
        for (int k = 0; k < 3; ++k) out.points.push_back(static_cast<float>(d.points(p, k)));
        out.point_kind.push_back(static_cast<std::uint8_t>(kind[v]));
      }
    for (std::size_t l = 0; l < d.lines.size(); ++l)
      for (std::size_t s = 1; s < d.lines[l].size(); ++s) {
        for (int e : {d.lines[l][s - 1], d.lines[l][s]})
          for (int k = 0; k < 3; ++k) out.segments.push_back(static_cast<float>(d.points(e, k)));
        out.segment_kind.push_back(static_cast<std::uint8_t>(kind[d.verts.size() + l]));
      }
  }
  return out;
}

nlohmann::json encode(const ViewerPhase& p, const Bounds& bounds) {
  auto part = [&](const Part& m, const std::vector<std::string>& float_arrays,
                  const std::vector<std::string>& int_arrays) {
    const bool small = m.positions.size() / 3 < 65536;
    nlohmann::json j = {{"positions", base64(quantise(m.positions, bounds))},
                        {"index_bits", small ? 16 : 32}};
    if (small)
      j["triangles"] = base64(std::vector<std::uint16_t>(m.triangles.begin(), m.triangles.end()));
    else
      j["triangles"] = base64(m.triangles);
    for (const std::string& name : float_arrays) j[name] = base64(m.values.at(name));
    for (const std::string& name : int_arrays) {
      const std::vector<float>& v = m.values.at(name);
      std::vector<std::int32_t> ids(v.size());
      for (std::size_t k = 0; k < v.size(); ++k)
        ids[k] = static_cast<std::int32_t>(std::lround(v[k]));
      j[name] = base64(ids);
    }
    return j;
  };
  return {{"surface", part(p.surface, {}, {"region"})},
          {"medial", part(p.medial, {"radius", "curvature"}, {"piece"})},
          {"curves",
           {{"positions", base64(quantise(p.segments, bounds))}, {"kind", base64(p.segment_kind)}}},
          {"points",
           {{"positions", base64(quantise(p.points, bounds))}, {"kind", base64(p.point_kind)}}}};
}

}  // namespace rvmedial::report_detail
