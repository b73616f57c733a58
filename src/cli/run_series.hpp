// The files of `rvmedial run` that span the whole cycle: series.pvd, tracking.json,
// summary.json, phases.csv, pieces.csv (README, "Outputs").
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli/run_phase.hpp"
#include "sequence/sequence.hpp"

namespace rvmedial::cli {

struct SeriesTracking {
  std::vector<int> phase_of;  // per tracked phase: index into the results
  Tracking pieces, sheets;
};

// `extra` goes into summary.json as it is (threads, seconds...).
void write_series(const std::vector<PhaseResult>& results, const SeriesTracking& tracking,
                  const TrackParams& params, const nlohmann::json& extra,
                  const std::filesystem::path& outdir);

nlohmann::json events_json(const Tracking& t);

}  // namespace rvmedial::cli
