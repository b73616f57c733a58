// One phase of `rvmedial run`: every stage, then (after the whole cycle is tracked) the
// files that carry tracked ids. Split from the command so the orchestration stays readable.
#pragma once
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "curvature/curvature.hpp"
#include "io/phases.hpp"
#include "medial/medial.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "sequence/sequence.hpp"
#include "surface/surface.hpp"
#include "surfacemap/surfacemap.hpp"

namespace rvmedial::cli {

struct RunParams {
  SurfaceParams surface;
  MedialParams medial;
  ScaffoldParams scaffold;
  CurvatureParams curvature;
  PartitionParams partition;
  SurfaceMapParams surfacemap;
  TrackParams tracking;
  std::vector<std::pair<int, ManualTarget>> targets;  // (phase or -1 for all, target)
};

// The parameters as report.json records them; `--resume` reuses a phase only if they match.
nlohmann::json parameters_json(const RunParams& p, int phase_index);

struct PieceFigures {
  int sheet = -1;
  double area_mm2 = 0;          // on the medial axis
  double mean_radius_mm = 0;    // area-weighted over its faces
  double surface_area_mm2 = 0;  // of the surface region it generates
};

struct PhaseResult {
  int index = 0;
  std::string dir, source;
  double time = std::numeric_limits<double>::quiet_NaN();  // as the input states it
  std::string error;                                       // empty on success
  bool parameter_error = false;    // the failure is the parameters' (exit code 2), not the input's
  std::vector<std::string> notes;  // what the surface stage did to the input, for the user
  bool resumed = false;            // loaded from an earlier run's complete outputs
  nlohmann::json report;
  std::vector<PieceFigures> pieces;
  PhaseLabels piece_labels, sheet_labels;  // what the tracker needs
  // Kept from the stages until the tracked files are written (computed phases only).
  Surface surface;
  Scaffold scaffold;
  CurvatureField field;
  Partition partition;
  SurfaceRegions regions;
};

// Called with the stage's name as each one starts ("surface", "medial", ...).
using StageCallback = std::function<void(const char* stage)>;

// Runs every stage and writes scaffold.vtp and scaffold.json into `dir`. Throws Error (with
// the phase's source in the message) on failure.
void process_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const std::filesystem::path& dir, const StageCallback& on_stage,
                   PhaseResult& out);

// --resume: loads a phase whose folder is complete (report.json last) and was made from the
// same source with the same parameters and version. Returns false, loading nothing, if not.
bool load_phase(const std::filesystem::path& dir, const nlohmann::json& parameters,
                PhaseResult& out);

// After tracking: surface.vtp (region = tracked piece id), medial.vtp (tracked_piece) and, last,
// report.json with the tracked ids. Releases the stage data kept in `r`.
void finish_phase(PhaseResult& r, const std::vector<int>& piece_ids,
                  const std::vector<int>& sheet_ids, const std::filesystem::path& dir);

}  // namespace rvmedial::cli
