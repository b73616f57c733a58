// Process-wide allocator tuning, for executables (the CLI, benchmarks), never the library.
#pragma once
#include <malloc.h>
#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>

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
#if defined(M_MMAP_THRESHOLD) && !defined(RVMEDIAL_SANITIZED)
  mallopt(M_MMAP_THRESHOLD, 1 << 30);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_ARENA_MAX, 1);
#endif
}

// Transparent huge pages for the heap's first `bytes` (call after keep_freed_memory, which
// keeps all of it in one heap that is never trimmed): the range is reserved by one
// allocation, marked MADV_HUGEPAGE and given back to malloc, so later allocations in it
// fault in 2 MiB pages instead of 4 KiB ones. Debian's kernel hands out huge pages only to
// ranges marked so ("madvise" mode). On this project's virtual machines a page fault cost
// about 4 us, 3 % of a heart phase's time; with huge pages 10 phases took 3.9k faults
// instead of 30k and ran 3-12 % faster on one thread and 4-5 % on two, at the same peak
// memory. Untouched pages stay uncommitted. `bytes` must stay under keep_freed_memory's
// mmap threshold (1 GiB): a larger block would be mapped apart and unmapped by its free.
// glibc's tunable glibc.malloc.hugetlb=1 does the same, but only from the environment.
inline void huge_pages_for_heap(std::size_t bytes = std::size_t{512} << 20) {
#if defined(MADV_HUGEPAGE) && !defined(RVMEDIAL_SANITIZED)  // sanitizers keep their own heap
  void* block = std::malloc(bytes);
  if (!block) return;
  constexpr std::uintptr_t huge = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(block) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(block) + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  std::free(block);
#else
  (void)bytes;
#endif
}

}  // namespace rvmedial
