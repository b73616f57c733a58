#include "io/modules.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

namespace rvmedial::io {

void* module_symbol(const std::string& file_name, const char* build_path, const char* symbol) {
  std::vector<std::string> candidates;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0)
    candidates.push_back(
        (std::filesystem::path(std::string(exe, static_cast<std::size_t>(n))).parent_path() /
         file_name)
            .string());
  if (build_path) candidates.emplace_back(build_path);
  for (const std::string& path : candidates) {
    void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module) continue;
    if (void* found = ::dlsym(module, symbol)) return found;
  }
  return nullptr;
}

}  // namespace rvmedial::io
