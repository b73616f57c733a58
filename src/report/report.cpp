#include "report/report.hpp"

#include <tbb/parallel_for.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/json_io.hpp"
#include "report/viewer_mesh.hpp"

namespace rvmedial {

namespace fs = std::filesystem;
using namespace report_detail;

namespace {

// The page around the data and the script. The layout's element ids are the script's.
constexpr const char* kHead = R"(<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>rvmedial report: )";

constexpr const char* kBody = R"(</title>
<style>
body { font: 14px/1.4 system-ui, sans-serif; margin: 0; color: #222; }
header { padding: 8px 14px; background: #f3f4f6; border-bottom: 1px solid #ddd; }
h1 { font-size: 18px; margin: 0 0 4px 0; }
main { display: grid; grid-template-columns: minmax(420px, 1.2fr) 1fr; gap: 10px; padding: 10px; }
#viewer { display: flex; flex-direction: column; gap: 6px; }
#view { width: 100%; height: 62vh; min-height: 380px; border: 1px solid #ccc; display: block; }
.controls { display: flex; flex-wrap: wrap; gap: 10px; align-items: center; }
.plot { width: 100%; height: 330px; }
#legend { font-size: 12px; }
.swatch { display: inline-block; width: 11px; height: 11px; margin: 0 3px 0 8px; border: 1px solid #555; vertical-align: middle; }
section { padding: 0 14px 14px 14px; }
table { border-collapse: collapse; font-size: 12px; }
td, th { border: 1px solid #ddd; padding: 2px 6px; text-align: right; }
pre { font-size: 11px; background: #f7f7f7; padding: 6px; max-height: 300px; overflow: auto; }
body.figure header, body.figure #plots, body.figure section, body.figure .controls, body.figure #legend { display: none; }
body.figure main { display: block; padding: 0; }
body.figure #view { width: 100vw; height: 100vh; border: 0; }
body.volume-figure header, body.volume-figure #viewer, body.volume-figure section,
body.volume-figure #plots > :not(#plot-volume) { display: none; }
body.volume-figure main { display: block; padding: 0; }
body.volume-figure #plot-volume { width: 100vw; height: 100vh; }
</style></head>
<body>
<header><h1>rvmedial report</h1><div id="summary"></div></header>
<main>
<div id="viewer">
<div class="controls">
<button id="play">play</button>
<input id="phase" type="range" min="0" max="0" step="1" value="0" style="width: 220px">
<span id="phase-label"></span>
<label>surface opacity <input id="opacity" type="range" min="0" max="1" step="0.05" value="0.35"></label>
<label>medial axis colour <select id="colour-by"><option value="piece">tracked piece</option>
<option value="radius">medial radius</option><option value="curvature">Gaussian curvature</option></select></label>
<label><input id="show-surface" type="checkbox" checked> surface</label>
<label><input id="show-medial" type="checkbox" checked> medial axis</label>
<label><input id="show-scaffold" type="checkbox" checked> rims, seams, cuts, junctions</label>
<button id="view-front">front</button><button id="view-side">side</button>
</div>
<canvas id="view"></canvas>
<div id="legend"></div>
</div>
<div id="plots">
<div id="plot-volume" class="plot"></div>
<div id="plot-regions" class="plot"></div>
<div id="plot-lifetimes" class="plot"></div>
<div id="plot-counts" class="plot"></div>
</div>
</main>
<section><h2>Phases: quality and timings</h2><table id="quality"></table></section>
<section><h2>Parameters</h2><pre id="parameters"></pre></section>
<pre id="selftest" hidden></pre>
<script type="application/json" id="rvmedial-data">)";

std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

// The 95th percentile of |K| over every medial triangle of the phases, for the colour scale
// (a few triangles at junctions reach 100 times the sheets' curvature).
double curvature_scale(const std::vector<ViewerPhase>& phases, const std::vector<char>& have) {
  std::vector<float> all;
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (have[i])
      for (float k : phases[i].medial.values.at("curvature")) all.push_back(std::abs(k));
  if (all.empty()) return 1;
  const auto at =
      all.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(all.size() - 1));
  std::nth_element(all.begin(), at, all.end());
  return *at > 0 ? *at : 1;
}

// The meshes' base64 strings moved out of `j` into `out`, each replaced by a marker holding
// its number: they are most of the page (6 MB for 10 heart phases), and dump() checks each
// character for escaping, then script_safe copies the page again; base64 needs neither (no
// quote, backslash or '<'), so the strings are written into the page as they are (the report
// at a run's end: 25 -> 14 ms on 10 heart phases; the same bytes).
constexpr const char* kMarker =
    "\x01"
    "b64:";

bool base64_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
         c == '/' || c == '=';
}

void take_payloads(nlohmann::json& j, std::vector<std::string>& out) {
  if (j.is_object() || j.is_array()) {
    for (auto& v : j) take_payloads(v, out);
  } else if (j.is_string() && is_base64(j.get_ref<const std::string&>())) {
    out.push_back(std::move(j.get_ref<std::string&>()));
    j = kMarker + std::to_string(out.size() - 1);
  }
}

// Where the payloads' markers are in the dumped page data (dump() writes a marker's \x01 as
// \u0001): the span of each, quotes excluded; empty unless they come back in order, one for
// each payload (else a string of the page's own looked like one: the page is then dumped
// whole, as before).
std::vector<std::pair<std::size_t, std::size_t>> find_markers(const std::string& dumped,
                                                              std::size_t payloads) {
  const std::string marker = "\"\\u0001b64:";
  std::vector<std::pair<std::size_t, std::size_t>> spans;
  for (std::size_t found = dumped.find(marker); found != std::string::npos;
       found = dumped.find(marker, found + 1)) {
    const std::size_t digits = found + marker.size(), end = dumped.find('"', digits);
    if (spans.size() == payloads || end == std::string::npos ||
        dumped.compare(digits, end - digits, std::to_string(spans.size())) != 0)
      return {};
    spans.emplace_back(found + 1, end);
  }
  if (spans.size() != payloads) return {};
  return spans;
}

// The payloads back in place of their markers (the same walk as take_payloads).
void restore_payloads(nlohmann::json& j, std::vector<std::string>& payload, std::size_t& next) {
  if (j.is_object() || j.is_array()) {
    for (auto& v : j) restore_payloads(v, payload, next);
  } else if (j.is_string() && j.get_ref<const std::string&>().rfind(kMarker, 0) == 0) {
    j = std::move(payload[next++]);
  }
}

}  // namespace

// Sixteen characters at a time (SSE2, part of x86-64): checking the 6 MB of payloads one
// character at a time was 5 of the report's 14.5 ms at a run's end (10 heart phases).
bool is_base64(const std::string& s) {
  std::size_t i = 0;
#if defined(__SSE2__)
  auto in = [](__m128i v, char lo, char hi) {  // signed bytes: 0x80 and above fail every range
    return _mm_and_si128(_mm_cmpgt_epi8(v, _mm_set1_epi8(static_cast<char>(lo - 1))),
                         _mm_cmplt_epi8(v, _mm_set1_epi8(static_cast<char>(hi + 1))));
  };
  for (; i + 16 <= s.size(); i += 16) {
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s.data() + i));
    const __m128i ok =
        _mm_or_si128(_mm_or_si128(_mm_or_si128(in(v, 'A', 'Z'), in(v, 'a', 'z')), in(v, '0', '9')),
                     _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi8(v, _mm_set1_epi8('+')),
                                               _mm_cmpeq_epi8(v, _mm_set1_epi8('/'))),
                                  _mm_cmpeq_epi8(v, _mm_set1_epi8('='))));
    if (_mm_movemask_epi8(ok) != 0xFFFF) return false;
  }
#endif
  return std::all_of(s.begin() + static_cast<std::ptrdiff_t>(i), s.end(), base64_char);
}

std::string script_safe(std::string s) {
  for (std::size_t at = s.find("</"); at != std::string::npos; at = s.find("</", at + 3))
    s.replace(at, 2, "<\\/");
  return s;
}

ReportFigures write_report(const fs::path& outdir, const fs::path& html,
                           const ReportParams& params) {
  return report_detail::write_report(outdir, html, params, {});
}

ReportFigures report_detail::write_report(const fs::path& outdir, const fs::path& html,
                                          const ReportParams& params,
                                          std::map<std::string, ViewerPhase> built) {
  const auto start = std::chrono::steady_clock::now();
  if (!(params.surface_cell_mm > 0) || !(params.medial_cell_mm > 0))
    throw ParameterError("the report's mesh cells must be > 0 mm");
  const fs::path summary_file = outdir / "summary.json";
  if (!fs::exists(summary_file))
    throw InputError(summary_file.string() +
                     ": not found; give the output folder of an rvmedial run");
  const nlohmann::json summary = io::read_json(summary_file);
  nlohmann::json tracking = nlohmann::json::object();
  if (fs::exists(outdir / "tracking.json")) tracking = io::read_json(outdir / "tracking.json");
  const nlohmann::json& phases = summary.at("phases");
  const std::size_t n = phases.size();

  // Per phase: the time and parameters from its report.json, the meshes from its files.
  std::vector<ViewerPhase> meshes(n);
  std::vector<char> have(n, 0);
  std::vector<nlohmann::json> reports(n);
  tbb::parallel_for(std::size_t{0}, n, std::size_t{1}, [&](std::size_t i) {
    const nlohmann::json& p = phases[i];
    if (!p.value("ok", false)) return;
    const std::string name = p.at("dir").get<std::string>();
    const fs::path dir = outdir / name;
    if (fs::exists(dir / "report.json")) reports[i] = io::read_json(dir / "report.json");
    if (const auto it = built.find(name); it != built.end()) {
      meshes[i] = std::move(it->second);  // each task its own element: no race
      have[i] = 1;
      return;
    }
    if (!fs::exists(dir / "surface.vtp") || !fs::exists(dir / "medial.vtp") ||
        !fs::exists(dir / "scaffold.vtp"))
      return;
    meshes[i] = viewer_phase(dir, params.surface_cell_mm, params.medial_cell_mm);
    have[i] = 1;
  });
  Bounds bounds{std::numeric_limits<double>::infinity(),  std::numeric_limits<double>::infinity(),
                std::numeric_limits<double>::infinity(),  -std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double r_lo = std::numeric_limits<double>::infinity(), r_hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!have[i]) continue;
    for (int k = 0; k < 3; ++k) {
      bounds[static_cast<std::size_t>(k)] = std::min(bounds[static_cast<std::size_t>(k)],
                                                     meshes[i].bounds[static_cast<std::size_t>(k)]);
      bounds[static_cast<std::size_t>(k) + 3] =
          std::max(bounds[static_cast<std::size_t>(k) + 3],
                   meshes[i].bounds[static_cast<std::size_t>(k) + 3]);
    }
    for (float r : meshes[i].medial.values.at("radius")) {
      r_lo = std::min(r_lo, static_cast<double>(r));
      r_hi = std::max(r_hi, static_cast<double>(r));
    }
  }
  ReportFigures figures;
  figures.phases = static_cast<int>(n);
  nlohmann::json data = {{"version", summary.value("version", "")},
                         {"seconds", summary.value("seconds", 0.0)},
                         {"threads", summary.value("threads", 0)},
                         {"cycle", summary.value("cycle", nlohmann::json())},
                         {"persistence", summary.value("persistence", nlohmann::json())},
                         {"tracking",
                          {{"pieces", tracking.value("pieces", nlohmann::json::array())},
                           {"events", tracking.value("events", nlohmann::json::array())}}},
                         {"parameters", nlohmann::json::object()},
                         {"names", nlohmann::json::object()},
                         {"phases", nlohmann::json::array()},
                         {"meshes", nlohmann::json::array()}};
  for (const auto& piece : data["tracking"]["pieces"])
    if (!piece.value("name", std::string()).empty())
      data["names"][std::to_string(piece.at("id").get<int>())] = piece.at("name");
  // The meshes' encodings (quantised, base64) in parallel: the report is written at the
  // run's end, which nothing else runs beside (10 heart phases: 26 ms to 23 ms).
  std::vector<nlohmann::json> encoded(n);
  tbb::parallel_for(std::size_t{0}, n, std::size_t{1}, [&](std::size_t i) {
    if (have[i]) encoded[i] = encode(meshes[i], bounds);
  });
  for (std::size_t i = 0; i < n; ++i) {
    nlohmann::json p = phases[i];
    if (reports[i].is_object()) {
      if (reports[i].contains("time_ms")) p["time_ms"] = reports[i]["time_ms"];
      if (data["parameters"].empty() && reports[i].contains("parameters"))
        data["parameters"] = reports[i]["parameters"];
    }
    data["phases"].push_back(p);
    if (have[i]) {
      data["meshes"].push_back(std::move(encoded[i]));
      ++figures.phases_shown;
    } else {
      data["meshes"].push_back(nullptr);
    }
  }
  if (figures.phases_shown == 0) bounds = {0, 0, 0, 1, 1, 1};
  data["bounds"] = bounds;
  data["ranges"] = {
      {"radius", {figures.phases_shown ? r_lo : 0.0, figures.phases_shown ? r_hi : 1.0}},
      {"curvature", curvature_scale(meshes, have)}};
  fs::path named = fs::absolute(outdir).lexically_normal();
  if (named.filename().empty()) named = named.parent_path();  // "out/" names "out"
  const std::string title = html_text(named.filename().string());
  // The bundled script is the same for every page: made safe once per process.
  static const std::string script = script_safe(report_script());
  std::vector<std::string> payload;
  take_payloads(data["meshes"], payload);
  std::string dumped = script_safe(data.dump());
  auto spans = find_markers(dumped, payload.size());
  if (spans.empty() && !payload.empty()) {
    std::size_t next = 0;
    restore_payloads(data["meshes"], payload, next);
    payload.clear();
    dumped = script_safe(data.dump());
  }
  const std::string head = std::string(kHead) + title + kBody,
                    tail = "</script>\n<script>" + script + "</script>\n</body></html>\n";
  std::size_t bytes = 0;
  io::write_atomically(html, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    auto write = [&](const char* text, std::size_t size) {
      out.write(text, static_cast<std::streamsize>(size));
      bytes += size;
    };
    write(head.data(), head.size());
    std::size_t at = 0;  // the dumped data, each marker's span replaced by its payload
    for (std::size_t k = 0; k < spans.size(); ++k) {
      write(dumped.data() + at, spans[k].first - at);
      write(payload[k].data(), payload[k].size());
      at = spans[k].second;
    }
    write(dumped.data() + at, dumped.size() - at);
    write(tail.data(), tail.size());
    out.close();
    if (!out) throw OutputError(html.string() + ": cannot write (disk full or no permission?)");
  });
  figures.bytes = bytes;
  figures.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return figures;
}

}  // namespace rvmedial
