// rvmedial surface INPUT -o surface.vtp: the surface stage alone.
#include <iostream>

#include "cli/common.hpp"
#include "cli/messages.hpp"
#include "core/error.hpp"
#include "core/mesh_measures.hpp"
#include "io/report.hpp"

namespace rvmedial::cli {

void register_surface(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "surface", "Smooth, closed, evenly sampled surface of a label volume or mesh");
  struct Opts {
    std::string input, output;
    int phase = 0;
    bool json = false;
    SurfaceParams surface;
    io::PhaseReadParams read;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option("INPUT", opts->input, "Label image or mesh file")->required();
  cmd->add_option("-o,--output", opts->output, "Output surface, VTK XML PolyData (.vtp)")
      ->required();
  cmd->add_option("--phase", opts->phase, "Time point of a 4D image (from 0)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", opts->json, "Print the surface figures as JSON instead of one line");
  add_surface_options(*cmd, opts->surface);
  add_read_options(*cmd, opts->read);
  cmd->callback([opts, &exit_code] {
    Stopwatch clock;
    validate(opts->surface);  // before any input is read: a bad option is exit code 2
    auto phases = io::read_phases(opts->input, opts->read);
    if (opts->phase >= static_cast<int>(phases.size()))
      throw ParameterError(opts->input + ": --phase " + std::to_string(opts->phase) +
                           " but the file has " + std::to_string(phases.size()) + " time point(s)");
    const Surface s = surface_of(phases[static_cast<std::size_t>(opts->phase)], opts->surface);
    write_surface(s, opts->output);
    const MeshMeasures& m = s.measures;
    if (opts->json) {
      nlohmann::json j = io::surface_report(s, m);
      j["output"] = opts->output;
      j["seconds"] = clock.seconds();
      std::cout << j.dump(2) << '\n';
    } else {
      for (const auto& note : s.notes) user_err() << "rvmedial: note: " << note << '\n';
      std::printf(
          "%s: %d samples, %d triangles, %.2f ml, %.0f mm2, bbox diagonal %.1f mm (%.2f s)\n",
          opts->output.c_str(), m.vertices, m.triangles, m.volume_ml(), m.area_mm2,
          m.bbox_diagonal_mm, clock.seconds());
    }
    exit_code = kOk;
  });
}

}  // namespace rvmedial::cli
