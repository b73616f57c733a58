// One partition for the whole beat: the reference phase is partitioned on its own, and its
// pieces are carried phase by phase around the cycle as labels of the surface, which each
// phase's medial axis then follows within its own sheets (docs/sequence.md, "One partition
// for the beat").
#pragma once
#include <array>
#include <exception>
#include <vector>

#include "curvature/curvature.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "surfacemap/surfacemap.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial {

// What partition_cycle needs of a phase (all pointers set, kept alive by the caller).
struct CyclePhaseInput {
  const Scaffold* scaffold = nullptr;
  const CurvatureField* curvature = nullptr;
  const TriangleMesh* surface = nullptr;  // the samples the medial axis was built from
};

struct CyclePartition {
  std::vector<Partition> phases;  // each with piece_part: the part (reference piece) per piece
  // Per phase, what its partition threw (null if nothing): a phase that fails does not stop
  // the others, which carry the parts past it.
  std::vector<std::exception_ptr> errors;
  int reference = -1;
  int parts = 0;  // the reference's pieces; parts of later phases' unlabelled sheets come after
};

// The reference is partitioned by partition() (with `manual`, the user's targets for it), and
// each of its pieces is a part. Its surface samples carry their region's part; from there,
// in both directions (up towards the last phase and down towards the first; with `periodic`,
// the phases form a loop and each direction goes halfway round it), each
// phase's samples take the part of their nearest sample in the phase before them on that way,
// each medial face the part its two generating samples agree on, and partition_from_labels()
// cuts the phase's sheets along the borders between parts, snapped to its ridges. A phase
// hands on the parts its own pieces' regions hold (so each phase starts from the ridges of
// the one before), and the carried part where it could not hold one. The two directions run in
// parallel; the result does not depend on the thread count. Throws ParameterError for a
// reference out of range or a phase with a pointer unset, and what the reference's partition
// throws; the other phases' exceptions are kept in `errors`.
CyclePartition partition_cycle(const std::vector<CyclePhaseInput>& phases, int reference,
                               const PartitionParams& params = {},
                               const std::vector<ManualTarget>& manual = {},
                               const SurfaceMapParams& map_params = {}, bool periodic = true);

// The steps of partition_cycle, for a caller that runs each phase as soon as it and the phase
// before it on its way are ready (pipeline::run): the same results.
struct CycleStart {
  Partition partition;           // the reference's, piece_part 0, 1, ...: its pieces are the parts
  std::vector<int> sample_part;  // per surface sample of the reference: its region's part
  int parts = 0;
  SurfaceRegions regions;  // the reference's surface regions (surface_regions of `partition`)
};
// The reference's partition (with `manual`, the user's targets for it).
CycleStart start_cycle(const CyclePhaseInput& reference, const PartitionParams& params = {},
                       const std::vector<ManualTarget>& manual = {},
                       const SurfaceMapParams& map_params = {});
// The two ways out of the reference among phases 0 .. n-1, each in the order it is walked.
std::array<std::vector<int>, 2> cycle_ways(int n, int reference, bool periodic);
// One phase on a way: carries `parts` (per sample of `from`, the phase before it on its way)
// onto its samples and partitions it; `parts` becomes what it hands on. What its partition
// throws is thrown with `parts` left the carried parts (they go on past a failed phase).
// `nearest`, if given, gets what the carry found: nearest_points(its samples, from), half of
// the correspondence tracking needs between the two phases (match_samples); `regions` the
// surface regions of the partition returned (surface_regions, made for what it hands on).
// `from_graph`, the Delaunay graph of `from` if the caller has it, makes the carry's search a
// walk along it (sequence/nearest_walk.hpp): the same samples, found faster.
Partition cycle_step(const CyclePhaseInput& phase, const RowMatrix3d& from, std::vector<int>& parts,
                     const PartitionParams& params = {}, const SurfaceMapParams& map_params = {},
                     std::vector<int>* nearest = nullptr, SurfaceRegions* regions = nullptr,
                     const DelaunayGraph* from_graph = nullptr);

// The parts carried onto `to` from the samples `from` labelled `from_part`: each sample of
// `to` takes the part of its nearest sample of `from` (nearest_points(to, from), into
// `nearest` if given; along `from_graph`, the Delaunay graph of `from`, if given: the same).
std::vector<int> carry_parts(const RowMatrix3d& from, const std::vector<int>& from_part,
                             const RowMatrix3d& to, std::vector<int>* nearest = nullptr,
                             const DelaunayGraph* from_graph = nullptr);

}  // namespace rvmedial
