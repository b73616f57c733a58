// pipeline::run stopped from outside: an observer that throws Cancelled at a stage (as the
// Python module does on Ctrl-C) ends the run with that exception, never a crash, whichever
// pass of the cycle partition it lands in and whatever the other phases are doing.
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "core/error.hpp"
#include "io/image_io.hpp"
#include "phantom/phantom.hpp"
#include "pipeline/run.hpp"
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
  // done; per phase and with the cycle partition (whose passes it then lands in). Each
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
    pipeline::RunObserver observer;
    observer.stage = [&](int, const char*) {
      if ((!at_done && ++stages >= 10 + 7 * round) || (at_done && phase_done))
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

}  // namespace
}  // namespace rvmedial
