#include "sequence/cycle_partition.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "sequence/nearest_walk.hpp"

namespace rvmedial {

std::vector<int> carry_parts(const RowMatrix3d& from, const std::vector<int>& from_part,
                             const RowMatrix3d& to, std::vector<int>* nearest,
                             const DelaunayGraph* from_graph) {
  // In parallel (each sample its own): a walk step is on the run's critical path.
  std::vector<int> near = nearest_points(to, from, from_graph);
  std::vector<int> out(near.size(), -1);
  for (std::size_t i = 0; i < near.size(); ++i)
    if (near[i] >= 0) out[i] = from_part[static_cast<std::size_t>(near[i])];
  if (nearest) *nearest = std::move(near);
  return out;
}

namespace {

// Each face's part: the one its two generating samples carry, -1 where they differ (the
// partition fills those from their neighbours). A sheet none of whose faces' generators
// agree (a thin sheet along a border) takes, face by face, the part of the first generator,
// so that it belongs to a carried part rather than to none.
std::vector<int> face_parts(const Scaffold& s, const std::vector<int>& sample_part) {
  std::vector<int> out(static_cast<std::size_t>(s.complex.face_count()), -1);
  std::vector<char> agreed(s.sheets.size(), 0);
  for (std::size_t f = 0; f < out.size(); ++f) {
    const auto [p, q] = s.complex.generators[f];
    const int a = sample_part[static_cast<std::size_t>(p)];
    const int b = sample_part[static_cast<std::size_t>(q)];
    if (a == b && a >= 0) {
      out[f] = a;
      agreed[static_cast<std::size_t>(s.face_sheet[f])] = 1;
    }
  }
  for (std::size_t f = 0; f < out.size(); ++f)
    if (!agreed[static_cast<std::size_t>(s.face_sheet[f])])
      out[f] = sample_part[static_cast<std::size_t>(s.complex.generators[f][0])];
  return out;
}

// What a phase hands on: each sample's part as the phase's own pieces hold it (their borders
// snapped to its ridges, so the next phase starts near its own ridges), except where a part
// the phase could not hold was carried: there the carried part goes on, so that it comes back
// in a later phase where the anatomy allows.
std::vector<int> handed_on(const Partition& p, const SurfaceRegions& regions,
                           const std::vector<int>& carried) {
  std::vector<char> held;
  for (int part : p.piece_part) {
    if (part >= static_cast<int>(held.size())) held.resize(static_cast<std::size_t>(part) + 1, 0);
    held[static_cast<std::size_t>(part)] = 1;
  }
  std::vector<int> out(carried);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int c = carried[i];
    const bool lost =
        c >= 0 && (c >= static_cast<int>(held.size()) || !held[static_cast<std::size_t>(c)]);
    if (!lost && regions.sample_piece[i] >= 0)
      out[i] = p.piece_part[static_cast<std::size_t>(regions.sample_piece[i])];
  }
  return out;
}

// From the reference outward along `order`: each phase carries what the phase before it
// hands on.
void walk(const std::vector<CyclePhaseInput>& phases, const std::vector<int>& order,
          const RowMatrix3d* from, std::vector<int> parts, const PartitionParams& params,
          const SurfaceMapParams& map_params, CyclePartition& out) {
  for (int t : order) {
    const CyclePhaseInput& in = phases[static_cast<std::size_t>(t)];
    try {
      out.phases[static_cast<std::size_t>(t)] = cycle_step(in, *from, parts, params, map_params);
    } catch (...) {
      out.errors[static_cast<std::size_t>(t)] = std::current_exception();
    }
    from = &in.surface->vertices;
  }
}

}  // namespace

CycleStart start_cycle(const CyclePhaseInput& ref, const PartitionParams& params,
                       const std::vector<ManualTarget>& manual,
                       const SurfaceMapParams& map_params) {
  if (!ref.scaffold || !ref.curvature || !ref.surface)
    throw ParameterError("start_cycle: the reference needs its scaffold, curvature and surface");
  CycleStart out;
  out.partition = partition(*ref.scaffold, *ref.curvature, params, manual);
  out.partition.piece_part.resize(out.partition.pieces.size());
  std::iota(out.partition.piece_part.begin(), out.partition.piece_part.end(), 0);
  out.parts = static_cast<int>(out.partition.pieces.size());
  out.regions = surface_regions(*ref.scaffold, out.partition, *ref.surface, map_params);
  out.sample_part = out.regions.sample_piece;
  return out;
}

std::array<std::vector<int>, 2> cycle_ways(int n, int reference, bool periodic) {
  // Around a periodic cycle each way goes halfway round (the last phase is next to the first),
  // which halves the longer chain.
  std::vector<int> up, down;
  if (periodic) {
    for (int k = 1; k < n; ++k) (k <= (n - 1) / 2 ? up : down).push_back(k);
    for (int& t : up) t = (reference + t) % n;
    std::reverse(down.begin(), down.end());
    for (int& t : down) t = (reference + t) % n;
  } else {
    for (int t = reference + 1; t < n; ++t) up.push_back(t);
    for (int t = reference - 1; t >= 0; --t) down.push_back(t);
  }
  return {std::move(up), std::move(down)};
}

Partition cycle_step(const CyclePhaseInput& in, const RowMatrix3d& from, std::vector<int>& parts,
                     const PartitionParams& params, const SurfaceMapParams& map_params,
                     std::vector<int>* nearest, SurfaceRegions* regions,
                     const DelaunayGraph* from_graph) {
  if (!in.scaffold || !in.curvature || !in.surface)
    throw ParameterError("cycle_step: the phase needs its scaffold, curvature and surface");
  parts = carry_parts(from, parts, in.surface->vertices, nearest, from_graph);
  Partition p =
      partition_from_labels(*in.scaffold, *in.curvature, face_parts(*in.scaffold, parts), params);
  SurfaceRegions made = surface_regions(*in.scaffold, p, *in.surface, map_params);
  parts = handed_on(p, made, parts);
  if (regions) *regions = std::move(made);
  return p;
}

CyclePartition partition_cycle(const std::vector<CyclePhaseInput>& phases, int reference,
                               const PartitionParams& params,
                               const std::vector<ManualTarget>& manual,
                               const SurfaceMapParams& map_params, bool periodic) {
  const int n = static_cast<int>(phases.size());
  if (reference < 0 || reference >= n)
    throw ParameterError("the reference phase of a cycle partition must be one of its phases");
  for (const CyclePhaseInput& p : phases)
    if (!p.scaffold || !p.curvature || !p.surface)
      throw ParameterError(
          "partition_cycle: every phase needs its scaffold, curvature and surface");
  CyclePartition out;
  out.reference = reference;
  out.phases.resize(phases.size());
  out.errors.resize(phases.size());
  const CyclePhaseInput& ref = phases[static_cast<std::size_t>(reference)];
  CycleStart start = start_cycle(ref, params, manual, map_params);
  out.phases[static_cast<std::size_t>(reference)] = std::move(start.partition);
  out.parts = start.parts;
  const auto ways = cycle_ways(n, reference, periodic);
  const RowMatrix3d* from = &ref.surface->vertices;
  const std::vector<int>& parts = start.sample_part;
  tbb::parallel_invoke([&] { walk(phases, ways[0], from, parts, params, map_params, out); },
                       [&] { walk(phases, ways[1], from, parts, params, map_params, out); });
  return out;
}

}  // namespace rvmedial
