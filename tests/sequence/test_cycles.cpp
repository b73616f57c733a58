// Synthetic cycles through every stage and the tracker: an ellipsoid breathing over 10
// phases (one piece, no events, volumes on the analytic curve) and an ellipsoid that grows a
// second lobe (the lobe appears at the phase it is first there; the body keeps its id).
// Slow: CTest label "e2e".
#include <gtest/gtest.h>

#include <cmath>

#include "core/mesh_measures.hpp"
#include "partition/partition.hpp"
#include "phantom/phantom.hpp"
#include "sequence/sequence.hpp"
#include "support/pipeline.hpp"
#include "surfacemap/surfacemap.hpp"

namespace rvmedial {
namespace {

struct PhaseRun {
  double volume_ml = 0;
  int pieces = 0;
  PhaseLabels labels;
};

PhaseRun run_phase(const PhantomParams& p, int phase) {
  const testing::StageRun r = testing::run_stages(make_phantom(p));
  const Partition part = partition(r.scaffold, r.curvature);
  const SurfaceRegions regions = surface_regions(r.scaffold, part, r.medial.surface);
  PhaseRun out;
  out.volume_ml = measure_mesh(r.medial.surface).volume_ml();
  out.pieces = static_cast<int>(part.pieces.size());
  out.labels.phase = phase;
  out.labels.positions = r.medial.surface.vertices;
  out.labels.area = regions.sample_area;
  out.labels.label = regions.sample_piece;
  out.labels.labels = out.pieces;
  return out;
}

TEST(Cycle, BreathingEllipsoidIsOnePersistingPiece) {
  std::vector<PhaseLabels> phases;
  for (int t = 0; t < 10; ++t) {
    // Scaled by s(t) = 1 - 0.15 (1 - cos(2 pi t / 10)) / 2: from 1 down to 0.85 and back.
    const double s = 1 - 0.075 * (1 - std::cos(2 * M_PI * t / 10));
    PhantomParams p;
    p.semi_axes = Eigen::Vector3d(40, 25, 15) * s;
    PhaseRun r = run_phase(p, t);
    const double exact = phantom_volume_mm3(p) / 1000;
    std::printf("phase %d: scale %.3f, volume %.2f ml (exact %.2f), %d piece(s)\n", t, s,
                r.volume_ml, exact, r.pieces);
    EXPECT_LT(std::abs(r.volume_ml - exact) / exact, 0.02);
    EXPECT_EQ(r.pieces, 1);
    phases.push_back(std::move(r.labels));
  }
  const Tracking t = track(phases);
  EXPECT_EQ(t.ids, 1);
  for (const auto& ids : t.id) EXPECT_EQ(ids, std::vector<int>{0});
  EXPECT_TRUE(t.events.empty());
  EXPECT_EQ(t.cycle, (std::vector<std::pair<int, int>>{{0, 0}}));
}

// The body: ellipsoid 35 x 22 x 12 mm. From phase 3 a lobe, an ellipsoid standing on top of
// it (semi-axes (14, 8, 12) x g, centred at (12, 0, 14)), grows with g = 0.8, 0.9, 1, 1, 1:
// its medial sheet lies in the plane y = 0, across the body's sheet (z = 0), and the surface it
// generates rises up to 14 mm above the body, beyond the tracker's 5 mm correspondence
// distance, so it has no predecessor: it appears at phase 3 and nowhere else.
TEST(Cycle, GrowingLobeAppearsWhereItIsFirstThere) {
  std::vector<PhaseLabels> phases;
  const double growth[8] = {0, 0, 0, 0.8, 0.9, 1, 1, 1};
  for (int t = 0; t < 8; ++t) {
    PhantomParams p;
    p.semi_axes = {35, 22, 12};
    p.lobe_semi_axes = Eigen::Vector3d(14, 8, 12) * growth[t];
    p.lobe_centre = {12, 0, 14};
    PhaseRun r = run_phase(p, t);
    std::printf("phase %d: lobe %.1f, %.2f ml, %d piece(s)\n", t, growth[t], r.volume_ml, r.pieces);
    phases.push_back(std::move(r.labels));
  }
  const Tracking t = track(phases);
  for (const TrackEvent& e : t.events) {
    std::printf("event phase %d%s: %s from", e.phase, e.closing ? " (closing)" : "",
                to_string(e.kind));
    for (int id : e.from) std::printf(" %d", id);
    std::printf(" to");
    for (int id : e.to) std::printf(" %d", id);
    std::printf("\n");
  }
  // The body's piece (the largest of phase 0) keeps its id in every phase.
  int body = -1;
  double largest = 0;
  for (int l = 0; l < phases[0].labels; ++l) {
    double a = 0;
    for (std::size_t i = 0; i < phases[0].label.size(); ++i)
      if (phases[0].label[i] == l) a += phases[0].area[i];
    if (a > largest) {
      largest = a;
      body = t.id[0][static_cast<std::size_t>(l)];
    }
  }
  for (std::size_t k = 0; k < t.id.size(); ++k)
    EXPECT_NE(std::find(t.id[k].begin(), t.id[k].end(), body), t.id[k].end()) << "phase " << k;
  int appear_at_3 = 0;
  for (const TrackEvent& e : t.events) {
    if (e.closing) continue;
    EXPECT_FALSE(e.kind == TrackEventKind::Appear && e.phase != 3) << "appear at phase " << e.phase;
    EXPECT_FALSE(e.phase < 3) << "an event before the lobe, at phase " << e.phase;
    appear_at_3 += e.kind == TrackEventKind::Appear && e.phase == 3;
  }
  EXPECT_GE(appear_at_3, 1);
}

}  // namespace
}  // namespace rvmedial
