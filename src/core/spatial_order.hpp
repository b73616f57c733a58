// A canonical order of points that keeps neighbours in space near each other in the order.
#pragma once
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

// Interleaves the low 21 bits of x, y and z (x in the lowest bit): a Morton (Z-order) code.
std::uint64_t morton_code(std::uint32_t x, std::uint32_t y, std::uint32_t z);

// Each point's place in the Morton order of the points, on a lattice of power-of-two cubes
// (at most 2^21 along the longest side of their bounding box); points in one cube in their
// lexicographic (x, y, z) order. It is a function of the set of points, whatever their
// order (coincident points, which nothing downstream accepts, keep their index order).
// Unlike a lexicographic order, which lays the points out in slices, points near each
// other get near ranks, so arrays in that order are read with far fewer cache misses.
std::vector<int> spatial_ranks(const std::vector<Vec3>& points);

}  // namespace rvmedial
