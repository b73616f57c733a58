// Union-find over int ids stored in a parent array (parent[x] == x for a root).
#pragma once
#include <vector>

namespace rvmedial {

// The root of x's set, halving the path on the way.
inline int find_root(std::vector<int>& parent, int x) {
  while (parent[static_cast<std::size_t>(x)] != x)
    x = parent[static_cast<std::size_t>(x)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
  return x;
}

}  // namespace rvmedial
