#include "pipeline/cycle.hpp"

namespace rvmedial::pipeline {

int cycle_reference(const std::vector<PhaseResult>& results, const std::vector<char>& eligible) {
  int reference = -1;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PhaseResult& r = results[i];
    if (!eligible[i]) continue;
    if (reference < 0 ||
        r.surface.measures.volume_ml() >
            results[static_cast<std::size_t>(reference)].surface.measures.volume_ml())
      reference = static_cast<int>(i);
  }
  return reference;
}

nlohmann::json cycle_figures(int reference_phase, int parts,
                             const std::vector<std::vector<int>>& piece_parts) {
  // Parts every phase holds: what the per-phase lines report as persisting.
  std::vector<std::size_t> phases_with(static_cast<std::size_t>(parts), 0);
  for (const std::vector<int>& of_phase : piece_parts) {
    std::vector<char> here(phases_with.size(), 0);
    for (int part : of_phase)
      if (part >= 0 && part < parts) here[static_cast<std::size_t>(part)] = 1;
    for (std::size_t q = 0; q < here.size(); ++q) phases_with[q] += here[q];
  }
  nlohmann::json persistent = nlohmann::json::array();
  for (std::size_t q = 0; q < phases_with.size(); ++q)
    if (phases_with[q] == piece_parts.size()) persistent.push_back(q);
  return {
      {"reference_phase", reference_phase}, {"parts", parts}, {"parts_in_every_phase", persistent}};
}

}  // namespace rvmedial::pipeline
