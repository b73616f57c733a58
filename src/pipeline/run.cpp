#include "pipeline/run.hpp"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <functional>
#include <map>
#include <mutex>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "io/image_io.hpp"
#include "io/inputs.hpp"
#include "io/mesh_io.hpp"
#include "io/outputs.hpp"
#include "pipeline/cycle.hpp"
#include "pipeline/cycle_flow.hpp"
#include "sequence/nearest_walk.hpp"

namespace rvmedial::pipeline {

namespace fs = std::filesystem;

namespace {

std::string phase_dir_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "phase_%03zu", index);
  return buf;
}

// What the phases start from: data already read, or the file a phase reads when it starts.
struct Inputs {
  std::vector<io::PhaseData> data;
  std::vector<fs::path> deferred;  // per phase: its file, read by the phase's task; or empty
  std::vector<double> read_seconds;
};

// Lists every input's phases (in parallel): a file may hold several (a 4D image), which are
// read here; a file of one phase (a 3D image, a mesh) is only checked here (its header) and
// read by its phase's task, so that a run holds the voxels of the phases running, not of all
// of them (on 25 heart phases 5 MiB each), and a resumed phase reads nothing. Phases keep the
// order of the inputs; a file that cannot be read is one failed phase.
std::vector<PhaseResult> read_inputs(const RunRequest& o, Inputs& in) {
  const std::vector<fs::path> files = io::expand_inputs(o.inputs);
  struct Read {
    std::vector<io::PhaseData> phases;
    bool deferred = false;
    std::string error;
    double seconds = 0;
  };
  std::vector<Read> reads(files.size());
  tbb::parallel_for(std::size_t{0}, files.size(), [&](std::size_t i) {
    Stopwatch clock;
    try {
      reads[i].deferred =
          io::is_mesh_path(files[i]) || io::read_image_info(files[i], o.read.image).dimension < 4;
      if (!reads[i].deferred) reads[i].phases = io::read_phases(files[i], o.read);
    } catch (const InputError& e) {
      reads[i].error = e.what();
    } catch (const std::exception& e) {
      reads[i].error = files[i].string() + ": cannot read the file (" + e.what() + ")";
    }
    reads[i].seconds =
        clock.seconds() / static_cast<double>(std::max<std::size_t>(1, reads[i].phases.size()));
  });
  std::vector<PhaseResult> results;
  for (std::size_t i = 0; i < files.size(); ++i) {
    auto add = [&](const std::string& source) -> PhaseResult& {
      PhaseResult& r = results.emplace_back();
      r.index = static_cast<int>(results.size() - 1);
      r.dir = phase_dir_name(results.size() - 1);
      r.source = source;
      in.data.emplace_back();
      in.deferred.emplace_back();
      in.read_seconds.push_back(reads[i].seconds);
      return r;
    };
    if (!reads[i].error.empty()) {
      add(files[i].string()).error = reads[i].error;
    } else if (reads[i].deferred) {
      add(files[i].string());
      in.deferred.back() = files[i];
    }
    for (io::PhaseData& p : reads[i].phases) {
      add(p.source).time = p.time;
      in.data.back() = std::move(p);
    }
  }
  return results;
}

// A deferred phase's file, read in its task. Throws InputError.
io::PhaseData read_deferred(const fs::path& file, const io::PhaseReadParams& params) {
  std::vector<io::PhaseData> phases = io::read_phases(file, params);
  if (phases.size() != 1)
    throw InputError(file.string() + ": holds " + std::to_string(phases.size()) +
                     " phases now, but held one when the run started: was it replaced? Run "
                     "again on files that do not change during the run");
  return std::move(phases.front());
}

}  // namespace

RunParams resolved_params(const RunRequest& request) {
  RunParams params = request.params;
  if (!request.targets_file.empty()) params.targets = io::read_targets(request.targets_file);
  if (!request.regions.landmarks_file.empty())
    params.landmark_points = read_landmarks(request.regions.landmarks_file);
  return params;
}

RunOutcome run(const RunRequest& o, const RunObserver& observer) {
  Stopwatch total;
  // No exception may leave a parallel loop over the phases: TBB would cancel the other
  // phases' tasks, and their stages' own parallel loops would return with work skipped (a
  // phase then went on with half-filled arrays: a segfault, seen when Python's Ctrl-C
  // stopped a run). The first exception that ends the run (an unusable output folder, the
  // caller's Cancelled, a fault while tracking) is kept: phases not begun are skipped, those
  // begun stop at their next stage, and it is rethrown once the loop is over.
  std::mutex stop_mutex;
  std::exception_ptr stop;
  std::atomic<bool> stopped{false};
  auto record_stop = [&](std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(stop_mutex);
    if (!stop) stop = e;
    stopped = true;
  };
  auto each_phase = [&](auto body) {
    return [&, body](std::size_t) {
      if (stopped) return;
      try {
        body();
      } catch (...) {
        record_stop(std::current_exception());
      }
    };
  };
  auto stop_if_stopped = [&] {
    if (stop) std::rethrow_exception(stop);
  };
  auto stage = [&](int phase, const char* name) {
    if (stopped) throw Cancelled("stopped");  // another phase ended the run
    if (observer.stage) observer.stage(phase, name);
  };
  auto warn = [&](const std::string& text) {
    if (observer.warning) observer.warning(text);
  };
  validate(o.params.surface);  // before any input is read: a bad option is exit code 2
  const int threads = o.threads > 0 ? o.threads : tbb::info::default_concurrency();
  tbb::global_control control(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
  const RunParams params = resolved_params(o);
  const ReportParams report_params;  // the report's defaults, as `rvmedial report` has them
  const fs::path& outdir = o.outdir;
  Inputs inputs;
  std::vector<PhaseResult> results = read_inputs(o, inputs);
  assign_times(results, o.regions);
  // Phases in parallel keep every thread busy; ITK's own pool on top of them would only
  // oversubscribe the cores (measured: 3 % slower on 10 heart phases with 2 threads).
  io::set_itk_threads(results.size() >= static_cast<std::size_t>(threads) ? 1 : threads);
  if (observer.start) observer.start(static_cast<int>(results.size()));
  // Phase folders of an earlier, longer run are not this run's: say so (they are left alone).
  std::vector<std::string> stale;
  if (fs::is_directory(outdir))
    for (const auto& e : fs::directory_iterator(outdir)) {
      const std::string name = e.path().filename().string();
      int n = -1;
      if (e.is_directory() && std::sscanf(name.c_str(), "phase_%d", &n) == 1 &&
          name == phase_dir_name(static_cast<std::size_t>(std::max(n, 0))) &&
          n >= static_cast<int>(results.size()))
        stale.push_back(name);
    }
  std::sort(stale.begin(), stale.end());
  if (!stale.empty())
    warn("rvmedial: warning: " + outdir.string() + " holds " + std::to_string(stale.size()) +
         " phase folder(s) from an earlier run (" + stale.front() +
         (stale.size() > 1 ? " ... " + stale.back() : "") +
         ") that this run does not have; series.pvd and the tables leave them out");
  // Every phase through every stage, in parallel (each stage is parallel inside as well). A
  // phase's tracked ids depend on the phases before it only, so as soon as a phase and all
  // before it are done it is tracked and its last files are written, while later phases run.
  // Each task takes the next phase in order (not the range split a parallel_for would make).
  // One partition for the beat, unless asked otherwise or there is one phase only.
  const bool cycle = params.cycle_partition && results.size() >= 2;
  SeriesTracking tracking;
  TrackParams part_tracking = params.tracking;
  part_tracking.labels_are_ids = cycle;  // the cycle partition's parts are the identities
  Tracker piece_tracker(part_tracking), sheet_tracker(params.tracking);
  std::mutex frontier_mutex;
  std::size_t frontier = 0;  // phases before it are tracked
  std::vector<char> done(results.size(), 0);
  std::vector<std::pair<std::vector<int>, std::vector<int>>> ids(results.size());  // tracked
  std::atomic<std::size_t> next{0};
  double t_track = 0;
  // Pieces and sheets label the same samples: one correspondence per pair of phases serves
  // both trackers.
  RowMatrix3d first_samples, last_samples;
  auto closes = [&] { return params.tracking.closed_cycle && tracking.phase_of.size() >= 3; };
  SampleMatches closing;
  bool closed = false;  // `closing` is computed
  // Half of many correspondences, found by a cycle partition's walk (CycleFlow::keep_nearest),
  // and the rest of some, found as phases complete (CycleFlow::prefetch_matches):
  // per sample of phase q (results index) its nearest sample of phase p, keyed (q, p); taken
  // when tracking pairs the two phases. On 10 heart phases this leaves tracking none of its
  // nearest-sample searches, which ran in the chain of the run's last phases.
  std::mutex nearest_mutex;
  std::map<std::pair<std::size_t, std::size_t>, std::vector<int>> known_nearest;
  auto take_nearest = [&](std::size_t q, std::size_t p) {
    std::lock_guard<std::mutex> lock(nearest_mutex);
    std::vector<int> out;
    const auto it = known_nearest.find({q, p});
    if (it != known_nearest.end()) {
      out = std::move(it->second);
      known_nearest.erase(it);
    }
    return out;
  };
  std::size_t first_tracked = 0, last_tracked = 0;  // results indices
  // The correspondence of phases a and b (results indices; their samples given).
  auto matches = [&](std::size_t a, const RowMatrix3d& a_samples, std::size_t b,
                     const RowMatrix3d& b_samples) {
    const std::vector<int> forward = take_nearest(a, b), backward = take_nearest(b, a);
    return match_samples(a_samples, b_samples, params.tracking.max_distance_mm, &forward,
                         &backward);
  };
  double t_closing = 0;
  // Tracks every phase up to the first not done yet (in phase order, `i` now done): returns
  // those tracked by this call without an error, whose last files can be written.
  auto track = [&](std::size_t i, bool& all_tracked) {
    std::vector<std::size_t> ready;
    // Isolated: while the tracker's own parallel loops wait, this thread must not pick up
    // another phase's task, which would come back here for the mutex it holds.
    tbb::this_task_arena::isolate([&] {
      std::lock_guard<std::mutex> lock(frontier_mutex);
      done[i] = 1;
      Stopwatch clock;
      for (; frontier < results.size() && done[frontier]; ++frontier) {
        PhaseResult& r = results[frontier];
        if (!r.error.empty()) continue;
        const bool first = tracking.phase_of.empty();
        tracking.phase_of.push_back(r.index);
        const SampleMatches m =
            first ? SampleMatches{}
                  : matches(last_tracked, last_samples, frontier, r.piece_labels.positions);
        if (first) first_tracked = frontier;
        last_tracked = frontier;
        ids[frontier] = {ids_per_piece(r, piece_tracker.add(r.piece_labels, first ? nullptr : &m)),
                         sheet_tracker.add(r.sheet_labels, first ? nullptr : &m)};
        if (first) first_samples = r.piece_labels.positions;
        last_samples = std::move(r.piece_labels.positions);
        r.piece_labels = {};
        r.sheet_labels = {};
        ready.push_back(frontier);
      }
      t_track += clock.seconds();
      all_tracked = frontier == results.size();
    });
    return ready;
  };
  auto finish = [&](std::size_t k) {
    finish_phase(results[k], ids[k].first, ids[k].second, outdir / results[k].dir,
                 o.report ? &report_params : nullptr);
  };
  auto close_cycle = [&] {
    Stopwatch clock;
    closing = matches(last_tracked, last_samples, first_tracked, first_samples);
    closed = true;
    t_closing = clock.seconds();
  };
  auto track_ready = [&](std::size_t i) {
    bool all_tracked = false;  // by this call: the last phases' files are what is left
    const std::vector<std::size_t> ready = track(i, all_tracked);
    auto finish_ready = [&] {
      for (std::size_t k : ready) finish(k);
    };
    // The cycle's closing correspondence beside the last files: nothing else is left to run.
    if (!all_tracked || !closes() || ready.empty()) return finish_ready();
    tbb::parallel_invoke(finish_ready, close_cycle);
  };
  // A phase's failure is its own: every exception but an unusable output folder ends it.
  auto guarded = [&](PhaseResult& r, auto&& stage) {
    try {
      stage();
    } catch (const OutputError&) {
      throw;  // the output folder is unusable: nothing else can succeed either
    } catch (const Cancelled&) {
      throw;  // the caller stopped the run (an observer threw it)
    } catch (const ParameterError& e) {
      r.error = e.what();
      r.parameter_error = true;
    } catch (const InternalError& e) {
      r.error = e.what();
      r.internal_error = true;
    } catch (const Error& e) {
      r.error = e.what();
    } catch (const std::bad_alloc&) {
      r.error = r.source +
                ": out of memory in this phase (run with fewer --threads, or on coarser voxels)";
    } catch (const std::exception& e) {
      // A fault of ours, not of the input: the phase fails with it and the others go on.
      r.error = r.source + ": internal error: " + e.what() + " (please report this with the input)";
      r.internal_error = true;
    }
  };
  // A phase's input, unless it is resumed or was read with its file (a 4D image).
  auto read_input = [&](std::size_t i) {
    PhaseResult& r = results[i];
    if (!r.error.empty() || r.resumed || inputs.deferred[i].empty()) return;
    stage(r.index, "reading");
    Stopwatch read_clock;
    try {
      inputs.data[i] = read_deferred(inputs.deferred[i], o.read);
    } catch (const InputError& e) {
      r.error = e.what();
    } catch (const std::exception& e) {  // out of memory, or a fault of ours: this phase's
      r.error = r.source + ": cannot read the file (" + e.what() + ")";
    }
    inputs.read_seconds[i] = read_clock.seconds();
  };
  auto try_resume = [&](PhaseResult& r) {
    try {
      return load_phase(outdir / r.dir, parameters_json(params, r.index), r);
    } catch (const Error&) {
      return false;  // an unreadable earlier output: the phase is computed again
    }
  };
  // One partition for the beat: the phases depend on each other, so --resume reuses them all
  // or none. A phase's own time: its stages, not the waits between them.
  std::vector<Stopwatch> clocks(results.size());
  std::vector<double> earlier_seconds(results.size(), 0.0);
  nlohmann::json cycle_json;
  bool flowed = false;  // the phases went through the cycle's tasks below, tracked and written
  if (cycle) {
    bool all = o.resume;
    std::vector<PhaseResult> loaded(results.size());
    for (std::size_t i = 0; i < results.size() && all; ++i) {
      loaded[i].index = results[i].index;
      loaded[i].dir = results[i].dir;
      loaded[i].source = results[i].source;
      loaded[i].time = results[i].time;
      loaded[i].time_ms = results[i].time_ms;
      all = results[i].error.empty() && try_resume(loaded[i]);
    }
    if (all) {
      results = std::move(loaded);
      cycle_json = results.front().report["partition"].value("cycle", nlohmann::json());
    } else {
      // The phases as tasks, each run as soon as what it needs is done (cycle_flow.hpp).
      flowed = true;
      CycleFlow flow{results,  params, outdir, o.report ? &report_params : nullptr,
                     observer, stopped};
      flow.threads = threads;
      flow.surface = [&](std::size_t i) {
        PhaseResult& r = results[i];
        read_input(i);
        if (r.error.empty())
          guarded(r, [&] {
            surface_phase(
                std::move(inputs.data[i]), params, inputs.read_seconds[i],
                [&](const char* name) { stage(r.index, name); }, r);
          });
      };
      flow.stage = stage;
      flow.guarded = [&](PhaseResult& r, const std::function<void()>& f) { guarded(r, f); };
      flow.track = track;
      flow.ids = &ids;
      flow.closes = closes;
      flow.close_cycle = close_cycle;
      flow.keep_nearest = [&](std::size_t q, std::size_t p, std::vector<int>&& nearest) {
        std::lock_guard<std::mutex> lock(nearest_mutex);
        known_nearest[{q, p}] = std::move(nearest);
      };
      // From the surfaces (the samples tracking pairs: piece_labels.positions are a copy made
      // as a phase completes), which neither phase releases before it is tracked.
      flow.prefetch_matches = [&](std::size_t a, std::size_t b, bool backward,
                                  const DelaunayGraph* a_graph, const DelaunayGraph* b_graph) {
        for (const auto& [q, p] : {std::pair{a, b}, std::pair{b, a}}) {
          if (q == b && !backward) continue;
          {
            std::lock_guard<std::mutex> lock(nearest_mutex);
            if (known_nearest.count({q, p})) continue;  // a walk step found it
          }
          const RowMatrix3d &queries = results[q].surface.mesh.vertices,
                            &points = results[p].surface.mesh.vertices;
          const DelaunayGraph* graph = p == a ? a_graph : b_graph;
          std::vector<int> nearest = nearest_points(queries, points, graph);
          std::lock_guard<std::mutex> lock(nearest_mutex);
          known_nearest[{q, p}] = std::move(nearest);
        }
      };
      flow.stop = record_stop;
      cycle_json = run_cycle(flow);
      stop_if_stopped();
    }
  }
  auto finish_next = [&] {
    const std::size_t i = next++;
    PhaseResult& r = results[i];
    if (!cycle) {
      clocks[i] = Stopwatch();
      if (r.error.empty() && o.resume) r.resumed = try_resume(r);
      read_input(i);
      if (r.error.empty() && !r.resumed)
        guarded(r, [&] {
          process_phase(
              std::move(inputs.data[i]), params, inputs.read_seconds[i], outdir / r.dir,
              [&](const char* name) { stage(r.index, name); }, r);
        });
    } else if (r.error.empty() && !r.resumed) {
      clocks[i] = Stopwatch();
      guarded(r, [&] {
        complete_phase(
            params, outdir / r.dir, [&](const char* name) { stage(r.index, name); }, r);
      });
    }
    if (observer.done) observer.done(r, earlier_seconds[i] + clocks[i].seconds());
    track_ready(i);
  };
  if (!flowed)
    tbb::parallel_for(std::size_t{0}, results.size(), std::size_t{1}, each_phase(finish_next));
  stop_if_stopped();
  {
    Stopwatch clock;
    const bool closes_cycle = closes();
    if (closes_cycle && !closed)  // the last phases failed: no files were left to write
      closing = matches(last_tracked, last_samples, first_tracked, first_samples);
    tbb::parallel_invoke(
        [&] {
          tracking.pieces = piece_tracker.finish(closes_cycle ? &closing : nullptr);
          for (std::size_t t = 0; t < tracking.phase_of.size(); ++t)  // per part -> per piece
            tracking.pieces.id[t] = ids_per_piece(
                results[static_cast<std::size_t>(tracking.phase_of[t])], tracking.pieces.id[t]);
        },
        [&] { tracking.sheets = sheet_tracker.finish(closes_cycle ? &closing : nullptr); });
    t_track += clock.seconds() + t_closing;
  }
  int failed = 0;
  for (const PhaseResult& r : results) failed += !r.error.empty();
  const RegionTable regions = region_table(results, tracking);
  const int untracked =
      write_series(results, tracking, regions, params.tracking,
                   {{"version", RVMEDIAL_VERSION},
                    {"stale_phase_folders", stale},
                    {"threads", threads},
                    {"partition", {{"mode", cycle ? "cycle" : "per-phase"}, {"cycle", cycle_json}}},
                    {"tracking_seconds", t_track},
                    {"seconds", total.seconds()}},
                   outdir);
  RunOutcome out;
  out.failed = failed;
  out.untracked = untracked;
  out.threads = threads;
  if (o.report && failed < static_cast<int>(results.size())) {
    // The phases' viewer meshes were built as their files were written: not read back.
    std::map<std::string, report_detail::ViewerPhase> built;
    for (PhaseResult& r : results)
      if (r.viewer) {
        built.emplace(r.dir, std::move(*r.viewer));
        r.viewer.reset();
      }
    out.report = report_detail::write_report(outdir, outdir / "report.html", report_params,
                                             std::move(built));
    out.report_written = true;
  }
  for (const PhaseResult& r : results) {
    out.parameter_error |= r.parameter_error;
    out.internal_error |= r.internal_error;
  }
  out.persistence = persistence(results, tracking);
  out.phases = std::move(results);
  out.tracking = std::move(tracking);
  out.regions = regions;
  out.seconds = total.seconds();
  return out;
}

}  // namespace rvmedial::pipeline
