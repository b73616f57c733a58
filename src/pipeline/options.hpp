// The options of a run, by name, default, unit and check: `rvmedial run` and the Python
// module (which passes its keyword arguments as these options) define them here once, so
// that both take the same names, defaults and units (README, "CLI reference").
#pragma once
#include <CLI/CLI.hpp>

#include "curvature/curvature.hpp"
#include "io/phases.hpp"
#include "medial/medial.hpp"
#include "partition/partition.hpp"
#include "pipeline/run.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"

namespace rvmedial::pipeline {

// --label, --grid-spacing, --sigma, --slice-sigma, --edge, --relax-iterations, ... --margin.
void add_surface_options(CLI::App& cmd, SurfaceParams& p);
// --theta, --rho.
void add_medial_options(CLI::App& cmd, MedialParams& p);
// --prune-angle, --junction-radius, --min-sheet-share.
void add_scaffold_options(CLI::App& cmd, ScaffoldParams& p);
// --smooth-iterations, --smooth-lambda.
void add_curvature_options(CLI::App& cmd, CurvatureParams& p);
// --ridge-ratio, --min-piece-area, ... --min-part-share.
void add_partition_options(CLI::App& cmd, PartitionParams& p);
// --mesh-space LPS|RAS.
void add_read_options(CLI::App& cmd, io::PhaseReadParams& p);
// --landmarks, --lv-label, --septum-distance, --mesh-labels.
void add_region_options(CLI::App& cmd, RunParams& params, RegionOptions& options,
                        io::PhaseReadParams& read);

// Every option of one phase's computation: the groups above and --targets.
void add_phase_options(CLI::App& cmd, RunRequest& r);

// Every option of `rvmedial run` but its inputs, -o and -q: the phase options, then those of
// the cycle (--partition, --frame-time, --rr, --resume, -j, --track-distance, --track-share,
// --no-report, --open-cycle).
void add_run_options(CLI::App& cmd, RunRequest& r);

}  // namespace rvmedial::pipeline
