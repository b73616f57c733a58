// Runs surface -> voronoi -> medial (-> scaffold -> curvature) on a test input.
#pragma once
#include "core/mesh_measures.hpp"
#include "curvature/curvature.hpp"
#include "medial/medial.hpp"
#include "medial/reconstruction.hpp"
#include "scaffold/scaffold.hpp"
#include "surface/surface.hpp"
#include "voronoi/voronoi.hpp"

namespace rvmedial::testing {

struct MedialRun {
  TriangleMesh surface;
  InnerVoronoi voronoi;
  MedialComplex complex;
  TriangleMesh triangles;  // the complex, fan-triangulated
  double diagonal = 0;     // the surface's bounding-box diagonal, mm
};

// On samples that are already a final surface (no surface stage).
inline MedialRun run_medial_on_surface(const TriangleMesh& surface_mesh,
                                       const MedialParams& mp = {}) {
  MedialRun r;
  r.surface = surface_mesh;
  r.voronoi = voronoi(r.surface);
  r.complex = medial(r.voronoi, r.surface, mp);
  r.triangles = triangulate(r.complex);
  r.diagonal = measure_mesh(r.surface).bbox_diagonal_mm;
  return r;
}

template <typename Input>
MedialRun run_medial(const Input& input, const SurfaceParams& sp = {},
                     const MedialParams& mp = {}) {
  return run_medial_on_surface(surface(input, sp).mesh, mp);
}

// On to the scaffold and the curvature field (the partition's input).
struct StageRun {
  MedialRun medial;
  Scaffold scaffold;
  CurvatureField curvature;
};

template <typename Input>
StageRun run_stages(const Input& input) {
  StageRun r{run_medial(input), {}, {}};
  r.scaffold = scaffold(r.medial.complex, r.medial.surface);
  r.curvature = curvature(r.scaffold);
  return r;
}

}  // namespace rvmedial::testing
