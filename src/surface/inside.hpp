// Point-in-solid queries against a closed surface mesh (CGAL AABB tree + exact predicates).
#pragma once
#include <memory>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

class InsideTest {
 public:
  // `closed_mesh` must be closed; it is copied into the search structure.
  explicit InsideTest(const TriangleMesh& closed_mesh);
  ~InsideTest();
  InsideTest(InsideTest&&) noexcept;
  InsideTest& operator=(InsideTest&&) noexcept;

  // True for points strictly inside; points on the surface count as outside.
  bool inside(const Eigen::Vector3d& p) const;

  // One answer per row of `points` (1 inside, 0 outside).
  std::vector<char> inside(
      const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rvmedial
