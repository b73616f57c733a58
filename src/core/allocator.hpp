// Process-wide allocator tuning, for executables (the CLI, benchmarks), never the library.
#pragma once
#include <malloc.h>

namespace rvmedial {

// glibc hands every allocation above 128 KiB back to the kernel when it is freed, so each
// phase (and each stage's large arrays) pays fresh page faults again: on this project's
// virtual machines that was 10-30 % of the voronoi stage. Keeping freed memory in the
// process reuses it; the peak memory is unchanged.
inline void keep_freed_memory() {
#ifdef M_MMAP_THRESHOLD
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

}  // namespace rvmedial
