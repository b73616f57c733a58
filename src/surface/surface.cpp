#include "surface/surface.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "surface/contour.hpp"
#include "surface/distance.hpp"
#include "surface/labels.hpp"
#include "surface/mesh_repair.hpp"
#include "surface/relax.hpp"
#include "surface/remesh.hpp"
#include "surface/voxelize.hpp"

namespace rvmedial {

namespace {

void check(const SurfaceParams& p) {
  if (!(p.grid_spacing_mm > 0) || !std::isfinite(p.grid_spacing_mm))
    throw ParameterError("grid spacing must be a positive number of mm");
  if (!(p.smoothing_sigma_mm >= 0) || !std::isfinite(p.smoothing_sigma_mm))
    throw ParameterError("smoothing sigma must be >= 0 mm");
  if (!(p.target_edge_mm > 0) || !std::isfinite(p.target_edge_mm))
    throw ParameterError("target edge length must be a positive number of mm");
  if (p.remesh_iterations < 0) throw ParameterError("remeshing iterations must be >= 0");
  if (p.relax_iterations < 0) throw ParameterError("relaxation rounds must be >= 0");
  if (!(p.snap_gap >= 0 && p.snap_gap < 0.5)) throw ParameterError("snap gap must be in [0, 0.5)");
  if (!(p.margin_mm >= 0)) throw ParameterError("margin must be >= 0 mm");
  if (p.label < 0) throw ParameterError("label must be >= 0");
  if (!(p.slice_anisotropy >= 1)) throw ParameterError("slice anisotropy must be >= 1");
  if (!(p.slice_sigma_ratio >= 0)) throw ParameterError("slice sigma ratio must be >= 0");
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// The grid the field is computed on and contoured. Relaxed flying-edges vertices on a grid
// of spacing h have edges of about 0.9 h (measured on the example heart), so the grid
// spacing is the target edge; but at most 2 sigma, where a Gaussian leaves under 1 % of the
// field's amplitude at the grid's Nyquist limit (coarser grids would alias the field).
double contour_spacing_mm(const SurfaceParams& p) {
  return p.smoothing_sigma_mm > 0 ? std::min(p.target_edge_mm, 2.0 * p.smoothing_sigma_mm)
                                  : p.target_edge_mm;
}

// The part common to both inputs: a clean binary mask to the final surface.
void mask_to_surface(const LabelImage& mask, const SurfaceParams& params, Surface& out) {
  const ScalarGrid phi = smooth_signed_distance(
      mask, {contour_spacing_mm(params), params.smoothing_sigma_mm, params.shape_based_slices,
             params.slice_anisotropy, params.slice_sigma_ratio});
  TriangleMesh raw = contour(phi, 0.0);
  if (raw.triangles.rows() == 0)
    throw InputError(
        "the object is too small to give a surface at this grid spacing and smoothing");
  if (params.preserve_volume) {
    // Contour at the level c whose surface encloses the voxel volume. phi grows outward by
    // about 1 mm per mm (less between coarse slices), so a level c moves the surface out by
    // about c: a Newton step from c = 0, then secant steps until the volume matches.
    std::size_t inside = 0;
    for (auto v : mask.voxels) inside += v != 0;
    const double target = static_cast<double>(inside) * mask.voxel_volume_mm3();
    const auto [volume0, area0] = mesh_volume_area(raw);
    double c_prev = 0, v_prev = std::abs(volume0);
    double c = (target - v_prev) / area0;
    for (int step = 0; step < 4 && std::abs(c) < 2 * params.grid_spacing_mm; ++step) {
      TriangleMesh candidate = contour(phi, c);
      const double v = std::abs(mesh_volume_mm3(candidate));
      raw = std::move(candidate);
      out.contour_level_mm = c;
      if (std::abs(v - target) < 1e-4 * target || v == v_prev) break;
      const double next = c + (target - v) * (c - c_prev) / (v - v_prev);
      c_prev = c;
      v_prev = v;
      c = next;
    }
  }
  if (params.remesh_iterations > 0) {
    out.mesh = remesh_evenly(raw, {params.target_edge_mm, params.remesh_iterations});
  } else {
    // Flying-edges vertices, kept off the grid points, made locally Delaunay, slid along
    // the level set, and made locally Delaunay again (docs/surface.md, step 9).
    const double level = out.contour_level_mm;
    TriangleMesh m = largest_component(
        contour(keep_off_level(phi, level, params.snap_gap * phi.spacing[0]), level));
    if (mesh_volume_mm3(m) < 0) m.triangles.col(1).swap(m.triangles.col(2));
    m = relax_on_level(delaunay_flips(m), phi, level, {params.relax_iterations});
    out.mesh = delaunay_flips(m);
  }
  out.measures = measure_mesh(out.mesh);
  const MeshMeasures& m = out.measures;
  if (!m.closed() || !m.manifold() || m.components != 1)
    throw Error("internal error: the surface is not a closed manifold (boundary edges " +
                std::to_string(m.boundary_edges) + ", non-manifold edges " +
                std::to_string(m.nonmanifold_edges) + ", components " +
                std::to_string(m.components) + ")");
  out.normals = vertex_normals(out.mesh);
}

}  // namespace

Surface surface(const LabelImage& labels, const SurfaceParams& params) {
  check(params);
  LabelSelectionParams sel_params;
  sel_params.label = params.label;
  sel_params.margin_mm = params.margin_mm;
  const LabelSelection sel = select_label(labels, sel_params);
  Surface out;
  out.label = sel.label;
  out.discarded_components_ml = sel.discarded_components_ml;
  out.filled_cavities_ml = sel.filled_cavities_ml;
  out.touched_border = sel.touches_border;
  // Components under 0.01 ml (10 mm^3, a few voxels) are segmentation specks: counted in
  // the report, not worth a note each time.
  const double speck_ml = 0.01;
  std::size_t pieces = 0;
  double total = 0;
  for (double v : sel.discarded_components_ml)
    if (v >= speck_ml) {
      ++pieces;
      total += v;
    }
  if (pieces > 0)
    out.notes.push_back("kept the largest connected component of label " +
                        std::to_string(sel.label) + "; dropped " + std::to_string(pieces) +
                        " other component(s) with " + fmt(total) + " ml in total (largest " +
                        fmt(sel.discarded_components_ml.front()) + " ml)");
  if (sel.filled_cavities_ml > 0)
    out.notes.push_back("filled internal cavities of " + fmt(sel.filled_cavities_ml) + " ml");
  if (sel.touches_border)
    out.notes.push_back("the object touches the image border; the surface closes it there");
  mask_to_surface(sel.mask, params, out);
  return out;
}

Surface surface(const TriangleMesh& mesh, const SurfaceParams& params) {
  check(params);
  const ClosedMesh closed = close_mesh(mesh);
  LabelImage mask = voxelize(closed.mesh, {params.grid_spacing_mm, params.margin_mm});
  SurfaceParams p = params;
  p.label = 1;
  Surface out = surface(mask, p);
  out.label = 0;
  out.capped_holes = closed.capped_holes;
  out.touched_border = false;
  if (closed.capped_holes > 0)
    out.notes.insert(out.notes.begin(), "the mesh was open: capped " +
                                            std::to_string(closed.capped_holes) + " hole(s)");
  return out;
}

}  // namespace rvmedial
