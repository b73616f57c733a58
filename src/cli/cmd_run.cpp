// rvmedial run INPUT... -o OUTDIR: the whole pipeline, phase by phase.
#include <iostream>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "io/inputs.hpp"
#include "io/json_io.hpp"
#include "io/report.hpp"
#include "medial/reconstruction.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::cli {

namespace fs = std::filesystem;

namespace {

std::string phase_dir_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "phase_%03zu", index);
  return buf;
}

struct PhaseOutcome {
  std::string source;
  std::string dir;
  std::string error;  // empty on success
  nlohmann::json report;
};

// Runs every stage on one phase and writes its folder. Throws on failure; the folder then
// holds nothing of this phase (each file is written atomically, the report last).
struct RunParams {
  SurfaceParams surface;
  MedialParams medial;
  ScaffoldParams scaffold;
  CurvatureParams curvature;
  PartitionParams partition;
  std::vector<std::pair<int, ManualTarget>> targets;  // (phase or -1, target)
};

nlohmann::json process_phase(const io::PhaseData& phase, int phase_index, const RunParams& params,
                             const fs::path& dir, double read_seconds) {
  Stopwatch clock;
  const Surface s = surface_of(phase, params.surface);
  const double t_surface = clock.seconds();
  Stopwatch medial_clock;
  InnerVoronoi vor;
  MedialComplex ma;
  try {
    vor = voronoi(s.mesh);
    ma = medial(vor, s.mesh, params.medial);
  } catch (const Error& e) {
    rethrow_with_context(e, phase.source);
  }
  const double t_voronoi_medial = medial_clock.seconds();
  Scaffold sc;
  try {
    sc = scaffold(ma, s.mesh, params.scaffold);
  } catch (const Error& e) {
    rethrow_with_context(e, phase.source);
  }
  CurvatureField field;
  try {
    field = curvature(sc, params.curvature);
  } catch (const Error& e) {
    rethrow_with_context(e, phase.source);
  }
  std::vector<ManualTarget> manual;
  for (const auto& [p, t] : params.targets)
    if (p < 0 || p == phase_index) manual.push_back(t);
  Partition part;
  try {
    part = partition(sc, field, params.partition, manual);
  } catch (const Error& e) {
    rethrow_with_context(e, phase.source);
  }
  int non_disk = 0;
  for (const Piece& piece : part.pieces) non_disk += !piece.disk();
  nlohmann::json sheet_curvature = nlohmann::json::array();
  for (std::size_t k = 0; k < sc.sheets.size(); ++k)
    sheet_curvature.push_back({{"sheet", k},
                               {"integrated", field.sheet_total[k]},
                               {"mean_abs_per_mm2", field.sheet_mean_abs[k]}});
  // The report's medial axis is the pruned one, as written to medial.vtp.
  Stopwatch rec_clock;
  const ReconstructionError rec = reconstruction_error(sc.complex, s.mesh, vor.inner_pole);
  const double t_reconstruction = rec_clock.seconds();
  nlohmann::json medial_json = io::medial_report(sc.complex, topology(sc.complex), rec, vor.stats);
  medial_json["before_pruning"] = {{"vertices", ma.vertex_count()}, {"faces", ma.face_count()}};
  nlohmann::json report{
      {"version", RVMEDIAL_VERSION},
      {"input", {{"source", phase.source}, {"kind", phase.data.index() == 0 ? "labels" : "mesh"}}},
      {"parameters",
       {{"surface", io::to_json(params.surface)},
        {"medial", io::to_json(params.medial)},
        {"scaffold", io::to_json(params.scaffold)},
        {"curvature",
         {{"smooth_iterations", params.curvature.iterations},
          {"smooth_lambda", params.curvature.lambda}}},
        {"partition", io::to_json(params.partition)},
        {"manual_targets", manual.size()}}},
      {"surface", io::surface_report(s, measure_mesh(s.mesh))},
      {"medial", medial_json},
      {"scaffold", io::scaffold_report(sc)},
      {"curvature",
       {{"smoothing_rounds", field.rounds},
        {"area_before_mm2", field.area_before_mm2},
        {"area_after_mm2", field.area_after_mm2},
        {"sheets", sheet_curvature}}},
      {"partition",
       {{"pieces", part.pieces.size()},
        {"cuts", part.cuts.size()},
        {"manual_cuts", manual.size()},
        {"non_disk_pieces", non_disk}}},
      {"timings_s",
       {{"read", read_seconds},
        {"surface", t_surface},
        {"delaunay", vor.stats.delaunay_seconds},
        {"medial", t_voronoi_medial - vor.stats.delaunay_seconds},
        {"scaffold", sc.stats.seconds},
        {"curvature", field.seconds},
        {"partition", part.seconds},
        {"reconstruction", t_reconstruction}}},
  };
  report["scaffold"]["counts"]["pieces"] = part.pieces.size();  // as in scaffold.json
  write_surface(s, dir / "surface.vtp");
  write_medial(sc, field, &part, dir / "medial.vtp");
  write_scaffold(sc, &part, dir / "scaffold.vtp");
  io::write_json(io::scaffold_graph(sc, &part), dir / "scaffold.json");
  io::write_json(report, dir / "report.json");
  return report;
}

}  // namespace

void register_run(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("run", "Run the pipeline on every phase of a heart");
  struct Opts {
    std::vector<std::string> inputs;
    std::string outdir;
    bool quiet = false;
    RunParams params;
    io::PhaseReadParams read;
    std::string targets_file;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option("INPUT", opts->inputs,
                  "Label images or meshes: files, folders or glob patterns, one phase each "
                  "(a 4D image: one phase per time point)")
      ->required();
  cmd->add_option("-o,--output", opts->outdir, "Output folder")->required();
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress on stderr");
  add_surface_options(*cmd, opts->params.surface);
  add_medial_options(*cmd, opts->params.medial);
  add_scaffold_options(*cmd, opts->params.scaffold);
  add_curvature_options(*cmd, opts->params.curvature);
  add_partition_options(*cmd, opts->params.partition);
  cmd->add_option("--targets", opts->targets_file,
                  "JSON file of manual cut targets: {\"targets\": [{\"phase\": N (optional), "
                  "\"source\": [x,y,z], \"target\": [x,y,z]}]} (mm); the sheets they name get "
                  "these cuts instead of the automatic ones");
  add_read_options(*cmd, opts->read);
  cmd->callback([opts, &exit_code] {
    Stopwatch total;
    if (!opts->targets_file.empty()) opts->params.targets = read_targets(opts->targets_file);
    const std::vector<fs::path> files = io::expand_inputs(opts->inputs);
    const fs::path outdir(opts->outdir);
    std::vector<PhaseOutcome> outcomes;
    std::size_t index = 0;
    for (const fs::path& file : files) {
      Stopwatch read_clock;
      std::vector<io::PhaseData> phases;
      try {
        phases = io::read_phases(file, opts->read);
      } catch (const InputError& e) {
        outcomes.push_back({file.string(), phase_dir_name(index++), e.what(), {}});
        if (!opts->quiet)
          std::cerr << "rvmedial: [" << outcomes.back().dir << "] failed: " << e.what() << '\n';
        continue;
      }
      const double read_seconds = read_clock.seconds() / static_cast<double>(phases.size());
      for (const auto& phase : phases) {
        PhaseOutcome o{phase.source, phase_dir_name(index++), "", {}};
        Stopwatch clock;
        try {
          o.report = process_phase(phase, static_cast<int>(index - 1), opts->params, outdir / o.dir,
                                   read_seconds);
          if (!opts->quiet) {
            const auto& m = o.report["medial"];
            std::fprintf(stderr,
                         "rvmedial: [%s] %s: %d samples, %.2f ml; medial axis %d faces, Euler %d, "
                         "%d component(s), reconstruction error %.2f %%; %d sheets, %d seams, "
                         "%d pieces (%.2f s)\n",
                         o.dir.c_str(), phase.source.c_str(),
                         o.report["surface"]["samples"].get<int>(),
                         o.report["surface"]["volume_ml"].get<double>(), m["faces"].get<int>(),
                         m["euler_characteristic"].get<int>(), m["components"].get<int>(),
                         100 * m["reconstruction_error"].get<double>(),
                         o.report["scaffold"]["counts"]["sheets"].get<int>(),
                         o.report["scaffold"]["counts"]["seam_curves"].get<int>(),
                         o.report["partition"]["pieces"].get<int>(), clock.seconds());
          }
        } catch (const OutputError&) {
          throw;  // the output folder is unusable: nothing else can succeed either
        } catch (const Error& e) {
          o.error = e.what();
          if (!opts->quiet) std::cerr << "rvmedial: [" << o.dir << "] failed: " << e.what() << '\n';
        }
        outcomes.push_back(std::move(o));
      }
    }
    nlohmann::json summary{{"version", RVMEDIAL_VERSION}, {"phases", nlohmann::json::array()}};
    std::size_t failed = 0;
    for (const auto& o : outcomes) {
      nlohmann::json p{{"dir", o.dir}, {"source", o.source}, {"ok", o.error.empty()}};
      if (!o.error.empty()) {
        p["error"] = o.error;
        ++failed;
      } else {
        p["volume_ml"] = o.report["surface"]["volume_ml"];
        p["area_mm2"] = o.report["surface"]["area_mm2"];
        p["samples"] = o.report["surface"]["samples"];
        p["medial_euler_characteristic"] = o.report["medial"]["euler_characteristic"];
        p["medial_components"] = o.report["medial"]["components"];
        p["reconstruction_error"] = o.report["medial"]["reconstruction_error"];
        p["scaffold"] = o.report["scaffold"]["counts"];
        p["pieces"] = o.report["partition"]["pieces"];
        p["cuts"] = o.report["partition"]["cuts"];
      }
      summary["phases"].push_back(p);
    }
    summary["failed"] = failed;
    summary["seconds"] = total.seconds();
    io::write_json(summary, outdir / "summary.json");
    if (!opts->quiet)
      std::cerr << "rvmedial: " << outcomes.size() - failed << " of " << outcomes.size()
                << " phases done in " << total.seconds() << " s; outputs in " << outdir.string()
                << '\n';
    exit_code = failed ? kInputError : kOk;
  });
}

}  // namespace rvmedial::cli
