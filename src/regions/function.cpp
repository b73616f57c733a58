#include "regions/function.hpp"

#include <cmath>

namespace rvmedial {

CycleFigures cycle_figures(const std::vector<double>& volume_ml) {
  CycleFigures out;
  for (std::size_t i = 0; i < volume_ml.size(); ++i) {
    const double v = volume_ml[i];
    if (std::isnan(v)) continue;
    if (out.ed < 0 || v > volume_ml[static_cast<std::size_t>(out.ed)]) out.ed = static_cast<int>(i);
    if (out.es < 0 || v < volume_ml[static_cast<std::size_t>(out.es)]) out.es = static_cast<int>(i);
  }
  if (out.ed < 0) return out;
  out.edv_ml = volume_ml[static_cast<std::size_t>(out.ed)];
  out.esv_ml = volume_ml[static_cast<std::size_t>(out.es)];
  out.sv_ml = out.edv_ml - out.esv_ml;
  out.ef = out.edv_ml > 0 ? out.sv_ml / out.edv_ml : kUnknown;
  return out;
}

RegionFunction region_function(const RegionSeries& region, int ed) {
  const std::size_t n = region.volume_ml.size();
  RegionFunction out{std::vector<double>(n, kUnknown), std::vector<double>(n, kUnknown)};
  if (ed < 0 || static_cast<std::size_t>(ed) >= n) return out;
  const double v0 = region.volume_ml[static_cast<std::size_t>(ed)];
  const double a0 = region.surface_area_mm2[static_cast<std::size_t>(ed)];
  for (std::size_t p = 0; p < n; ++p) {
    if (v0 > 0) out.ejection_fraction[p] = (v0 - region.volume_ml[p]) / v0;  // NaN stays NaN
    if (a0 > 0) out.area_strain[p] = (region.surface_area_mm2[p] - a0) / a0;
  }
  return out;
}

}  // namespace rvmedial
