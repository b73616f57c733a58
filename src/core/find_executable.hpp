// The first of `names` that PATH holds as an executable (for the tools rvmedial runs: Chromium
// for figures, Snakemake for cohorts); empty when none.
#pragma once
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>

namespace rvmedial {

inline std::string find_executable(std::initializer_list<const char*> names) {
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : names) {
    std::size_t from = 0;
    while (from <= dirs.size()) {
      const std::size_t to = std::min(dirs.find(':', from), dirs.size());
      const std::filesystem::path candidate =
          std::filesystem::path(dirs.substr(from, to - from)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      from = to + 1;
    }
  }
  return {};
}

}  // namespace rvmedial
