// The partition stage: cuts each sheet of the medial axis along curvature ridges, from its
// A1A3 points, into pieces (the paper's section 2.3), automatically. See docs/partition.md.
#pragma once
#include <array>
#include <vector>

#include "curvature/curvature.hpp"
#include "medial/complex_edges.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial {

struct PartitionParams {
  // Edge cost of a dividing path: length x 1 / (flat_cost + |K| / K_sheet), with |K| the
  // mean at the edge's ends and K_sheet the sheet's mean |K| (so the scale is the sheet's
  // own): along a ridge (|K| several times K_sheet) an edge costs a fraction of its length,
  // on flat ground 1/flat_cost times it. Dimensionless.
  double flat_cost = 0.05;
  // |K| / K_sheet is capped at this in the cost, so that a single spike of curvature (a
  // vertex with a tiny area) does not pull paths towards it; a ridge must be sustained.
  double max_ridge = 20;
  // The paper's failure was a path from a source straight to the rim next to it. A target
  // must be at least this fraction of the sheet's extent (its bounding-box diagonal) away
  // from the source (straight line), ...
  double min_target_distance = 0.15;
  // ... the cut must leave both sides at least this fraction of the sheet's area, ...
  double min_piece_area = 0.10;
  // ... and follow a ridge: its vertices' mean |K| at least this many times the sheet's.
  double ridge_ratio = 2.0;
  // Candidate targets tried per source, cheapest first (one per 5 % of the sheet's extent:
  // neighbouring targets give nearly the same cut).
  int max_candidates = 64;
  // Sheets smaller than this fraction of the whole medial axis's area are not cut.
  double min_sheet_area = 0.02;
  // Optional recursive subdivision, off by default (0 rounds). Each round cuts every piece
  // again that still holds enough curvature, by the same rules (target distance and both
  // sides' area relative to the piece, no new non-disk piece; the ridge ratio on the median
  // |K| of the path, so the ridge must hold over most of its length), along a path from a cut
  // on its boundary to its rim or a junction; within two median edge lengths of a cut the path
  // may only move away from it, and its ridge is measured beyond that band, so it cannot
  // follow the ridge already cut. Stopping rule: a
  // piece is final when its area is below recursive_min_area of its sheet's, or its integrated
  // |K| (sum of |K| x vertex area over its free vertices) is below recursive_min_curvature,
  // or no path passes the rules; and after recursive_levels rounds.
  int recursive_levels = 0;
  double recursive_min_area = 0.2;       // fraction of the piece's sheet's area
  double recursive_min_curvature = 1.0;  // integrated |K| of the piece, dimensionless
  // partition_from_labels: rounds of the majority filter that evens the borders between the
  // carried labels of a sheet's faces (each face takes its own and its neighbours' most
  // common label). Rounds.
  int label_smoothing = 2;
  // No piece smaller than this fraction of the whole medial axis's area: a cut must leave
  // both sides at least this much (as well as min_piece_area of the sheet), and in
  // partition_from_labels a run of one label (or a piece, once its border is snapped) below
  // it joins the neighbour it shares most border with (the reference phase decided the part
  // exists; another phase keeps it while it is significant there). Fraction.
  double min_part_share = 0.01;
  // partition_from_labels: a border between carried labels is moved onto this phase's own
  // ridge, the cheapest path between its ends (the automatic cuts' edge cost) within this
  // many rings of edges (about as many sample spacings) of where the labels put it; 0 keeps
  // the borders where the labels are. Rings.
  int snap_hops = 5;
};

struct Cut {
  int sheet = -1;
  int source_point = -1;      // the A1A3 point it starts from
  std::vector<int> vertices;  // medial-axis vertices, source first
  double length_mm = 0;
  double mean_abs_curvature = 0;  // over its vertices inside the sheet, 1/mm^2
  bool manual = false;            // from a targets file
  int level = 0;                  // 0: a first cut (automatic, manual or disk-making);
                                  // k: made by the k-th round of recursive subdivision
};

struct Piece {
  int sheet = -1;
  int faces = 0;
  double area_mm2 = 0;
  int euler_characteristic = 0;  // of its polygons: 1 for a disk
  int boundary_loops = 0;        // closed chains of its boundary edges: 1 for a disk
  bool disk() const { return euler_characteristic == 1 && boundary_loops == 1; }
};

struct Partition {
  std::vector<Cut> cuts;
  std::vector<int> face_piece;  // per medial-axis polygon
  std::vector<Piece> pieces;
  // Per piece, the part of the cycle it belongs to (partition_from_labels: the label its faces
  // carry); empty for a partition of one phase on its own, where each piece is its own part.
  std::vector<int> piece_part;
  double seconds = 0;
};

// A manual target: from the A1A3 point nearest `source` (mm), to the rim vertex of the same
// sheet nearest `target` (mm).
struct ManualTarget {
  Eigen::Vector3d source = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
};

// Throws ParameterError for parameters out of range.
void validate(const PartitionParams& params);

// Automatic cuts, or, for the sheets that `manual` names (through their source points), the
// manual ones instead. Throws ParameterError for parameters out of range.
Partition partition(const Scaffold& scaffold, const CurvatureField& curvature,
                    const PartitionParams& params = {},
                    const std::vector<ManualTarget>& manual = {});

// Pieces that follow labels given to the faces (sequence/cycle_partition.hpp: the part of the
// cycle each face carries from the reference phase; -1 for none). Within each sheet: faces
// with no label take their neighbours' (breadth first), label_smoothing rounds of a majority
// filter even the borders, runs of one label under min_part_share of the axis join the
// neighbouring run they share most edge length with, the
// borders between runs are cut, and each cut is snapped onto the phase's own ridge within
// snap_hops rings of edges. A sheet with no label at all gets a label of its own
// (above every label given). Then every piece is made a disk as partition() does; piece_part
// is each piece's label. Throws ParameterError for parameters out of range or a label array
// of the wrong size, InternalError if a piece cannot be made a disk.
Partition partition_from_labels(const Scaffold& scaffold, const CurvatureField& curvature,
                                const std::vector<int>& face_label,
                                const PartitionParams& params = {});

// Pieces: faces joined across interior edges of one sheet that no cut crosses, with their
// topology (cut open along the cuts).
void build_pieces(const Scaffold& scaffold, Partition& p);
void build_pieces(const Scaffold& scaffold, const detail::ComplexEdges& edges, Partition& p);

}  // namespace rvmedial
