// The regional figures of a run for one phase: the landmarks its input carries, the
// solid split between its pieces, its region image and junction markups (README, "Regional
// function"). Split from phase.hpp so each stays readable.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/phases.hpp"
#include "pipeline/phase.hpp"
#include "regions/function.hpp"

namespace rvmedial::pipeline {

// Before the input is freed: the sample tags from the landmarks the phase carries (a mesh's
// cell array through params.mesh_codes, the caps of an open mesh's two largest holes as
// tricuspid then pulmonary, the voxels of params.lv_labels as septum, params.landmark_points)
// and, for label input, its grid and RV voxels for the region image. Throws InputError when
// an --lv-label is absent from the phase.
void keep_landmarks(const io::PhaseData& phase, const RunParams& params, PhaseResult& out);

// After the surface map: each piece's volume (regions/volumes.hpp), largest radius and
// anatomy areas into out.pieces; the region image by piece into out.region_runs (on the
// input's grid, or the grid a mesh was voxelised on); junctions.mrk.json into `dir` (empty:
// no file). Returns
// the figures for report.json's "regions".
nlohmann::json measure_regions(const RunParams& params, const std::filesystem::path& dir,
                               PhaseResult& out);

// After tracking: the region image (each RV voxel: its region's tracked id + 1, 0 outside),
// regions.nii.gz or, for NRRD input, regions.seg.nrrd. For a resumed phase whose ids changed,
// the written image is relabelled (`old_ids`: the ids it was written with, per piece).
void write_region_image(const PhaseResult& r, const std::vector<int>& piece_ids,
                        const std::vector<int>& old_ids, const std::filesystem::path& dir);

// The region image's file name for a phase read from `source`.
std::string region_image_name(const std::string& source);

// What `run` reads for the regional figures besides RunParams: the times and a landmarks file.
struct RegionOptions {
  double frame_time_ms = kUnknown, rr_ms = kUnknown;
  std::string landmarks_file;
};

// Each phase's time in ms from the first: --frame-time apart, or --rr over the phases, or the
// time axis of a 4D image (read as seconds when its step is under 5, since a cardiac frame
// is 10 to 100 ms, else as ms); unknown (NaN) otherwise. Throws ParameterError for both
// --frame-time and --rr.
void assign_times(std::vector<PhaseResult>& results, const RegionOptions& options);

// The landmark points of a Slicer markups file, by their names (regions/anatomy.hpp's
// parse_anatomy). Throws InputError naming the file when none is a tricuspid, pulmonary or
// apex point (or septum or free wall).
std::vector<std::pair<Anatomy, Eigen::Vector3d>> read_landmarks(const std::filesystem::path& path);

}  // namespace rvmedial::pipeline
