#include "io/inputs.hpp"

#include <glob.h>

#include <algorithm>
#include <cctype>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/mesh_io.hpp"

namespace rvmedial::io {

namespace fs = std::filesystem;

bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

namespace {

void sort_naturally(std::vector<fs::path>& files) {
  std::sort(files.begin(), files.end(), [](const fs::path& x, const fs::path& y) {
    return natural_less(x.string(), y.string());
  });
}

bool readable_kind(const fs::path& p) {
  return is_image_path(p) || is_mesh_path(p);
}

}  // namespace

std::vector<fs::path> expand_inputs(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& arg : args) {
    std::vector<fs::path> files;
    const fs::path p(arg);
    if (fs::is_directory(p)) {
      for (const auto& entry : fs::directory_iterator(p))
        if (entry.is_regular_file() && readable_kind(entry.path()) &&
            entry.path().filename().string().front() != '.')
          files.push_back(entry.path());
      if (files.empty())
        throw InputError(arg +
                         ": the folder holds no image (.nii, .nii.gz, .nrrd, .mha, .mhd) or "
                         "mesh (.stl, .obj, .ply, .vtk, .vtp) files");
    } else if (fs::exists(p)) {
      files.push_back(p);
    } else if (arg.find_first_of("*?[") != std::string::npos) {
      glob_t g{};
      if (::glob(arg.c_str(), 0, nullptr, &g) == 0)
        for (std::size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
      ::globfree(&g);
      if (files.empty()) throw InputError(arg + ": the pattern matches no file");
    } else {
      throw InputError(arg + ": no such file or folder");
    }
    sort_naturally(files);
    out.insert(out.end(), files.begin(), files.end());
  }
  return out;
}

}  // namespace rvmedial::io
