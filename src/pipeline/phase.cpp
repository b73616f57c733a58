#include "pipeline/phase.hpp"

#include <tbb/parallel_invoke.h>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "core/stopwatch.hpp"
#include "io/json_io.hpp"
#include "io/outputs.hpp"
#include "io/report.hpp"
#include "io/vtp_edit.hpp"
#include "medial/reconstruction.hpp"
#include "pipeline/regions.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::pipeline {

Surface surface_of(const io::PhaseData& phase, const SurfaceParams& p) {
  try {
    return std::visit([&](const auto& data) { return surface(data, p); }, phase.data);
  } catch (const Error& e) {
    rethrow_with_context(e, phase.source);
  }
}

namespace fs = std::filesystem;

namespace {

std::vector<PieceFigures> piece_figures(const Scaffold& sc, const Partition& part,
                                        const SurfaceRegions& regions) {
  std::vector<PieceFigures> out(part.pieces.size());
  const std::vector<double> area = face_areas(sc);
  std::vector<double> weighted(part.pieces.size(), 0.0), weight(part.pieces.size(), 0.0);
  for (int f = 0; f < sc.complex.face_count(); ++f) {
    const int begin = sc.complex.face_offsets[static_cast<std::size_t>(f)],
              end = sc.complex.face_offsets[static_cast<std::size_t>(f) + 1];
    const auto piece = static_cast<std::size_t>(part.face_piece[static_cast<std::size_t>(f)]);
    double r = 0;
    for (int k = begin; k < end; ++k) {
      const double rk = sc.complex.radius[static_cast<std::size_t>(
          sc.complex.face_vertices[static_cast<std::size_t>(k)])];
      r += rk;
      out[piece].max_radius_mm = std::max(out[piece].max_radius_mm, rk);
    }
    weighted[piece] += area[static_cast<std::size_t>(f)] * r / (end - begin);
    weight[piece] += area[static_cast<std::size_t>(f)];
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].sheet = part.pieces[k].sheet;
    out[k].area_mm2 = part.pieces[k].area_mm2;
    out[k].mean_radius_mm = weight[k] > 0 ? weighted[k] / weight[k] : 0;
    out[k].surface_area_mm2 = regions.piece_area[k];
  }
  return out;
}

nlohmann::json pieces_json(const std::vector<PieceFigures>& pieces, const std::vector<int>& part) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    nlohmann::json touches = nlohmann::json::object();
    for (int a = 1; a < kAnatomyKinds; ++a)
      if (pieces[k].anatomy[static_cast<std::size_t>(a)] > 0)
        touches[to_string(static_cast<Anatomy>(a))] =
            pieces[k].anatomy[static_cast<std::size_t>(a)];
    out.push_back({{"piece", k},
                   {"part", part.empty() ? static_cast<int>(k) : part[k]},
                   {"sheet", pieces[k].sheet},
                   {"area_mm2", pieces[k].area_mm2},
                   {"mean_radius_mm", pieces[k].mean_radius_mm},
                   {"max_radius_mm", pieces[k].max_radius_mm},
                   {"surface_area_mm2", pieces[k].surface_area_mm2},
                   {"volume_ml", pieces[k].volume_ml},
                   {"touches_mm2", touches}});
  }
  return out;
}

PieceFigures piece_from_json(const nlohmann::json& p) {
  PieceFigures f;
  f.sheet = p["sheet"].get<int>();
  f.area_mm2 = p["area_mm2"].get<double>();
  f.mean_radius_mm = p["mean_radius_mm"].get<double>();
  f.max_radius_mm = p.value("max_radius_mm", 0.0);
  f.surface_area_mm2 = p["surface_area_mm2"].get<double>();
  f.volume_ml = p.value("volume_ml", 0.0);
  const nlohmann::json touches = p.value("touches_mm2", nlohmann::json::object());
  for (const auto& [name, area] : touches.items())
    f.anatomy[static_cast<std::size_t>(parse_anatomy(name))] = area.get<double>();
  return f;
}

// The tracker's view of a phase: its surface samples labelled by part (a piece's part of the
// cycle; each piece its own outside a cycle partition), and by sheet.
void set_labels(PhaseResult& r, const TriangleMesh& mesh, const std::vector<double>& area,
                const std::vector<int>& sample_piece, int sheets) {
  for (PhaseLabels* l : {&r.piece_labels, &r.sheet_labels}) {
    l->phase = r.index;
    l->positions = mesh.vertices;
    l->area = area;
  }
  r.piece_labels.label.resize(sample_piece.size());
  for (std::size_t i = 0; i < sample_piece.size(); ++i)
    r.piece_labels.label[i] = sample_piece[i] >= 0 ? part_of(r, sample_piece[i]) : -1;
  r.piece_labels.labels = 0;
  for (std::size_t k = 0; k < r.pieces.size(); ++k)
    r.piece_labels.labels = std::max(r.piece_labels.labels, part_of(r, static_cast<int>(k)) + 1);
  r.sheet_labels.labels = sheets;
  r.sheet_labels.label.resize(sample_piece.size());
  for (std::size_t i = 0; i < sample_piece.size(); ++i)
    r.sheet_labels.label[i] =
        sample_piece[i] >= 0 ? r.pieces[static_cast<std::size_t>(sample_piece[i])].sheet : -1;
}

template <typename F>
auto with_context(const std::string& source, F&& stage) {
  try {
    return stage();
  } catch (const Error& e) {
    rethrow_with_context(e, source);
  }
}

nlohmann::json regions_parameters(const RunParams& p) {
  nlohmann::json codes = nlohmann::json::object(), points = nlohmann::json::array();
  for (const auto& [code, a] : p.mesh_codes) codes[std::to_string(code)] = to_string(a);
  for (const auto& [a, x] : p.landmark_points)
    points.push_back({{"name", to_string(a)}, {"position", {x.x(), x.y(), x.z()}}});
  return {{"patch_distance_mm", p.anatomy.patch_distance_mm},
          {"septum_distance_mm", p.anatomy.septum_distance_mm},
          {"lv_labels", p.lv_labels},
          {"mesh_codes", codes},
          {"landmarks", points}};
}

}  // namespace

std::vector<ManualTarget> targets_of(const RunParams& p, int phase_index) {
  std::vector<ManualTarget> out;
  for (const auto& [phase, t] : p.targets)
    if (phase < 0 || phase == phase_index) out.push_back(t);
  return out;
}

nlohmann::json parameters_json(const RunParams& p, int phase_index) {
  nlohmann::json targets = nlohmann::json::array();
  for (const ManualTarget& t : targets_of(p, phase_index))
    targets.push_back({{"source", {t.source.x(), t.source.y(), t.source.z()}},
                       {"target", {t.target.x(), t.target.y(), t.target.z()}}});
  return {{"surface", io::to_json(p.surface)},
          {"medial", io::to_json(p.medial)},
          {"scaffold", io::to_json(p.scaffold)},
          {"curvature",
           {{"smooth_iterations", p.curvature.iterations}, {"smooth_lambda", p.curvature.lambda}}},
          {"partition", io::to_json(p.partition)},
          {"partition_mode", p.cycle_partition ? "cycle" : "per-phase"},
          {"surfacemap", {{"max_fill_rings", p.surfacemap.max_fill_rings}}},
          {"regions", regions_parameters(p)},
          {"manual_targets", targets}};
}

void surface_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const StageCallback& on_stage, PhaseResult& out) {
  if (out.source.empty()) out.source = phase.source;  // medial_phase names it in its errors
  PreparedFigures& f = out.prepared;
  f.kind = phase.data.index() == 0 ? "labels" : "mesh";
  f.read_seconds = read_seconds;
  on_stage("surface");
  Stopwatch clock;
  out.surface = surface_of(phase, params.surface);
  keep_landmarks(phase, params, out);
  phase.data = TriangleMesh{};  // the input is no longer needed; free it early
  out.notes = out.surface.notes;
  f.t_surface = clock.seconds();
}

void medial_phase(const RunParams& params, const StageCallback& on_stage, PhaseResult& out) {
  const std::string& source = out.source;
  PreparedFigures& f = out.prepared;
  const TriangleMesh& mesh = out.surface.mesh;
  on_stage("medial");
  Stopwatch medial_clock;
  // The diagram and the unpruned medial axis are freed once the scaffold is made (only their
  // figures are reported), so that the later stages reuse their memory.
  InnerVoronoi vor = with_context(source, [&] { return voronoi(mesh); });
  MedialComplex ma = with_context(source, [&] { return medial(vor, mesh, params.medial); });
  f.t_voronoi_medial = medial_clock.seconds();
  f.voronoi = vor.stats;
  out.sample_graph = std::make_shared<const DelaunayGraph>(std::move(vor.graph));
  vor = {};
  on_stage("scaffold");
  out.scaffold = with_context(source, [&] { return scaffold(ma, mesh, params.scaffold); });
  f.unpruned_vertices = ma.vertex_count();
  f.unpruned_faces = ma.face_count();
  ma = {};
  on_stage("curvature");
  // The reconstruction error needs only the scaffold: measured beside the curvature stage (the
  // smoothing is serial), where a run's last phase, which nothing else runs beside, has a
  // thread free; on a busy run the same thread measures it after the curvature. (TBB runs
  // the last of parallel_invoke's functions first on the calling thread and leaves the
  // others to be taken: the curvature goes last.)
  tbb::parallel_invoke(
      [&] {
        Stopwatch rec_clock;
        f.reconstruction = reconstruction_error(out.scaffold.complex, mesh);
        f.t_reconstruction = rec_clock.seconds();
      },
      [&] {
        out.field = with_context(source, [&] { return curvature(out.scaffold, params.curvature); });
      });
}

void prepare_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const StageCallback& on_stage, PhaseResult& out) {
  surface_phase(std::move(phase), params, read_seconds, on_stage, out);
  medial_phase(params, on_stage, out);
}

void process_phase(io::PhaseData&& phase, const RunParams& params, double read_seconds,
                   const fs::path& dir, const StageCallback& on_stage, PhaseResult& out) {
  const std::string source = phase.source;
  prepare_phase(std::move(phase), params, read_seconds, on_stage, out);
  on_stage("partition");
  out.partition = with_context(source, [&] {
    return partition(out.scaffold, out.field, params.partition, targets_of(params, out.index));
  });
  complete_phase(params, dir, on_stage, out);
}

void complete_phase(const RunParams& params, const fs::path& dir, const StageCallback& on_stage,
                    PhaseResult& out) {
  const std::string& source = out.source;
  const PreparedFigures& f = out.prepared;
  const TriangleMesh& mesh = out.surface.mesh;
  const std::size_t manual = targets_of(params, out.index).size();
  on_stage("surface map");
  Stopwatch map_clock;
  // A cycle's walk made them already (its time is then the partition's).
  if (!out.regions_made)
    out.regions = with_context(source, [&] {
      return surface_regions(out.scaffold, out.partition, mesh, params.surfacemap);
    });
  const double t_map = map_clock.seconds();
  out.pieces = piece_figures(out.scaffold, out.partition, out.regions);
  out.piece_part = out.partition.piece_part;
  set_labels(out, mesh, out.regions.sample_area, out.regions.sample_piece,
             static_cast<int>(out.scaffold.sheets.size()));
  on_stage("reconstruction");
  Stopwatch rec_clock;
  // The report's medial axis is the pruned one, as written to medial.vtp.
  const ReconstructionError rec =
      f.reconstruction ? *f.reconstruction : reconstruction_error(out.scaffold.complex, mesh);
  const double t_reconstruction = f.reconstruction ? f.t_reconstruction : rec_clock.seconds();
  on_stage("regions");
  Stopwatch regions_clock;
  const nlohmann::json regions_json =
      with_context(source, [&] { return measure_regions(params, dir, out); });
  const double t_regions = regions_clock.seconds();

  int non_disk = 0;
  for (const Piece& piece : out.partition.pieces) non_disk += !piece.disk();
  nlohmann::json sheet_curvature = nlohmann::json::array();
  for (std::size_t k = 0; k < out.scaffold.sheets.size(); ++k)
    sheet_curvature.push_back({{"sheet", k},
                               {"integrated", out.field.sheet_total[k]},
                               {"mean_abs_per_mm2", out.field.sheet_mean_abs[k]}});
  nlohmann::json medial_json =
      io::medial_report(out.scaffold.complex,
                        topology(out.scaffold.complex, &out.scaffold.face_edges), rec, f.voronoi);
  out.scaffold.face_edges = {};  // its last use: free it while the phase waits to be tracked
  medial_json["before_pruning"] = {{"vertices", f.unpruned_vertices}, {"faces", f.unpruned_faces}};
  out.report = {
      {"version", RVMEDIAL_VERSION},
      {"input", {{"source", source}, {"kind", f.kind}}},
      {"phase", out.index},
      {"parameters", parameters_json(params, out.index)},
      {"surface", io::surface_report(out.surface, out.surface.measures)},
      {"medial", medial_json},
      {"scaffold", io::scaffold_report(out.scaffold)},
      {"curvature",
       {{"smoothing_rounds", out.field.rounds},
        {"area_before_mm2", out.field.area_before_mm2},
        {"area_after_mm2", out.field.area_after_mm2},
        {"sheets", sheet_curvature}}},
      {"partition",
       {{"pieces", out.partition.pieces.size()},
        {"cuts", out.partition.cuts.size()},
        {"manual_cuts", manual},
        {"mode", out.cycle.is_null() ? "per-phase" : "cycle"},
        {"cycle", out.cycle},
        {"non_disk_pieces", non_disk},
        {"piece_details", pieces_json(out.pieces, out.piece_part)}}},
      {"regions",
       {{"generated_samples", out.regions.generated},
        {"filled_samples", out.regions.filled},
        {"unlabelled_samples",
         static_cast<int>(mesh.vertices.rows()) - out.regions.generated - out.regions.filled},
        {"image", regions_json["image"]},
        {"image_voxels", regions_json["image_voxels"]},
        {"image_voxel_ml", regions_json["image_voxel_ml"]}}},
      {"timings_s",
       {{"read", f.read_seconds},
        {"surface", f.t_surface},
        {"delaunay", f.voronoi.delaunay_seconds},
        {"medial", f.t_voronoi_medial - f.voronoi.delaunay_seconds},
        {"scaffold", out.scaffold.stats.seconds},
        {"curvature", out.field.seconds},
        {"partition", out.partition.seconds},
        {"surface_map", t_map},
        {"reconstruction", t_reconstruction},
        {"regions", t_regions}}},
  };
  if (!std::isnan(out.time)) out.report["file_time"] = out.time;
  if (!std::isnan(out.time_ms)) out.report["time_ms"] = out.time_ms;
  out.report["scaffold"]["counts"]["pieces"] = out.partition.pieces.size();  // as scaffold.json
  if (dir.empty()) return;
  on_stage("writing");
  io::write_scaffold(out.scaffold, &out.partition, dir / "scaffold.vtp");
  io::write_json(io::scaffold_graph(out.scaffold, &out.partition), dir / "scaffold.json");
}

bool load_phase(const fs::path& dir, const nlohmann::json& parameters, PhaseResult& out) {
  out.region_image = region_image_name(out.source);
  for (const std::string& name :
       {std::string("report.json"), std::string("surface.vtp"), std::string("medial.vtp"),
        std::string("scaffold.vtp"), std::string("scaffold.json"),
        std::string("junctions.mrk.json"), out.region_image})
    if (!fs::exists(dir / name)) return false;
  nlohmann::json report;
  try {
    report = io::read_json(dir / "report.json");
  } catch (const Error&) {
    return false;
  }
  if (report.value("version", "") != RVMEDIAL_VERSION ||
      report["input"].value("source", "") != out.source || report["parameters"] != parameters ||
      !report.contains("partition") || !report["partition"].contains("piece_details"))
    return false;
  io::VtpMesh surface = io::read_vtp_mesh(dir / "surface.vtp", "piece");
  out.pieces.clear();
  out.piece_part.clear();
  for (const auto& p : report["partition"]["piece_details"]) {
    if (!p.contains("volume_ml")) return false;  // from a version before the regional figures
    out.pieces.push_back(piece_from_json(p));
    out.piece_part.push_back(p.value("part", static_cast<int>(out.piece_part.size())));
    if (out.piece_part.back() < 0) return false;
  }
  std::vector<int> sample_piece(surface.values.size());
  for (std::size_t i = 0; i < sample_piece.size(); ++i) {
    sample_piece[i] = static_cast<int>(surface.values[i]);
    if (sample_piece[i] >= static_cast<int>(out.pieces.size())) return false;
  }
  set_labels(out, surface.mesh, vertex_areas(surface.mesh), sample_piece,
             report["scaffold"]["counts"]["sheets"].get<int>());
  out.notes.clear();
  const nlohmann::json notes = report["surface"].value("notes", nlohmann::json::array());
  for (const auto& n : notes)
    if (n.is_string()) out.notes.push_back(n.get<std::string>());
  out.report = std::move(report);
  out.resumed = true;
  return true;
}

int part_of(const PhaseResult& r, int piece) {
  return r.piece_part.empty() ? piece : r.piece_part[static_cast<std::size_t>(piece)];
}

std::vector<int> ids_per_piece(const PhaseResult& r, const std::vector<int>& part_ids) {
  std::vector<int> out(r.pieces.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = part_ids[static_cast<std::size_t>(part_of(r, static_cast<int>(k)))];
  return out;
}

namespace {

std::vector<double> map_ids(const std::vector<int>& labels, const std::vector<int>& ids) {
  std::vector<double> out;
  out.reserve(labels.size());
  for (int l : labels) out.push_back(l >= 0 ? ids[static_cast<std::size_t>(l)] : -1);
  return out;
}

// surface.vtp's point arrays: region (tracked piece id), piece, sheet, tracked_sheet.
std::vector<io::NamedArray> surface_arrays(const PhaseResult& r, const std::vector<int>& piece_ids,
                                           const std::vector<int>& sheet_ids) {
  const std::vector<int>& piece = r.regions.sample_piece;
  const std::vector<int>& sheet = r.regions.sample_sheet;
  return {{"region", map_ids(piece, piece_ids), 1, true},
          {"piece", std::vector<double>(piece.begin(), piece.end()), 1, true},
          {"sheet", std::vector<double>(sheet.begin(), sheet.end()), 1, true},
          {"tracked_sheet", map_ids(sheet, sheet_ids), 1, true}};
}

// report.json's tracked ids, per phase and per piece.
void add_tracking(PhaseResult& r, const std::vector<int>& piece_ids,
                  const std::vector<int>& sheet_ids) {
  r.report["tracking"] = {{"piece_ids", piece_ids}, {"sheet_ids", sheet_ids}};
  if (std::isnan(r.time_ms))
    r.report.erase("time_ms");
  else
    r.report["time_ms"] = r.time_ms;
  auto& details = r.report["partition"]["piece_details"];
  for (std::size_t k = 0; k < details.size(); ++k) {
    details[k]["tracked_id"] = piece_ids[k];
    const int sheet = details[k]["sheet"].get<int>();
    details[k]["tracked_sheet"] = sheet >= 0 ? sheet_ids[static_cast<std::size_t>(sheet)] : -1;
  }
}

// Frees the stage data kept in `r` once its files are written.
void release(PhaseResult& r) {
  r.surface = {};
  r.scaffold = {};
  r.field = {};
  r.partition = {};
  r.regions = {};
  r.sample_tags = {};
  r.region_runs = {};
  r.sample_graph.reset();
}

}  // namespace

void write_piece_files(PhaseResult& r, const std::vector<int>& piece_ids, const fs::path& dir,
                       const ReportParams* viewer) {
  const io::PolyDataContent medial =
      io::medial_content(r.scaffold, r.field, &r.partition, &piece_ids, &r.surface.mesh);
  // Three independent writers side by side: on a busy run each runs after the other on its
  // own thread, but a run's last phase, which nothing else waits beside, has a thread free.
  tbb::parallel_invoke(
      [&] { io::write_vtp(medial, dir / "medial.vtp"); },
      [&] { write_region_image(r, piece_ids, {}, dir); },
      [&] {
        if (viewer)  // the viewer's surface needs only each sample's region
          r.viewer = report_detail::viewer_phase(
              io::surface_content(
                  r.surface, {{"region", map_ids(r.regions.sample_piece, piece_ids), 1, true}}),
              medial, io::scaffold_content(r.scaffold, &r.partition), viewer->surface_cell_mm,
              viewer->medial_cell_mm, dir);
      });
  r.piece_file_ids = piece_ids;
  r.scaffold = {};  // what surface.vtp does not need
  r.field = {};
  r.partition = {};
  r.region_runs = {};
}

void write_phase_files(PhaseResult& r, const std::vector<int>& piece_ids,
                       const std::vector<int>& sheet_ids, const fs::path& dir,
                       const ReportParams* viewer) {
  const bool same_ids = r.resumed && r.report.contains("tracking") &&
                        r.report["tracking"]["piece_ids"] == piece_ids &&
                        r.report["tracking"]["sheet_ids"] == sheet_ids;
  if (!r.resumed) {
    if (!r.piece_file_ids)
      write_piece_files(r, piece_ids, dir, viewer);
    else if (*r.piece_file_ids != piece_ids)
      throw InternalError(r.source + ": the tracked piece ids differ from those medial.vtp and " +
                          "the region image were written with (please report this)");
    io::write_vtp(io::surface_content(r.surface, surface_arrays(r, piece_ids, sheet_ids)),
                  dir / "surface.vtp");
  } else if (!same_ids) {
    io::map_vtp_array(dir / "surface.vtp", "piece", "region", piece_ids);
    io::map_vtp_array(dir / "surface.vtp", "sheet", "tracked_sheet", sheet_ids);
    io::map_vtp_array(dir / "medial.vtp", "piece", "tracked_piece", piece_ids);
    write_region_image(r, piece_ids,
                       r.report.contains("tracking")
                           ? r.report["tracking"]["piece_ids"].get<std::vector<int>>()
                           : piece_ids,
                       dir);
  }
  add_tracking(r, piece_ids, sheet_ids);
  release(r);
}

void write_phase_report(const PhaseResult& r, const fs::path& dir) {
  io::write_json(r.report, dir / "report.json");
}

void finish_phase(PhaseResult& r, const std::vector<int>& piece_ids,
                  const std::vector<int>& sheet_ids, const fs::path& dir,
                  const ReportParams* viewer) {
  write_phase_files(r, piece_ids, sheet_ids, dir, viewer);
  write_phase_report(r, dir);
}

PhaseOutputs run_phase(io::PhaseData&& phase, const RunParams& params,
                       const StageCallback& on_stage) {
  // As run() makes a phase of one input: phase 0, per-phase partition, tracked alone.
  validate(params.surface);
  std::vector<PhaseResult> results(1);
  PhaseResult& r = results.front();
  r.dir = "phase_000";
  r.source = phase.source;
  r.time = phase.time;
  assign_times(results, {});
  const StageCallback stage = on_stage ? on_stage : [](const char*) {};
  process_phase(std::move(phase), params, 0.0, {}, stage, r);
  Tracker pieces(params.tracking), sheets(params.tracking);
  const std::vector<int> piece_ids = ids_per_piece(r, pieces.add(r.piece_labels));
  const std::vector<int> sheet_ids = sheets.add(r.sheet_labels);
  PhaseOutputs out;
  out.surface = io::surface_content(r.surface, surface_arrays(r, piece_ids, sheet_ids));
  out.medial = io::medial_content(r.scaffold, r.field, &r.partition, &piece_ids, &r.surface.mesh);
  out.scaffold = io::scaffold_content(r.scaffold, &r.partition);
  out.scaffold_graph = io::scaffold_graph(r.scaffold, &r.partition);
  add_tracking(r, piece_ids, sheet_ids);
  out.report = std::move(r.report);
  out.notes = std::move(r.notes);
  return out;
}

}  // namespace rvmedial::pipeline
