// A phase's meshes for the report's viewer: read from the run's .vtp files, simplified by
// vertex clustering (report/clustering.hpp), quantised and base64-encoded.
#include "report/viewer_mesh.hpp"

#include <vtkBase64Utilities.h>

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

// A .vtp file as the content the writers made of it: polygons as triangle fans, a vertex
// cell of several points as one per point; each cell array's value goes to every cell made
// of the file's cell. (rvmedial writes triangles and single vertices: then nothing changes.)
io::PolyDataContent as_content(io::VtpData&& d) {
  io::PolyDataContent c;
  std::vector<std::size_t> from;  // per content cell: the file's cell
  std::size_t cell = 0;
  for (const auto& v : d.verts) {
    for (int p : v) {
      c.verts.push_back(p);
      from.push_back(cell);
    }
    ++cell;
  }
  for (auto& l : d.lines) {
    c.lines.push_back(std::move(l));
    from.push_back(cell++);
  }
  std::vector<std::array<int, 3>> triangles;
  for (const auto& p : d.polys) {
    for (std::size_t k = 2; k < p.size(); ++k) {
      triangles.push_back({p[0], p[k - 1], p[k]});
      from.push_back(cell);
    }
    ++cell;
  }
  c.mesh.vertices = std::move(d.points);
  c.mesh.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      c.mesh.triangles(static_cast<Eigen::Index>(t), k) = triangles[t][static_cast<std::size_t>(k)];
  for (auto& [name, a] : d.point_data)
    c.point_data.push_back({name, std::move(a.values), a.components});
  for (const auto& [name, a] : d.cell_data) {
    io::NamedArray out{name, {}, a.components};
    const auto n = static_cast<std::size_t>(a.components);
    if (a.values.size() == n * cell + n * d.strips.size()) {
      out.values.reserve(n * from.size());
      for (std::size_t f : from)
        out.values.insert(out.values.end(), a.values.begin() + static_cast<std::ptrdiff_t>(n * f),
                          a.values.begin() + static_cast<std::ptrdiff_t>(n * (f + 1)));
    } else {
      out.values = a.values;  // the wrong size: array_of says so
    }
    c.cell_data.push_back(std::move(out));
  }
  return c;
}

// One value per point or cell (`count` of them) of the array `name`.
const std::vector<double>& array_of(const std::vector<io::NamedArray>& arrays,
                                    const std::string& name, std::size_t count,
                                    const std::filesystem::path& file) {
  const auto it = std::find_if(arrays.begin(), arrays.end(),
                               [&](const io::NamedArray& a) { return a.name == name; });
  if (it == arrays.end())
    throw InputError(file.string() + ": has no array '" + name +
                     "' (not written by this version of rvmedial? run it again)");
  if (it->components != 1 || it->values.size() != count)
    throw InputError(file.string() + ": its array '" + name + "' has " +
                     std::to_string(it->values.size()) + " values for " + std::to_string(count) +
                     " (a damaged file? run again)");
  return it->values;
}

std::size_t cell_count(const io::PolyDataContent& c) {
  return c.verts.size() + c.lines.size() + static_cast<std::size_t>(c.mesh.triangles.rows());
}

}  // namespace

ViewerPhase viewer_phase(const std::filesystem::path& dir, double surface_cell_mm,
                         double medial_cell_mm) {
  auto read = [&](const char* name) {
    const std::filesystem::path file = dir / name;
    io::VtpData d = io::read_vtp(file);
    check_cells(d, file);
    return as_content(std::move(d));
  };
  return viewer_phase(read("surface.vtp"), read("medial.vtp"), read("scaffold.vtp"),
                      surface_cell_mm, medial_cell_mm, dir);
}

ViewerPhase viewer_phase(const io::PolyDataContent& surface, const io::PolyDataContent& medial,
                         const io::PolyDataContent& scaffold, double surface_cell_mm,
                         double medial_cell_mm, const std::filesystem::path& dir) {
  ViewerPhase out;
  {
    const RowMatrix3d& points = surface.mesh.vertices;
    const RowMatrix3i& triangles = surface.mesh.triangles;
    const std::vector<double>& region = array_of(
        surface.point_data, "region", static_cast<std::size_t>(points.rows()), dir / "surface.vtp");
    // A triangle's region: the one most of its corners have (the first corner's on a tie).
    std::vector<double> value(static_cast<std::size_t>(triangles.rows()));
    for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
      const double a = region[static_cast<std::size_t>(triangles(t, 0))],
                   b = region[static_cast<std::size_t>(triangles(t, 1))],
                   c = region[static_cast<std::size_t>(triangles(t, 2))];
      value[static_cast<std::size_t>(t)] = (b == c && a != b) ? b : a;
    }
    out.surface = cluster_vertices(surface.mesh, {{"region", value}}, surface_cell_mm);
    if (points.rows() > 0)
      for (int k = 0; k < 3; ++k) {
        out.bounds[static_cast<std::size_t>(k)] = points.col(k).minCoeff();
        out.bounds[static_cast<std::size_t>(k) + 3] = points.col(k).maxCoeff();
      }
  }
  {
    const std::filesystem::path file = dir / "medial.vtp";
    const RowMatrix3i& triangles = medial.mesh.triangles;
    const auto points = static_cast<std::size_t>(medial.mesh.vertices.rows());
    const std::vector<double>& radius = array_of(medial.point_data, "radius", points, file);
    const std::vector<double>& curvature =
        array_of(medial.point_data, "gaussian_curvature", points, file);
    const std::vector<double>& piece =
        array_of(medial.cell_data, "tracked_piece", cell_count(medial), file);
    const std::size_t first = medial.verts.size() + medial.lines.size();
    const auto nt = static_cast<std::size_t>(triangles.rows());
    std::vector<double> r(nt), k(nt), id(nt);
    for (std::size_t t = 0; t < nt; ++t) {
      for (int c = 0; c < 3; ++c) {
        const auto v = static_cast<std::size_t>(triangles(static_cast<Eigen::Index>(t), c));
        r[t] += radius[v] / 3;
        k[t] += curvature[v] / 3;
      }
      id[t] = piece[first + t];
    }
    out.medial = cluster_vertices(medial.mesh, {{"piece", id}, {"radius", r}, {"curvature", k}},
                                  medial_cell_mm);
  }
  {
    const RowMatrix3d& points = scaffold.mesh.vertices;
    const std::vector<double>& kind =
        array_of(scaffold.cell_data, "kind", cell_count(scaffold), dir / "scaffold.vtp");
    for (std::size_t v = 0; v < scaffold.verts.size(); ++v) {
      for (int k = 0; k < 3; ++k)
        out.points.push_back(static_cast<float>(points(scaffold.verts[v], k)));
      out.point_kind.push_back(static_cast<std::uint8_t>(kind[v]));
    }
    for (std::size_t l = 0; l < scaffold.lines.size(); ++l)
      for (std::size_t s = 1; s < scaffold.lines[l].size(); ++s) {
        for (int e : {scaffold.lines[l][s - 1], scaffold.lines[l][s]})
          for (int k = 0; k < 3; ++k) out.segments.push_back(static_cast<float>(points(e, k)));
        out.segment_kind.push_back(static_cast<std::uint8_t>(kind[scaffold.verts.size() + l]));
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
