// Internal to the partition stage: the search context and the path search shared by the
// first cuts (partition.cpp) and recursive subdivision (recursive.cpp).
#pragma once
#include <array>
#include <memory>
#include <vector>

#include "curvature/curvature.hpp"
#include "medial/complex_edges.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial::partition_detail {

// What the search needs, built once.
struct Context {
  const Scaffold& s;
  const CurvatureField& c;
  const PartitionParams& p;
  // The scaffold's face edges, or (when it lacks them) our own, held on the heap so that the
  // reference stays valid when the context moves.
  std::unique_ptr<const detail::ComplexEdges> own_edges;
  const detail::ComplexEdges& e;
  std::vector<double> face_area;
  double total_area = 0;  // of the whole medial axis, mm^2
  // Interior edges inside one sheet, per vertex: (neighbour, edge).
  std::vector<int> offsets;
  std::vector<std::pair<int, int>> adjacent;
  std::vector<char> is_cut;                   // per edge
  std::vector<char> on_cut;                   // per vertex
  std::vector<int> edge_sheet;                // sheet of an interior edge's faces, -1 otherwise
  std::vector<std::vector<int>> rim;          // per sheet: its rim vertices
  std::vector<std::vector<int>> sheet_faces;  // per sheet: its faces
  // Per sheet: the edges that hold exactly two of its faces (interior edges, and seams it runs
  // across) with those faces' indices in sheet_faces.
  std::vector<std::vector<std::array<int, 3>>> sheet_edges;
  std::vector<std::vector<int>> sheet_touch_edges;  // per sheet: every edge on its faces
  std::vector<int> face_local;                      // a face's index in its sheet's list
  std::vector<double> edge_cost;  // per interior edge: its Dijkstra cost (PartitionParams)
};

// Dijkstra from the source vertices within `sheet`; targets end paths. Returns per target
// reached its cost, and the predecessor map.
struct Search {
  std::vector<double> cost;
  std::vector<int> previous;  // vertex
  std::vector<int> via;       // edge
};

// Within one piece only (recursive subdivision): its interior edges; closer than `reach` to a
// cut, a path may only move away from it.
struct PieceLimit {
  const std::vector<int>* face_piece = nullptr;
  int piece = -1;
  const std::vector<double>* cut_distance = nullptr;  // per vertex, up to reach
  double reach = 0;
  // Within a corridor only (a label border snapped to a ridge): per vertex, whether a path
  // may pass it (targets always may). Null: anywhere.
  const std::vector<char>* corridor = nullptr;
};

bool passable(const Context& x, int v);
Context make_context(const Scaffold& s, const CurvatureField& c, const PartitionParams& p);
// Areas of the parts of `sheet` with the current cuts plus `extra` edges cut: one full count
// (TrialParts below gives the same for many trials at once; this is its reference in tests).
std::vector<double> part_areas(Context& x, int sheet, const std::vector<int>& extra);

// Part areas for many trial cuts drawn from one pool of edges (the paths of one search's
// candidates): the sheet's parts with the current cuts and every pool edge cut are found
// once, so that a trial only joins those parts across the pool edges it leaves uncut. Over
// 20 trials on a heart's main sheet cost a full union-find of the sheet each before.
class TrialParts {
 public:
  TrialParts(Context& x, int sheet, std::vector<int> pool);
  // The parts with the trial's edges (all in the pool) cut as well: those of
  // part_areas(x, sheet, cut), in another order and summed in another order.
  std::vector<double> operator()(const std::vector<int>& cut) const;

 private:
  std::vector<int> pool_;                  // sorted: this sheet's uncut edges among the pool's
  std::vector<std::array<int, 2>> sides_;  // per pool edge: the base parts of its two faces
  std::vector<double> area_;               // per base part
};

// With stop_after > 0 the search ends once that many targets (those marked in `counts`, or
// any with counts null) are settled and every target as cheap as the last of them is too:
// the cheapest targets and their paths are then exactly those of the full search (others
// keep tentative costs, all higher).
Search dijkstra(const Context& x, int sheet, const std::vector<int>& sources,
                const std::vector<char>& is_target, const std::vector<int>& also_passable = {},
                const PieceLimit& limit = {}, int stop_after = 0,
                const std::vector<char>* counts = nullptr);
// The path to `target` as a cut (its length and mean |K|); `edges` gets its edges.
Cut trace(const Context& x, const Search& r, int target, int sheet, int point,
          std::vector<int>& edges);
// A cut's length and mean |K| from its vertices.
void measure(const Context& x, Cut& cut);
void accept(Context& x, Partition& out, Cut cut, const std::vector<int>& edges);
// Cuts along `edges` (inside `sheet`), one per chain between nodes: vertices marked in
// is_node, or where other than two of the edges meet; closed loops with no node are one cut.
void cut_along(Context& x, Partition& out, int sheet, const std::vector<int>& edges,
               const std::vector<char>& is_node);
// Every piece a disk (partition/disks.cpp): the cheapest ridge path between two boundary
// loops of a piece while it has several, then a cut graph from a spanning tree of its faces
// for what is left (a handle, a Moebius band, a closed sheet). Leaves out.pieces built.
// `built`: out.pieces are built for out.cuts already (build_pieces), so the first round does
// not build them again. Throws InternalError if a piece is still not a disk.
void make_disks(Context& x, Partition& out, bool built = false);
// The source vertices of a point within a sheet: its members on the sheet's faces.
std::vector<int> members_in(const Scaffold& s, const ScaffoldPoint& p, int sheet);
// The members of a junction on rims or seams (where a cut starts or ends to divide a sheet).
std::vector<int> boundary_members(const Scaffold& s, const std::vector<int>& members);
int non_disks(const Partition& p, int sheet);
// One round of recursive subdivision (partition/recursive.cpp).
void recursive_cuts(Context& x, Partition& out, int level);

}  // namespace rvmedial::partition_detail
