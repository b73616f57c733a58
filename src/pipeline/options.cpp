#include "pipeline/options.hpp"

namespace rvmedial::pipeline {

void add_surface_options(CLI::App& cmd, SurfaceParams& p) {
  cmd.add_option("--label", p.label, "Label value of the RV (0: the only non-zero label)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--grid-spacing", p.grid_spacing_mm,
                 "Isotropic grid on which mesh input is voxelised, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--sigma", p.smoothing_sigma_mm,
                 "Gaussian smoothing sigma on the signed distance, mm (0: none)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--slice-sigma", p.slice_sigma_ratio,
                 "Per image axis, sigma is at least this times the voxel spacing (smooths slice "
                 "creases; 0: off)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("!--no-slice-interpolation", p.shape_based_slices,
               "Use 3D distances even for a stack of coarse slices");
  cmd.add_option(
         "--slice-anisotropy", p.slice_anisotropy,
         "An axis whose spacing exceeds this times the finest is interpolated slice by slice")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e9));
  cmd.add_option("--edge", p.target_edge_mm,
                 "Sample spacing aimed for (the contour grid, at most 2 sigma), mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--relax-iterations", p.relax_iterations,
                 "Tangential relaxation rounds on the level set (0: flying-edges vertices)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd.add_option("--remesh-iterations", p.remesh_iterations,
                 "CGAL isotropic remeshing rounds instead of the relaxation (0: none; slower)")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  cmd.add_option("--margin", p.margin_mm, "Background margin around the object, mm")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("!--no-preserve-volume", p.preserve_volume,
               "Contour the smoothed distance at 0 instead of at the level that keeps the label's "
               "voxel volume");
}

void add_medial_options(CLI::App& cmd, MedialParams& p) {
  cmd.add_option("--theta", p.theta_deg, "Dey-Zhao angle condition, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  cmd.add_option("--rho", p.rho, "Dey-Zhao ratio condition (lower: hairier medial axis)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

void add_read_options(CLI::App& cmd, io::PhaseReadParams& p) {
  static const std::map<std::string, io::CoordinateSpace> spaces{{"LPS", io::CoordinateSpace::LPS},
                                                                 {"RAS", io::CoordinateSpace::RAS}};
  cmd.add_option("--mesh-space", p.mesh.space, "Coordinate space of mesh files: LPS or RAS")
      ->transform(CLI::CheckedTransformer(spaces, CLI::ignore_case))
      ->default_str("LPS");
}

void add_curvature_options(CLI::App& cmd, CurvatureParams& p) {
  cmd.add_option("--smooth-iterations", p.iterations,
                 "Laplacian smoothing rounds of the medial axis before its curvature is measured "
                 "(rim, seam and junction vertices fixed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  cmd.add_option("--smooth-lambda", p.lambda, "Smoothing step weight, in (0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
}

void add_partition_options(CLI::App& cmd, PartitionParams& p) {
  cmd.add_option("--ridge-ratio", p.ridge_ratio,
                 "A cut's mean |K| must be at least this many times its sheet's")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--min-piece-area", p.min_piece_area,
                 "Each side of a cut keeps at least this fraction of the sheet's area")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.49));
  cmd.add_option("--min-target-distance", p.min_target_distance,
                 "A cut's target lies at least this fraction of the sheet's extent from its source")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--recursive-levels", p.recursive_levels,
                 "Rounds of recursive subdivision: pieces cut again from the cuts on their "
                 "boundary (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  cmd.add_option("--recursive-min-area", p.recursive_min_area,
                 "Recursion stops at pieces below this fraction of their sheet's area")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--recursive-min-curvature", p.recursive_min_curvature,
                 "Recursion stops at pieces whose integrated |K| is below this")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--snap-rings", p.snap_hops,
                 "Cycle partition: a carried border moves onto the phase's own ridge within this "
                 "many rings of edges (0: where the carried labels put it)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  cmd.add_option("--min-part-share", p.min_part_share,
                 "No piece under this share of the medial axis's area: a cut leaves both sides "
                 "at least this, and a cycle partition's smaller runs join a neighbour (fraction)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.49));
}

void add_scaffold_options(CLI::App& cmd, ScaffoldParams& p) {
  cmd.add_option("--prune-angle", p.prune_angle_deg,
                 "Pruning: faces whose spokes are closer than this go, from free rims "
                 "(degrees; 0 turns it off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 179.9));
  cmd.add_option("--junction-radius", p.junction_radius,
                 "Junction points gather what lies within this many sample spacings")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_option("--min-sheet-share", p.min_sheet_share,
                 "Sheets under this share of the medial axis's area are collapsed from free "
                 "rims or absorbed into a neighbour (fraction; 0 keeps every sheet)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.49));
}

void add_region_options(CLI::App& cmd, RunParams& params, RegionOptions& o,
                        io::PhaseReadParams& read) {
  cmd.add_option("--landmarks", o.landmarks_file,
                 "3D Slicer markups file (.mrk.json) of points named tricuspid, pulmonary, apex "
                 "(and septum, free wall), mm; names the regions in every phase");
  cmd.add_option("--lv-label", params.lv_labels,
                 "Label value(s) of the left ventricle in the label volumes: RV surface near it "
                 "is septum")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--septum-distance", params.anatomy.septum_distance_mm,
                 "RV surface within this distance of an --lv-label voxel is septum, mm")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 50.0));
  cmd.add_option("--mesh-labels", read.mesh.cell_array,
                 "Mesh cell array of the RV's parts (1 free wall, 2 septum, 3 tricuspid cap, 4 "
                 "pulmonary cap; \"\": none)")
      ->capture_default_str();
}

void add_phase_options(CLI::App& cmd, RunRequest& r) {
  add_surface_options(cmd, r.params.surface);
  add_medial_options(cmd, r.params.medial);
  add_scaffold_options(cmd, r.params.scaffold);
  add_curvature_options(cmd, r.params.curvature);
  add_partition_options(cmd, r.params.partition);
  cmd.add_option("--targets", r.targets_file,
                 "JSON file of manual cut targets: {\"targets\": [{\"phase\": N (optional), "
                 "\"source\": [x,y,z], \"target\": [x,y,z]}]} (mm); the sheets they name get "
                 "these cuts instead of the automatic ones");
  add_read_options(cmd, r.read);
  add_region_options(cmd, r.params, r.regions, r.read);
}

void add_run_options(CLI::App& cmd, RunRequest& r) {
  add_phase_options(cmd, r);
  cmd.add_option_function<std::string>(
         "--partition",
         [&r](const std::string& mode) { r.params.cycle_partition = mode == "cycle"; },
         "cycle (default): one partition for the beat, the pieces of the reference phase "
         "(largest volume) carried to every phase as parts, along its own sheets and ridges; "
         "per-phase: each phase cut on its own (the paper's method)")
      ->check(CLI::IsMember({"cycle", "per-phase"}))
      ->default_str("cycle");
  cmd.add_option("--frame-time", r.regions.frame_time_ms,
                 "Time between phases, ms (times in report.json, phases.csv, regions.csv and "
                 "series.pvd); default: a 4D image's time axis, if any")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--rr", r.regions.rr_ms, "RR interval, ms: the phases evenly spread over it")
      ->check(CLI::PositiveNumber);
  cmd.add_flag("--resume", r.resume,
               "Skip phases whose outputs in OUTDIR are complete and were made from the same "
               "input with the same parameters (tracking and series files are redone)");
  cmd.add_option("-j,--threads", r.threads, "Threads (0: all cores)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--track-distance", r.params.tracking.max_distance_mm,
                 "Tracking: a surface sample corresponds to the nearest sample of the next phase "
                 "within this distance, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd.add_option("--track-share", r.params.tracking.min_share,
                 "Tracking: pieces of consecutive phases are linked when this fraction of either "
                 "one's region maps onto the other")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1.0));
  cmd.add_flag("!--no-report", r.report,
               "Do not write OUTDIR/report.html (the viewer and plots; `rvmedial report` "
               "writes it later)");
  cmd.add_flag("!--open-cycle", r.params.tracking.closed_cycle,
               "The phases are not one periodic cycle: do not match the last phase to the first");
}

}  // namespace rvmedial::pipeline
