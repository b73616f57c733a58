// `rvmedial run` on the whole example heart (25 phases), from labels and from meshes: every
// phase done, volumes within 3 % of the listed mesh volumes, regions covering every surface
// sample, series.pvd readable by VTK, tracking consistent with the per-phase outputs; and the
// run's partitions equal to partition_cycle's.
// Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include <map>

#include "io/json_io.hpp"
#include "io/mesh_io.hpp"
#include "io/phases.hpp"
#include "io/series.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/run.hpp"
#include "sequence/cycle_partition.hpp"
#include "support/cycle_run.hpp"
#include "support/heart.hpp"
#include "support/run_cli.hpp"
#include "support/temp_dir.hpp"
#include "support/vtp_checks.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;

class HeartSeries : public ::testing::TestWithParam<const char*> {};

TEST_P(HeartSeries, WholeCycleInOneRun) {
  testing::TempDir dir;
  const fs::path out = dir / "out";
  const auto r = testing::run_cli("run " + testing::quote(testing::heart_folder(GetParam())) +
                                  " -o " + testing::quote(out.string()) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto summary = io::read_json(out / "summary.json");
  ASSERT_EQ(summary["phases"].size(), 25u);
  EXPECT_EQ(summary["failed"], 0);
  int tracked_rows = 0;
  for (int phase = 0; phase < 25; ++phase) {
    const auto& p = summary["phases"][static_cast<std::size_t>(phase)];
    ASSERT_TRUE(p["ok"].get<bool>()) << p.dump();
    const double ml = p["volume_ml"].get<double>();
    EXPECT_LT(std::abs(ml - testing::kMeshVolumesMl[phase]) / testing::kMeshVolumesMl[phase], 0.03)
        << "phase " << phase << ": " << ml << " ml";
    const fs::path folder = out / p["dir"].get<std::string>();
    const io::VtpInfo s = io::inspect_vtp(folder / "surface.vtp");
    const io::VtpArrayInfo* region = s.point_array("region");
    ASSERT_TRUE(region);
    EXPECT_EQ(region->tuples, s.points);
    EXPECT_GE(region->min, 0) << "phase " << phase << ": a surface sample without a region";
    const auto report = io::read_json(folder / "report.json");
    // The files alone say what the report says: medial.vtp's topology and balls, scaffold.vtp's
    // kinds.
    {
      SCOPED_TRACE("phase " + std::to_string(phase));
      const io::VtpData surface = io::read_vtp(folder / "surface.vtp");
      testing::expect_faithful_medial(folder / "medial.vtp", report["medial"], surface.points);
      testing::expect_scaffold_kinds(folder / "scaffold.vtp",
                                     io::read_json(folder / "scaffold.json"));
    }
    for (const auto& id : report["tracking"]["piece_ids"]) tracked_rows += id.get<int>() >= 0;
  }
  const io::PvdInfo pvd = io::inspect_pvd(out / "series.pvd");
  ASSERT_EQ(pvd.times.size(), 25u);
  EXPECT_EQ(pvd.times.front(), 0);
  EXPECT_EQ(pvd.times.back(), 24);
  ASSERT_EQ(pvd.first_step_block_points.size(), 3u);
  for (long long n : pvd.first_step_block_points) EXPECT_GT(n, 0);
  const auto tracking = io::read_json(out / "tracking.json");
  std::map<std::string, int> kinds;
  int longest = 0, rows = 0;
  for (const auto& piece : tracking["pieces"]) {
    longest = std::max(longest, static_cast<int>(piece["phases"].size()));
    rows += static_cast<int>(piece["phases"].size());
  }
  EXPECT_EQ(rows, tracked_rows);
  for (const auto& e : tracking["events"]) {
    const std::string kind = e["kind"];
    EXPECT_TRUE(kind == "split" || kind == "merge" || kind == "appear" || kind == "vanish");
    ++kinds[kind];
  }
  std::printf("%s: %zu tracked pieces (longest over %d phases); events:", GetParam(),
              tracking["pieces"].size(), longest);
  for (const auto& [k, n] : kinds) std::printf(" %s %d", k.c_str(), n);
  std::printf("; %.1f s\n", summary["seconds"].get<double>());
  EXPECT_GE(longest, 20);  // the RV's main piece is followed over (nearly) the whole cycle
}

INSTANTIATE_TEST_SUITE_P(Inputs, HeartSeries,
                         ::testing::Values("labels_0p39x0p39x5mm", "meshes_closed"));

// The run's phases as tasks (pipeline/cycle_flow.cpp) give each phase the partition that
// partition_cycle, the walk as one sequential call, gives the same prepared phases: 8 heart
// phases around end-diastole (the reference, the 6th file), each way with its cuts.
TEST(HeartSeries, TheRunPartitionsAsPartitionCycleDoes) {
  testing::TempDir dir;
  std::vector<std::string> files;
  for (int phase : {20, 21, 22, 23, 24, 0, 1, 2})
    files.push_back(testing::phase_file("labels_0p39x0p39x5mm", phase, "nii.gz"));
  pipeline::RunRequest request;
  request.inputs = files;
  request.outdir = dir / "out";
  request.threads = 2;
  request.report = false;
  const pipeline::RunOutcome out = pipeline::run(request);
  ASSERT_EQ(out.failed, 0);
  testing::PreparedCycle one_call;
  testing::partition_in_one_call(files, request, 5, one_call);
  const CyclePartition& cp = one_call.partition;
  std::size_t cuts = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    SCOPED_TRACE("file " + std::to_string(k));
    ASSERT_FALSE(cp.errors[k]);
    const auto report = io::read_json(dir / "out" / out.phases[k].dir / "report.json");
    EXPECT_EQ(report["partition"]["cycle"]["reference_phase"], 5);
    EXPECT_EQ(testing::report_parts(report), cp.phases[k].piece_part);
    EXPECT_EQ(report["partition"]["cuts"], cp.phases[k].cuts.size());
    cuts += cp.phases[k].cuts.size();
  }
  EXPECT_GT(cuts, files.size());  // the ways carry cuts, not only whole sheets
}

}  // namespace
}  // namespace rvmedial
