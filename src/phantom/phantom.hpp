// Analytic test solids voxelised as label volumes. The tests and `rvmedial phantom` use
// the same generators; the solids are axis-aligned in physical (LPS) space around `centre`.
#pragma once
#include <array>

#include <string>
#include "phantom/twisted_slab.hpp"

#include "core/types.hpp"

namespace rvmedial {

enum class PhantomShape { Ellipsoid, RoundedBox, Torus, RoundedPrism, TwistedSlab };

struct PhantomParams {
  PhantomShape shape = PhantomShape::Ellipsoid;
  Eigen::Vector3d spacing = Eigen::Vector3d::Constant(0.5);  // voxel size, mm
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();          // solid's centre, mm (LPS)
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();   // grid axes (may be oblique)
  Eigen::Vector3d semi_axes = Eigen::Vector3d(40, 25, 15);   // ellipsoid a, b, c, mm
  Eigen::Vector3d box_half = Eigen::Vector3d(30, 20, 12);    // rounded box core L, W, H, mm
  double box_radius = 5;                                     // rounded box offset r, mm
  double torus_major = 30;                                   // torus R (centre to tube axis), mm
  double torus_minor = 10;                                   // torus r (tube radius), mm
  // Rounded prism: the r-offset (radius prism_radius) of the triangle prism_triangle (in the
  // y-z plane, mm) extruded over x in [-prism_half_length, prism_half_length].
  std::array<Eigen::Vector2d, 3> prism_triangle{Eigen::Vector2d(-20, -10), Eigen::Vector2d(20, -10),
                                                Eigen::Vector2d(0, 16)};
  double prism_half_length = 25;  // mm
  double prism_radius = 4;        // mm
  TwistedSlab twisted;            // the twisted slab's patch and offset (phantom/twisted_slab.hpp)
  // A lobe: an axis-aligned ellipsoid with these semi-axes (mm) at lobe_centre (relative to
  // centre, mm), united with the shape. Zero semi-axes: no lobe.
  Eigen::Vector3d lobe_semi_axes = Eigen::Vector3d::Zero();
  Eigen::Vector3d lobe_centre = Eigen::Vector3d::Zero();
  double margin_mm = 4;  // background around the solid, mm
  int label = 1;         // label value of the solid
};

// Parses "ellipsoid", "rounded-box", "torus", "rounded-prism" or "twisted-slab"; throws
// ParameterError otherwise.
PhantomShape parse_phantom_shape(const std::string& name);

// True when the physical point lies inside the solid.
bool phantom_contains(const PhantomParams& p, const Eigen::Vector3d& x);

// Exact volume of the solid, mm^3 (the rounded box by Steiner's formula). A solid with a
// lobe, or the twisted slab, has no closed form: ParameterError.
double phantom_volume_mm3(const PhantomParams& p);

// Half-extent of the solid's axis-aligned bounding box, mm.
Eigen::Vector3d phantom_half_extent(const PhantomParams& p);

// The voxelised solid: a voxel gets `label` when its centre is inside. The grid has an
// even number of voxels per axis, symmetric about the centre.
LabelImage make_phantom(const PhantomParams& p);

}  // namespace rvmedial
