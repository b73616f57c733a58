// Plain data passed between stages. Coordinates are millimetres in the image's physical
// space (ITK's LPS convention), never voxel units.
#pragma once
#include <Eigen/Core>

#include "core/label_image.hpp"

namespace rvmedial {

using RowMatrix3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrix3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// An indexed triangle mesh. Triangles are counter-clockwise seen from outside when the
// mesh is oriented.
struct TriangleMesh {
  RowMatrix3d vertices;   // mm
  RowMatrix3i triangles;  // vertex indices
};

inline Eigen::Vector3d to_eigen(const Vec3& v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}
inline Vec3 to_vec3(const Eigen::Vector3d& v) {
  return {v[0], v[1], v[2]};
}

}  // namespace rvmedial
