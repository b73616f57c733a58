// Nearest-point queries between the surface samples of two phases, on a uniform bucket grid.
#pragma once
#include <limits>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

// The points of one phase, bucketed in cubes whose side gives about one point per cube of
// the bounding box, rounded up to a power of two (on a surface: a few tens per occupied
// cube). Against CGAL's kd-tree on two heart phases (30k samples each, both directions, one
// thread): 14 instead of 24 ms (11 since a cube's distances are scanned as packets), of
// which 1.2 instead of 7 to build; a query starts in its own cube and opens only the cubes
// its best distance so far reaches. Coordinates are stored one array per axis, in cube order.
class NearestGrid {
 public:
  explicit NearestGrid(const RowMatrix3d& points);
  // The point nearest to q within max_distance (mm), the lowest index among equally near
  // ones; -1 when none is that near.
  int nearest(const Eigen::RowVector3d& q, double max_distance) const;
  // Every point within `radius` of q (mm), appended to `out` in no particular order.
  void within(const Eigen::RowVector3d& q, double radius, std::vector<int>& out) const;
  double cube_mm() const { return h_; }

 private:
  int cube_coord(double x, int axis) const;
  int cube(int x, int y, int z) const { return (z * n_[1] + y) * n_[0] + x; }

  double h_ = 1, inverse_h_ = 1;  // cube side (a power of two, mm) and its inverse
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  int n_[3] = {1, 1, 1};
  std::vector<int> start_;         // cube c holds sorted entries start_[c] .. start_[c+1]
  std::vector<int> index_;         // per sorted entry: the point's index
  std::vector<double> x_, y_, z_;  // per sorted entry: its coordinates, one array per axis
};

// Per point of `queries`, the index of its nearest point of `points` within max_distance (mm;
// NearestGrid::nearest: the lowest index among equally near ones, -1 when none is that near),
// in parallel.
std::vector<int> nearest_points(const RowMatrix3d& queries, const RowMatrix3d& points,
                                double max_distance = std::numeric_limits<double>::infinity());

}  // namespace rvmedial
