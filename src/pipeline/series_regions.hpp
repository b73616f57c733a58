// The regional figures of a whole run (README, "Regional function"): the cycle's ED, ES and
// EF, each tracked region's volume, area, radii, regional EF and area strain per phase, and
// its anatomical name. Split from series.hpp so each stays readable.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/phase.hpp"
#include "regions/function.hpp"

namespace rvmedial::pipeline {

struct SeriesTracking;

struct RegionRow {  // one tracked region in one tracked phase
  double volume_ml = kUnknown, surface_area_mm2 = kUnknown, mean_radius_mm = kUnknown,
         max_radius_mm = kUnknown, regional_ef = kUnknown, area_strain = kUnknown;
};

struct RegionTable {
  CycleFigures cycle;                // ed, es: indices into the tracked phases
  int ed_phase = -1, es_phase = -1;  // the phases' own indices
  std::vector<std::string> name;     // per tracked id ("" where the landmarks say nothing)
  std::vector<std::vector<std::string>> touches;  // per tracked id
  std::vector<std::vector<RegionRow>> rows;       // per tracked id, per tracked phase
};

RegionTable region_table(const std::vector<PhaseResult>& results, const SeriesTracking& tracking);

// regions.csv (one row per tracked region and phase it is present in) and regions_labels.txt
// (ITK-SNAP's label description format: the region images' values, id + 1, with names).
void write_region_tables(const RegionTable& table, const std::vector<PhaseResult>& results,
                         const SeriesTracking& tracking, const std::filesystem::path& outdir);

// summary.json's "cycle".
nlohmann::json cycle_json(const RegionTable& table);

}  // namespace rvmedial::pipeline
