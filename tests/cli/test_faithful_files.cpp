// The output files read back alone (VTK's reader, as ParaView or a script would) say what
// report.json and scaffold.json say: medial.vtp's Euler characteristic and components, its
// bare edges as lines, its points and radii the medial axis transform of the samples, and
// scaffold.vtp's kinds.
#include <gtest/gtest.h>

#include "io/json_io.hpp"
#include "io/vtp_edit.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"
#include "support/vtp_checks.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using testing::run_cli;
using testing::TempDir;

// One phase through `run`, then every file of it checked against the reports.
nlohmann::json run_and_check(const std::string& phantom, const std::string& options) {
  TempDir dir;
  const fs::path input = dir / "in.nii.gz", out = dir / "out";
  EXPECT_EQ(run_cli("phantom " + phantom + " -o " + quote(input.string())).exit_code, 0);
  const auto r = run_cli("run " + quote(input.string()) + " -o " + quote(out.string()) +
                         " --quiet " + options);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const fs::path phase = out / "phase_000";
  const nlohmann::json report = io::read_json(phase / "report.json");
  const io::VtpData surface = io::read_vtp(phase / "surface.vtp");
  testing::expect_faithful_medial(phase / "medial.vtp", report["medial"], surface.points);
  testing::expect_scaffold_kinds(phase / "scaffold.vtp", io::read_json(phase / "scaffold.json"));
  return report;
}

// A torus whose tube (0.5 mm) is about one tetrahedron thick: its medial axis is partly a
// curve, which medial.vtp must carry as lines for its own topology (Euler 0, one component)
// to be the reported one.
TEST(FaithfulFiles, ThinTorusKeepsItsBareEdges) {
  const nlohmann::json report = run_and_check(
      "--shape torus --major 15 --minor 0.5 --spacing 0.1,0.1,0.1", "--sigma 0.3 --margin 2");
  EXPECT_GT(report["medial"]["bare_edges"].get<int>(), 0) << "the test needs bare edges";
  EXPECT_EQ(report["medial"]["euler_characteristic"].get<int>(), 0);
  EXPECT_EQ(report["medial"]["components"].get<int>(), 1);
}

// A rounded box: rims, seams, A1A3 and A1^4 points, each with its own kind in scaffold.vtp.
TEST(FaithfulFiles, RoundedBoxKindsMatchTheGraph) {
  const nlohmann::json report =
      run_and_check("--shape rounded-box --size 12,8,5 --radius 3 --spacing 0.5,0.5,0.5", "");
  const auto& counts = report["scaffold"]["counts"];
  EXPECT_GT(counts["seam_curves"].get<int>(), 0);
  EXPECT_GT(counts["a1a3_points"].get<int>(), 0);
}

}  // namespace
}  // namespace rvmedial
