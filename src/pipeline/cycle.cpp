#include "pipeline/cycle.hpp"

#include "sequence/cycle_partition.hpp"

namespace rvmedial::pipeline {

nlohmann::json partition_as_cycle(
    std::vector<PhaseResult>& results, const RunParams& params,
    const std::function<void(PhaseResult&, std::exception_ptr)>& fail) {
  std::vector<std::size_t> ok;
  std::vector<CyclePhaseInput> in;
  int reference = -1;
  for (std::size_t i = 0; i < results.size(); ++i) {
    PhaseResult& r = results[i];
    if (!r.error.empty()) continue;
    if (reference < 0 ||
        r.surface.measures.volume_ml() >
            results[ok[static_cast<std::size_t>(reference)]].surface.measures.volume_ml())
      reference = static_cast<int>(ok.size());
    ok.push_back(i);
    in.push_back({&r.scaffold, &r.field, &r.surface.mesh});
  }
  if (ok.empty()) return nullptr;
  const PhaseResult& ref = results[ok[static_cast<std::size_t>(reference)]];
  CyclePartition cp;
  std::exception_ptr failed;
  try {
    cp = partition_cycle(in, reference, params.partition, targets_of(params, ref.index),
                         params.surfacemap, params.tracking.closed_cycle);
  } catch (...) {
    failed = std::current_exception();
  }
  for (std::size_t k = 0; k < ok.size(); ++k) {
    PhaseResult& r = results[ok[k]];
    if (const std::exception_ptr e = failed ? failed : cp.errors[k])
      fail(r, e);
    else
      r.partition = std::move(cp.phases[k]);
  }
  if (failed) return nullptr;
  // Parts every phase holds: what the per-phase lines report as persisting.
  std::vector<int> phases_with(static_cast<std::size_t>(cp.parts), 0);
  int partitioned = 0;
  for (std::size_t k = 0; k < ok.size(); ++k) {
    if (cp.errors[k]) continue;
    ++partitioned;
    std::vector<char> here(phases_with.size(), 0);
    for (int part : results[ok[k]].partition.piece_part)
      if (part >= 0 && part < cp.parts) here[static_cast<std::size_t>(part)] = 1;
    for (std::size_t q = 0; q < here.size(); ++q) phases_with[q] += here[q];
  }
  nlohmann::json persistent = nlohmann::json::array();
  for (std::size_t q = 0; q < phases_with.size(); ++q)
    if (phases_with[q] == partitioned) persistent.push_back(q);
  nlohmann::json out = {
      {"reference_phase", ref.index}, {"parts", cp.parts}, {"parts_in_every_phase", persistent}};
  for (std::size_t k = 0; k < ok.size(); ++k)
    if (!cp.errors[k]) results[ok[k]].cycle = out;
  return out;
}

}  // namespace rvmedial::pipeline
