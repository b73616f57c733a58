// Label volumes and scalar grids with their physical geometry. Deliberately free of Eigen:
// ITK 5.2 bundles its own Eigen 3.3 under the same include guards as the system Eigen 3.4,
// so translation units that use ITK must not see Eigen headers. Coordinates are
// millimetres in ITK's physical space (LPS).
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rvmedial {

using Vec3 = std::array<double, 3>;
using Size3 = std::array<int, 3>;

// Voxel (i,j,k) has its centre at origin + direction * (spacing .* (i,j,k)).
struct GridGeometry {
  Size3 size{0, 0, 0};                                         // voxels along i, j, k
  Vec3 origin{0, 0, 0};                                        // mm, centre of voxel (0,0,0)
  Vec3 spacing{1, 1, 1};                                       // mm between voxel centres
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major; columns: axes i, j, k

  std::size_t voxel_count() const {
    return static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) *
           static_cast<std::size_t>(size[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(size[1]) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(size[0]) +
           static_cast<std::size_t>(i);
  }
  double dir(int row, int col) const { return direction[static_cast<std::size_t>(3 * row + col)]; }
  // Physical position of a (possibly fractional) grid coordinate.
  Vec3 point(double i, double j, double k) const {
    const double g[3] = {i * spacing[0], j * spacing[1], k * spacing[2]};
    Vec3 p = origin;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) p[static_cast<std::size_t>(r)] += dir(r, c) * g[c];
    return p;
  }
  double voxel_volume_mm3() const { return spacing[0] * spacing[1] * spacing[2]; }
};

// A 3D label volume; storage is i fastest, then j, then k.
struct LabelImage : GridGeometry {
  std::vector<std::int32_t> voxels;  // label per voxel, 0 = background
};

// A scalar field on a regular grid (same layout as LabelImage).
struct ScalarGrid : GridGeometry {
  std::vector<float> values;
};

}  // namespace rvmedial
