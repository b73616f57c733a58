#pragma once
#include <chrono>
#include <cstdio>
struct TmpLap {
  const char* name; std::chrono::steady_clock::time_point t = std::chrono::steady_clock::now();
  explicit TmpLap(const char* n) : name(n) {}
  void lap(const char* what) { auto n = std::chrono::steady_clock::now(); std::fprintf(stderr, "  [%s] %s %.1f ms\n", name, what, std::chrono::duration<double, std::milli>(n - t).count()); t = n; }
};
