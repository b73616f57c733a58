// Process-wide allocator tuning, for executables (the CLI, benchmarks), never the library.
#pragma once
#include <malloc.h>

namespace rvmedial {

// glibc hands every allocation above 128 KiB back to the kernel when it is freed, so each
// phase (and each stage's large arrays) pays fresh page faults again: on this project's
// virtual machines that was 10-30 % of the voronoi stage. Keeping freed memory in the
// process reuses it; the peak memory is unchanged.
// One arena for all threads: glibc gives other threads arenas of 64 MiB heaps that it
// creates and unmaps again, so a large array allocated on a TBB worker thread paid its page
// faults every time (a stage run beside another one was 3.5x slower for it; the medial
// stage at 200k samples 12 % slower). Measured on a whole heart with two phases at a time:
// no cost from the shared lock.
inline void keep_freed_memory() {
#ifdef M_MMAP_THRESHOLD
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
#endif
}

}  // namespace rvmedial
