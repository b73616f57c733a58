// One partition for the whole beat: the reference phase is partitioned on its own, and its
// pieces are carried phase by phase around the cycle as labels of the surface, which each
// phase's medial axis then follows within its own sheets (docs/sequence.md, "One partition
// for the beat").
#pragma once
#include <exception>
#include <vector>

#include "curvature/curvature.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "surfacemap/surfacemap.hpp"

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

// The parts carried onto `to` from the samples `from` labelled `from_part`: each sample of
// `to` takes the part of its nearest sample of `from`.
std::vector<int> carry_parts(const RowMatrix3d& from, const std::vector<int>& from_part,
                             const RowMatrix3d& to);

}  // namespace rvmedial
