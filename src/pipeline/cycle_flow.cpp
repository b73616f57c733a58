#include "pipeline/cycle_flow.hpp"

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "pipeline/cycle.hpp"
#include "pipeline/ready_queue.hpp"
#include "sequence/cycle_partition.hpp"
#include "sequence/sequence.hpp"

namespace rvmedial::pipeline {

nlohmann::json run_cycle(CycleFlow& f) {
  // Each phase's stages are tasks, each run as soon as what it needs is done (ReadyQueue,
  // the walk first, then what frees memory): every surface first (the reference is the
  // largest volume: end-diastole); every phase to its curvature, in the order of the walk
  // (the reference, then its two ways alternately; the last ones ahead of completions, see
  // queue_prepare); a phase's cycle partition once it and the phase before it on its way are
  // (cycle_step); its completion, and at once the files that
  // need only its parts (medial.vtp, the region image, the viewer's meshes), which frees most
  // of its stage data; tracking in phase order, then surface.vtp (tracked sheet ids); and its
  // report.json once every phase is partitioned (the figures of what persists are in it, and
  // in the phase's line). Before, every phase was held to its curvature, the walk ran alone,
  // then the rest: 10 heart phases on 2 threads took 3.06-3.21 s at a peak of 385 MiB, then
  // 2.79-2.88 s at 205 MiB (alternated runs, 2026-12-22). The results are the same, whatever
  // order the tasks run in. A step hands tracking its carry's nearest samples (keep_nearest)
  // and the phase its surface regions, which nothing makes again.
  // The walk's state and each phase's progress are under flow_mutex; a task's own phase is
  // its own while it runs (no other task of that phase is queued before it ends).
  std::vector<PhaseResult>& results = f.results;
  const RunParams& params = f.params;
  const std::filesystem::path& outdir = f.outdir;
  auto& stage = f.stage;
  auto& guarded = f.guarded;
  auto& track = f.track;
  auto& ids = *f.ids;
  auto& closes = f.closes;
  auto& close_cycle = f.close_cycle;
  std::atomic<bool>& stopped = f.stopped;
  nlohmann::json cycle_json;
  const std::size_t n = results.size();
  // kLast: the run's last preparations; kFinal: the very last one (queue_prepare).
  enum : int {
    kPrepare = 1,
    kSurface = 2,
    kComplete = 3,
    kFinish = 4,
    kLast = 5,
    kWalk = 6,
    kFinal = 7
  };
  ReadyQueue tasks;
  std::mutex flow_mutex;
  std::size_t surfaces_left = n;
  std::vector<char> prepared(n, 0), failed(n, 0), walked(n, 0), partitioned(n, 0);
  std::vector<double> own_seconds(n, 0.0);
  std::vector<std::size_t> ok;  // phases with a surface, in phase order
  int reference = -1, parts = 0;
  bool started = false, reference_done = false, all_walked = false;
  std::exception_ptr reference_error;  // the reference's partition failed: every phase's
  std::size_t walks_left = 0;
  struct Way {
    std::vector<std::size_t> order;
    std::size_t next = 0;    // the next phase of `order` to partition
    RowMatrix3d from;        // the samples of the phase before it (a copy: finish_phase
    std::vector<int> parts;  // frees them); per sample, its part
    std::shared_ptr<const DelaunayGraph> from_graph;  // their Delaunay graph (may be null)
    std::size_t from_phase = 0;                       // that phase
    bool busy = false;                                // a phase of it is being partitioned
  };
  std::array<Way, 2> ways;
  std::vector<int> walked_from(n, -1);          // per phase: the one before it on its way (plan)
  std::vector<std::vector<int>> piece_part(n);  // of each partitioned phase, for cycle_json
  std::vector<std::size_t> unreported;  // files written, waiting for every phase's partition
  auto task = [&](ReadyQueue::Priority priority, std::function<void()> body) {
    tasks.push(priority, [&, body = std::move(body)] {
      if (stopped) return;
      try {
        body();
      } catch (...) {
        f.stop(std::current_exception());
      }
    });
  };
  auto on_stage = [&](std::size_t i) {
    return [&, i](const char* name) { stage(results[i].index, name); };
  };
  // The ways out of `reference` over the phases with a surface (a phase that fails later
  // is passed over when its turn comes).
  auto plan = [&] {
    std::size_t at = 0;
    while (ok[at] != static_cast<std::size_t>(reference)) ++at;
    const auto w =
        cycle_ways(static_cast<int>(ok.size()), static_cast<int>(at), params.tracking.closed_cycle);
    for (int k = 0; k < 2; ++k) {
      ways[k] = Way{};
      int before = reference;
      for (int t : w[k]) {
        ways[k].order.push_back(ok[static_cast<std::size_t>(t)]);
        walked_from[ok[static_cast<std::size_t>(t)]] = before;
        before = static_cast<int>(ok[static_cast<std::size_t>(t)]);
      }
    }
  };
  std::function<void(std::size_t)> tracked;  // below: a phase's turn for tracking
  std::function<void()> advance;
  // A phase's report.json last (its folder is then complete), once the cycle's figures
  // are known.
  auto report_task = [&](std::size_t k) {
    task({kFinish, 0}, [&, k] {
      PhaseResult& r = results[k];
      if (partitioned[k]) {  // complete_phase ran before the cycle's figures were known
        r.cycle = cycle_json;
        r.report["partition"]["mode"] = "cycle";
        r.report["partition"]["cycle"] = cycle_json;
      }
      write_phase_report(r, outdir / r.dir);
      if (f.observer.done) f.observer.done(r, own_seconds[k]);
    });
  };
  auto files_task = [&](std::size_t k) {
    task({kFinish, 0}, [&, k] {
      PhaseResult& r = results[k];
      write_phase_files(r, ids[k].first, ids[k].second, outdir / r.dir, f.viewer);
      std::lock_guard<std::mutex> lock(flow_mutex);
      if (all_walked)
        report_task(k);
      else
        unreported.push_back(k);
    });
  };
  // With flow_mutex held: phase `i` is through the walk (partitioned, or failed).
  auto walk_done = [&](std::size_t i) {
    if (walked[i]) return;
    walked[i] = 1;
    if (--walks_left > 0) return;
    all_walked = true;
    if (reference_done) {
      std::vector<std::vector<int>> of_partitioned;
      for (std::size_t k = 0; k < n; ++k)
        if (partitioned[k]) of_partitioned.push_back(std::move(piece_part[k]));
      cycle_json =
          cycle_figures(results[static_cast<std::size_t>(reference)].index, parts, of_partitioned);
    }
    for (std::size_t k : unreported) report_task(k);
    unreported.clear();
  };
  // With flow_mutex held: a phase failed (its error set).
  auto fail_phase = [&](std::size_t i) {
    failed[i] = 1;
    task({kComplete, 0}, [&, i] { tracked(i); });
  };
  tracked = [&](std::size_t i) {
    bool all_tracked = false;
    const std::vector<std::size_t> ready = track(i, all_tracked);
    if (failed[i] && f.observer.done) f.observer.done(results[i], own_seconds[i]);
    for (std::size_t k : ready) files_task(k);
    if (all_tracked && closes()) task({kComplete, 0}, close_cycle);
  };
  auto complete_task = [&](std::size_t i) {
    task({kComplete, 0}, [&, i] {
      PhaseResult& r = results[i];
      Stopwatch clock;
      // The correspondences of this phase with the next, and the first phase's with the last
      // (the closing pair of a closed cycle), which tracking will search for (the later phase
      // cannot be tracked before this one is), are searched beside the completion: the walk
      // ends where its two ways meet, so otherwise the phases after the last one completed
      // were all tracked at once, in the run's last chain, and the closing pair after them,
      // while there the completion leaves a thread free (10 heart phases: the run's last
      // completion 54 -> 44 ms when searched after it, then 25 phases 1.5 % faster, alternated
      // runs; the closing correspondence at the run's end 8.8 -> 0.3 ms, task traces). What a
      // later phase's own walk step will find (walking from this one) is left to it.
      // Each phase's samples' Delaunay graph goes with it where the phase is prepared (read
      // under the lock: a phase being prepared is writing its own).
      struct Pair {
        std::size_t a, b;
        bool backward;
        std::shared_ptr<const DelaunayGraph> a_graph, b_graph;
      };
      std::vector<Pair> pairs;
      {
        std::lock_guard<std::mutex> lock(flow_mutex);
        auto add = [&](std::size_t b) {
          if (!f.prefetch_matches || failed[b]) return;
          pairs.push_back({i, b, !(walked_from[b] == static_cast<int>(i) && !walked[b]),
                           r.sample_graph, prepared[b] ? results[b].sample_graph : nullptr});
        };
        if (i + 1 < n) add(i + 1);
        if (i == 0 && n >= 3 && params.tracking.closed_cycle) add(n - 1);
      }
      // Isolated: a thread waiting for the other half must not take up another phase's task
      // meanwhile, which would hold this phase's tracking back for as long as that one runs.
      tbb::this_task_arena::isolate([&] {
        tbb::parallel_invoke(
            [&] {
              guarded(r, [&] {
                complete_phase(params, outdir / r.dir, on_stage(i), r);
                // A cycle's piece ids are its parts: the files that need no sheet ids are
                // written now, not when the phases before this one are tracked.
                write_piece_files(r, ids_per_piece(r, label_ids(r.piece_labels)), outdir / r.dir,
                                  f.viewer);
              });
            },
            [&] {
              for (const Pair& p : pairs)
                f.prefetch_matches(p.a, p.b, p.backward, p.a_graph.get(), p.b_graph.get());
            });
      });
      own_seconds[i] += clock.seconds();
      if (!r.error.empty()) {
        std::lock_guard<std::mutex> lock(flow_mutex);
        failed[i] = 1;
      }
      tracked(i);
    });
  };
  auto step_task = [&](int k, std::size_t t) {
    task({kWalk, 0}, [&, k, t] {
      Way& w = ways[static_cast<std::size_t>(k)];
      PhaseResult& r = results[t];
      Stopwatch clock;
      stage(r.index, "partition");
      std::vector<int> carried = std::move(w.parts);  // w is this task's while busy
      std::vector<int> nearest;
      guarded(r, [&] {
        try {
          r.partition = cycle_step({&r.scaffold, &r.field, &r.surface.mesh}, w.from, carried,
                                   params.partition, params.surfacemap, &nearest, &r.regions,
                                   w.from_graph.get());
          r.regions_made = true;
        } catch (const Error& x) {
          rethrow_with_context(x, r.source);
        }
      });
      if (r.error.empty() && f.keep_nearest) f.keep_nearest(t, w.from_phase, std::move(nearest));
      own_seconds[t] += clock.seconds();
      std::lock_guard<std::mutex> lock(flow_mutex);
      w.parts = std::move(carried);
      w.from = r.surface.mesh.vertices;
      w.from_graph = r.sample_graph;
      w.from_phase = t;
      w.busy = false;
      ++w.next;
      if (r.error.empty()) {
        partitioned[t] = 1;
        piece_part[t] = r.partition.piece_part;
        complete_task(t);
      } else {
        fail_phase(t);
      }
      walk_done(t);
      advance();
    });
  };
  auto reference_task = [&] {
    task({kWalk, 0}, [&] {
      const auto t = static_cast<std::size_t>(reference);
      PhaseResult& r = results[t];
      Stopwatch clock;
      stage(r.index, "partition");
      CycleStart start;
      std::exception_ptr error;
      try {
        start = start_cycle({&r.scaffold, &r.field, &r.surface.mesh}, params.partition,
                            targets_of(params, r.index), params.surfacemap);
      } catch (...) {
        error = std::current_exception();
      }
      own_seconds[t] += clock.seconds();
      std::lock_guard<std::mutex> lock(flow_mutex);
      reference_done = !error;
      reference_error = error;
      if (!error) {
        r.partition = std::move(start.partition);
        r.regions = std::move(start.regions);
        r.regions_made = true;
        piece_part[t] = r.partition.piece_part;
        parts = start.parts;
        for (Way& w : ways) {
          w.parts = start.sample_part;
          w.from = r.surface.mesh.vertices;
          w.from_graph = r.sample_graph;
          w.from_phase = t;
        }
      }
      advance();
    });
  };
  // With flow_mutex held: the reference's partition failed, and so does phase t with it.
  auto fail_with_reference = [&](std::size_t t) {
    PhaseResult& r = results[t];
    guarded(r, [&] {
      try {
        std::rethrow_exception(reference_error);
      } catch (const Error& x) {
        rethrow_with_context(x, r.source);
      }
    });
    fail_phase(t);
  };
  // With flow_mutex held: starts what has become ready on the walk.
  advance = [&] {
    while (!started) {
      if (reference < 0) return;  // every phase failed before its partition
      const auto t = static_cast<std::size_t>(reference);
      if (!prepared[t]) return;
      if (!failed[t]) {
        started = true;
        return reference_task();
      }
      // The reference failed before its partition: the largest phase not failed yet
      // (a larger one that fails later is passed over in turn).
      walk_done(t);
      std::vector<char> eligible(n, 0);
      for (std::size_t i : ok) eligible[i] = !failed[i];
      reference = cycle_reference(results, eligible);
      if (reference < 0) return;
      plan();
    }
    const auto ref = static_cast<std::size_t>(reference);
    if (reference_error && !walked[ref]) {
      fail_with_reference(ref);
      walk_done(ref);
    }
    if (!reference_done && !reference_error) return;
    if (reference_done && !walked[ref]) {
      partitioned[ref] = 1;
      complete_task(ref);
      walk_done(ref);
    }
    for (int k = 0; k < 2; ++k) {
      Way& w = ways[static_cast<std::size_t>(k)];
      while (!w.busy && w.next < w.order.size() && prepared[w.order[w.next]]) {
        const std::size_t t = w.order[w.next];
        if (reference_error && !failed[t]) fail_with_reference(t);
        if (failed[t]) {  // failed before its turn: the way goes on past it
          walk_done(t);
          ++w.next;
          continue;
        }
        w.busy = true;
        step_task(k, t);
      }
    }
  };
  // The phases' preparations in the walk's order, one queued at a time (each one queues the
  // next as it starts), so that the last ones can be put before what waits: the run's last
  // `threads` preparations run side by side, ahead of the completions of earlier phases,
  // which then fill the threads while the last phases are walked. Queued after those
  // completions, the run's last preparation ran alone for 0.25 s on 10 heart phases with 2
  // threads (the other thread had nothing left); so, the run took 1.5-2 % less time at the
  // same peak memory (alternated runs, 2026-12-22). Holding completions back for the end
  // instead cost 35-80 MiB and no time. On one thread there is nothing to run beside them:
  // none is put ahead (it only held one more phase: 25 MiB). The very last one goes ahead
  // of the walks too (kFinal): from its start the run's end is its preparation, walk and
  // completion one after the other, and a walk run before it had delayed all three by its
  // 35 ms while the other thread idled at the end anyway (10 heart phases on 2 threads: 1 %
  // less time, alternated runs, 2026-12-22).
  std::vector<std::size_t> prepare_order;
  std::size_t prepares_queued = 0;
  const std::size_t last_prepares = f.threads > 1 ? static_cast<std::size_t>(f.threads) : 0;
  std::function<void()> queue_prepare;  // with flow_mutex held
  queue_prepare = [&] {
    if (prepares_queued == prepare_order.size()) return;
    const std::size_t rank = prepares_queued++, i = prepare_order[rank];
    const bool last = rank + last_prepares >= prepare_order.size();
    const int priority = !last ? kPrepare : rank + 1 < prepare_order.size() ? kLast : kFinal;
    task({priority, 0}, [&, i] {
      {
        std::lock_guard<std::mutex> lock(flow_mutex);
        queue_prepare();
      }
      PhaseResult& r = results[i];
      Stopwatch clock;
      guarded(r, [&] { medial_phase(params, on_stage(i), r); });
      own_seconds[i] += clock.seconds();
      std::lock_guard<std::mutex> lock(flow_mutex);
      prepared[i] = 1;
      if (!r.error.empty()) fail_phase(i);
      advance();
    });
  };
  // Once every surface is made: the reference, its ways, and each phase's next stages.
  auto surfaces_made = [&] {
    std::lock_guard<std::mutex> lock(flow_mutex);
    for (std::size_t i = 0; i < n; ++i)
      if (!failed[i]) ok.push_back(i);
    walks_left = ok.size();
    std::vector<char> eligible(n, 0);
    for (std::size_t i : ok) eligible[i] = 1;
    reference = cycle_reference(results, eligible);
    if (reference < 0) {
      all_walked = true;
      return;
    }
    plan();
    prepare_order.push_back(static_cast<std::size_t>(reference));
    for (std::size_t j = 0; j < std::max(ways[0].order.size(), ways[1].order.size()); ++j)
      for (int k = 0; k < 2; ++k)
        if (j < ways[k].order.size()) prepare_order.push_back(ways[k].order[j]);
    queue_prepare();
  };
  for (std::size_t i = 0; i < n; ++i)
    task({kSurface, 0}, [&, i] {
      PhaseResult& r = results[i];
      Stopwatch clock;
      f.surface(i);
      own_seconds[i] += clock.seconds();
      bool last = false;
      {
        std::lock_guard<std::mutex> lock(flow_mutex);
        if (!r.error.empty()) fail_phase(i);
        last = --surfaces_left == 0;
      }
      if (last) surfaces_made();
    });
  tasks.wait();
  return cycle_json;
}

}  // namespace rvmedial::pipeline
