// The bundled example heart (examples/biv-me-patient1): its files and listed volumes.
#pragma once
#include <cstdio>
#include <string>

namespace rvmedial::testing {

// examples/biv-me-patient1/README.md, "Volumes of the closed meshes" (ml).
inline constexpr double kMeshVolumesMl[25] = {
    170.10, 165.34, 153.98, 141.76, 129.02, 114.19, 101.58, 87.71,  82.72,
    76.66,  77.62,  78.17,  82.02,  99.26,  117.97, 122.20, 128.52, 132.95,
    135.30, 136.20, 141.97, 146.95, 158.18, 166.98, 167.83};

inline std::string heart_folder(const char* folder) {
  return std::string(RVMEDIAL_EXAMPLE_DIR) + "/" + folder;
}

inline std::string phase_file(const char* folder, int phase, const char* ext) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s/%s/phase_%03d.%s", RVMEDIAL_EXAMPLE_DIR, folder, phase, ext);
  return buf;
}

}  // namespace rvmedial::testing
