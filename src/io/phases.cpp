#include "io/phases.hpp"

#include "core/error.hpp"

namespace rvmedial::io {

std::vector<PhaseData> read_phases(const std::filesystem::path& path,
                                   const PhaseReadParams& params) {
  std::vector<PhaseData> out;
  if (is_mesh_path(path)) {
    out.push_back({path.string(), read_mesh(path, params.mesh)});
    return out;
  }
  // Anything else goes to ITK's factories, which recognise images by content as well.
  std::vector<LabelImage> images = read_label_phases(path, params.image);
  for (std::size_t t = 0; t < images.size(); ++t) {
    std::string source = path.string();
    if (images.size() > 1) source += "[t=" + std::to_string(t) + "]";
    out.push_back({source, std::move(images[t])});
  }
  return out;
}

}  // namespace rvmedial::io
