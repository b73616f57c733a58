// The cohort's tables and page from the subjects' outputs (cohort.hpp, write_cohort).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "cohort/cohort.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/json_io.hpp"
#include "io/series.hpp"
#include "report/report.hpp"

namespace rvmedial::cohort {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}

// A CSV table with its columns by name.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Table read_table(const fs::path& path) {
  Table t;
  if (!fs::exists(path)) return t;
  auto rows = io::read_csv(path);
  if (rows.empty()) return t;
  t.header = std::move(rows.front());
  t.rows.assign(std::make_move_iterator(rows.begin() + 1), std::make_move_iterator(rows.end()));
  return t;
}

double as_number(const std::string& s) {
  if (s.empty()) return NAN;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return NAN;
  }
}

// The medial axis's mean radius in a phase: the pieces' mean radii weighted by their areas.
double mean_radius(const Table& pieces, int phase) {
  const int p = pieces.column("phase"), a = pieces.column("area_mm2"),
            r = pieces.column("mean_radius_mm");
  if (p < 0 || a < 0 || r < 0) return NAN;
  double sum = 0, area = 0;
  for (const auto& row : pieces.rows)
    if (static_cast<int>(as_number(row[p])) == phase) {
      sum += as_number(row[a]) * as_number(row[r]);
      area += as_number(row[a]);
    }
  return area > 0 ? sum / area : NAN;
}

// Per region name, the regional ejection fraction of the regions of that name together
// (1 - their volume at ES / their volume at ED).
std::map<std::string, double> named_ef(const Table& regions, int ed, int es) {
  const int p = regions.column("phase"), n = regions.column("name"),
            v = regions.column("volume_ml");
  std::map<std::string, std::pair<double, double>> volumes;  // name: ED, ES
  if (p < 0 || n < 0 || v < 0) return {};
  for (const auto& row : regions.rows) {
    if (row[n].empty()) continue;
    const int phase = static_cast<int>(as_number(row[p]));
    if (phase == ed) volumes[row[n]].first += as_number(row[v]);
    if (phase == es) volumes[row[n]].second += as_number(row[v]);
  }
  std::map<std::string, double> ef;
  for (const auto& [name, edes] : volumes)
    if (edes.first > 0) ef[name] = 1 - edes.second / edes.first;
  return ef;
}

std::string column_name(std::string name) {
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return "ef_" + name;
}

struct Row {
  std::map<std::string, std::string> text;  // column: value
  std::map<std::string, double> values;     // numeric columns, for the page
};

// The fixed columns of cohort.csv, then one ef_NAME per region name of any subject.
const std::vector<std::pair<std::string, std::string>> kColumns = {
    {"phases", "phases"},
    {"edv_ml", "EDV (ml)"},
    {"esv_ml", "ESV (ml)"},
    {"sv_ml", "stroke volume (ml)"},
    {"ef", "ejection fraction"},
    {"ed_phase", "ED phase"},
    {"es_phase", "ES phase"},
    {"sheets_ed", "significant sheets at ED"},
    {"sheets_es", "significant sheets at ES"},
    {"pieces_ed", "pieces at ED"},
    {"pieces_es", "pieces at ES"},
    {"persistent_parts", "parts in every phase"},
    {"persistent_surface_share", "surface share of the persistent parts"},
    {"mean_radius_ed_mm", "mean medial radius at ED (mm)"},
    {"mean_radius_es_mm", "mean medial radius at ES (mm)"},
};

Row subject_row(const Subject& s, const fs::path& dir, Table& regions_out) {
  Row row;
  row.text["subject"] = s.name;
  row.text["group"] = s.group;
  const fs::path status_file = dir / "status.json";
  if (!fs::exists(status_file)) {
    row.text["ok"] = "0";
    row.text["error"] = "not run (no status.json yet: run the workflow)";
    return row;
  }
  const json status = io::read_json(status_file);
  const bool ok = status.value("ok", false);
  row.text["ok"] = ok ? "1" : "0";
  row.text["error"] = status.value("error", std::string());
  auto put = [&](const std::string& key, double v) {
    row.text[key] = number(v);
    if (std::isfinite(v)) row.values[key] = v;
  };
  put("phases", status.value("phases", 0));
  if (!ok || !fs::exists(dir / "summary.json")) return row;
  const json summary = io::read_json(dir / "summary.json");
  const json cycle = summary.value("cycle", json::object());
  if (!cycle.contains("ed_phase")) return row;
  const int ed = cycle["ed_phase"].get<int>(), es = cycle["es_phase"].get<int>();
  for (const char* k : {"edv_ml", "esv_ml", "sv_ml", "ef", "ed_phase", "es_phase"})
    put(k, cycle.value(k, NAN));
  for (const json& p : summary.value("phases", json::array())) {
    const int phase = p.value("phase", -1);
    const std::string when = phase == ed ? "_ed" : phase == es ? "_es" : "";
    if (when.empty() || !p.contains("counts")) continue;
    put("sheets" + when, p["counts"].value("sheets", NAN));
    put("pieces" + when, p["counts"].value("pieces", NAN));
  }
  const json persistence = summary.value("persistence", json::object());
  put("persistent_parts",
      static_cast<double>(persistence.value("ids_in_every_phase", json::array()).size()));
  put("persistent_surface_share", persistence.value("surface_share", NAN));
  const Table pieces = read_table(dir / "pieces.csv");
  put("mean_radius_ed_mm", mean_radius(pieces, ed));
  put("mean_radius_es_mm", mean_radius(pieces, es));
  const Table regions = read_table(dir / "regions.csv");
  for (const auto& [name, ef] : named_ef(regions, ed, es)) put(column_name(name), ef);
  // cohort_regions.csv: the subject's regions.csv rows behind its subject and group.
  if (regions_out.header.empty() && !regions.header.empty()) {
    regions_out.header = {"subject", "group"};
    regions_out.header.insert(regions_out.header.end(), regions.header.begin(),
                              regions.header.end());
  }
  for (const auto& r : regions.rows) {
    std::vector<std::string> out = {s.name, s.group};
    for (std::size_t c = 2; c < regions_out.header.size(); ++c) {
      const int at = regions.column(regions_out.header[c]);
      out.push_back(at >= 0 ? r[static_cast<std::size_t>(at)] : "");
    }
    regions_out.rows.push_back(std::move(out));
  }
  return row;
}

constexpr const char* kPage = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>rvmedial cohort</title>
<style>
body { font: 14px/1.4 system-ui, sans-serif; margin: 0 14px 14px 14px; color: #222; }
h1 { font-size: 18px; }
#plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(360px, 1fr)); gap: 8px; }
.plot { height: 300px; }
table { border-collapse: collapse; font-size: 12px; margin-top: 10px; }
td, th { border: 1px solid #ddd; padding: 2px 6px; }
.failed { color: #b00; }
</style></head>
<body>
<h1>rvmedial cohort</h1><div id="summary"></div>
<div id="plots"></div>
<h2>Subjects</h2><table id="subjects"></table>
<pre id="selftest" hidden></pre>
<script type="application/json" id="rvmedial-data">)";

}  // namespace

CohortFigures write_cohort(const std::vector<Subject>& subjects, const fs::path& out) {
  CohortFigures figures;
  std::vector<Row> rows;
  Table regions;
  std::set<std::string> named;  // the ef_NAME columns
  for (const Subject& s : subjects) {
    Row row = subject_row(s, subject_dir(out, s.name), regions);
    for (const auto& [key, v] : row.values)
      if (key.rfind("ef_", 0) == 0) named.insert(key);
    ++figures.subjects;
    ++(row.text["ok"] == "1" ? figures.ok : figures.failed);
    rows.push_back(std::move(row));
  }
  std::vector<std::pair<std::string, std::string>> columns = kColumns;
  for (const std::string& k : named) columns.emplace_back(k, "regional EF, " + k.substr(3));
  std::vector<std::string> header = {"subject", "group", "ok", "error"};
  for (const auto& c : columns) header.push_back(c.first);
  std::vector<std::vector<std::string>> table;
  json data = {{"metrics", json::array()}, {"subjects", json::array()}};
  for (const auto& [key, label] : columns)
    if (key != "ed_phase" && key != "es_phase" && key != "phases")
      data["metrics"].push_back({{"key", key}, {"label", label}});
  for (Row& row : rows) {
    std::vector<std::string> line;
    for (const std::string& h : header) line.push_back(row.text[h]);
    table.push_back(std::move(line));
    const std::string name = row.text["subject"];
    const bool has_report = fs::exists(subject_dir(out, name) / "report.html");
    data["subjects"].push_back({{"subject", name},
                                {"group", row.text["group"]},
                                {"ok", row.text["ok"] == "1"},
                                {"error", row.text["error"]},
                                {"report", has_report ? "subjects/" + name + "/report.html" : ""},
                                {"values", row.values}});
  }
  io::write_csv(header, table, out / "cohort.csv");
  if (regions.header.empty())
    regions.header = {"subject", "group", "id", "phase", "time_ms", "name", "volume_ml"};
  io::write_csv(regions.header, regions.rows, out / "cohort_regions.csv");
  static const std::string script = script_safe(cohort_script());
  io::write_text_atomically(out / "cohort.html", std::string(kPage) + script_safe(data.dump()) +
                                                     "</script>\n<script>" + script +
                                                     "</script>\n</body></html>\n");
  return figures;
}

}  // namespace rvmedial::cohort
