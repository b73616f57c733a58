// The regions stage (see volumes.hpp): the cycle's function from its volumes, overall and per
// region. See docs/regions.md.
#pragma once
#include <limits>
#include <vector>

namespace rvmedial {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

struct CycleFigures {
  int ed = -1, es = -1;  // indices into the volumes given: end-diastole and end-systole
  double edv_ml = kUnknown, esv_ml = kUnknown;
  double sv_ml = kUnknown;  // stroke volume, EDV - ESV
  double ef = kUnknown;     // ejection fraction SV / EDV, a fraction
};

// End-diastole is the phase of largest volume and end-systole the one of smallest (the
// definition 3D echo and MRI packages use when no ECG is at hand). Ties, equal to the last
// bit, go to the earliest phase. NaN volumes (failed phases) are skipped; with none left,
// every field stays unknown.
CycleFigures cycle_figures(const std::vector<double>& volume_ml);

// One region over the cycle: its figures per phase (NaN where the phase does not hold it).
struct RegionSeries {
  std::vector<double> volume_ml, surface_area_mm2;
};

// Relative to end-diastole (phase index `ed`): per phase, the regional ejection fraction
// (V_ed - V) / V_ed, which at end-systole is the region's EF, and the area strain
// (A - A_ed) / A_ed. NaN where the region is absent at ED or in the phase.
struct RegionFunction {
  std::vector<double> ejection_fraction, area_strain;
};
RegionFunction region_function(const RegionSeries& region, int ed);

}  // namespace rvmedial
