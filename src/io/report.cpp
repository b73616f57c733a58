#include "io/report.hpp"

#include "io/json_io.hpp"

namespace rvmedial::io {

nlohmann::json surface_report(const Surface& s, const MeshMeasures& m) {
  return {
      {"samples", m.vertices},
      {"triangles", m.triangles},
      {"volume_ml", m.volume_ml()},
      {"area_mm2", m.area_mm2},
      {"bbox_diagonal_mm", m.bbox_diagonal_mm},
      {"bbox_min_mm", to_json(m.bbox_min)},
      {"bbox_max_mm", to_json(m.bbox_max)},
      {"centroid_mm", to_json(m.centroid)},
      {"euler_characteristic", m.euler_characteristic},
      {"edge_length_mean_mm", m.edge_length_mean_mm},
      {"edge_length_cv", m.edge_length_cv},
      {"label", s.label},
      {"discarded_components_ml", s.discarded_components_ml},
      {"filled_cavities_ml", s.filled_cavities_ml},
      {"capped_holes", s.capped_holes},
      {"contour_level_mm", s.contour_level_mm},
      {"notes", s.notes},
  };
}

nlohmann::json to_json(const SurfaceParams& p) {
  return {{"label", p.label},
          {"grid_spacing_mm", p.grid_spacing_mm},
          {"smoothing_sigma_mm", p.smoothing_sigma_mm},
          {"slice_sigma_ratio", p.slice_sigma_ratio},
          {"target_edge_mm", p.target_edge_mm},
          {"remesh_iterations", p.remesh_iterations},
          {"margin_mm", p.margin_mm},
          {"preserve_volume", p.preserve_volume}};
}

}  // namespace rvmedial::io
