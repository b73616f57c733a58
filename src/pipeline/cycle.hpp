// The partition of `rvmedial run` for a whole cycle (sequence/cycle_partition.hpp) over the
// phases prepared up to their curvature: picks the reference, partitions, and says what
// persists. A library call: the CLI makes it between the phases' two halves.
#pragma once
#include <exception>
#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "pipeline/phase.hpp"

namespace rvmedial::pipeline {

// Partitions every phase of `results` without an error (each prepared by prepare_phase) as
// one cycle: the reference is the phase of largest volume (end-diastole; ties: the first).
// Sets each such phase's partition and `cycle`; a phase whose partition failed goes to `fail`
// with its exception (the reference's failure is every phase's). Returns the cycle's figures
// for summary.json (`reference_phase`, `parts`, `parts_in_every_phase`), null if none.
nlohmann::json partition_as_cycle(
    std::vector<PhaseResult>& results, const RunParams& params,
    const std::function<void(PhaseResult&, std::exception_ptr)>& fail);

}  // namespace rvmedial::pipeline
