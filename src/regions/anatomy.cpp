#include "regions/anatomy.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <numeric>

#include "core/cgal_bridge.hpp"
#include "sequence/nearest_grid.hpp"

namespace rvmedial {

namespace {

using K = detail::Kernel;
using Triangle = K::Triangle_3;
using Iterator = std::vector<Triangle>::const_iterator;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, Iterator>>>;

std::string squeeze(const std::string& s) {
  std::string out;
  for (char c : s)
    if (std::isalnum(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

double area_of(const AnatomyAreas& a, Anatomy k) {
  return a[static_cast<std::size_t>(k)];
}

// The region with the most area of kind k, skipping `taken`; -1 if none has any.
int most(const std::vector<AnatomyAreas>& r, Anatomy k, int taken) {
  int best = -1;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (static_cast<int>(i) != taken && area_of(r[i], k) > 0 &&
        (best < 0 || area_of(r[i], k) > area_of(r[static_cast<std::size_t>(best)], k)))
      best = static_cast<int>(i);
  return best;
}

double total(const std::vector<AnatomyAreas>& r, Anatomy k) {
  double t = 0;
  for (const AnatomyAreas& a : r) t += area_of(a, k);
  return t;
}

}  // namespace

const char* to_string(Anatomy a) {
  switch (a) {
    case Anatomy::FreeWall:
      return "free_wall";
    case Anatomy::Septum:
      return "septum";
    case Anatomy::Tricuspid:
      return "tricuspid";
    case Anatomy::Pulmonary:
      return "pulmonary";
    case Anatomy::Apex:
      return "apex";
    default:
      return "";
  }
}

Anatomy parse_anatomy(const std::string& name) {
  const std::string s = squeeze(name);
  auto starts = [&](const char* p) { return s.rfind(p, 0) == 0; };
  if (starts("tricusp") || s == "tv" || starts("inflow")) return Anatomy::Tricuspid;
  if (starts("pulmon") || s == "pv" || starts("outflow") || s == "rvot") return Anatomy::Pulmonary;
  if (starts("apex") || starts("apical")) return Anatomy::Apex;
  if (starts("sept")) return Anatomy::Septum;
  if (starts("freewall")) return Anatomy::FreeWall;
  return Anatomy::None;
}

std::vector<Anatomy> sample_anatomy(const TriangleMesh& surface, const Landmarks& lm,
                                    const AnatomyParams& params) {
  const Eigen::Index n = surface.vertices.rows();
  std::vector<Anatomy> tag(static_cast<std::size_t>(n), Anatomy::None);
  if (lm.septum_points.rows() > 0) {
    const NearestGrid grid(lm.septum_points);
    for (Eigen::Index i = 0; i < n; ++i)
      if (grid.nearest(surface.vertices.row(i), params.septum_distance_mm) >= 0)
        tag[static_cast<std::size_t>(i)] = Anatomy::Septum;
  }
  if (!lm.patch_tag.empty()) {
    std::vector<Triangle> tris;
    tris.reserve(lm.patch_tag.size());
    const RowMatrix3d& v = lm.patches.vertices;
    for (Eigen::Index t = 0; t < lm.patches.triangles.rows(); ++t) {
      auto p = [&](int c) {
        const int k = lm.patches.triangles(t, c);
        return detail::Point3(v(k, 0), v(k, 1), v(k, 2));
      };
      tris.emplace_back(p(0), p(1), p(2));
    }
    Tree tree(tris.cbegin(), tris.cend());
    tree.accelerate_distance_queries();
    const double reach2 = params.patch_distance_mm * params.patch_distance_mm;
    for (Eigen::Index i = 0; i < n; ++i) {
      const detail::Point3 q(surface.vertices(i, 0), surface.vertices(i, 1),
                             surface.vertices(i, 2));
      const auto [point, primitive] = tree.closest_point_and_primitive(q);
      if (CGAL::squared_distance(point, q) > reach2) continue;
      const Anatomy a = lm.patch_tag[static_cast<std::size_t>(primitive - tris.cbegin())];
      if (a != Anatomy::None) tag[static_cast<std::size_t>(i)] = a;
    }
  }
  if (!lm.points.empty() && n > 0) {
    const NearestGrid grid(surface.vertices);
    const double anywhere = std::numeric_limits<double>::infinity();
    for (const auto& [a, p] : lm.points)
      if (a != Anatomy::None)
        tag[static_cast<std::size_t>(grid.nearest(p.transpose(), anywhere))] = a;
  }
  return tag;
}

void add_anatomy_areas(const std::vector<int>& sample_region,
                       const std::vector<double>& sample_area, const std::vector<Anatomy>& tags,
                       std::vector<AnatomyAreas>& per_region) {
  for (std::size_t i = 0; i < sample_region.size() && i < tags.size(); ++i) {
    const int r = sample_region[i];
    if (r < 0) continue;
    if (per_region.size() <= static_cast<std::size_t>(r))
      per_region.resize(static_cast<std::size_t>(r) + 1, AnatomyAreas{});
    per_region[static_cast<std::size_t>(r)][static_cast<std::size_t>(tags[i])] += sample_area[i];
  }
}

std::vector<std::string> region_names(const std::vector<AnatomyAreas>& r) {
  const std::size_t n = r.size();
  std::vector<std::string> name(n);
  int outflow = most(r, Anatomy::Pulmonary, -1), inflow = most(r, Anatomy::Tricuspid, -1);
  if (outflow >= 0 && outflow == inflow) {
    const auto& a = r[static_cast<std::size_t>(outflow)];
    const double p = area_of(a, Anatomy::Pulmonary) / total(r, Anatomy::Pulmonary);
    const double t = area_of(a, Anatomy::Tricuspid) / total(r, Anatomy::Tricuspid);
    if (p >= t)
      inflow = most(r, Anatomy::Tricuspid, outflow);
    else
      outflow = most(r, Anatomy::Pulmonary, inflow);
  }
  const bool valves = outflow >= 0 || inflow >= 0;
  const bool walls = total(r, Anatomy::Septum) > 0 || total(r, Anatomy::FreeWall) > 0;
  std::vector<double> area(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    area[i] = std::accumulate(r[i].begin(), r[i].end(), 0.0);
    if (static_cast<int>(i) == outflow) {
      name[i] = "outflow";
      continue;
    }
    if (static_cast<int>(i) == inflow) {
      name[i] = "inflow";
      continue;
    }
    const bool apical = valves || area_of(r[i], Anatomy::Apex) > 0;
    std::string side;
    if (walls && (area_of(r[i], Anatomy::Septum) > 0 || area_of(r[i], Anatomy::FreeWall) > 0))
      side = area_of(r[i], Anatomy::Septum) > area_of(r[i], Anatomy::FreeWall) ? "septal"
                                                                               : "free wall";
    name[i] = apical ? (side.empty() ? "apical" : "apical " + side) : side;
  }
  // Repeated names: the largest region keeps the plain one.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return area[a] > area[b]; });
  std::vector<std::string> base = name;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    if (base[i].empty()) continue;
    int seen = 0;
    for (std::size_t m = 0; m < k; ++m) seen += base[order[m]] == base[i];
    if (seen > 0) name[i] = base[i] + " " + std::to_string(seen + 1);
  }
  return name;
}

std::vector<std::string> touched(const AnatomyAreas& areas) {
  std::vector<std::string> out;
  for (int k = 1; k < kAnatomyKinds; ++k)
    if (areas[static_cast<std::size_t>(k)] > 0) out.push_back(to_string(static_cast<Anatomy>(k)));
  return out;
}

}  // namespace rvmedial
