#include "io/phases.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/header_checks.hpp"

namespace rvmedial::io {

std::vector<PhaseData> read_phases(const std::filesystem::path& path,
                                   const PhaseReadParams& params) {
  std::vector<PhaseData> out;
  if (is_mesh_path(path)) {
    PhaseData phase;
    phase.source = path.string();
    phase.data = read_mesh(path, params.mesh, &phase.triangle_values);
    out.push_back(std::move(phase));
    return out;
  }
  // Anything else goes to ITK's factories, which recognise images by content as well.
  const ImageInfo info = read_image_info(path, params.image);
  std::vector<LabelImage> images = read_label_phases(path, params.image);
  for (std::size_t t = 0; t < images.size(); ++t) {
    std::string source = path.string();
    PhaseData phase{source, std::move(images[t])};
    for (int a = 0; a < 3; ++a)
      phase.file_grid.size[static_cast<std::size_t>(a)] =
          static_cast<int>(info.size[static_cast<std::size_t>(a)]);
    phase.file_grid.spacing = info.spacing;
    phase.file_grid.origin = info.origin;
    phase.file_grid.direction = info.direction;
    if (info.dimension == 4) {
      phase.source += "[t=" + std::to_string(t) + "]";
      phase.time = info.time_origin + static_cast<double>(t) * info.time_spacing;
    }
    out.push_back(std::move(phase));
  }
  return out;
}

PhaseData label_phase(const LabelImage& full, const std::string& source) {
  PhaseData phase;
  phase.source = source;
  // As a file's header is checked: a grid of positive, finite spacings and orthonormal axes.
  for (double s : full.spacing)
    if (!(std::isfinite(s) && s > 0))
      throw InputError(source + ": voxel spacing " + std::to_string(s) +
                       ": spacings must be positive and finite (mm)");
  for (double x : full.origin)
    if (!std::isfinite(x)) throw InputError(source + ": the origin must be finite (mm)");
  checks::check_direction(source, full.direction, 3);
  try {
    phase.data = crop_to_labels(full);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  phase.file_grid = full;  // the geometry only
  return phase;
}

}  // namespace rvmedial::io
