// The regions stage (see volumes.hpp): which valve or wall each surface region touches, from
// the landmarks an input carries, and the anatomical names that follow. See docs/regions.md.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

enum class Anatomy : int {
  None = 0,
  FreeWall = 1,
  Septum = 2,
  Tricuspid = 3,
  Pulmonary = 4,
  Apex = 5
};
constexpr int kAnatomyKinds = 6;

// "free_wall", "septum", "tricuspid", "pulmonary", "apex" ("" for None).
const char* to_string(Anatomy a);
// A landmark's name as people write it: case and separators ignored; "tricuspid" (or "TV",
// "inflow"), "pulmonary" ("pulmonic", "PV", "outflow", "RVOT"), "apex" ("apical"), "septum"
// ("septal"), "free wall" ("freewall", "free_wall"). Anything else is None.
Anatomy parse_anatomy(const std::string& name);

// What an input says about its anatomy, in mm (LPS).
struct Landmarks {
  // Tagged triangles: a mesh's cell labels, or the caps that closed an open mesh's holes.
  TriangleMesh patches;
  std::vector<Anatomy> patch_tag;  // per triangle of `patches`
  // Named points (3D Slicer markups): the sample nearest each takes its tag.
  std::vector<std::pair<Anatomy, Eigen::Vector3d>> points;
  // Points of the neighbouring left ventricle (the voxels of an LV label): samples within
  // AnatomyParams::septum_distance_mm of one are septal.
  RowMatrix3d septum_points;

  bool empty() const { return patch_tag.empty() && points.empty() && septum_points.rows() == 0; }
};

struct AnatomyParams {
  // A sample takes the tag of its nearest tagged triangle if that is within this distance
  // (the smoothed surface lies within about a smoothing sigma of the input mesh). mm.
  double patch_distance_mm = 3.0;
  // A sample this close to a point of the left ventricle is septal: the septum between the
  // two cavities is 8 to 12 mm thick in adults, so 12 mm reaches across it from the LV blood
  // pool, and 0 mm suffices when the LV myocardium is labelled. mm.
  double septum_distance_mm = 12.0;
};

// One tag per sample. Sources in increasing priority: septum points, tagged triangles,
// named points (a valve point outranks the wall it sits on).
std::vector<Anatomy> sample_anatomy(const TriangleMesh& surface, const Landmarks& landmarks,
                                    const AnatomyParams& params = {});

// Per region: the surface area of its samples carrying each tag, mm^2 (index: Anatomy).
using AnatomyAreas = std::array<double, kAnatomyKinds>;
void add_anatomy_areas(const std::vector<int>& sample_region,
                       const std::vector<double>& sample_area, const std::vector<Anatomy>& tags,
                       std::vector<AnatomyAreas>& per_region);

// Names from the areas of each region (summed over the phases, so a region keeps one name):
// "outflow" for the region with the most pulmonary area, "inflow" for the one with the most
// tricuspid area (when both are one region, it takes the valve it holds the larger share of,
// and the other valve goes to the next region touching it); a region holding the apex point,
// and every other region once a valve is known, is "apical". Where walls are tagged, the
// names other than inflow and outflow gain their side, "septal" or "free wall", by the larger
// area; with walls alone the side is the name. Repeated names get " 2", " 3"... in order of
// decreasing area. Empty names where the landmarks say nothing.
std::vector<std::string> region_names(const std::vector<AnatomyAreas>& per_region);

// The tags a region touches, in Anatomy order, as names.
std::vector<std::string> touched(const AnatomyAreas& areas);

}  // namespace rvmedial
