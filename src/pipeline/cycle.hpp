// The partition of `rvmedial run` for a whole cycle (sequence/cycle_partition.hpp): which
// phase is the reference, and what persists. run() walks the phases itself (each as soon as
// it and the phase before it on its way are ready); these are the decisions it makes.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "pipeline/phase.hpp"

namespace rvmedial::pipeline {

// The reference of a cycle partition among the phases of `results` marked `eligible` (their
// surface made): the largest volume (end-diastole; ties: the first). -1 if none.
int cycle_reference(const std::vector<PhaseResult>& results, const std::vector<char>& eligible);

// Once every phase is partitioned: the cycle's figures for summary.json and each partitioned
// phase's `cycle`: `reference_phase` (its index), `parts` (the reference's pieces) and
// `parts_in_every_phase`, from `piece_parts`: per phase whose cycle partition succeeded, the
// part of each of its pieces.
nlohmann::json cycle_figures(int reference_phase, int parts,
                             const std::vector<std::vector<int>>& piece_parts);

}  // namespace rvmedial::pipeline
