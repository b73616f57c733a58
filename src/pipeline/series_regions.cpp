#include "pipeline/series_regions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/atomic_file.hpp"
#include "io/json_io.hpp"
#include "io/series.hpp"
#include "pipeline/series.hpp"

namespace rvmedial::pipeline {

namespace fs = std::filesystem;

namespace {

std::string number(double x) {
  if (std::isnan(x)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string joined(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const std::string& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

nlohmann::json or_null(double x) {
  return std::isnan(x) ? nlohmann::json() : nlohmann::json(x);
}

}  // namespace

RegionTable region_table(const std::vector<PhaseResult>& results, const SeriesTracking& tr) {
  RegionTable t;
  const std::size_t phases = tr.phase_of.size(), ids = static_cast<std::size_t>(tr.pieces.ids);
  std::vector<double> volume(phases, kUnknown);
  for (std::size_t p = 0; p < phases; ++p)
    volume[p] = results[static_cast<std::size_t>(tr.phase_of[p])]
                    .report["surface"]["volume_ml"]
                    .get<double>();
  t.cycle = cycle_figures(volume);
  if (t.cycle.ed >= 0) {
    t.ed_phase = tr.phase_of[static_cast<std::size_t>(t.cycle.ed)];
    t.es_phase = tr.phase_of[static_cast<std::size_t>(t.cycle.es)];
  }
  t.rows.assign(ids, std::vector<RegionRow>(phases));
  std::vector<AnatomyAreas> anatomy(ids, AnatomyAreas{});
  for (std::size_t p = 0; p < phases; ++p) {
    const PhaseResult& r = results[static_cast<std::size_t>(tr.phase_of[p])];
    std::vector<double> weighted(ids, 0.0), weight(ids, 0.0);
    for (std::size_t k = 0; k < r.pieces.size(); ++k) {
      const int id = tr.pieces.id[p][k];
      if (id < 0) continue;
      const PieceFigures& f = r.pieces[k];
      RegionRow& row = t.rows[static_cast<std::size_t>(id)][p];
      if (std::isnan(row.volume_ml)) row = {0, 0, 0, 0, kUnknown, kUnknown};
      row.volume_ml += f.volume_ml;
      row.surface_area_mm2 += f.surface_area_mm2;
      row.max_radius_mm = std::max(row.max_radius_mm, f.max_radius_mm);
      weighted[static_cast<std::size_t>(id)] += f.mean_radius_mm * f.area_mm2;
      weight[static_cast<std::size_t>(id)] += f.area_mm2;
      for (std::size_t a = 0; a < anatomy[static_cast<std::size_t>(id)].size(); ++a)
        anatomy[static_cast<std::size_t>(id)][a] += f.anatomy[a];
    }
    for (std::size_t id = 0; id < ids; ++id)
      if (weight[id] > 0) t.rows[id][p].mean_radius_mm = weighted[id] / weight[id];
  }
  for (std::size_t id = 0; id < ids; ++id) {
    RegionSeries series;
    for (const RegionRow& row : t.rows[id]) {
      series.volume_ml.push_back(row.volume_ml);
      series.surface_area_mm2.push_back(row.surface_area_mm2);
    }
    const RegionFunction f = region_function(series, t.cycle.ed);
    for (std::size_t p = 0; p < phases; ++p) {
      t.rows[id][p].regional_ef = f.ejection_fraction[p];
      t.rows[id][p].area_strain = f.area_strain[p];
    }
  }
  t.name = region_names(anatomy);
  for (const AnatomyAreas& a : anatomy) t.touches.push_back(touched(a));
  return t;
}

void write_region_tables(const RegionTable& t, const std::vector<PhaseResult>& results,
                         const SeriesTracking& tr, const fs::path& outdir) {
  std::vector<std::vector<std::string>> rows;
  for (std::size_t id = 0; id < t.rows.size(); ++id)
    for (std::size_t p = 0; p < tr.phase_of.size(); ++p) {
      const RegionRow& row = t.rows[id][p];
      if (std::isnan(row.volume_ml)) continue;  // the region is absent in this phase
      const PhaseResult& r = results[static_cast<std::size_t>(tr.phase_of[p])];
      rows.push_back({std::to_string(id), std::to_string(r.index), number(r.time_ms), t.name[id],
                      joined(t.touches[id], ";"), number(row.volume_ml),
                      number(row.surface_area_mm2), number(row.mean_radius_mm),
                      number(row.max_radius_mm), number(row.regional_ef), number(row.area_strain)});
    }
  io::write_csv({"id", "phase", "time_ms", "name", "touches", "volume_ml", "surface_area_mm2",
                 "mean_radius_mm", "max_radius_mm", "regional_ef", "area_strain"},
                rows, outdir / "regions.csv");
  // ITK-SNAP's label description file, so the region images open with names and colours
  // (the same palette order as the viewer's: hues spread by the golden angle).
  std::string text =
      "################################################\n"
      "# ITK-SnAP Label Description File (rvmedial regions: value = tracked id + 1)\n"
      "# IDX   -R-  -G-  -B-  -A--  VIS MSH  LABEL\n"
      "################################################\n"
      "    0     0    0    0        0  0  0    \"Clear Label\"\n";
  for (std::size_t id = 0; id < t.name.size(); ++id) {
    const double h = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 6;
    const double x = 1 - std::abs(std::fmod(h, 2.0) - 1);
    const double rgb[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
    const auto* c = rgb[static_cast<int>(h) % 6];
    char line[256];
    const std::string name = t.name[id].empty() ? "region " + std::to_string(id) : t.name[id];
    std::snprintf(line, sizeof line, "%5zu %5d %4d %4d        1  1  1    \"%s\"\n", id + 1,
                  static_cast<int>(200 * c[0] + 40), static_cast<int>(200 * c[1] + 40),
                  static_cast<int>(200 * c[2] + 40), name.c_str());
    text += line;
  }
  io::write_text_atomically(outdir / "regions_labels.txt", text);
}

nlohmann::json cycle_json(const RegionTable& t) {
  nlohmann::json regions = nlohmann::json::array();
  for (std::size_t id = 0; id < t.name.size(); ++id) {
    const RegionRow* es =
        t.cycle.es >= 0 ? &t.rows[id][static_cast<std::size_t>(t.cycle.es)] : nullptr;
    regions.push_back({{"id", id},
                       {"name", t.name[id]},
                       {"touches", t.touches[id]},
                       {"regional_ef", or_null(es ? es->regional_ef : kUnknown)}});
  }
  return {{"ed_phase", t.ed_phase >= 0 ? nlohmann::json(t.ed_phase) : nlohmann::json()},
          {"es_phase", t.es_phase >= 0 ? nlohmann::json(t.es_phase) : nlohmann::json()},
          {"edv_ml", or_null(t.cycle.edv_ml)},
          {"esv_ml", or_null(t.cycle.esv_ml)},
          {"sv_ml", or_null(t.cycle.sv_ml)},
          {"ef", or_null(t.cycle.ef)},
          {"rule", "ED: the phase of largest volume, ES: of smallest; ties go to the earliest"},
          {"regions", regions}};
}

}  // namespace rvmedial::pipeline
