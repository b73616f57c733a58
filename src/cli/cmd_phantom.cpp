// rvmedial phantom: analytic test solids as label volumes.
#include <iostream>

#include <optional>

#include "cli/common.hpp"
#include "core/error.hpp"
#include "io/image_io.hpp"
#include "phantom/phantom.hpp"

namespace rvmedial::cli {

namespace {

Eigen::Vector3d vec3(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw ParameterError(std::string(what) + " takes three numbers, e.g. 1,1,2");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace

void register_phantom(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("phantom", "Write an analytic test solid as a label volume");
  struct Opts {
    std::string shape = "ellipsoid", output;
    std::vector<double> spacing{0.5, 0.5, 0.5}, centre{0, 0, 0}, size;
    std::optional<double> radius;
    double major = 30, minor = 10;
  };
  auto opts = std::make_shared<Opts>();
  cmd->add_option("--shape", opts->shape,
                  "ellipsoid | rounded-box | torus | rounded-prism | twisted-slab")
      ->capture_default_str()
      ->check(
          CLI::IsMember({"ellipsoid", "rounded-box", "torus", "rounded-prism", "twisted-slab"}));
  cmd->add_option("--spacing", opts->spacing, "Voxel size X,Y,Z, mm")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  cmd->add_option("--centre,--center", opts->centre, "Centre of the solid X,Y,Z in LPS, mm")
      ->delimiter(',')
      ->expected(3)
      ->capture_default_str();
  cmd->add_option(
         "--size", opts->size,
         "Ellipsoid semi-axes a,b,c (default 40,25,15) or rounded-box core half-sizes L,W,H "
         "(default 30,20,12), mm")
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--radius", opts->radius,
                  "Rounded box and prism: offset radius r, mm (the prism's default is 4)");
  cmd->add_option("--major", opts->major, "Torus: R, centre to tube axis, mm")
      ->capture_default_str();
  cmd->add_option("--minor", opts->minor, "Torus: r, tube radius, mm")->capture_default_str();
  cmd->add_option("-o,--output", opts->output, "Output label image (.nii.gz, .nrrd, .mha, ...)")
      ->required();
  cmd->callback([opts, &exit_code] {
    PhantomParams p;
    p.shape = parse_phantom_shape(opts->shape);
    p.spacing = vec3(opts->spacing, "--spacing");
    p.centre = vec3(opts->centre, "--centre");
    if (!opts->size.empty()) {
      if (p.shape == PhantomShape::Ellipsoid)
        p.semi_axes = vec3(opts->size, "--size");
      else
        p.box_half = vec3(opts->size, "--size");
    }
    if (opts->radius) p.box_radius = p.prism_radius = *opts->radius;
    p.torus_major = opts->major;
    p.torus_minor = opts->minor;
    const LabelImage img = make_phantom(p);
    io::write_label_image(img, opts->output);
    std::printf("%s: %s, %d x %d x %d voxels", opts->output.c_str(), opts->shape.c_str(),
                img.size[0], img.size[1], img.size[2]);
    if (p.shape == PhantomShape::TwistedSlab)
      std::printf(" (no closed-form volume)\n");
    else
      std::printf(", exact volume %.3f ml\n", phantom_volume_mm3(p) / 1000.0);
    exit_code = kOk;
  });
}

}  // namespace rvmedial::cli
