// pipeline::run's phases as tasks (pipeline/cycle_flow.cpp): stopped from outside (an
// observer that throws Cancelled at a stage, as the Python module does on Ctrl-C), the run
// ends with that exception, never a crash, wherever it lands and whatever the other phases
// are doing; a phase that fails after its surface is passed over; and the partitions are
// those of partition_cycle, the walk as one sequential call.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "io/json_io.hpp"
#include "io/phases.hpp"
#include "phantom/phantom.hpp"
#include "pipeline/phase.hpp"
#include "pipeline/run.hpp"
#include "sequence/cycle_partition.hpp"
#include "support/cycle_run.hpp"
#include "support/temp_dir.hpp"

namespace rvmedial {
namespace {

namespace fs = std::filesystem;

TEST(Run, AnObserverThatStopsTheRunEndsItWithItsException) {
  const testing::TempDir dir;
  PhantomParams p;
  p.spacing = {0.8, 0.8, 1.0};
  for (int k = 0; k < 12; ++k) {
    p.semi_axes = Eigen::Vector3d(20, 12, 8) * (1 - 0.02 * k);
    io::write_label_image(make_phantom(p), dir / ("in/p" + std::to_string(100 + k) + ".nii.gz"));
  }
  // Stopped at the 10th, 17th, ... stage started (two phases at a time: mid-way through the first
  // few, while the others run their stages' own parallel loops, where the stop once left a phase
  // with half-filled arrays and a segfault), or at the first stage started after a phase is
  // done or a third phase's partition began (with the cycle partition, phases are done only
  // once every phase is partitioned: the stop then lands among the walk's steps, the other
  // phases' stages and the first phases' files); per phase and with the cycle partition. Each
  // twice, since where the stop lands varies.
  for (int round = 0; round < 8; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    pipeline::RunRequest request;
    request.inputs = {(dir / "in").string()};
    request.outdir = dir / ("out" + std::to_string(round));
    request.threads = 2;
    request.report = false;
    request.params.cycle_partition = round % 2 == 1;
    const bool at_done = round % 4 >= 2;
    std::atomic<int> stages{0};
    std::atomic<bool> phase_done{false};
    std::atomic<int> partitions{0};
    pipeline::RunObserver observer;
    observer.stage = [&](int, const char* name) {
      const bool third = std::string(name) == "partition" && ++partitions == 3;
      if ((!at_done && ++stages >= 10 + 7 * round) || (at_done && (phase_done || third)))
        throw Cancelled("stopped by the test");
    };
    observer.done = [&](const pipeline::PhaseResult&, double) { phase_done = true; };
    try {
      pipeline::run(request, observer);
      ADD_FAILURE() << "the run was not stopped";
    } catch (const Cancelled& e) {
      EXPECT_NE(std::string(e.what()).find("stopped"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(request.outdir / "summary.json"));
  }
  // And a run that nothing stops completes: the stop left no state behind.
  pipeline::RunRequest request;
  request.inputs = {(dir / "in").string()};
  request.outdir = dir / "whole";
  request.threads = 2;
  request.report = false;
  const pipeline::RunOutcome out = pipeline::run(request);
  EXPECT_EQ(out.failed, 0);
  EXPECT_EQ(out.phases.size(), 12u);
  EXPECT_TRUE(fs::exists(request.outdir / "summary.json"));
}

// With the cycle partition each phase's partition waits for the phase before it on its way:
// a phase that fails after its surface is passed over (the others carry the parts past it),
// and if it was the reference (the largest volume), the next largest is the reference.
TEST(Run, ACyclePassesOverAPhaseThatFailsAfterItsSurface) {
  const testing::TempDir dir;
  PhantomParams p;
  p.spacing = {0.8, 0.8, 1.0};
  for (int k = 0; k < 5; ++k) {  // volumes decreasing: phase 0 is the reference
    p.semi_axes = Eigen::Vector3d(20, 12, 8) * (1 - 0.03 * k);
    io::write_label_image(make_phantom(p), dir / ("in/p" + std::to_string(100 + k) + ".nii.gz"));
  }
  for (int failing : {2, 0}) {
    SCOPED_TRACE("phase " + std::to_string(failing) + " fails");
    pipeline::RunRequest request;
    request.inputs = {(dir / "in").string()};
    request.outdir = dir / ("out" + std::to_string(failing));
    request.threads = 2;
    request.report = false;
    pipeline::RunObserver observer;
    observer.stage = [&](int phase, const char* name) {
      if (phase == failing && std::string(name) == "medial")
        throw InputError("the test's failure of phase " + std::to_string(phase));
    };
    const pipeline::RunOutcome out = pipeline::run(request, observer);
    EXPECT_EQ(out.failed, 1);
    ASSERT_EQ(out.phases.size(), 5u);
    for (int k = 0; k < 5; ++k) {
      const pipeline::PhaseResult& r = out.phases[static_cast<std::size_t>(k)];
      if (k == failing) {
        EXPECT_NE(r.error.find("the test's failure"), std::string::npos) << r.error;
        EXPECT_FALSE(fs::exists(request.outdir / r.dir / "report.json"));
        continue;
      }
      ASSERT_TRUE(r.error.empty()) << r.error;
      const nlohmann::json report = io::read_json(request.outdir / r.dir / "report.json");
      EXPECT_EQ(report["partition"]["mode"], "cycle");
      EXPECT_EQ(report["partition"]["cycle"]["reference_phase"], failing == 0 ? 1 : 0);
      EXPECT_EQ(report["partition"]["non_disk_pieces"], 0);
    }
    const nlohmann::json summary = io::read_json(request.outdir / "summary.json");
    EXPECT_EQ(summary["partition"]["cycle"]["reference_phase"], failing == 0 ? 1 : 0);
    EXPECT_EQ(summary["failed"], 1);
  }
}

// The run's tasks give each phase the partition that partition_cycle (the walk as one
// sequential call) gives the same prepared phases, around a closed cycle and along an open
// one, with the reference (the largest volume) in the middle.
TEST(Run, ACycleRunPartitionsAsPartitionCycleDoes) {
  const testing::TempDir dir;
  std::vector<std::string> files;
  for (int k = 0; k < 6; ++k) {  // a rounded box (13 sheets: 13 parts), the largest at phase 2
    PhantomParams p;
    p.shape = PhantomShape::RoundedBox;
    p.spacing = {0.8, 0.8, 0.8};
    const double s = 0.7 * (1 - 0.03 * std::abs(k - 2));
    p.box_half *= s;
    p.box_radius *= s;
    files.push_back((dir / ("in/p" + std::to_string(100 + k) + ".nii.gz")).string());
    io::write_label_image(make_phantom(p), files.back());
  }
  for (const bool closed : {true, false}) {
    SCOPED_TRACE(closed ? "closed cycle" : "open cycle");
    pipeline::RunRequest request;
    request.inputs = {(dir / "in").string()};
    request.outdir = dir / (closed ? "closed" : "open");
    request.threads = 2;
    request.report = false;
    request.params.tracking.closed_cycle = closed;
    const pipeline::RunOutcome out = pipeline::run(request);
    ASSERT_EQ(out.failed, 0);
    // The same phases prepared one by one, and walked by partition_cycle.
    testing::PreparedCycle one_call;
    testing::partition_in_one_call(files, request, 2, one_call);
    const CyclePartition& cp = one_call.partition;
    for (std::size_t k = 0; k < files.size(); ++k) {
      SCOPED_TRACE("phase " + std::to_string(k));
      ASSERT_FALSE(cp.errors[k]);
      const nlohmann::json report =
          io::read_json(request.outdir / out.phases[k].dir / "report.json");
      EXPECT_EQ(report["partition"]["cycle"]["reference_phase"], 2);
      EXPECT_EQ(report["partition"]["cycle"]["parts"], cp.parts);
      EXPECT_EQ(testing::report_parts(report), cp.phases[k].piece_part);
      EXPECT_EQ(report["partition"]["cuts"], cp.phases[k].cuts.size());
    }
  }
}

}  // namespace
}  // namespace rvmedial
