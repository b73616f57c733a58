// The files of `rvmedial run` that span the whole cycle: series.pvd, tracking.json,
// summary.json, phases.csv, pieces.csv (README, "Outputs").
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "pipeline/phase.hpp"
#include "pipeline/series_regions.hpp"
#include "sequence/sequence.hpp"

namespace rvmedial::pipeline {

struct SeriesTracking {
  std::vector<int> phase_of;  // per tracked phase: index into the results
  Tracking pieces, sheets;
};

// `extra` goes into summary.json as it is (threads, seconds...). With no phase tracked (all
// failed) only summary.json and phases.csv are written, and an earlier run's series.pvd,
// tracking.json and pieces.csv are removed. Returns the number of pieces (over all phases)
// that own no surface region and so have no tracked id (pieces.csv lists them with id -1).
// `regions`: the run's regional figures (series_regions.hpp), for tracking.json, regions.csv,
// regions_labels.txt and summary.json's "cycle".
int write_series(const std::vector<PhaseResult>& results, const SeriesTracking& tracking,
                 const RegionTable& regions, const TrackParams& params, const nlohmann::json& extra,
                 const std::filesystem::path& outdir);

nlohmann::json events_json(const Tracking& t);

// The tracked parts present in every tracked phase, and the share of the surface their
// regions cover (mean over the tracked phases).
struct Persistence {
  std::vector<int> ids;
  double surface_share = 0;
  int phases = 0;  // tracked
};
Persistence persistence(const std::vector<PhaseResult>& results, const SeriesTracking& tracking);

}  // namespace rvmedial::pipeline
