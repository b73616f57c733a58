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

nlohmann::json medial_report(const MedialComplex& c, const ComplexTopology& t,
                             const ReconstructionError& r, const VoronoiStats& v) {
  return {
      {"vertices", t.vertices},
      {"faces", t.faces},
      {"edges", t.edges},
      {"euler_characteristic", t.euler_characteristic},
      {"components", t.components},
      {"reconstruction_error", r.relative},
      {"reconstruction_error_mm", r.hausdorff_mm},
      {"surface_to_balls_mm", r.surface_to_balls_mm},
      {"balls_to_surface_mm", r.balls_to_surface_mm},
      {"edges_by_face_count",
       {t.edges_by_face_count[0], t.edges_by_face_count[1], t.edges_by_face_count[2],
        t.edges_by_face_count[3]}},
      {"bare_edges", t.bare_edges},
      {"faces_chosen_by_angle", c.stats.chosen_angle},
      {"faces_chosen_by_ratio", c.stats.chosen_ratio},
      {"faces_kept_for_topology", c.stats.kept_for_topology},
      {"inner_voronoi_facets", c.stats.inner_facets},
      {"delaunay",
       {{"vertices", v.delaunay_vertices},
        {"cells", v.delaunay_cells},
        {"inside_cells", v.inside_cells},
        {"solid_euler_characteristic", v.solid_euler_characteristic},
        {"boundary_manifold", v.boundary_manifold},
        {"surface_triangles_not_delaunay", v.missing_surface_triangles},
        {"cells_labelled_exactly", v.relabelled_cells},
        {"walls_contradict", v.labels_met},
        {"cospherical_cells_merged", v.merged_cells},
        {"flat_cells_repositioned", v.repositioned_cells}}},
  };
}

namespace {

nlohmann::json counts_json(const ScaffoldCounts& n) {
  return {{"sheets", n.sheets},
          {"rim_curves", n.rim_curves},
          {"seam_curves", n.seam_curves},
          {"a1a3_points", n.a1a3_points},
          {"a14_points", n.a14_points}};
}

const char* kind_name(EdgeKind k) {
  return k == EdgeKind::Rim        ? "rim"
         : k == EdgeKind::Seam     ? "seam"
         : k == EdgeKind::Interior ? "interior"
                                   : "bare";
}

}  // namespace

nlohmann::json scaffold_report(const Scaffold& s) {
  return {{"counts", counts_json(s.counts())},
          {"pruned_faces", s.stats.pruned_faces},
          {"pruned_area_mm2", s.stats.pruned_area_mm2},
          {"pruned_edges", s.stats.pruned_edges},
          {"junction_radius_mm", s.stats.junction_radius_mm},
          {"seam_ends_off_rim", s.stats.seam_ends_off_rim},
          // Before the insignificant sheets went (ScaffoldParams::min_sheet_share).
          {"raw_counts", counts_json(s.stats.raw)},
          {"collapsed_faces", s.stats.collapsed_faces},
          {"collapsed_area_mm2", s.stats.collapsed_area_mm2},
          {"absorbed_sheets", s.stats.absorbed_sheets}};
}

nlohmann::json scaffold_graph(const Scaffold& s, const Partition* partition) {
  nlohmann::json points = nlohmann::json::array(), curves = nlohmann::json::array(),
                 sheets = nlohmann::json::array();
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    const ScaffoldPoint& p = s.points[i];
    points.push_back({{"id", i},
                      {"kind", p.kind == PointKind::A14 ? "A1^4" : "A1A3"},
                      {"position_mm", to_json(p.position)},
                      {"radius_mm", p.radius},
                      {"vertex", p.vertex},
                      {"curves", p.curves}});
  }
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const ScaffoldCurve& c = s.curves[i];
    curves.push_back({{"id", i},
                      {"kind", kind_name(c.kind)},
                      {"closed", c.closed},
                      {"end_points", {c.end_points[0], c.end_points[1]}},
                      {"length_mm", c.length_mm},
                      {"sheets", c.sheets},
                      {"vertices", c.vertices}});
  }
  for (std::size_t i = 0; i < s.sheets.size(); ++i) {
    const ScaffoldSheet& sh = s.sheets[i];
    sheets.push_back({{"id", i},
                      {"faces", sh.faces},
                      {"area_mm2", sh.area_mm2},
                      {"mean_radius_mm", sh.mean_radius_mm},
                      {"curves", sh.curves},
                      {"neighbours", sh.neighbours}});
  }
  nlohmann::json out{{"version", RVMEDIAL_VERSION},
                     {"counts", counts_json(s.counts())},
                     {"points", points},
                     {"curves", curves},
                     {"sheets", sheets}};
  if (partition) {
    nlohmann::json cuts = nlohmann::json::array(), pieces = nlohmann::json::array();
    for (std::size_t i = 0; i < partition->cuts.size(); ++i) {
      const Cut& c = partition->cuts[i];
      cuts.push_back({{"id", i},
                      {"sheet", c.sheet},
                      {"source_point", c.source_point},
                      {"manual", c.manual},
                      {"level", c.level},
                      {"length_mm", c.length_mm},
                      {"mean_abs_curvature_per_mm2", c.mean_abs_curvature},
                      {"vertices", c.vertices}});
    }
    for (std::size_t i = 0; i < partition->pieces.size(); ++i) {
      const Piece& p = partition->pieces[i];
      pieces.push_back({{"id", i},
                        {"sheet", p.sheet},
                        {"faces", p.faces},
                        {"area_mm2", p.area_mm2},
                        {"euler_characteristic", p.euler_characteristic},
                        {"boundary_loops", p.boundary_loops},
                        {"disk", p.disk()}});
    }
    out["counts"]["pieces"] = partition->pieces.size();
    out["cuts"] = cuts;
    out["pieces"] = pieces;
  }
  return out;
}

nlohmann::json to_json(const PartitionParams& p) {
  return {{"flat_cost", p.flat_cost},
          {"max_ridge", p.max_ridge},
          {"min_target_distance", p.min_target_distance},
          {"min_piece_area", p.min_piece_area},
          {"ridge_ratio", p.ridge_ratio},
          {"max_candidates", p.max_candidates},
          {"min_sheet_area", p.min_sheet_area},
          {"recursive_levels", p.recursive_levels},
          {"recursive_min_area", p.recursive_min_area},
          {"recursive_min_curvature", p.recursive_min_curvature},
          {"label_smoothing", p.label_smoothing},
          {"min_part_share", p.min_part_share},
          {"snap_hops", p.snap_hops}};
}

nlohmann::json to_json(const ScaffoldParams& p) {
  return {{"prune_angle_deg", p.prune_angle_deg},
          {"junction_radius", p.junction_radius},
          {"min_sheet_share", p.min_sheet_share}};
}

nlohmann::json to_json(const MedialParams& p) {
  return {{"theta_deg", p.theta_deg}, {"rho", p.rho}};
}

nlohmann::json to_json(const SurfaceParams& p) {
  return {{"label", p.label},
          {"grid_spacing_mm", p.grid_spacing_mm},
          {"smoothing_sigma_mm", p.smoothing_sigma_mm},
          {"slice_sigma_ratio", p.slice_sigma_ratio},
          {"shape_based_slices", p.shape_based_slices},
          {"slice_anisotropy", p.slice_anisotropy},
          {"target_edge_mm", p.target_edge_mm},
          {"relax_iterations", p.relax_iterations},
          {"snap_gap", p.snap_gap},
          {"remesh_iterations", p.remesh_iterations},
          {"margin_mm", p.margin_mm},
          {"preserve_volume", p.preserve_volume}};
}

}  // namespace rvmedial::io
