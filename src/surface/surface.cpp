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
             params.slice_anisotropy, params.slice_sigma_ratio, params.max_grid_voxels});
  TriangleMesh raw = contour(phi, 0.0);
  if (raw.triangles.rows() == 0)
    throw InputError(
        "the object is too small to give a surface at this grid spacing and smoothing");
  double target = 0;  // the label's voxel volume, mm^3, when it is to be kept
  if (params.preserve_volume) {
    // Contour at the level c whose surface encloses the voxel volume. phi grows outward by
    // about 1 mm per mm (less between coarse slices), so a level c moves the surface out by
    // about c: a Newton step from c = 0, then secant steps until the volume matches.
    std::size_t inside = 0;
    for (auto v : mask.voxels) inside += v != 0;
    target = static_cast<double>(inside) * mask.voxel_volume_mm3();
    const auto [volume0, area0] = mesh_volume_area(raw);
    double c_prev = 0, v_prev = std::abs(volume0);
    double c = (target - v_prev) / area0;
    // The level is searched within two of the coarsest spacings (the contour grid's or the
    // input's: a stack of 10 mm slices, smoothed across them, loses its caps and needs a
    // level of several mm), in at most 8 steps.
    const double reach = 2 * std::max({params.grid_spacing_mm, contour_spacing_mm(params),
                                       mask.spacing[0], mask.spacing[1], mask.spacing[2]});
    for (int step = 0; step < 8 && std::abs(c) < reach; ++step) {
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
  // Said, not hidden: a surface whose volume is off the voxels' by more than 3 % (the level
  // search failed, or the largest component is only part of the object).
  const double volume = std::abs(m.volume_mm3);
  if (target > 0 && std::abs(volume - target) > 0.03 * target)
    out.notes.push_back("the surface encloses " + fmt(volume / 1000) + " ml, " +
                        fmt(100 * (volume - target) / target) +
                        " % off the label's voxel volume of " + fmt(target / 1000) +
                        " ml: check the surface against the image");
}

}  // namespace

void validate(const SurfaceParams& p) {
  // The upper bounds are far beyond any heart (an RV is about 100 mm across) and keep the
  // grids and kernels they size finite.
  auto in = [](double v, double lo, double hi) { return v >= lo && v <= hi; };
  if (!(p.grid_spacing_mm > 0) || !in(p.grid_spacing_mm, 0, 50))
    throw ParameterError("--grid-spacing must be in (0, 50] mm");
  if (!in(p.smoothing_sigma_mm, 0, 50)) throw ParameterError("--sigma must be in [0, 50] mm");
  if (!(p.target_edge_mm > 0) || !in(p.target_edge_mm, 0, 50))
    throw ParameterError("--edge must be in (0, 50] mm");
  if (!in(p.remesh_iterations, 0, 100))
    throw ParameterError("--remesh-iterations must be in [0, 100]");
  if (!in(p.relax_iterations, 0, 100))
    throw ParameterError("--relax-iterations must be in [0, 100]");
  if (!(p.snap_gap >= 0 && p.snap_gap < 0.5)) throw ParameterError("snap gap must be in [0, 0.5)");
  if (!in(p.margin_mm, 0, 500)) throw ParameterError("--margin must be in [0, 500] mm");
  if (p.label < 0) throw ParameterError("--label must be >= 0");
  if (!in(p.slice_anisotropy, 1, 1e9)) throw ParameterError("--slice-anisotropy must be >= 1");
  if (!in(p.slice_sigma_ratio, 0, 10)) throw ParameterError("--slice-sigma must be in [0, 10]");
  if (!(p.max_grid_voxels >= 1)) throw ParameterError("the grid limit must be at least 1 voxel");
}

Surface surface(const LabelImage& labels, const SurfaceParams& params) {
  validate(params);
  LabelSelectionParams sel_params;
  sel_params.label = params.label;
  sel_params.margin_mm = params.margin_mm;
  sel_params.max_voxels = params.max_grid_voxels;
  const LabelSelection sel = select_label(labels, sel_params);
  // An object of under three contour-grid spacings has no surface worth the name (a few
  // triangles): say so with the figures, before any work.
  double extent = 0;
  for (int a = 0; a < 3; ++a)
    extent = std::max(
        extent, (sel.mask.size[a] - 2 * (std::ceil(params.margin_mm / sel.mask.spacing[a]) + 1)) *
                    sel.mask.spacing[a]);
  if (extent < 3 * contour_spacing_mm(params))
    throw InputError("the object is only " + fmt(extent) +
                     " mm across, too small for a surface "
                     "sampled every " +
                     fmt(contour_spacing_mm(params)) +
                     " mm: for a small object scale --edge, --sigma and --margin to it (or check "
                     "the voxel spacing in the header: is it in mm?)");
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
  validate(params);
  const ClosedMesh closed = close_mesh(mesh);
  LabelImage mask =
      voxelize(closed.mesh, {params.grid_spacing_mm, params.margin_mm, params.max_grid_voxels});
  SurfaceParams p = params;
  p.label = 1;
  Surface out = surface(mask, p);
  out.label = 0;
  out.capped_holes = closed.capped_holes;
  out.input_mesh = closed.mesh;
  out.input_hole = closed.triangle_hole;
  out.touched_border = false;
  if (closed.capped_holes > 0)
    out.notes.insert(out.notes.begin(), "the mesh was open: capped " +
                                            std::to_string(closed.capped_holes) + " hole(s)");
  return out;
}

}  // namespace rvmedial
