// A cycle run's inputs prepared one by one as the run prepares them, and walked by
// partition_cycle in one sequential call: what the run's partitions must equal.
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "io/phases.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/run.hpp"
#include "sequence/cycle_partition.hpp"

namespace rvmedial::testing {

struct PreparedCycle {
  std::vector<pipeline::PhaseResult> phases;  // what the partition's pointers point into
  CyclePartition partition;
};

inline void partition_in_one_call(const std::vector<std::string>& files,
                                  const pipeline::RunRequest& request, int reference,
                                  PreparedCycle& out) {
  out.phases.resize(files.size());
  std::vector<CyclePhaseInput> in;
  for (std::size_t k = 0; k < files.size(); ++k) {
    pipeline::prepare_phase(
        std::move(io::read_phases(files[k], request.read).front()), request.params, 0.0,
        [](const char*) {}, out.phases[k]);
    in.push_back({&out.phases[k].scaffold, &out.phases[k].field, &out.phases[k].surface.mesh});
  }
  out.partition = partition_cycle(in, reference, request.params.partition, {},
                                  request.params.surfacemap, request.params.tracking.closed_cycle);
}

// report.json's part of each piece, in piece order.
inline std::vector<int> report_parts(const nlohmann::json& report) {
  std::vector<int> parts;
  for (const auto& piece : report["partition"]["piece_details"])
    parts.push_back(piece["part"].get<int>());
  return parts;
}

}  // namespace rvmedial::testing
