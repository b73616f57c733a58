// One partition for the beat on a shape whose answer is known: the rounded box 30 x 20 x 12 +
// 5 mm breathing over 10 phases (every length scaled by 1 - 0.1 (1 - cos(2 pi t / 10)), from 1
// down to 0.8 and back). Its medial axis has 13 sheets (the central one and the 12 that reach
// the box's edges), 12 seams, 8 A1A3 and 4 A1^4 points in every phase, and no ridge to cut:
// the cycle's parts are the 13 sheets, each phase has exactly one piece of each, and the
// tracker (labels_are_ids) names no event. Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "phantom/phantom.hpp"
#include "sequence/cycle_partition.hpp"
#include "sequence/sequence.hpp"
#include "support/pipeline.hpp"
#include "surfacemap/surfacemap.hpp"

namespace rvmedial {
namespace {

TEST(CyclePartition, BreathingBoxKeepsItsThirteenParts) {
  const int n = 10;
  std::vector<std::unique_ptr<testing::StageRun>> runs;
  std::vector<CyclePhaseInput> in;
  for (int t = 0; t < n; ++t) {
    PhantomParams p;
    p.shape = PhantomShape::RoundedBox;
    const double s = 1 - 0.1 * (1 - std::cos(2 * M_PI * t / n));
    p.box_half *= s;
    p.box_radius *= s;
    runs.push_back(std::make_unique<testing::StageRun>(testing::run_stages(make_phantom(p))));
    const ScaffoldCounts c = runs.back()->scaffold.counts();
    EXPECT_EQ(c.sheets, 13) << "phase " << t;
    EXPECT_EQ(c.seam_curves, 12) << "phase " << t;
    EXPECT_EQ(c.a1a3_points, 8) << "phase " << t;
    EXPECT_EQ(c.a14_points, 4) << "phase " << t;
    in.push_back({&runs.back()->scaffold, &runs.back()->curvature, &runs.back()->medial.surface});
  }
  const CyclePartition cp = partition_cycle(in, 0);
  EXPECT_EQ(cp.parts, 13);
  TrackParams tp;
  tp.labels_are_ids = true;
  Tracker tracker(tp);
  for (int t = 0; t < n; ++t) {
    SCOPED_TRACE("phase " + std::to_string(t));
    ASSERT_FALSE(cp.errors[static_cast<std::size_t>(t)]);
    const Partition& part = cp.phases[static_cast<std::size_t>(t)];
    // One piece per part, each a whole sheet (nothing to cut), each a disk.
    ASSERT_EQ(part.pieces.size(), 13u);
    std::vector<int> seen(13, 0);
    for (std::size_t k = 0; k < part.pieces.size(); ++k) {
      EXPECT_TRUE(part.pieces[k].disk());
      ASSERT_GE(part.piece_part[k], 0);
      ASSERT_LT(part.piece_part[k], 13);
      ++seen[static_cast<std::size_t>(part.piece_part[k])];
    }
    for (int c : seen) EXPECT_EQ(c, 1);
    const testing::StageRun& r = *runs[static_cast<std::size_t>(t)];
    const SurfaceRegions regions = surface_regions(r.scaffold, part, r.medial.surface);
    PhaseLabels labels;
    labels.phase = t;
    labels.positions = r.medial.surface.vertices;
    labels.area = regions.sample_area;
    labels.labels = 13;
    for (int piece : regions.sample_piece)
      labels.label.push_back(piece >= 0 ? part.piece_part[static_cast<std::size_t>(piece)] : -1);
    tracker.add(labels);
    // The parts follow the sheets: each piece is its whole sheet.
    for (std::size_t k = 0; k < part.pieces.size(); ++k)
      EXPECT_EQ(part.pieces[k].faces,
                r.scaffold.sheets[static_cast<std::size_t>(part.pieces[k].sheet)].faces);
  }
  const Tracking tr = tracker.finish();
  EXPECT_TRUE(tr.events.empty()) << tr.events.size() << " events";
  EXPECT_EQ(tr.ids, 13);
}

}  // namespace
}  // namespace rvmedial
