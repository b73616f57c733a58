// The command-line tool end to end on small phantoms.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "io/mesh_io.hpp"
#include "io/series.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

using testing::quote;
using testing::run_cli;
using testing::TempDir;

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(Cli, HelpOnEveryCommand) {
  for (const char* cmd : {"", "info", "surface", "phantom", "run"}) {
    const auto r = run_cli(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << cmd;
  }
  EXPECT_NE(run_cli("").exit_code, 0);  // a subcommand is required
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
}

TEST(Cli, PhantomInfoSurface) {
  TempDir dir;
  const std::string img = (dir / "ell.nii.gz").string();
  auto r =
      run_cli("phantom --shape ellipsoid --size 20,12,8 --spacing 0.5,0.5,1 --centre 5,6,7 -o " +
              quote(img));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("8.042"), std::string::npos) << r.output;  // 4/3 pi 20 12 8 = 8042 mm^3

  r = run_cli("info " + quote(img));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("label     1"), std::string::npos) << r.output;
  r = run_cli("info --json " + quote(img));
  const auto info = nlohmann::json::parse(r.output);
  EXPECT_EQ(info["labels"][1]["label"], 1);
  EXPECT_NEAR(info["labels"][1]["volume_ml"].get<double>(), 8.042, 0.08);

  const std::string vtp = (dir / "s.vtp").string();
  r = run_cli("surface " + quote(img) + " -o " + quote(vtp) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  for (const char* key : {"samples", "triangles", "volume_ml", "area_mm2", "bbox_diagonal_mm",
                          "bbox_min_mm", "bbox_max_mm"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["volume_ml"].get<double>(), 8.042, 0.12);
  EXPECT_EQ(j["samples"].get<int>(), static_cast<int>(io::read_mesh(vtp).vertices.rows()));

  r = run_cli("surface " + quote(img) + " -o " + quote(vtp));
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("samples"), std::string::npos);  // the one-line summary

  r = run_cli("info " + quote(vtp));
  EXPECT_NE(r.output.find("\"closed\"") == std::string::npos ? r.output.find("closed") : 0,
            std::string::npos);
  EXPECT_NE(r.output.find("true"), std::string::npos) << r.output;
}

TEST(Cli, RunWritesOneFolderPerPhase) {
  TempDir dir;
  for (int i = 0; i < 2; ++i) {
    const std::string size = i == 0 ? "15,10,7" : "13,9,6";
    ASSERT_EQ(run_cli("phantom --size " + size + " --spacing 0.6,0.6,1.2 -o " +
                      quote((dir / ("in/p_" + std::to_string(i + 1) + ".nii.gz")).string()))
                  .exit_code,
              0);
  }
  const auto out = dir / "out";
  const auto r = run_cli("run " + quote((dir / "in").string()) + " -o " + quote(out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* phase : {"phase_000", "phase_001"}) {
    EXPECT_TRUE(std::filesystem::exists(out / phase / "surface.vtp")) << phase;
    const auto report = read_json(out / phase / "report.json");
    for (const char* key : {"samples", "triangles", "volume_ml", "area_mm2", "bbox_diagonal_mm"})
      EXPECT_TRUE(report["surface"].contains(key)) << key;
    EXPECT_TRUE(report["timings_s"].contains("surface"));
    EXPECT_TRUE(std::filesystem::exists(out / phase / "medial.vtp")) << phase;
    for (const char* key :
         {"vertices", "faces", "euler_characteristic", "components", "reconstruction_error"})
      EXPECT_TRUE(report["medial"].contains(key)) << key;
    EXPECT_EQ(report["medial"]["euler_characteristic"], 1);
    EXPECT_EQ(report["medial"]["components"], 1);
    EXPECT_LT(report["medial"]["reconstruction_error"].get<double>(), 0.01);
    for (const char* key : {"delaunay", "medial"})
      EXPECT_TRUE(report["timings_s"].contains(key)) << key;
    // medial.vtp holds the triangulated polygons with their radii, kinds and sheets.
    const TriangleMesh ma = io::read_mesh(out / phase / "medial.vtp");
    EXPECT_GE(ma.triangles.rows(), report["medial"]["faces"].get<int>());
    const io::VtpInfo medial = io::inspect_vtp(out / phase / "medial.vtp");
    ASSERT_TRUE(medial.point_array("radius") && medial.point_array("kind") &&
                medial.point_array("sheet") && medial.cell_array("sheet") &&
                medial.point_array("gaussian_curvature"));
    EXPECT_TRUE(report["timings_s"].contains("curvature"));
    EXPECT_LE(report["curvature"]["area_after_mm2"].get<double>(),
              report["curvature"]["area_before_mm2"].get<double>());
    EXPECT_EQ(medial.point_array("kind")->min, 0);  // interior vertices
    EXPECT_EQ(medial.point_array("kind")->max, 1);  // rims; an ellipsoid has nothing else
    EXPECT_EQ(medial.cell_array("sheet")->min, 0);
    EXPECT_EQ(medial.cell_array("sheet")->max, 0);  // one sheet
    // The scaffold: an ellipsoid's is one sheet bounded by one rim loop.
    const auto graph = read_json(out / phase / "scaffold.json");
    EXPECT_EQ(graph["counts"], report["scaffold"]["counts"]);
    EXPECT_EQ(graph["counts"]["sheets"], 1);
    EXPECT_EQ(graph["counts"]["rim_curves"], 1);
    EXPECT_EQ(graph["counts"]["seam_curves"], 0);
    EXPECT_EQ(graph["counts"]["a1a3_points"], 0);
    EXPECT_EQ(graph["counts"]["a14_points"], 0);
    ASSERT_EQ(graph["curves"].size(), 1u);
    EXPECT_EQ(graph["curves"][0]["kind"], "rim");
    EXPECT_TRUE(graph["curves"][0]["closed"].get<bool>());
    EXPECT_TRUE(report["timings_s"].contains("scaffold"));
    const io::VtpInfo scaffold = io::inspect_vtp(out / phase / "scaffold.vtp");
    EXPECT_EQ(scaffold.lines, 1);
    EXPECT_EQ(scaffold.verts, 0);
    ASSERT_TRUE(scaffold.cell_array("kind") && scaffold.cell_array("curve"));
    EXPECT_EQ(scaffold.cell_array("kind")->max, 1);
  }
  const auto r0 = read_json(out / "phase_000" / "report.json");
  const auto r1 = read_json(out / "phase_001" / "report.json");
  EXPECT_NEAR(r0["surface"]["volume_ml"].get<double>(), 4.0 / 3.0 * M_PI * 15 * 10 * 7 / 1000, 0.1);
  EXPECT_GT(r0["surface"]["volume_ml"].get<double>(), r1["surface"]["volume_ml"].get<double>());
  EXPECT_EQ(read_json(out / "summary.json")["failed"], 0);
}

// A rounded box's scaffold through the CLI: junction points as vertex cells, curves as
// polylines, the graph in scaffold.json (counts derived in tests/support/analytic_medial.hpp).
TEST(Cli, RunWritesTheScaffoldOfABox) {
  TempDir dir;
  const auto img = (dir / "box.nii.gz").string();
  ASSERT_EQ(run_cli("phantom --shape rounded-box -o " + quote(img)).exit_code, 0);
  const auto out = dir / "out";
  const auto r = run_cli("run " + quote(img) + " -o " + quote(out.string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto graph = read_json(out / "phase_000" / "scaffold.json");
  EXPECT_EQ(graph["counts"]["sheets"], 13);
  EXPECT_EQ(graph["counts"]["rim_curves"], 12);
  EXPECT_EQ(graph["counts"]["seam_curves"], 12);
  EXPECT_EQ(graph["counts"]["a1a3_points"], 8);
  EXPECT_EQ(graph["counts"]["a14_points"], 4);
  for (const auto& p : graph["points"]) EXPECT_EQ(p["curves"].size(), 4u) << p;  // 3+1 or 2+2
  const io::VtpInfo v = io::inspect_vtp(out / "phase_000" / "scaffold.vtp");
  EXPECT_EQ(v.verts, 12);
  EXPECT_EQ(v.lines, 24);
  ASSERT_TRUE(v.cell_array("kind"));
  EXPECT_EQ(v.cell_array("kind")->min, 1);
  EXPECT_EQ(v.cell_array("kind")->max, 4);
  const io::VtpInfo m = io::inspect_vtp(out / "phase_000" / "medial.vtp");
  ASSERT_TRUE(m.cell_array("sheet") && m.cell_array("piece") && m.point_array("piece"));
  EXPECT_EQ(m.cell_array("sheet")->max, 12);
  EXPECT_EQ(m.point_array("kind")->max, 4);
  // Flat sheets have no ridge: no automatic cut, one piece per sheet.
  EXPECT_EQ(graph["counts"]["pieces"], 13);
  EXPECT_EQ(graph["cuts"].size(), 0u);
  EXPECT_EQ(m.cell_array("piece")->max, 12);

  // A manual target: a cut from the corner (-30,-20,12) to the rim at (-30,5,12) splits the
  // edge sheet there in two.
  const auto targets = dir / "targets.json";
  {
    std::ofstream f(targets);
    f << R"({"targets": [{"source": [-30, -20, 12], "target": [-30, 5, 12]}]})";
  }
  const auto out2 = dir / "out2";
  const auto r2 = run_cli("run " + quote(img) + " -o " + quote(out2.string()) +
                          " --quiet --targets " + quote(targets.string()));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto graph2 = read_json(out2 / "phase_000" / "scaffold.json");
  EXPECT_EQ(graph2["counts"]["pieces"], 14);
  ASSERT_EQ(graph2["cuts"].size(), 1u);
  EXPECT_TRUE(graph2["cuts"][0]["manual"].get<bool>());
  const io::VtpInfo v2 = io::inspect_vtp(out2 / "phase_000" / "scaffold.vtp");
  EXPECT_EQ(v2.lines, 25);  // 24 curves and the cut
  EXPECT_EQ(v2.cell_array("kind")->max, 5);
  const auto report2 = read_json(out2 / "phase_000" / "report.json");
  EXPECT_EQ(report2["partition"]["manual_cuts"], 1);
  EXPECT_TRUE(report2["timings_s"].contains("partition"));

  // A broken targets file is refused with its name.
  {
    std::ofstream f(dir / "bad.json");
    f << R"({"targets": [{"source": [1, 2]}]})";
  }
  const auto r3 = run_cli("run " + quote(img) + " -o " + quote((dir / "out3").string()) +
                          " --targets " + quote((dir / "bad.json").string()));
  EXPECT_EQ(r3.exit_code, 1);
  EXPECT_NE(r3.output.find("bad.json"), std::string::npos) << r3.output;
}

TEST(Cli, RunReportsAFailedPhaseAndFinishesTheOthers) {
  TempDir dir;
  ASSERT_EQ(run_cli("phantom --size 12,9,6 --spacing 0.6,0.6,1.2 -o " +
                    quote((dir / "in/p_1.nii.gz").string()))
                .exit_code,
            0);
  std::ofstream(dir / "in/p_2.nii.gz") << "garbage";
  ASSERT_EQ(run_cli("phantom --size 12,9,6 --spacing 0.6,0.6,1.2 -o " +
                    quote((dir / "in/p_3.nii.gz").string()))
                .exit_code,
            0);
  const auto out = dir / "out";
  const auto r =
      run_cli("run " + quote((dir / "in").string()) + " -o " + quote(out.string()) + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "phase_000" / "report.json"));
  EXPECT_FALSE(std::filesystem::exists(out / "phase_001"));
  EXPECT_TRUE(std::filesystem::exists(out / "phase_002" / "report.json"));
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_EQ(summary["phases"][1]["ok"], false);
  EXPECT_NE(summary["phases"][1]["error"].get<std::string>().find("p_2.nii.gz"), std::string::npos);
  // The cycle's files cover the phases that worked: tracked across the gap, in the series.
  const auto tracking = read_json(out / "tracking.json");
  ASSERT_EQ(tracking["pieces"].size(), 1u);
  EXPECT_EQ(tracking["pieces"][0]["phases"], (nlohmann::json{0, 2}));
  EXPECT_EQ(io::inspect_pvd(out / "series.pvd").times, (std::vector<double>{0, 2}));
}

// A file whose header reads but whose voxels are cut short fails when its phase reads it
// (single-phase files are read by their phase's task), with the reason, and the others run.
TEST(Cli, RunReportsAPhaseWhoseVoxelsAreCutShort) {
  TempDir dir;
  for (const char* name : {"p_1.nii.gz", "p_2.nii.gz", "p_3.nii.gz"})
    ASSERT_EQ(run_cli("phantom --size 12,9,6 --spacing 0.6,0.6,1.2 -o " +
                      quote((dir / "in" / name).string()))
                  .exit_code,
              0);
  const auto cut = dir / "in" / "p_2.nii.gz";
  std::filesystem::resize_file(cut, std::filesystem::file_size(cut) - 200);
  const auto out = dir / "out";
  const auto r = run_cli("run " + quote((dir / "in").string()) + " -o " + quote(out.string()) +
                         " --quiet -j 2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["failed"], 1);
  EXPECT_EQ(summary["phases"][0]["ok"], true);
  EXPECT_EQ(summary["phases"][2]["ok"], true);
  const std::string error = summary["phases"][1]["error"].get<std::string>();
  EXPECT_NE(error.find("p_2.nii.gz"), std::string::npos) << error;
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  EXPECT_FALSE(std::filesystem::exists(out / "phase_001"));
}

}  // namespace
}  // namespace rvmedial
