// The pipeline: a whole run as one library call, every phase through every stage (in
// parallel), the cycle's partition and tracking, and every output file (README, "Outputs").
// `rvmedial run` is a front end over it; so is any other.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "io/phases.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/regions.hpp"
#include "pipeline/series.hpp"
#include "pipeline/series_regions.hpp"
#include "report/report.hpp"

namespace rvmedial::pipeline {

struct RunRequest {
  std::vector<std::string> inputs;  // files, folders, glob patterns (io::expand_inputs)
  std::filesystem::path outdir;     // created; this run's phase folders are overwritten
  // Reuse the phase folders that are complete and were made from the same input with the
  // same parameters (with a cycle partition: all of them or none).
  bool resume = false;
  bool report = true;  // write report.html at the end (report/report.hpp)
  int threads = 0;     // 0: all cores; the outputs do not depend on it
  RunParams params;
  io::PhaseReadParams read;
  std::string targets_file;  // manual cut targets (io::read_targets); empty: none
  RegionOptions regions;     // frame times and a landmarks file
};

// What a front end hears while a run goes; every callback may be empty. stage and done are
// called from the worker threads, any number at a time.
struct RunObserver {
  std::function<void(int phases)> start;                         // the inputs are listed
  std::function<void(int phase, const char* stage)> stage;       // a phase starts a stage
  std::function<void(const PhaseResult&, double seconds)> done;  // a phase finished or failed
  std::function<void(const std::string&)> warning;               // e.g. stale phase folders
};

struct RunOutcome {
  std::vector<PhaseResult> phases;  // figures, report.json and errors; the meshes are freed
  SeriesTracking tracking;
  RegionTable regions;      // the cycle's ED, ES, EF and the regional figures
  Persistence persistence;  // the tracked ids in every phase and their share of the surface
  int failed = 0;           // phases that failed (each with its error)
  int untracked = 0;        // pieces that own no surface region
  int threads = 0;
  bool parameter_error = false, internal_error = false;  // of any phase
  bool report_written = false;
  ReportFigures report;
  double seconds = 0;
};

// request.params with what request's files add: the manual targets (targets_file) and the
// landmark points (regions.landmarks_file). Throws InputError naming an unreadable file.
RunParams resolved_params(const RunRequest& request);

// Runs every phase of `request.inputs` and writes every output into request.outdir. A phase
// that fails is one failed phase (its error in the outcome and the files); throws
// ParameterError for bad parameters, InputError for an unreadable targets or landmarks file,
// OutputError when the output folder cannot be written.
RunOutcome run(const RunRequest& request, const RunObserver& observer = {});

}  // namespace rvmedial::pipeline
