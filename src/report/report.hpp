// The report: a finished run's outputs as one self-contained HTML page (OUTDIR/report.html)
// with a 3D viewer of the phases and the cycle's plots, and PNG figures rendered from it by
// headless Chromium. Reads the files a run wrote; the page's script is bundled from web/ at
// build time and embedded in the library. See docs/report.md.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace rvmedial {

struct ReportParams {
  // The viewer's meshes are simplified by vertex clustering (report/clustering.hpp) on
  // a grid of these cells, mm, so that a 25-phase heart stays a page of a few MB: about
  // 15 MB at the defaults, against 150 MB for the full meshes. The files keep every vertex.
  double surface_cell_mm = 2.0;
  double medial_cell_mm = 1.5;
};

struct ReportFigures {
  std::size_t bytes = 0;  // the page's size
  int phases = 0;         // phases of the run
  int phases_shown = 0;   // with meshes in the viewer
  double seconds = 0;     // time to build the page
};

// Reads OUTDIR's summary.json and tracking.json, and per phase report.json, surface.vtp,
// medial.vtp and scaffold.vtp, and writes `html` (atomically). A failed phase, or one whose
// meshes are gone, is listed without a 3D view. Throws InputError naming the file when
// summary.json is missing or a file cannot be read, OutputError when the page cannot be
// written.
ReportFigures write_report(const std::filesystem::path& outdir, const std::filesystem::path& html,
                           const ReportParams& params = {});

// The embedded page script (web/src, bundled by esbuild).
std::string report_script();

// `s` made safe inside <script>: "</" must not start "</script>" (JSON and JavaScript both
// read "<\/" as "</").
std::string script_safe(std::string s);

// Every character of `s` is one of base64's (A-Z, a-z, 0-9, +, /, =): such a string can go
// into the page as it is, with no escaping. True for the empty string.
bool is_base64(const std::string& s);

struct FigureParams {
  int width = 1200, height = 900;  // pixels at 96 dpi
  int dpi = 192;                   // the PNGs are width x dpi/96 by height x dpi/96 pixels
  std::string chromium;  // the browser; empty: chromium, chromium-browser or google-chrome on PATH
  double timeout_s = 120;  // per figure
};

// PNG figures from OUTDIR/report.html (written first when missing) by headless Chromium: the
// end-diastolic and end-systolic phases from the front and the side, coloured by tracked
// region, and the volume curve, into `dir`. Returns the files written. Throws InputError when
// the run has no cycle figures, OutputError when Chromium is missing or fails (naming it).
std::vector<std::filesystem::path> write_figures(const std::filesystem::path& outdir,
                                                 const std::filesystem::path& dir,
                                                 const FigureParams& params = {});

}  // namespace rvmedial
