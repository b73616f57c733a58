// Merging small regions into their neighbours, shared by the scaffold's significance step
// (sheets) and the partition's carried labels (runs of one label).
#pragma once
#include <map>
#include <numeric>
#include <utility>
#include <vector>

#include "core/union_find.hpp"

namespace rvmedial {

// Groups 0 .. area.size()-1 (only those marked in `live`, if given), with `border` the length
// they share, keyed (a, b), a < b. Smallest first, every group under `min_area` joins the
// neighbouring group it shares the longest border with (ties: the lower id), until none is
// left that has a neighbour; `area` is summed as groups join. Returns the union-find parents:
// find_root(result, g) is the group g ended in. `merged`, if given, counts the joins.
inline std::vector<int> merge_small(std::vector<double>& area,
                                    const std::map<std::pair<int, int>, double>& border,
                                    double min_area, const std::vector<char>* live = nullptr,
                                    int* merged = nullptr) {
  const std::size_t n = area.size();
  std::vector<int> into(n);
  std::iota(into.begin(), into.end(), 0);
  std::vector<char> stuck(n, 0);  // small but with no neighbour (a whole component)
  for (;;) {
    int small = -1;
    for (std::size_t k = 0; k < n; ++k)
      if ((!live || (*live)[k]) && find_root(into, static_cast<int>(k)) == static_cast<int>(k) &&
          !stuck[k] && area[k] < min_area &&
          (small < 0 || area[k] < area[static_cast<std::size_t>(small)]))
        small = static_cast<int>(k);
    if (small < 0) break;
    std::map<int, double> by;
    for (const auto& [pair, len] : border) {
      const int a = find_root(into, pair.first), b = find_root(into, pair.second);
      if (a == b) continue;
      if (a == small) by[b] += len;
      if (b == small) by[a] += len;
    }
    int best = -1;
    for (const auto& [g, len] : by)  // map order: ties go to the lower id
      if (best < 0 || len > by[best]) best = g;
    if (best < 0) {
      stuck[static_cast<std::size_t>(small)] = 1;
      continue;
    }
    into[static_cast<std::size_t>(small)] = best;
    area[static_cast<std::size_t>(best)] += area[static_cast<std::size_t>(small)];
    if (merged) ++*merged;
  }
  return into;
}

}  // namespace rvmedial
