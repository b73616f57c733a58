// The curvature stage: smooths the medial axis's triangle mesh within each sheet (rim, seam
// and junction vertices fixed) and measures its Gaussian curvature by angle deficit, per
// vertex and per sheet (the paper's section 2.3). See docs/curvature.md.
#pragma once
#include <vector>

#include "core/types.hpp"
#include "scaffold/scaffold.hpp"

namespace rvmedial {

struct CurvatureParams {
  // Laplacian smoothing rounds: every free vertex moves by lambda towards the mean of its
  // neighbours in its sheet, unless that would enlarge its triangles (so the area never
  // grows). It removes the Voronoi vertices' noise, whose angle deficits would swamp the
  // curvature.
  int iterations = 20;
  double lambda = 0.5;  // step weight, 0 < lambda <= 1
};

// A triangle mesh with what the curvature stage measured on it.
struct CurvatureField {
  TriangleMesh mesh;               // the smoothed medial axis (mm); triangles as triangulate()
  std::vector<int> triangle_face;  // the medial-axis polygon each triangle comes from
  std::vector<char> fixed;         // per vertex: kept in place (rim, seam, junction, bare)
  // Per vertex, 1/mm^2: angle deficit over a third of the area of its triangles; at vertices
  // on a sheet's boundary (where the deficit measures the boundary's turning, not the
  // surface) the area-weighted mean of the interior vertices next to it, 0 if none.
  std::vector<double> gaussian;
  std::vector<double> vertex_area;     // a third of the area of its triangles, mm^2
  std::vector<double> sheet_total;     // per sheet: integrated curvature (sum of deficits), 1
  std::vector<double> sheet_mean_abs;  // per sheet: area-weighted mean |K| of its interior, 1/mm^2
  int rounds = 0;                      // smoothing rounds done
  double area_before_mm2 = 0, area_after_mm2 = 0;
  double seconds = 0;
};

// On the scaffold's (pruned) medial axis. Throws ParameterError for parameters out of range.
CurvatureField curvature(const Scaffold& scaffold, const CurvatureParams& params = {});

// Angle deficits of a triangle mesh: 2 pi minus the angles at each vertex (a vertex on no
// triangle gets 2 pi); and a third of the area of each vertex's triangles.
void angle_deficits(const TriangleMesh& mesh, std::vector<double>& deficit,
                    std::vector<double>& third_area);

// Laplacian smoothing of a triangle mesh: each free vertex moves towards the mean of its
// neighbours (vertices sharing a triangle of its own group; no groups: all triangles).
// A vertex moves only if the area of its triangles does not grow. Returns the rounds done
// (fewer when nothing moved).
int smooth_mesh(TriangleMesh& mesh, const std::vector<char>& fixed,
                const std::vector<int>& triangle_group, const CurvatureParams& params);

}  // namespace rvmedial
