// File names as the readers tell formats apart: by a lower-case ending.
#pragma once
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace rvmedial::io {

// The file name (not the folder), lower-cased.
inline std::string lower_file_name(const std::filesystem::path& p) {
  std::string s = p.filename().string();
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace rvmedial::io
