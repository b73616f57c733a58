// Sorting of the short runs that bucketed arrays hold (a vertex's corners or neighbours).
#pragma once
#include <algorithm>

namespace rvmedial {

// Sorts [b, e) ascending in place: by insertion when the run is short (a dozen values, where
// std::sort's set-up per call costs more than the sort), by std::sort otherwise.
template <typename T>
void sort_short(T* b, T* e) {
  if (e - b > 32) {
    std::sort(b, e);
    return;
  }
  for (T* i = b + 1; i < e; ++i) {
    const T x = *i;
    T* j = i;
    for (; j > b && *(j - 1) > x; --j) *j = *(j - 1);
    *j = x;
  }
}

}  // namespace rvmedial
