// rvmedial report OUTDIR and rvmedial figures OUTDIR: the page and the PNG figures of a run.
#include <cstdio>

#include "cli/common.hpp"
#include "cli/messages.hpp"
#include "report/report.hpp"

namespace rvmedial::cli {

void register_report(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "report", "Write OUTDIR/report.html (viewer and plots) from a run's outputs again");
  struct Opts {
    std::string outdir, html;
    ReportParams params;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option("OUTDIR", opts->outdir, "Output folder of `rvmedial run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("-o,--output", opts->html, "The page (default OUTDIR/report.html)");
  cmd->add_option("--surface-cell", opts->params.surface_cell_mm,
                  "The viewer's surface is simplified on cells of this size, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--medial-cell", opts->params.medial_cell_mm,
                  "The viewer's medial axis is simplified on cells of this size, mm")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->callback([opts, &exit_code] {
    const std::filesystem::path outdir(opts->outdir);
    const std::filesystem::path html =
        opts->html.empty() ? outdir / "report.html" : std::filesystem::path(opts->html);
    const ReportFigures r = write_report(outdir, html, opts->params);
    std::fprintf(user_stderr(), "rvmedial: %s: %d phases (%d in the viewer), %.1f MB, %.1f s\n",
                 html.string().c_str(), r.phases, r.phases_shown, r.bytes / 1e6, r.seconds);
    exit_code = kOk;
  });

  auto* fig = app.add_subcommand(
      "figures",
      "PNG figures of a run for a paper (ED and ES from the front and the side, coloured by "
      "region; the volume curve), rendered by headless Chromium");
  struct FigOpts {
    std::string outdir, dir;
    FigureParams params;
  };
  auto f = std::make_shared<FigOpts>();
  fig->add_option("OUTDIR", f->outdir, "Output folder of `rvmedial run`")
      ->required()
      ->check(CLI::ExistingDirectory);
  fig->add_option("-o,--output", f->dir, "Folder for the PNGs (default OUTDIR/figures)");
  fig->add_option("--width", f->params.width, "Figure width in CSS pixels (1/96 inch)")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  fig->add_option("--height", f->params.height, "Figure height in CSS pixels")
      ->capture_default_str()
      ->check(CLI::Range(64, 8192));
  fig->add_option("--dpi", f->params.dpi,
                  "Dots per inch: the PNG has width x dpi / 96 by height x dpi / 96 pixels")
      ->capture_default_str()
      ->check(CLI::Range(48, 1200));
  fig->add_option("--chromium", f->params.chromium,
                  "The Chromium executable (default: chromium, chromium-browser or "
                  "google-chrome on PATH)");
  fig->callback([f, &exit_code] {
    const std::filesystem::path outdir(f->outdir);
    const std::filesystem::path dir =
        f->dir.empty() ? outdir / "figures" : std::filesystem::path(f->dir);
    for (const auto& png : write_figures(outdir, dir, f->params))
      std::fprintf(user_stderr(), "rvmedial: %s\n", png.string().c_str());
    exit_code = kOk;
  });
}

}  // namespace rvmedial::cli
