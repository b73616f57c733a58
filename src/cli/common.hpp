// Pieces shared by the rvmedial subcommands.
#pragma once
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>

#include "core/stopwatch.hpp"
#include "curvature/curvature.hpp"
#include "io/mesh_io.hpp"
#include "io/outputs.hpp"
#include "io/phases.hpp"
#include "medial/medial.hpp"
#include "partition/partition.hpp"
#include "pipeline/options.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/regions.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"

namespace rvmedial::cli {

using io::read_targets;
using io::write_scaffold;
using io::write_surface;
using pipeline::surface_of;

// Exit codes: documented in README ("Exit codes").
enum ExitCode { kOk = 0, kInputError = 1, kUsageError = 2, kOutputError = 3, kInternalError = 70 };

// The option groups are the library's (pipeline/options.hpp), shared with the Python module.
using pipeline::add_read_options;
using pipeline::add_run_options;
using pipeline::add_surface_options;

// Subcommand registration; each sets `exit_code` when it runs.
void register_info(CLI::App& app, int& exit_code);
void register_surface(CLI::App& app, int& exit_code);
void register_phantom(CLI::App& app, int& exit_code);
void register_run(CLI::App& app, int& exit_code);
void register_report(CLI::App& app, int& exit_code);  // report and figures
void register_cohort(CLI::App& app, int& exit_code);  // cohort and its workflow steps

}  // namespace rvmedial::cli
