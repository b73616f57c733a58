#include "pipeline/series.hpp"

#include <cmath>
#include <cstdio>

#include "io/json_io.hpp"
#include "io/series.hpp"

namespace rvmedial::pipeline {

namespace fs = std::filesystem;

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// The per-phase figures of summary.json and phases.csv, in that order.
const char* const kCounts[] = {"sheets",      "rim_curves", "seam_curves",
                               "a1a3_points", "a14_points", "pieces"};
const char* const kTimings[] = {"read",      "surface",     "delaunay",
                                "medial",    "scaffold",    "curvature",
                                "partition", "surface_map", "reconstruction"};

nlohmann::json phase_summary(const PhaseResult& r) {
  nlohmann::json p{
      {"phase", r.index}, {"dir", r.dir}, {"source", r.source}, {"ok", r.error.empty()}};
  if (!std::isnan(r.time_ms)) p["time_ms"] = r.time_ms;
  if (!r.error.empty()) {
    p["error"] = r.error;
    return p;
  }
  const nlohmann::json& rep = r.report;
  p["resumed"] = r.resumed;
  p["volume_ml"] = rep["surface"]["volume_ml"];
  p["area_mm2"] = rep["surface"]["area_mm2"];
  p["samples"] = rep["surface"]["samples"];
  for (const char* c : kCounts) p["counts"][c] = rep["scaffold"]["counts"][c];
  p["cuts"] = rep["partition"]["cuts"];
  p["euler_characteristic"] = rep["medial"]["euler_characteristic"];
  p["components"] = rep["medial"]["components"];
  p["reconstruction_error"] = rep["medial"]["reconstruction_error"];
  p["timings_s"] = rep["timings_s"];
  return p;
}

}  // namespace

nlohmann::json events_json(const Tracking& t) {
  nlohmann::json out = nlohmann::json::array();
  for (const TrackEvent& e : t.events)
    out.push_back({{"phase", e.phase},
                   {"kind", to_string(e.kind)},
                   {"from", e.from},
                   {"to", e.to},
                   {"closing", e.closing}});
  return out;
}

Persistence persistence(const std::vector<PhaseResult>& results, const SeriesTracking& tr) {
  Persistence out;
  out.phases = static_cast<int>(tr.phase_of.size());
  if (tr.phase_of.empty()) return out;
  std::vector<int> seen(static_cast<std::size_t>(tr.pieces.ids), 0);
  for (std::size_t t = 0; t < tr.phase_of.size(); ++t) {
    std::vector<char> here(seen.size(), 0);
    for (int id : tr.pieces.id[t])
      if (id >= 0) here[static_cast<std::size_t>(id)] = 1;
    for (std::size_t k = 0; k < seen.size(); ++k) seen[k] += here[k];
  }
  std::vector<char> kept(seen.size(), 0);
  for (std::size_t k = 0; k < seen.size(); ++k)
    if (seen[k] == out.phases) {
      kept[k] = 1;
      out.ids.push_back(static_cast<int>(k));
    }
  for (std::size_t t = 0; t < tr.phase_of.size(); ++t) {
    const PhaseResult& r = results[static_cast<std::size_t>(tr.phase_of[t])];
    double total = 0, in = 0;
    for (std::size_t k = 0; k < r.pieces.size(); ++k) {
      total += r.pieces[k].surface_area_mm2;
      const int id = tr.pieces.id[t][k];
      if (id >= 0 && kept[static_cast<std::size_t>(id)]) in += r.pieces[k].surface_area_mm2;
    }
    out.surface_share += total > 0 ? in / total : 0;
  }
  out.surface_share /= out.phases;
  return out;
}

namespace {

int write_tracked(const std::vector<PhaseResult>& results, const SeriesTracking& tr,
                  const RegionTable& regions, const TrackParams& params, const fs::path& outdir) {
  int untracked = 0;
  // tracking.json: every tracked piece with its figures per phase, then the events.
  nlohmann::json pieces = nlohmann::json::array();
  for (int id = 0; id < tr.pieces.ids; ++id)
    pieces.push_back({{"id", id},
                      {"name", regions.name[static_cast<std::size_t>(id)]},
                      {"touches", regions.touches[static_cast<std::size_t>(id)]},
                      {"phases", nlohmann::json::array()},
                      {"piece", nlohmann::json::array()},
                      {"sheet", nlohmann::json::array()},
                      {"area_mm2", nlohmann::json::array()},
                      {"mean_radius_mm", nlohmann::json::array()},
                      {"surface_area_mm2", nlohmann::json::array()},
                      {"region", nlohmann::json::array()}});
  // The region's figures per phase it is present in (several pieces of one part add up).
  auto or_null = [](double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); };
  for (int id = 0; id < tr.pieces.ids; ++id)
    for (std::size_t t = 0; t < tr.phase_of.size(); ++t) {
      const RegionRow& row = regions.rows[static_cast<std::size_t>(id)][t];
      if (std::isnan(row.volume_ml)) continue;
      pieces[static_cast<std::size_t>(id)]["region"].push_back(
          {{"phase", tr.phase_of[t]},
           {"volume_ml", row.volume_ml},
           {"surface_area_mm2", row.surface_area_mm2},
           {"mean_radius_mm", or_null(row.mean_radius_mm)},
           {"max_radius_mm", row.max_radius_mm},
           {"regional_ef", or_null(row.regional_ef)},
           {"area_strain", or_null(row.area_strain)}});
    }
  std::vector<std::vector<std::string>> piece_rows;
  for (std::size_t t = 0; t < tr.phase_of.size(); ++t) {
    const PhaseResult& r = results[static_cast<std::size_t>(tr.phase_of[t])];
    for (std::size_t k = 0; k < r.pieces.size(); ++k) {
      const int id = tr.pieces.id[t][k];
      const PieceFigures& f = r.pieces[k];
      const int sheet_id = f.sheet >= 0 ? tr.sheets.id[t][static_cast<std::size_t>(f.sheet)] : -1;
      if (id < 0) {  // no surface region, so not tracked: listed in pieces.csv with id -1
        ++untracked;
        piece_rows.push_back({"-1", std::to_string(r.index), std::to_string(k),
                              std::to_string(f.sheet), std::to_string(sheet_id), number(f.area_mm2),
                              number(f.mean_radius_mm), number(f.surface_area_mm2)});
        continue;
      }
      nlohmann::json& p = pieces[static_cast<std::size_t>(id)];
      p["phases"].push_back(r.index);
      p["piece"].push_back(k);
      p["sheet"].push_back(sheet_id);
      p["area_mm2"].push_back(f.area_mm2);
      p["mean_radius_mm"].push_back(f.mean_radius_mm);
      p["surface_area_mm2"].push_back(f.surface_area_mm2);
      piece_rows.push_back({std::to_string(id), std::to_string(r.index), std::to_string(k),
                            std::to_string(f.sheet), std::to_string(sheet_id), number(f.area_mm2),
                            number(f.mean_radius_mm), number(f.surface_area_mm2)});
    }
  }
  nlohmann::json sheets = nlohmann::json::array();
  for (int id = 0; id < tr.sheets.ids; ++id)
    sheets.push_back({{"id", id}, {"phases", nlohmann::json::array()}});
  for (std::size_t t = 0; t < tr.phase_of.size(); ++t)
    for (int id : tr.sheets.id[t])
      if (id >= 0)
        sheets[static_cast<std::size_t>(id)]["phases"].push_back(
            results[static_cast<std::size_t>(tr.phase_of[t])].index);
  auto cycle = [](const Tracking& t) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& [last, first] : t.cycle) out.push_back({{"last", last}, {"first", first}});
    return out;
  };
  io::write_json(
      {{"measure",
        "overlap of the surface regions of consecutive phases: each surface sample maps to the "
        "nearest sample of the other phase within max_distance_mm; two labels are linked when at "
        "least min_share of either one's area maps onto the other"},
       {"parameters",
        {{"max_distance_mm", params.max_distance_mm},
         {"min_share", params.min_share},
         {"min_event_area", params.min_event_area},
         {"closed_cycle", params.closed_cycle}}},
       {"pieces", pieces},
       {"events", events_json(tr.pieces)},
       {"cycle", cycle(tr.pieces)},
       {"sheets",
        {{"tracks", sheets}, {"events", events_json(tr.sheets)}, {"cycle", cycle(tr.sheets)}}}},
      outdir / "tracking.json");
  io::write_csv({"id", "phase", "piece", "sheet", "tracked_sheet", "area_mm2", "mean_radius_mm",
                 "surface_area_mm2"},
                piece_rows, outdir / "pieces.csv");
  write_region_tables(regions, results, tr, outdir);

  // series.pvd: the phases that succeeded, surface / medial / scaffold as three blocks.
  bool stated_times = !tr.phase_of.empty();
  for (int i : tr.phase_of)
    stated_times = stated_times && !std::isnan(results[static_cast<std::size_t>(i)].time_ms);
  std::vector<io::PvdEntry> entries;
  for (int i : tr.phase_of) {
    const PhaseResult& r = results[static_cast<std::size_t>(i)];
    const double time = stated_times ? r.time_ms : r.index;  // ms where known
    int part = 0;
    for (const char* name : {"surface", "medial", "scaffold"})
      entries.push_back({time, part++, name, r.dir + "/" + name + ".vtp"});
  }
  io::write_pvd(entries, outdir / "series.pvd");
  return untracked;
}

void write_tables(const std::vector<PhaseResult>& results, const SeriesTracking& tr,
                  const RegionTable& regions, const nlohmann::json& extra, const fs::path& outdir) {
  // summary.json and phases.csv: one entry per phase, failed ones with their reason.
  nlohmann::json summary = extra;
  summary["phases"] = nlohmann::json::array();
  std::vector<std::vector<std::string>> rows;
  int failed = 0;
  for (const PhaseResult& r : results) {
    const nlohmann::json p = phase_summary(r);
    summary["phases"].push_back(p);
    failed += !r.error.empty();
    std::vector<std::string> row{
        std::to_string(r.index),     r.dir,   r.source,
        r.error.empty() ? "1" : "0", r.error, std::isnan(r.time_ms) ? "" : number(r.time_ms)};
    auto field = [&](const nlohmann::json& j) {
      row.push_back(j.is_null() ? "" : number(j.get<double>()));
    };
    if (r.error.empty()) {
      for (const char* k : {"volume_ml", "area_mm2", "samples"}) field(p[k]);
      for (const char* c : kCounts) field(p["counts"][c]);
      for (const char* k : {"cuts", "euler_characteristic", "components", "reconstruction_error"})
        field(p[k]);
      for (const char* k : kTimings) field(p["timings_s"].value(k, nlohmann::json()));
    } else {
      row.resize(row.size() + 3 + std::size(kCounts) + 4 + std::size(kTimings));
    }
    rows.push_back(std::move(row));
  }
  summary["failed"] = failed;
  summary["tracking"] = {{"pieces", tr.pieces.ids},
                         {"sheets", tr.sheets.ids},
                         {"piece_events", tr.pieces.events.size()},
                         {"sheet_events", tr.sheets.events.size()}};
  const Persistence kept = persistence(results, tr);
  summary["persistence"] = {{"ids_in_every_phase", kept.ids},
                            {"surface_share", kept.surface_share},
                            {"tracked_phases", kept.phases}};
  summary["cycle"] = cycle_json(regions);
  io::write_json(summary, outdir / "summary.json");
  std::vector<std::string> header{"phase",   "dir",       "source",   "ok",     "error",
                                  "time_ms", "volume_ml", "area_mm2", "samples"};
  for (const char* c : kCounts) header.push_back(c);
  for (const char* k : {"cuts", "euler_characteristic", "components", "reconstruction_error"})
    header.push_back(k);
  for (const char* k : kTimings) header.push_back(std::string("t_") + k + "_s");
  io::write_csv(header, rows, outdir / "phases.csv");
}

}  // namespace

int write_series(const std::vector<PhaseResult>& results, const SeriesTracking& tr,
                 const RegionTable& regions, const TrackParams& params, const nlohmann::json& extra,
                 const fs::path& outdir) {
  int untracked = 0;
  if (tr.phase_of.empty()) {
    // No phase succeeded: nothing to track or show. Only summary.json and phases.csv (with
    // every phase's reason) are written; series files of an earlier run would describe
    // phases this run does not have, so they go.
    for (const char* name :
         {"series.pvd", "tracking.json", "pieces.csv", "regions.csv", "regions_labels.txt"}) {
      std::error_code ec;
      fs::remove(outdir / name, ec);
    }
  } else {
    untracked = write_tracked(results, tr, regions, params, outdir);
  }
  write_tables(results, tr, regions, extra, outdir);
  return untracked;
}

}  // namespace rvmedial::pipeline
