// run()'s phases with a cycle partition, as tasks each run as soon as what it needs is done:
// the walk of the cycle partition beside the other phases' stages, and each phase's files
// written (its stage data released) as soon as it is tracked.
#pragma once
#include <atomic>
#include <exception>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "pipeline/phase.hpp"
#include "pipeline/run.hpp"

namespace rvmedial::pipeline {

// What run() hands the tasks: its phases and settings, and its own steps (reading, the
// guard that turns a stage's exception into the phase's failure, tracking in phase order).
struct CycleFlow {
  std::vector<PhaseResult>& results;
  const RunParams& params;
  const std::filesystem::path& outdir;
  const ReportParams* viewer;  // the report's settings, or null: no viewer meshes
  const RunObserver& observer;
  std::atomic<bool>& stopped;                // set by `stop`: tasks not begun are skipped
  int threads = 1;                           // the run's threads
  std::function<void(std::size_t)> surface;  // reads phase i and makes its surface
  std::function<void(int phase, const char* stage)> stage;  // throws Cancelled once stopped
  std::function<void(PhaseResult&, const std::function<void()>&)> guarded;
  // Tracks every phase up to the first not done yet, phase i now done: those tracked without
  // an error, and whether every phase now is.
  std::function<std::vector<std::size_t>(std::size_t i, bool& all_tracked)> track;
  const std::vector<std::pair<std::vector<int>, std::vector<int>>>* ids = nullptr;  // tracked
  std::function<bool()> closes;       // the cycle is closed (tracked last to first)
  std::function<void()> close_cycle;  // the closing correspondence
  // What a walk step found: per sample of phase q, its nearest sample of phase p (results
  // indices; nearest_points), for tracking to use. May be empty.
  std::function<void(std::size_t q, std::size_t p, std::vector<int>&& nearest)> keep_nearest;
  // The nearest samples tracking will need for phases a and b (results indices, a < b; a
  // being completed, b with a surface, neither tracked: b cannot be before a is) that no walk
  // step found, found now from their surfaces' samples: those of a in b, and `backward` those
  // of b in a (false where b's own walk step will find them); along each phase's samples'
  // Delaunay graph where it is given (null: b is not prepared yet). May be empty.
  std::function<void(std::size_t a, std::size_t b, bool backward, const DelaunayGraph* a_graph,
                     const DelaunayGraph* b_graph)>
      prefetch_matches;
  std::function<void(std::exception_ptr)> stop;  // ends the run with this exception
};

// Every phase through every stage: surface; to its curvature; its cycle partition
// (sequence/cycle_partition.hpp: start_cycle, cycle_step, from the reference of largest
// volume); completion; tracking; files; report.json last. A phase's failure is its own (it is
// passed over on its way); an exception the run ends with goes to `stop`. Returns the cycle's
// figures (cycle_figures), null if no phase was partitioned.
nlohmann::json run_cycle(CycleFlow& flow);

}  // namespace rvmedial::pipeline
