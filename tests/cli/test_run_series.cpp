// `rvmedial run` over a cycle: the series files, the same outputs whatever the thread count,
// and --resume.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "io/image_io.hpp"
#include "io/itk_fixtures.hpp"
#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "io/series.hpp"
#include "phantom/phantom.hpp"
#include "support/report_page.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;
using testing::quote;
using testing::run_cli;
using testing::TempDir;

// Four phases of a small ellipsoid that shrinks and grows back.
void write_cycle(const fs::path& dir) {
  const char* sizes[4] = {"15,10,7", "14,9.5,6.5", "13,9,6", "14,9.5,6.5"};
  for (int i = 0; i < 4; ++i)
    ASSERT_EQ(run_cli(std::string("phantom --size ") + sizes[i] + " --spacing 0.6,0.6,1.2 -o " +
                      quote((dir / ("p_" + std::to_string(i) + ".nii.gz")).string()))
                  .exit_code,
              0);
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A JSON file without what depends on the clock or the thread count.
nlohmann::json timeless(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"timings_s", "seconds", "tracking_seconds", "threads", "resumed"})
      j.erase(key);
    for (auto& [k, v] : j.items()) v = timeless(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = timeless(v);
  }
  return j;
}

// phases.csv without its timing columns (t_*).
std::vector<std::string> timeless_csv(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::vector<std::string> rows;
  std::vector<bool> keep;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    if (keep.empty())
      for (const auto& f : fields) keep.push_back(f.rfind("t_", 0) != 0);
    std::string row;
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (i < keep.size() && keep[i]) row += fields[i] + ",";
    rows.push_back(row);
  }
  return rows;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    const std::string ext = rel.extension().string();
    if (ext == ".json")
      EXPECT_EQ(timeless(io::read_json(a / rel)), timeless(io::read_json(b / rel))) << rel;
    else if (rel == "phases.csv")
      EXPECT_EQ(timeless_csv(a / rel), timeless_csv(b / rel));
    else if (rel == "report.html")  // the run's figures, less its clock and thread count
      EXPECT_EQ(timeless(testing::page_data(slurp(a / rel))),
                timeless(testing::page_data(slurp(b / rel))));
    else
      EXPECT_TRUE(slurp(a / rel) == slurp(b / rel)) << rel << " differs";
  }
}

TEST(CliSeries, OutputsOfACycleAndTheSameWithOneOrTwoThreads) {
  TempDir dir;
  write_cycle(dir / "in");
  const fs::path one = dir / "one", two = dir / "two";
  auto r = run_cli("run " + quote((dir / "in").string()) + " -o " + quote(one.string()) + " -j 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("4 of 4 phases done"), std::string::npos) << r.output;
  r = run_cli("run " + quote((dir / "in").string()) + " -o " + quote(two.string()) +
              " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_same_outputs(one, two);

  // series.pvd, through VTK's own parser and PolyData reader.
  const io::PvdInfo pvd = io::inspect_pvd(one / "series.pvd");
  EXPECT_EQ(pvd.times, (std::vector<double>{0, 1, 2, 3}));
  ASSERT_EQ(pvd.first_step_block_points.size(), 3u);  // surface, medial, scaffold
  for (long long n : pvd.first_step_block_points) EXPECT_GT(n, 0);
  // One ellipsoid, one piece, tracked through every phase with no event.
  const auto tracking = io::read_json(one / "tracking.json");
  ASSERT_EQ(tracking["pieces"].size(), 1u);
  EXPECT_EQ(tracking["pieces"][0]["phases"], (nlohmann::json{0, 1, 2, 3}));
  EXPECT_EQ(tracking["pieces"][0]["area_mm2"].size(), 4u);
  EXPECT_TRUE(tracking["events"].empty());
  EXPECT_EQ(tracking["cycle"].size(), 1u);
  // Regions cover the surface and carry the tracked id; the medial axis carries it too.
  for (int phase = 0; phase < 4; ++phase) {
    char name[16];
    std::snprintf(name, sizeof name, "phase_%03d", phase);
    const io::VtpInfo s = io::inspect_vtp(one / name / "surface.vtp");
    const io::VtpArrayInfo* region = s.point_array("region");
    ASSERT_TRUE(region);
    EXPECT_EQ(region->tuples, s.points);
    EXPECT_EQ(region->min, 0);
    EXPECT_EQ(region->max, 0);
    const io::VtpInfo m = io::inspect_vtp(one / name / "medial.vtp");
    ASSERT_TRUE(m.cell_array("tracked_piece"));
    EXPECT_EQ(m.cell_array("tracked_piece")->min, 0);
    const auto report = io::read_json(one / name / "report.json");
    EXPECT_EQ(report["tracking"]["piece_ids"], nlohmann::json{0});
    EXPECT_EQ(report["partition"]["piece_details"][0]["tracked_id"], 0);
  }
  // The tables: a header and one row per phase, one per tracked piece and phase.
  EXPECT_EQ(timeless_csv(one / "phases.csv").size(), 5u);
  EXPECT_EQ(timeless_csv(one / "pieces.csv").size(), 5u);
  const auto summary = io::read_json(one / "summary.json");
  EXPECT_EQ(summary["phases"].size(), 4u);
  EXPECT_EQ(summary["phases"][0]["counts"]["pieces"], 1);
  EXPECT_GT(summary["phases"][0]["volume_ml"].get<double>(),
            summary["phases"][2]["volume_ml"].get<double>());
}

std::size_t resumed_phases(const std::string& output) {
  std::size_t n = 0;
  for (auto at = output.find("(resumed)"); at != std::string::npos;
       at = output.find("(resumed)", at + 1))
    ++n;
  return n;
}

// Each phase cut on its own (--partition per-phase): a phase is resumed when its own outputs
// are complete.
TEST(CliSeries, ResumeSkipsCompletePhasesOnly) {
  TempDir dir;
  write_cycle(dir / "in");
  const fs::path out = dir / "out", fresh = dir / "fresh";
  const std::string run = "run " + quote((dir / "in").string()) + " --partition per-phase -o ";
  ASSERT_EQ(run_cli(run + quote(out.string())).exit_code, 0);
  ASSERT_EQ(run_cli(run + quote(fresh.string())).exit_code, 0);
  // A phase whose report is gone is incomplete; the others are reused as they are.
  fs::remove(out / "phase_002" / "report.json");
  auto r = run_cli(run + quote(out.string()) + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(resumed_phases(r.output), 3u) << r.output;
  expect_same_outputs(fresh, out);
  // An unreadable earlier output is computed again, not an error.
  std::ofstream(out / "phase_001" / "surface.vtp") << "garbage";
  r = run_cli(run + quote(out.string()) + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(resumed_phases(r.output), 3u) << r.output;
  expect_same_outputs(fresh, out);
  // Other parameters: nothing can be reused.
  r = run_cli(run + quote(out.string()) + " --resume --rho 7");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("(resumed)"), std::string::npos) << r.output;
}

// One partition for the beat (the default): its phases depend on each other, so a run is
// resumed whole or computed whole, and either way the outputs are those of a fresh run.
TEST(CliSeries, CyclePartitionResumesAllOrNothing) {
  TempDir dir;
  write_cycle(dir / "in");
  const fs::path out = dir / "out", fresh = dir / "fresh";
  const std::string run = "run " + quote((dir / "in").string()) + " -o ";
  ASSERT_EQ(run_cli(run + quote(out.string())).exit_code, 0);
  ASSERT_EQ(run_cli(run + quote(fresh.string())).exit_code, 0);
  auto r = run_cli(run + quote(out.string()) + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(resumed_phases(r.output), 4u) << r.output;
  expect_same_outputs(fresh, out);
  fs::remove(out / "phase_002" / "report.json");
  r = run_cli(run + quote(out.string()) + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(resumed_phases(r.output), 0u) << r.output;
  expect_same_outputs(fresh, out);
}

// A 4D image (3 time points, 40 ms apart): one phase per time point, and series.pvd uses the
// times the file states.
TEST(CliSeries, FourDimensionalImageKeepsItsTimes) {
  TempDir dir;
  PhantomParams p;
  p.semi_axes = {15, 10, 7};
  p.spacing = {0.6, 0.6, 1.2};
  const LabelImage img = make_phantom(p);
  testing::write_4d({img, img, img}, dir / "cycle.nii.gz");
  const fs::path out = dir / "out";
  fs::create_directories(out / "phase_005");  // left by an earlier, longer run
  const auto r = run_cli("run " + quote((dir / "cycle.nii.gz").string()) + " -o " +
                         quote(out.string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::inspect_pvd(out / "series.pvd").times, (std::vector<double>{0, 40, 80}));
  const auto report = io::read_json(out / "phase_002" / "report.json");
  EXPECT_EQ(report["time_ms"], 80);  // a step of 40: milliseconds (seconds would be < 5)
  EXPECT_EQ(report["file_time"], 80);
  EXPECT_NE(report["input"]["source"].get<std::string>().find("[t=2]"), std::string::npos);
  const auto tracking = io::read_json(out / "tracking.json");
  ASSERT_EQ(tracking["pieces"].size(), 1u);
  EXPECT_TRUE(tracking["events"].empty());
  EXPECT_EQ(io::read_json(out / "summary.json")["stale_phase_folders"],
            nlohmann::json::array({"phase_005"}));
}

// --rr spreads the phases over the RR interval and --frame-time spaces them; both at once is
// a usage error. The times reach phases.csv, regions.csv, series.pvd and report.json.
TEST(CliSeries, FrameTimesFromTheRrInterval) {
  TempDir dir;
  PhantomParams p;
  p.semi_axes = {15, 10, 7};
  p.spacing = {0.6, 0.6, 1.2};
  for (int k = 0; k < 3; ++k) {
    p.semi_axes = Eigen::Vector3d(15, 10, 7) * (1 - 0.1 * k);
    io::write_label_image(make_phantom(p), dir / ("p" + std::to_string(k) + ".nii.gz"));
  }
  const std::string in = quote((dir / "p*.nii.gz").string());
  const auto r =
      run_cli("run " + in + " -o " + quote((dir / "out").string()) + " --quiet --rr 900");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(io::inspect_pvd(dir / "out" / "series.pvd").times, (std::vector<double>{0, 300, 600}));
  EXPECT_EQ(io::read_json(dir / "out" / "phase_001" / "report.json")["time_ms"], 300);
  const auto summary = io::read_json(dir / "out" / "summary.json");
  EXPECT_EQ(summary["cycle"]["ed_phase"], 0);
  EXPECT_EQ(summary["cycle"]["es_phase"], 2);
  const double v0 = summary["phases"][0]["volume_ml"], v2 = summary["phases"][2]["volume_ml"];
  EXPECT_NEAR(summary["cycle"]["ef"].get<double>(), (v0 - v2) / v0, 1e-12);
  const auto both = run_cli("run " + in + " -o " + quote((dir / "o2").string()) +
                            " --quiet --rr 900 --frame-time 30");
  EXPECT_EQ(both.exit_code, 2) << both.output;
  EXPECT_NE(both.output.find("--frame-time or --rr"), std::string::npos) << both.output;
}

// NRRD input gives the region image as a 3D Slicer segmentation (regions.seg.nrrd) whose
// segments are the tracked regions, over exactly the input's RV voxels.
TEST(CliSeries, NrrdInputGivesASlicerSegmentation) {
  TempDir dir;
  PhantomParams p;
  p.semi_axes = {15, 10, 7};
  p.spacing = {0.6, 0.6, 1.2};
  const LabelImage input = make_phantom(p);
  io::write_label_image(input, dir / "p.nrrd");
  const auto r = run_cli("run " + quote((dir / "p.nrrd").string()) + " -o " +
                         quote((dir / "out").string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path seg = dir / "out" / "phase_000" / "regions.seg.nrrd";
  ASSERT_TRUE(fs::exists(seg));
  const io::ImageInfo info = io::read_image_info(seg);  // the file: the input's whole grid
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(info.size[static_cast<std::size_t>(a)],
              static_cast<std::size_t>(input.size[static_cast<std::size_t>(a)]));
  // Read back cropped to its labels (as rvmedial reads every label volume): the same voxels.
  const LabelImage regions = io::read_label_phases(seg).front();
  int offset[3];
  for (int a = 0; a < 3; ++a)
    offset[a] = static_cast<int>(std::lround(
        (regions.origin[static_cast<std::size_t>(a)] - input.origin[static_cast<std::size_t>(a)]) /
        input.spacing[static_cast<std::size_t>(a)]));
  std::map<int, int> seen;
  long long labelled = 0, input_voxels = 0, mismatched = 0;
  for (int k = 0; k < regions.size[2]; ++k)
    for (int j = 0; j < regions.size[1]; ++j)
      for (int i = 0; i < regions.size[0]; ++i) {
        const int v = regions.voxels[regions.index(i, j, k)];
        mismatched +=
            (v > 0) != (input.voxels[input.index(i + offset[0], j + offset[1], k + offset[2])] > 0);
        labelled += v > 0;
        if (v > 0) ++seen[v];
      }
  for (std::int32_t v : input.voxels) input_voxels += v > 0;
  EXPECT_EQ(mismatched, 0);
  EXPECT_EQ(labelled, input_voxels);
  ASSERT_FALSE(seen.empty());
  for (const auto& [value, n] : seen) {
    ASSERT_TRUE(info.segment_names.count(value)) << value;
    EXPECT_EQ(info.segment_names.at(value), "region " + std::to_string(value - 1));
  }
}

}  // namespace
}  // namespace rvmedial
