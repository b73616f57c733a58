// rvmedial run INPUT... -o OUTDIR: the options, progress and closing lines around
// pipeline::run (every phase through every stage in parallel, then the tracking over the
// cycle and the series outputs).

#include <memory>
#include "cli/common.hpp"
#include "cli/messages.hpp"
#include "cli/progress.hpp"
#include "core/error.hpp"
#include "io/phases.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/regions.hpp"
#include "pipeline/run.hpp"

#include <algorithm>
#include <cstdio>

namespace rvmedial::cli {

namespace fs = std::filesystem;
using namespace pipeline;  // the run of phases and of the cycle: library calls

namespace {

// The phase's line, then its notes (what the surface stage did to the input), one a line.
std::string done_line(const PhaseResult& r, double seconds) {
  if (!r.error.empty()) return "rvmedial: [" + r.dir + "] failed: " + r.error;
  std::string notes;
  for (const std::string& n : r.notes) notes += "\nrvmedial: [" + r.dir + "] note: " + n;
  const nlohmann::json& rep = r.report;
  const auto& m = rep["medial"];
  char buf[512];
  // A cycle partition's parts that persist over the whole cycle, and their share of this
  // phase's surface.
  std::string parts;
  const nlohmann::json& cycle = rep["partition"].value("cycle", nlohmann::json());
  if (cycle.is_object() && cycle.contains("parts_in_every_phase")) {
    const auto& kept = cycle["parts_in_every_phase"];
    double total = 0, in = 0;
    for (const auto& d : rep["partition"]["piece_details"]) {
      total += d["surface_area_mm2"].get<double>();
      if (std::find(kept.begin(), kept.end(), d["part"]) != kept.end())
        in += d["surface_area_mm2"].get<double>();
    }
    char p[160];
    std::snprintf(p, sizeof p,
                  " of %d parts, %zu persisting over the cycle (%.0f %% of the surface)",
                  cycle["parts"].get<int>(), kept.size(), total > 0 ? 100 * in / total : 0.0);
    parts = p;
  }
  std::snprintf(
      buf, sizeof buf,
      "rvmedial: [%s] %s: %d samples, %.2f ml; medial axis %d faces, Euler %d, "
      "%d component(s), reconstruction error %.2f %%; %d sheets, %d seams, %d pieces%s "
      "(%s)",
      r.dir.c_str(), r.source.c_str(), rep["surface"]["samples"].get<int>(),
      rep["surface"]["volume_ml"].get<double>(), m["faces"].get<int>(),
      m["euler_characteristic"].get<int>(), m["components"].get<int>(),
      100 * m["reconstruction_error"].get<double>(), rep["scaffold"]["counts"]["sheets"].get<int>(),
      rep["scaffold"]["counts"]["seam_curves"].get<int>(), rep["partition"]["pieces"].get<int>(),
      parts.c_str(), r.resumed ? "resumed" : (std::to_string(seconds).substr(0, 4) + " s").c_str());
  return buf + notes;
}

struct RunOptions : RunRequest {
  bool quiet = false;
};

void run(const RunOptions& o, int& exit_code) {
  std::unique_ptr<Progress> progress;
  RunObserver observer;
  observer.start = [&](int phases) { progress = std::make_unique<Progress>(phases, o.quiet); };
  observer.stage = [&](int phase, const char* stage) { progress->stage(phase, stage); };
  observer.done = [&](const PhaseResult& r, double seconds) {
    progress->done(r.index, done_line(r, seconds), !r.error.empty());
  };
  observer.warning = [&](const std::string& text) { progress->message(text); };
  const RunOutcome out = pipeline::run(o, observer);
  if (progress) progress->finish();
  const fs::path& outdir = o.outdir;
  const std::size_t phases = out.phases.size();
  if (!o.quiet && out.report_written)
    std::fprintf(user_stderr(), "rvmedial: report %s (%.1f MB, %.1f s): open it in a browser\n",
                 (outdir / "report.html").string().c_str(), out.report.bytes / 1e6,
                 out.report.seconds);
  if (!o.quiet && out.untracked > 0)
    std::fprintf(user_stderr(),
                 "rvmedial: note: %d piece(s) own no surface region (a few faces each) and are "
                 "not tracked; pieces.csv lists them with id -1\n",
                 out.untracked);
  if (!o.quiet && out.failed == static_cast<int>(phases))
    std::fprintf(user_stderr(),
                 "rvmedial: no phase succeeded: only summary.json and phases.csv (with each "
                 "phase's reason) were written to %s\n",
                 outdir.string().c_str());
  else if (!o.quiet) {
    std::fprintf(user_stderr(),
                 "rvmedial: %zu of %zu phases done in %.1f s (%d threads); %d tracked pieces, "
                 "%zu in every phase (%.0f %% of the surface), %zu events; outputs in %s\n",
                 phases - static_cast<std::size_t>(out.failed), phases, out.seconds, out.threads,
                 out.tracking.pieces.ids, out.persistence.ids.size(),
                 100 * out.persistence.surface_share, out.tracking.pieces.events.size(),
                 outdir.string().c_str());
    const RegionTable& regions = out.regions;
    if (regions.cycle.ed >= 0)
      std::fprintf(user_stderr(),
                   "rvmedial: end-diastole phase %d (%.1f ml), end-systole phase %d (%.1f ml): "
                   "stroke volume %.1f ml, ejection fraction %.1f %%\n",
                   regions.ed_phase, regions.cycle.edv_ml, regions.es_phase, regions.cycle.esv_ml,
                   regions.cycle.sv_ml, 100 * regions.cycle.ef);
  }
  // A broken promise of ours outranks the rest: it is a bug to report.
  exit_code = out.internal_error    ? kInternalError
              : out.parameter_error ? kUsageError
              : out.failed          ? kInputError
                                    : kOk;
}

}  // namespace

void register_run(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run the pipeline on every phase of a heart");
  auto opts = std::make_shared<RunOptions>();
  cmd->add_option("INPUT", opts->inputs,
                  "Label images or meshes: files, folders or glob patterns, one phase each "
                  "(a 4D image: one phase per time point)")
      ->required();
  cmd->add_option("-o,--output", opts->outdir, "Output folder")->required();
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress on stderr");
  add_run_options(*cmd, *opts);
  cmd->callback([opts, &exit_code] { run(*opts, exit_code); });
}

}  // namespace rvmedial::cli
