// The scaffold stage: prunes noise from the medial axis without changing its topology, then
// splits it into symmetry sheets (A1^2), the curves that bound them (rims A3, seams A1^3) and
// the points where curves meet (A1A3, A1^4), as a graph. See docs/scaffold.md.
#pragma once
#include <array>
#include <vector>

#include "core/types.hpp"
#include "medial/medial.hpp"

namespace rvmedial {

struct ScaffoldParams {
  // Pruning: a face whose spokes (ball centre to its two generating samples) make an angle
  // below this is noise, and goes when it can be collapsed from a free rim, least important
  // first (the angle is scale-free, so the threshold suits thin and thick parts alike).
  // Sheet interiors are near 180 degrees, a box's edge sheets 90, and the rims of smooth
  // shapes fall to 0 (they retract a little); 0 keeps all but the faces far below the
  // sampling (area under (1 % of a sample spacing)^2), which always go. Degrees.
  double prune_angle_deg = 45.0;
  // Junction points are resolved only down to the sampling: everything within this many
  // sample spacings (median surface edge length) of a junction vertex belongs to the
  // junction. Curves end where they enter it, sheets are not joined through it, and
  // junctions closer than that are one. Where the solid has a corner (a box's: three rims,
  // one seam) the Voronoi axis resolves it into a tiny generic A1A3 point plus a fold a
  // fraction of a spacing across; without this the fold joins two sheets. Spacings.
  double junction_radius = 1.0;
  // Significance: a sheet smaller than this fraction of the whole medial axis's area is not
  // a part of its own (a fin of a face or two from a bump of the sampling, a sliver between
  // seams). Such sheets are first collapsed from their free rims (elementary collapses, so the
  // Euler characteristic and the components stay), the scaffold is classified again (a seam
  // that only held a fin becomes interior, and the sheets it split join), and what cannot
  // be collapsed (a sheet bounded by seams alone) is absorbed into the neighbouring sheet it
  // shares most edges with. A share of the axis is scale-free, so one value serves a small
  // and a dilated ventricle, and every sheet and piece reported is at least this share. 0
  // keeps every sheet. Fraction.
  double min_sheet_share = 0.01;
};

enum class EdgeKind : int { Bare = 0, Rim = 1, Interior = 2, Seam = 3 };
enum class PointKind : int { Interior = 0, Rim = 1, Seam = 2, A1A3 = 3, A14 = 4 };

struct ScaffoldPoint {       // a junction point: kind A1A3 or A14
  int vertex = -1;           // its vertex (the junction vertex with the most seam edges)
  std::vector<int> members;  // every vertex of the junction (within junction_radius)
  PointKind kind = PointKind::A1A3;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // mm
  double radius = 0;                                   // mm
  std::vector<int> curves;                             // curves ending here
};

struct ScaffoldCurve {
  EdgeKind kind = EdgeKind::Rim;  // Rim or Seam
  std::vector<int> vertices;      // in order; a loop does not repeat its first vertex
  bool closed = false;
  std::array<int, 2> end_points{-1, -1};  // junction point at each end, -1 if none (or a loop)
  double length_mm = 0;
  std::vector<int> sheets;  // sheets the curve bounds
};

struct ScaffoldSheet {
  int faces = 0;
  double area_mm2 = 0;
  double mean_radius_mm = 0;    // area-weighted
  std::vector<int> curves;      // bounding curves
  std::vector<int> neighbours;  // sheets sharing a curve with this one
};

struct ScaffoldCounts {
  int sheets = 0, rim_curves = 0, seam_curves = 0, a1a3_points = 0, a14_points = 0;
};

struct ScaffoldStats {
  int pruned_faces = 0;           // faces removed by the pruning
  double pruned_area_mm2 = 0;     // their area
  int pruned_edges = 0;           // edges on no face removed with them (hairs)
  int seam_ends_off_rim = 0;      // A1A3 points that are a seam's end away from any rim
  double junction_radius_mm = 0;  // junction_radius in mm
  ScaffoldCounts raw;             // counts before the insignificant sheets went
  int collapsed_faces = 0;        // faces of insignificant sheets collapsed from free rims
  double collapsed_area_mm2 = 0;  // their area
  int absorbed_sheets = 0;        // insignificant sheets absorbed into a neighbour
  double seconds = 0;             // time of the stage
};

struct Scaffold {
  MedialComplex complex;  // the pruned medial axis; everything below indexes it
  // Edges: those of the faces (ordered by their ends), then the bare edges.
  std::vector<std::array<int, 2>> edges;  // smaller vertex first
  std::vector<EdgeKind> edge_kind;        // by the number of faces on the edge: 0, 1, 2, 3+
  std::vector<int> edge_faces;            // that number
  std::vector<int> edge_curve;            // curve of a rim or seam edge, else -1
  std::vector<PointKind> vertex_kind;
  std::vector<int> vertex_point;  // junction point a vertex belongs to, else -1
  std::vector<int> face_sheet;    // every face's sheet
  // Sheets at each vertex: vertex_sheets[vertex_sheet_offsets[v] .. [v+1]), ascending.
  std::vector<int> vertex_sheet_offsets;
  std::vector<int> vertex_sheets;
  std::vector<ScaffoldPoint> points;
  std::vector<ScaffoldCurve> curves;
  std::vector<ScaffoldSheet> sheets;
  ScaffoldStats stats;
  // The complex's face edges with their faces (edges[i] == face_edges.ends[i] for the face
  // edges), kept so that the partition and the topology report need not rebuild them.
  detail::ComplexEdges face_edges;
  std::vector<double> face_area;  // per face (face_areas of the complex), mm^2

  ScaffoldCounts counts() const;
  // One of the vertex's sheets (the first), -1 for vertices on no face.
  int vertex_sheet(int v) const;
};

// `surface` holds the samples the medial axis was built from (its faces' generators).
// Throws ParameterError for a pruning angle outside [0, 180).
Scaffold scaffold(const MedialComplex& medial_axis, const TriangleMesh& surface,
                  const ScaffoldParams& params = {});

// The pruning alone (part of scaffold()): the complex without its noise faces and hairs.
MedialComplex prune(const MedialComplex& medial_axis, const TriangleMesh& surface,
                    const ScaffoldParams& params, ScaffoldStats* stats = nullptr);

// Angle between the spokes of each face (mean over its vertices), degrees.
std::vector<double> spoke_angles(const MedialComplex& medial_axis, const TriangleMesh& surface);

// Median edge length of the surface: its sample spacing, mm.
double sample_spacing(const TriangleMesh& surface);

// The significance step alone (part of scaffold()): collapses, then absorbs, the sheets of a
// classified scaffold below params.min_sheet_share of its area, classifying it again as
// needed. `surface` as for scaffold().
void significant_sheets(Scaffold& s, const TriangleMesh& surface, const ScaffoldParams& params);

// Area of each face (fan triangulation), mm^2.
std::vector<double> face_areas(const MedialComplex& medial_axis);

// A scaffold's face areas: those it holds, or computed when it holds none (one built by hand).
std::vector<double> face_areas(const Scaffold& scaffold);

// A scaffold's face edges: those it holds, or built into `own` when it holds none (one built
// by hand, or once the CLI has freed them).
const detail::ComplexEdges& face_edges(const Scaffold& scaffold, detail::ComplexEdges& own);

}  // namespace rvmedial
