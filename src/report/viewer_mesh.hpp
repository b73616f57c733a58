// Internal to the report: one phase's meshes as the viewer gets them.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "io/mesh_io.hpp"
#include "report/clustering.hpp"
#include "report/report.hpp"

namespace rvmedial::report_detail {

using Bounds = std::array<double, 6>;  // x0 y0 z0 x1 y1 z1, mm

struct ViewerPhase {
  Part surface;                 // values: region (tracked id)
  Part medial;                  // values: piece (tracked id), radius (mm), curvature (1/mm^2)
  std::vector<float> segments;  // scaffold curves and cuts: two xyz per segment
  std::vector<std::uint8_t> segment_kind;  // 1 rim, 2 seam, 5 cut
  std::vector<float> points;               // junction points, xyz
  std::vector<std::uint8_t> point_kind;    // 3 A1A3, 4 A1^4
  Bounds bounds{};                         // of the full surface
};

// Reads surface.vtp, medial.vtp and scaffold.vtp of a phase folder. Throws InputError naming
// the file when one is unreadable or lacks an array.
ViewerPhase viewer_phase(const std::filesystem::path& dir, double surface_cell_mm,
                         double medial_cell_mm);

// The same from the files' content as the writers make it (io/outputs.hpp): what a run
// builds in memory as it writes a phase, so that its report need not read the files back.
// surface: point data region; medial: point data radius and gaussian_curvature, cell data
// tracked_piece; scaffold: cell data kind. Errors name the files in `dir` they stand for.
ViewerPhase viewer_phase(const io::PolyDataContent& surface, const io::PolyDataContent& medial,
                         const io::PolyDataContent& scaffold, double surface_cell_mm,
                         double medial_cell_mm, const std::filesystem::path& dir);

// write_report (report.hpp) with some phases' meshes built already, by phase folder name
// (summary.json's "dir"); the other phases' are read from their files.
ReportFigures write_report(const std::filesystem::path& outdir, const std::filesystem::path& html,
                           const ReportParams& params, std::map<std::string, ViewerPhase> built);

// As the page's script decodes it (web/src/decode.js): positions quantised to 16 bits over
// `bounds`, triangles 16 or 32 bits, ids int32, scalars float32, each base64.
nlohmann::json encode(const ViewerPhase& phase, const Bounds& bounds);

}  // namespace rvmedial::report_detail
