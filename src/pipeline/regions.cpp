#include "pipeline/regions.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "io/file_names.hpp"
#include "io/image_io.hpp"
#include "io/markups.hpp"
#include "surface/voxelize.hpp"

namespace rvmedial::pipeline {

namespace fs = std::filesystem;

namespace {

Landmarks mesh_landmarks(const io::PhaseData& phase, const Surface& s, const RunParams& params) {
  Landmarks lm;
  const auto rows = static_cast<std::size_t>(s.input_mesh.triangles.rows());
  if (rows == 0 || s.input_hole.size() != rows) return lm;
  std::vector<Anatomy> tag(rows, Anatomy::None);
  std::size_t own = 0;
  for (int h : s.input_hole) own += h < 0;
  // The cell values are the input's triangles', in order; a mismatch (triangles dropped on
  // reading) leaves them out rather than shifting every tag.
  const bool values = phase.triangle_values.size() == own;
  std::size_t t_in = 0;
  for (std::size_t t = 0; t < rows; ++t) {
    const int hole = s.input_hole[t];
    if (hole < 0) {
      if (values) {
        const auto it = params.mesh_codes.find(phase.triangle_values[t_in]);
        if (it != params.mesh_codes.end()) tag[t] = it->second;
      }
      ++t_in;
    } else if (s.capped_holes >= 2 && hole <= 1) {
      // The larger opening of an RV is the tricuspid valve's (about 4 cm across against the
      // pulmonary valve's 2 to 2.5 cm).
      tag[t] = hole == 0 ? Anatomy::Tricuspid : Anatomy::Pulmonary;
    }
  }
  if (std::any_of(tag.begin(), tag.end(), [](Anatomy a) { return a != Anatomy::None; })) {
    lm.patches = s.input_mesh;
    lm.patch_tag = std::move(tag);
  }
  return lm;
}

}  // namespace

std::string region_image_name(const std::string& source) {
  const std::string name = io::lower_file_name(source.substr(0, source.find("[t=")));
  const bool nrrd = io::ends_with(name, ".nrrd") || io::ends_with(name, ".nhdr");
  return nrrd ? "regions.seg.nrrd" : "regions.nii.gz";
}

void keep_landmarks(const io::PhaseData& phase, const RunParams& params, PhaseResult& out) {
  Landmarks lm;
  if (const auto* image = std::get_if<LabelImage>(&phase.data)) {
    out.input_grid = *image;
    out.file_grid = phase.file_grid.voxel_count() > 0 ? phase.file_grid : *image;
    // The crop's first voxel in the file's grid: its origin's offset along the axes.
    for (int a = 0; a < 3; ++a) {
      double along = 0;
      for (int row = 0; row < 3; ++row)
        along += out.file_grid.dir(row, a) * (image->origin[static_cast<std::size_t>(row)] -
                                              out.file_grid.origin[static_cast<std::size_t>(row)]);
      out.file_offset[static_cast<std::size_t>(a)] =
          static_cast<int>(std::lround(along / out.file_grid.spacing[static_cast<std::size_t>(a)]));
    }
    out.input_rv.resize(image->voxels.size());
    const int rv = out.surface.label;
    for (std::size_t v = 0; v < image->voxels.size(); ++v) out.input_rv[v] = image->voxels[v] == rv;
    std::vector<Eigen::Vector3d> lv;
    for (int label : params.lv_labels) {
      const std::size_t before = lv.size();
      for (int k = 0; k < image->size[2]; ++k)
        for (int j = 0; j < image->size[1]; ++j)
          for (int i = 0; i < image->size[0]; ++i)
            if (image->voxels[image->index(i, j, k)] == label) {
              const Vec3 p = image->point(i, j, k);
              lv.emplace_back(p[0], p[1], p[2]);
            }
      if (lv.size() == before)
        throw InputError(phase.source + ": no voxel has the left-ventricle label " +
                         std::to_string(label) + " (--lv-label); check the label values with " +
                         "`rvmedial info`");
    }
    lm.septum_points.resize(static_cast<Eigen::Index>(lv.size()), 3);
    for (std::size_t i = 0; i < lv.size(); ++i)
      lm.septum_points.row(static_cast<Eigen::Index>(i)) = lv[i].transpose();
  } else {
    lm = mesh_landmarks(phase, out.surface, params);
  }
  lm.points = params.landmark_points;
  out.sample_tags = sample_anatomy(out.surface.mesh, lm, params.anatomy);
  out.region_image = region_image_name(phase.source);
}

nlohmann::json measure_regions(const RunParams& params, const fs::path& dir, PhaseResult& out) {
  const TriangleMesh& mesh = out.surface.mesh;
  const std::vector<int>& piece = out.regions.sample_piece;
  const int pieces = static_cast<int>(out.pieces.size());
  std::vector<AnatomyAreas> anatomy(out.pieces.size(), AnatomyAreas{});
  add_anatomy_areas(piece, out.regions.sample_area, out.sample_tags, anatomy);
  // The region image, and the regional volumes from it: the input's own voxels (label input)
  // or the grid the mesh was voxelised on, each labelled by the spoke rule (its nearest
  // sample's region). Against integrating the smoothed surface's inside on a 0.5 mm grid as
  // well: the same volumes within 1.1 % per region on a heart phase of 5 mm slices, for a
  // third of the time (no second voxelisation and labelling of a million voxels per phase).
  GridGeometry grid;
  std::vector<std::uint8_t> mask;
  if (!out.input_rv.empty()) {
    grid = out.input_grid;
    mask = std::move(out.input_rv);
  } else {
    const SurfaceParams& sp = params.surface;
    const LabelImage v =
        voxelize(out.surface.input_mesh, {sp.grid_spacing_mm, sp.margin_mm, sp.max_grid_voxels});
    grid = v;
    mask.resize(v.voxels.size());
    for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = v.voxels[i] != 0;
  }
  if (!out.sample_graph)
    throw InternalError("measure_regions: the samples' Delaunay graph is gone");
  out.region_runs =
      encode_runs(grid, nearest_sample_labels(grid, mask, mesh.vertices, *out.sample_graph, piece));
  if (out.file_grid.voxel_count() > 0)  // label input: on the file's whole grid
    out.region_runs = embed_runs(out.region_runs, out.file_grid, out.file_offset);
  out.input_rv = {};
  const std::vector<long long> voxels = run_counts(out.region_runs, pieces);
  long long rv_voxels = 0;
  for (std::uint8_t m : mask) rv_voxels += m;
  for (std::size_t k = 0; k < out.pieces.size(); ++k) {
    out.pieces[k].volume_ml = static_cast<double>(voxels[k]) * grid.voxel_volume_mm3() / 1000;
    out.pieces[k].anatomy = anatomy[k];
  }
  // The junction points for 3D Slicer.
  std::vector<io::MarkupPoint> points;
  for (std::size_t p = 0; p < out.scaffold.points.size(); ++p) {
    const ScaffoldPoint& q = out.scaffold.points[p];
    char text[64];
    std::snprintf(text, sizeof text, "medial radius %.2f mm", q.radius);
    points.push_back({std::string(q.kind == PointKind::A14 ? "A1^4-" : "A1A3-") + std::to_string(p),
                      text, q.position});
  }
  if (!dir.empty()) io::write_markups(points, "junctions", dir / "junctions.mrk.json");
  return {{"image", out.region_image},
          {"image_voxels", rv_voxels},
          {"image_voxel_ml", grid.voxel_volume_mm3() / 1000}};
}

void write_region_image(const PhaseResult& r, const std::vector<int>& piece_ids,
                        const std::vector<int>& old_ids, const fs::path& dir) {
  const fs::path path = dir / r.region_image;
  std::vector<int> value(piece_ids.size());
  std::map<int, std::string> segments;  // for .seg.nrrd: the names are the run's, at its end
  for (std::size_t k = 0; k < value.size(); ++k) {
    value[k] = piece_ids[k] + 1;
    segments[value[k]] = "region " + std::to_string(piece_ids[k]);
  }
  if (!r.region_runs.empty()) {
    io::write_label_image(decode_runs(r.region_runs, value), path, segments);
    return;
  }
  // Resumed: relabel the image written before (old id + 1 -> new id + 1, per piece).
  std::map<int, int> to;
  for (std::size_t k = 0; k < old_ids.size() && k < piece_ids.size(); ++k)
    to[old_ids[k] + 1] = piece_ids[k] + 1;
  LabelImage image = io::read_label_phases(path).front();
  for (std::int32_t& v : image.voxels)
    if (v > 0) v = to.count(v) ? to[v] : 0;
  io::write_label_image(image, path, segments);
}

void assign_times(std::vector<PhaseResult>& results, const RegionOptions& o) {
  if (!std::isnan(o.frame_time_ms) && !std::isnan(o.rr_ms))
    throw ParameterError("give --frame-time or --rr, not both");
  const double n = static_cast<double>(results.size());
  double step = !std::isnan(o.frame_time_ms) ? o.frame_time_ms : o.rr_ms / n;
  if (std::isnan(step)) {  // the files' own times, if every phase states one
    bool all = !results.empty();
    for (const PhaseResult& r : results) all = all && !std::isnan(r.time);
    if (!all) return;
    double largest = 0;
    for (std::size_t i = 1; i < results.size(); ++i)
      largest = std::max(largest, std::abs(results[i].time - results[i - 1].time));
    const double scale = largest > 0 && largest < 5 ? 1000.0 : 1.0;
    for (PhaseResult& r : results) r.time_ms = (r.time - results.front().time) * scale;
    return;
  }
  for (std::size_t i = 0; i < results.size(); ++i)
    results[i].time_ms = static_cast<double>(i) * step;
}

std::vector<std::pair<Anatomy, Eigen::Vector3d>> read_landmarks(const fs::path& path) {
  std::vector<std::pair<Anatomy, Eigen::Vector3d>> out;
  for (const io::MarkupPoint& p : io::read_markups(path)) {
    const Anatomy a = parse_anatomy(p.label);
    if (a != Anatomy::None) out.emplace_back(a, p.position);
  }
  if (out.empty())
    throw InputError(path.string() +
                     ": no landmark is named tricuspid, pulmonary, apex, septum or free wall; "
                     "rename the points in Slicer's Markups module (their labels name them)");
  return out;
}

}  // namespace rvmedial::pipeline
