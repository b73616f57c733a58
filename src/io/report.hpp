// The JSON figures a stage reports (report.json, `--json`).
#pragma once
#include <nlohmann/json.hpp>

#include "core/mesh_measures.hpp"
#include "medial/medial.hpp"
#include "medial/reconstruction.hpp"
#include "partition/partition.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"

namespace rvmedial::io {

// "surface": samples, triangles, volume_ml, area_mm2, bbox_diagonal_mm, bbox_min_mm,
// bbox_max_mm, centroid_mm, euler_characteristic, edge_length_mean_mm, edge_length_cv,
// label, discarded_components_ml, filled_cavities_ml, capped_holes, notes.
nlohmann::json surface_report(const Surface& s, const MeshMeasures& m);

// "medial": vertices, faces, euler_characteristic, components, reconstruction_error (relative
// to the bbox diagonal), and the details behind them.
nlohmann::json medial_report(const MedialComplex& c, const ComplexTopology& t,
                             const ReconstructionError& r, const VoronoiStats& v);

// "scaffold": counts (sheets, rim_curves, seam_curves, a1a3_points, a14_points) and what the
// pruning removed.
nlohmann::json scaffold_report(const Scaffold& s);

// scaffold.json: counts, then the graph: points, curves, sheets (ids are array indices);
// with a partition also its cuts and pieces, and counts.pieces.
nlohmann::json scaffold_graph(const Scaffold& s, const Partition* partition = nullptr);

// The parameters, so that a report says how it was made.
nlohmann::json to_json(const SurfaceParams& p);
nlohmann::json to_json(const MedialParams& p);
nlohmann::json to_json(const ScaffoldParams& p);
nlohmann::json to_json(const PartitionParams& p);

}  // namespace rvmedial::io
