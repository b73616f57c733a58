#include "io/modules.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace rvmedial::io {

namespace {

#ifndef RVMEDIAL_DICOM_MODULE
#define RVMEDIAL_DICOM_MODULE ""
#endif
#ifndef RVMEDIAL_MESHIO_MODULE
#define RVMEDIAL_MESHIO_MODULE ""
#endif

struct ModuleFile {
  const char* name;        // its file name
  const char* build_path;  // where the build put it ("": unknown)
};

// The build's paths are its compile definitions (src/CMakeLists.txt).
ModuleFile file_of(Module m) {
  return m == Module::kDicom ? ModuleFile{"librvmedial_dicom.so", RVMEDIAL_DICOM_MODULE}
                             : ModuleFile{"librvmedial_meshio.so", RVMEDIAL_MESHIO_MODULE};
}

}  // namespace

void* module_symbol(Module module, const char* symbol) {
  const ModuleFile file = file_of(module);
  std::vector<std::string> candidates;
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0)
    candidates.push_back(
        (std::filesystem::path(std::string(exe, static_cast<std::size_t>(n))).parent_path() /
         file.name)
            .string());
  if (*file.build_path) candidates.emplace_back(file.build_path);
  for (const std::string& path : candidates) {
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) continue;
    if (void* found = ::dlsym(handle, symbol)) return found;
  }
  return nullptr;
}

}  // namespace rvmedial::io
