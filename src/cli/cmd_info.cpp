// rvmedial info INPUT: what a file holds.
#include <iomanip>
#include <iostream>

#include "cli/common.hpp"
#include "core/mesh_measures.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"

namespace rvmedial::cli {

namespace {

nlohmann::json image_info(const std::filesystem::path& path, const io::PhaseReadParams& read) {
  const io::ImageInfo info = io::read_image_info(path, read.image);
  nlohmann::json j{{"file", path.string()},
                   {"kind", "image"},
                   {"format", info.format},
                   {"dimension", info.dimension},
                   {"size", info.size},
                   {"spacing_mm", io::to_json(info.spacing)},
                   {"origin_mm", io::to_json(info.origin)},
                   {"pixel_type", info.pixel_type},
                   {"components", info.components}};
  nlohmann::json dir = nlohmann::json::array();
  for (std::size_t r = 0; r < 3; ++r)
    dir.push_back({info.direction[3 * r], info.direction[3 * r + 1], info.direction[3 * r + 2]});
  j["direction"] = dir;
  if (info.dimension == 4) {
    j["time_points"] = info.size[3];
    j["time_spacing"] = info.time_spacing;
  }
  const auto phases = io::read_label_phases(path, read.image);
  const double voxel_ml = phases.front().voxel_volume_mm3() / 1000.0;
  nlohmann::json per_phase = nlohmann::json::array();
  for (const auto& img : phases) {
    nlohmann::json labels = nlohmann::json::array();
    // The phases come cropped to their labels: the background is what the header's grid
    // holds beyond the labelled voxels.
    std::map<int, std::size_t> counts = io::label_histogram(img);
    std::size_t labelled = 0;
    for (const auto& [label, n] : counts) labelled += label != 0 ? n : 0;
    counts[0] = info.size[0] * info.size[1] * info.size[2] - labelled;
    for (const auto& [label, n] : counts) {
      nlohmann::json l{{"label", label}, {"voxels", n}, {"volume_ml", n * voxel_ml}};
      if (info.segment_names.count(label)) l["name"] = info.segment_names.at(label);
      labels.push_back(l);
    }
    per_phase.push_back(labels);
  }
  j["labels"] = per_phase.size() == 1 ? per_phase.front() : per_phase;
  return j;
}

nlohmann::json mesh_info(const std::filesystem::path& path, const io::PhaseReadParams& read) {
  const TriangleMesh mesh = io::read_mesh(path, read.mesh);
  const MeshMeasures m = measure_mesh(mesh);
  nlohmann::json j{{"file", path.string()},
                   {"kind", "mesh"},
                   {"vertices", m.vertices},
                   {"triangles", m.triangles},
                   {"closed", m.closed()},
                   {"manifold", m.manifold()},
                   {"boundary_edges", m.boundary_edges},
                   {"nonmanifold_edges", m.nonmanifold_edges},
                   {"components", m.components},
                   {"euler_characteristic", m.euler_characteristic},
                   {"area_mm2", m.area_mm2},
                   {"bbox_min_mm", io::to_json(m.bbox_min)},
                   {"bbox_max_mm", io::to_json(m.bbox_max)},
                   {"edge_length_mean_mm", m.edge_length_mean_mm}};
  if (m.closed()) j["volume_ml"] = std::abs(m.volume_ml());
  return j;
}

void print_text(const nlohmann::json& j) {
  std::cout << j["file"].get<std::string>() << '\n';
  for (const auto& [key, value] : j.items()) {
    if (key == "file" || key == "labels") continue;
    std::cout << "  " << std::left << std::setw(22) << key << value.dump() << '\n';
  }
  if (!j.contains("labels")) return;
  const auto print_labels = [](const nlohmann::json& labels, const std::string& indent) {
    for (const auto& l : labels) {
      std::cout << indent << "label " << std::right << std::setw(5) << l["label"].get<int>()
                << std::setw(12) << l["voxels"].get<std::size_t>() << " voxels " << std::fixed
                << std::setprecision(3) << l["volume_ml"].get<double>() << " ml";
      if (l.contains("name")) std::cout << "  " << l["name"].get<std::string>();
      std::cout << '\n';
    }
  };
  const auto& labels = j["labels"];
  if (!labels.empty() && labels.front().is_array()) {
    for (std::size_t t = 0; t < labels.size(); ++t) {
      std::cout << "  time point " << t << ":\n";
      print_labels(labels[t], "    ");
    }
  } else {
    std::cout << "  labels:\n";
    print_labels(labels, "    ");
  }
}

}  // namespace

void register_info(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "info", "Print what an image or mesh file holds (geometry, labels, closedness)");
  struct Opts {
    std::string input;
    bool json = false;
    io::PhaseReadParams read;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option(
         "INPUT", opts->input,
         "Label image (.nii, .nii.gz, .nrrd, .mha, .mhd) or mesh (.stl, .obj, .ply, .vtk, .vtp)")
      ->required();
  cmd->add_flag("--json", opts->json, "Print JSON instead of text");
  add_read_options(*cmd, opts->read);
  cmd->callback([opts, &exit_code] {
    const std::filesystem::path path(opts->input);
    const nlohmann::json j =
        io::is_mesh_path(path) ? mesh_info(path, opts->read) : image_info(path, opts->read);
    if (opts->json)
      std::cout << j.dump(2) << '\n';
    else
      print_text(j);
    exit_code = kOk;
  });
}

}  // namespace rvmedial::cli
