// The pipeline: what a run does, as library calls that the CLI (and any other front end)
// makes. This file: one phase, every stage, then (after the whole cycle is tracked) the files
// that carry tracked ids.
#pragma once
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "curvature/curvature.hpp"
#include "io/mesh_io.hpp"
#include "io/phases.hpp"
#include "medial/medial.hpp"
#include "medial/reconstruction.hpp"
#include "partition/partition.hpp"
#include "regions/anatomy.hpp"
#include "regions/volumes.hpp"
#include "report/viewer_mesh.hpp"
#include "scaffold/scaffold.hpp"
#include "sequence/sequence.hpp"
#include "surface/surface.hpp"
#include "surfacemap/surfacemap.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::pipeline {

// The surface stage on one phase; errors name the phase's source file.
Surface surface_of(const io::PhaseData& phase, const SurfaceParams& p);

struct RunParams {
  SurfaceParams surface;
  MedialParams medial;
  ScaffoldParams scaffold;
  CurvatureParams curvature;
  PartitionParams partition;
  SurfaceMapParams surfacemap;
  TrackParams tracking;
  std::vector<std::pair<int, ManualTarget>> targets;  // (phase or -1 for all, target)
  // One partition for the beat (sequence/cycle_partition.hpp), else each phase on its own.
  bool cycle_partition = true;
  AnatomyParams anatomy;
  // Landmarks (README, "Anatomical names"): a mesh's cell array values (io::MeshReadParams::
  // cell_array) and what they mean (the example heart's meshes by default); label values of
  // the left ventricle beside the RV in a label volume (septum); named points (every phase).
  std::map<int, Anatomy> mesh_codes{{1, Anatomy::FreeWall},
                                    {2, Anatomy::Septum},
                                    {3, Anatomy::Tricuspid},
                                    {4, Anatomy::Pulmonary}};
  std::vector<int> lv_labels;
  std::vector<std::pair<Anatomy, Eigen::Vector3d>> landmark_points;
};

// The manual targets that apply to a phase.
std::vector<ManualTarget> targets_of(const RunParams& p, int phase_index);

// The parameters as report.json records them; `--resume` reuses a phase only if they match.
nlohmann::json parameters_json(const RunParams& p, int phase_index);

struct PieceFigures {
  int sheet = -1;
  double area_mm2 = 0;          // on the medial axis
  double mean_radius_mm = 0;    // area-weighted over its faces
  double surface_area_mm2 = 0;  // of the surface region it generates
  double max_radius_mm = 0;     // over its faces' vertices
  double volume_ml = 0;         // of the solid its spokes sweep: its voxels in the region image
  AnatomyAreas anatomy{};       // surface area of its region per landmark tag, mm^2
};

// What the stages before the partition measured, for the report.
struct PreparedFigures {
  const char* kind = "labels";  // of the input: labels or mesh
  double read_seconds = 0, t_surface = 0, t_voronoi_medial = 0;
  VoronoiStats voronoi;
  int unpruned_vertices = 0, unpruned_faces = 0;
  // The pruned medial axis's reconstruction error, measured beside the curvature stage
  // (medial_phase), and its time (s); complete_phase measures it where it is not set.
  std::optional<ReconstructionError> reconstruction;
  double t_reconstruction = 0;
};

struct PhaseResult {
  int index = 0;
  std::string dir, source;
  double time = std::numeric_limits<double>::quiet_NaN();     // as the input states it
  double time_ms = std::numeric_limits<double>::quiet_NaN();  // ms from the first phase
  std::string error;                                          // empty on success
  bool parameter_error = false;    // the failure is the parameters' (exit code 2), not the input's
  bool internal_error = false;     // the failure is a fault of ours (exit code 70)
  std::vector<std::string> notes;  // what the surface stage did to the input, for the user
  bool resumed = false;            // loaded from an earlier run's complete outputs
  nlohmann::json report;
  std::vector<PieceFigures> pieces;
  std::vector<int> piece_part;             // per piece: its part of the cycle (empty: each its own)
  PhaseLabels piece_labels, sheet_labels;  // what the tracker needs
  PreparedFigures prepared;
  nlohmann::json cycle;  // of a cycle partition: its reference phase and parts (report.json)
  // Kept from the stages until the tracked files are written (computed phases only).
  Surface surface;
  Scaffold scaffold;
  CurvatureField field;
  Partition partition;
  SurfaceRegions regions;
  bool regions_made = false;  // `regions` are those of `partition` (a cycle's walk made them)
  std::vector<Anatomy> sample_tags;  // per surface sample, from the input's landmarks
  GridGeometry input_grid;           // label input: its grid (as read: cropped), RV voxels
  std::vector<std::uint8_t> input_rv;
  GridGeometry file_grid;            // label input: the file's whole grid
  std::array<int, 3> file_offset{};  // where input_grid starts in it
  // The Delaunay graph of the surface samples, for the region image and the nearest-sample
  // walks (the cycle's carry, tracking's correspondences), released with the surface (shared:
  // the walk to the next phase on the cycle's way keeps it past that).
  std::shared_ptr<const DelaunayGraph> sample_graph;
  LabelRuns region_runs;     // the region image by piece, until the tracked ids are known
  std::string region_image;  // its file name in the phase folder
  // The report viewer's meshes, built from the files' content as they are written (with
  // finish_phase's `viewer`), so that the report need not read them back.
  std::optional<report_detail::ViewerPhase> viewer;
  // The piece ids medial.vtp and the region image were written with before the phase was
  // tracked (write_piece_files), if they were.
  std::optional<std::vector<int>> piece_file_ids;
};

// Called with the stage's name as each one starts ("surface", "medial", ...).
using StageCallback = std::function<void(const char* stage)>;

// The stages before the partition: surface, Voronoi and medial axis, scaffold, curvature (and
// beside it the reconstruction error, into out.prepared). Throws Error (with the phase's source in
// the message) on failure. In two halves: the surface, and the rest (on the surface in `out`).
void surface_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const StageCallback& on_stage, PhaseResult& out);
void medial_phase(const RunParams& params, const StageCallback& on_stage, PhaseResult& out);
void prepare_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const StageCallback& on_stage, PhaseResult& out);

// After the partition (out.partition set): surface map, reconstruction error (unless
// medial_phase measured it), the report,
// and scaffold.vtp, scaffold.json and junctions.mrk.json into `dir` (empty: no file).
void complete_phase(const RunParams& params, const std::filesystem::path& dir,
                    const StageCallback& on_stage, PhaseResult& out);

// Every stage of one phase on its own (prepare, partition, complete).
void process_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const std::filesystem::path& dir, const StageCallback& on_stage,
                   PhaseResult& out);

// --resume: loads a phase whose folder is complete (report.json last) and was made from the
// same source with the same parameters and version. Returns false, loading nothing, if not.
bool load_phase(const std::filesystem::path& dir, const nlohmann::json& parameters,
                PhaseResult& out);

// A piece's part of the cycle (the label the tracker follows): itself outside a cycle
// partition.
int part_of(const PhaseResult& r, int piece);
// Tracked ids per piece, from the tracker's ids per part.
std::vector<int> ids_per_piece(const PhaseResult& r, const std::vector<int>& part_ids);

// After tracking (`piece_ids` per piece): surface.vtp (region = tracked piece id), medial.vtp
// (tracked_piece) and, last, report.json with the tracked ids. Releases the stage data kept in `r`.
// With `viewer` (of a computed phase): r.viewer, the report's meshes of those files.
void finish_phase(PhaseResult& r, const std::vector<int>& piece_ids,
                  const std::vector<int>& sheet_ids, const std::filesystem::path& dir,
                  const ReportParams* viewer = nullptr);
// finish_phase in two halves: every file but report.json (the tracked ids added to r.report;
// the stage data released), and report.json, which a run may still add to in between.
// write_piece_files, before them, writes what needs only the tracked piece ids (medial.vtp,
// the region image, r.viewer) and frees the stage data only those need: with a cycle
// partition the ids are the parts (sequence's label_ids), known before the phase is tracked.
// write_phase_files then checks the tracked ids are those.
void write_piece_files(PhaseResult& r, const std::vector<int>& piece_ids,
                       const std::filesystem::path& dir, const ReportParams* viewer = nullptr);
void write_phase_files(PhaseResult& r, const std::vector<int>& piece_ids,
                       const std::vector<int>& sheet_ids, const std::filesystem::path& dir,
                       const ReportParams* viewer = nullptr);
void write_phase_report(const PhaseResult& r, const std::filesystem::path& dir);

// One phase in memory: what `rvmedial run` on this phase alone (one input, so partitioned on
// its own) writes into its phase folder, as data. The region image and junction markups are
// left out (pipeline::run writes them).
struct PhaseOutputs {
  nlohmann::json report;                          // report.json (timings: this call's; read: 0)
  nlohmann::json scaffold_graph;                  // scaffold.json
  io::PolyDataContent surface, medial, scaffold;  // surface.vtp, medial.vtp, scaffold.vtp
  std::vector<std::string> notes;                 // what the surface stage did to the input
};

// Every stage of one phase, no file read or written (the Python module's run_phase). Throws
// Error (InputError, ParameterError, InternalError) with phase.source in the message.
PhaseOutputs run_phase(io::PhaseData&& phase, const RunParams& params,
                       const StageCallback& on_stage = {});

}  // namespace rvmedial::pipeline
