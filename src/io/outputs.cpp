#include "io/outputs.hpp"

#include "core/error.hpp"
#include "io/json_io.hpp"

namespace rvmedial::io {

PolyDataContent surface_content(const Surface& s, std::vector<io::NamedArray> point_data) {
  io::PolyDataContent content;
  content.mesh = s.mesh;
  content.normals = s.normals;
  content.point_data = std::move(point_data);
  return content;
}

void write_surface(const Surface& s, const std::filesystem::path& path,
                   std::vector<io::NamedArray> point_data) {
  io::write_vtp(surface_content(s, std::move(point_data)), path);
}

namespace {

// The kind written for a curve: scaffold.vtp's cell kinds follow PointKind (rim 1, seam 2,
// A1A3 3, A1^4 4; cuts 5), not EdgeKind, whose seam is 3.
double curve_kind(EdgeKind k) {
  return static_cast<double>(k == EdgeKind::Seam ? PointKind::Seam : PointKind::Rim);
}

}  // namespace

PolyDataContent medial_content(const Scaffold& s, const CurvatureField& field,
                               const Partition* partition, const std::vector<int>* tracked,
                               const TriangleMesh* samples) {
  const MedialComplex& c = s.complex;
  const std::vector<int>& triangle_face = field.triangle_face;
  // The points are the ball centres, so that the file's (centre, radius) pairs are the medial
  // axis transform itself (each ball touches the samples it was built from); the smoothed
  // positions the curvature was measured on are a point array. Cells: isolated vertices
  // (vertex cells), bare edges (lines), then the polygons' triangles, so that the file alone
  // has the reported Euler characteristic and components.
  io::PolyDataContent content;
  TriangleMesh& mesh = content.mesh;
  mesh.vertices = c.vertices;
  mesh.triangles = field.mesh.triangles;
  content.verts = c.isolated_vertices;
  for (const auto& e : c.bare_edges) content.lines.push_back({e[0], e[1]});
  const std::size_t extra_cells = content.verts.size() + content.lines.size();
  std::vector<double> kind, sheet, cell_sheet(extra_cells, -1.0);
  kind.reserve(static_cast<std::size_t>(c.vertex_count()));
  sheet.reserve(static_cast<std::size_t>(c.vertex_count()));
  cell_sheet.reserve(extra_cells + triangle_face.size());
  for (int v = 0; v < c.vertex_count(); ++v) {
    kind.push_back(static_cast<double>(s.vertex_kind[static_cast<std::size_t>(v)]));
    sheet.push_back(s.vertex_sheet(v));
  }
  for (int f : triangle_face) cell_sheet.push_back(s.face_sheet[static_cast<std::size_t>(f)]);
  content.point_data.push_back({"radius", c.radius, 1, false});
  content.point_data.push_back({"kind", kind, 1, true});
  content.point_data.push_back({"sheet", sheet, 1, true});
  content.point_data.push_back({"gaussian_curvature", field.gaussian, 1, false});
  content.point_data.push_back(
      {"smoothed_position",
       std::vector<double>(field.mesh.vertices.data(),
                           field.mesh.vertices.data() + field.mesh.vertices.size()),
       3, false});
  if (partition) {
    std::vector<double> vertex_piece(static_cast<std::size_t>(c.vertex_count()), -1),
        cell_piece(extra_cells, -1.0);
    cell_piece.reserve(extra_cells + triangle_face.size());
    for (int f = c.face_count() - 1; f >= 0; --f)  // the first face's piece wins
      for (int k = c.face_offsets[static_cast<std::size_t>(f)];
           k < c.face_offsets[static_cast<std::size_t>(f) + 1]; ++k)
        vertex_piece[static_cast<std::size_t>(c.face_vertices[static_cast<std::size_t>(k)])] =
            partition->face_piece[static_cast<std::size_t>(f)];
    for (int f : triangle_face)
      cell_piece.push_back(partition->face_piece[static_cast<std::size_t>(f)]);
    content.point_data.push_back({"piece", vertex_piece, 1, true});
    content.cell_data.push_back({"piece", cell_piece, 1, true});
    if (tracked) {
      auto map = [&](std::vector<double> v) {
        for (double& x : v)
          x = x >= 0 && x < static_cast<double>(tracked->size())
                  ? (*tracked)[static_cast<std::size_t>(x)]
                  : -1;
        return v;
      };
      content.point_data.push_back({"tracked_piece", map(vertex_piece), 1, true});
      content.cell_data.push_back({"tracked_piece", map(cell_piece), 1, true});
    }
  }
  std::vector<double> cell_face(extra_cells, -1.0);
  cell_face.insert(cell_face.end(), triangle_face.begin(), triangle_face.end());
  content.cell_data.push_back({"face", cell_face, 1, true});
  content.cell_data.push_back({"sheet", cell_sheet, 1, true});
  if (samples) {
    std::vector<double> spoke[2];
    for (auto& sp : spoke) {
      sp.reserve(3 * (extra_cells + static_cast<std::size_t>(mesh.triangles.rows())));
      sp.assign(3 * extra_cells, 0.0);
    }
    for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
      const Eigen::RowVector3d centre =
          (c.vertices.row(mesh.triangles(t, 0)) + c.vertices.row(mesh.triangles(t, 1)) +
           c.vertices.row(mesh.triangles(t, 2))) /
          3;
      const auto& g =
          c.generators[static_cast<std::size_t>(triangle_face[static_cast<std::size_t>(t)])];
      for (int k = 0; k < 2; ++k) {
        const Eigen::RowVector3d d = samples->vertices.row(g[static_cast<std::size_t>(k)]) - centre;
        spoke[k].insert(spoke[k].end(), {d.x(), d.y(), d.z()});
      }
    }
    content.cell_data.push_back({"spoke_0", std::move(spoke[0]), 3, false, true});
    content.cell_data.push_back({"spoke_1", std::move(spoke[1]), 3, false, true});
  }
  return content;
}

PolyDataContent scaffold_content(const Scaffold& s, const Partition* partition) {
  const RowMatrix3d& at = s.complex.vertices;
  io::PolyDataContent content;
  std::vector<double> kind, curve, point, cut;
  for (std::size_t p = 0; p < s.points.size(); ++p) {
    content.verts.push_back(s.points[p].vertex);
    kind.push_back(static_cast<double>(s.points[p].kind));
    curve.push_back(-1);
    point.push_back(static_cast<double>(p));
    cut.push_back(-1);
  }
  for (std::size_t k = 0; k < s.curves.size(); ++k) {
    std::vector<int> line = s.curves[k].vertices;
    if (s.curves[k].closed) line.push_back(line.front());
    content.lines.push_back(std::move(line));
    kind.push_back(curve_kind(s.curves[k].kind));
    curve.push_back(static_cast<double>(k));
    point.push_back(-1);
    cut.push_back(-1);
  }
  if (partition)
    for (std::size_t k = 0; k < partition->cuts.size(); ++k) {
      content.lines.push_back(partition->cuts[k].vertices);
      kind.push_back(5);
      curve.push_back(-1);
      point.push_back(-1);
      cut.push_back(static_cast<double>(k));
    }
  // Only the medial-axis vertices the cells use (a few percent of them), renumbered; point
  // data `vertex` keeps each one's index in medial.vtp.
  std::vector<int> index(static_cast<std::size_t>(s.complex.vertex_count()), -1);
  std::vector<double> vertex, radius;
  RowMatrix3d& points = content.mesh.vertices;
  auto use = [&](int& v) {
    int& i = index[static_cast<std::size_t>(v)];
    if (i < 0) {
      i = static_cast<int>(vertex.size());
      vertex.push_back(v);
      radius.push_back(s.complex.radius[static_cast<std::size_t>(v)]);
    }
    v = i;
  };
  for (int& v : content.verts) use(v);
  for (auto& line : content.lines)
    for (int& v : line) use(v);
  points.resize(static_cast<Eigen::Index>(vertex.size()), 3);
  for (std::size_t i = 0; i < vertex.size(); ++i)
    points.row(static_cast<Eigen::Index>(i)) = at.row(static_cast<Eigen::Index>(vertex[i]));
  content.point_data.push_back({"vertex", vertex, 1, true});
  content.point_data.push_back({"radius", radius, 1, false});
  content.cell_data.push_back({"kind", kind, 1, true});
  content.cell_data.push_back({"curve", curve, 1, true});
  content.cell_data.push_back({"point", point, 1, true});
  content.cell_data.push_back({"cut", cut, 1, true});
  return content;
}

void write_scaffold(const Scaffold& s, const Partition* partition,
                    const std::filesystem::path& path) {
  io::write_vtp(scaffold_content(s, partition), path);
}

std::vector<std::pair<int, ManualTarget>> read_targets(const std::filesystem::path& path) {
  nlohmann::json j;
  j = io::read_json(path);
  std::vector<std::pair<int, ManualTarget>> out;
  auto point = [&](const nlohmann::json& v, const char* what) {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() ||
        !v[2].is_number())
      throw InputError(path.string() + ": '" + what + "' must be [x, y, z] in mm");
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  if (!j.is_object() || !j.contains("targets") || !j["targets"].is_array())
    throw InputError(path.string() +
                     ": expected {\"targets\": [{\"source\": [x,y,z], \"target\": [x,y,z]}, ...]}");
  for (const auto& t : j["targets"]) {
    if (!t.is_object() || !t.contains("source") || !t.contains("target"))
      throw InputError(path.string() + ": every target needs \"source\" and \"target\"");
    const int phase = t.contains("phase") ? t["phase"].get<int>() : -1;
    out.emplace_back(phase,
                     ManualTarget{point(t["source"], "source"), point(t["target"], "target")});
  }
  return out;
}

}  // namespace rvmedial::io
