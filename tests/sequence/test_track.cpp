// The tracker on labelled point sets whose story is known: persistence, a split, a merge, a
// lobe that appears far from the rest and vanishes, a closed cycle, and noise-sized labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/error.hpp"
#include "sequence/nearest_grid.hpp"
#include "sequence/sequence.hpp"

namespace rvmedial {
namespace {

// n samples evenly over a sphere (Fibonacci lattice), each with its share of the area.
void add_sphere(PhaseLabels& p, const Eigen::Vector3d& centre, double radius, int n,
                const std::function<int(const Eigen::Vector3d&)>& label) {
  const Eigen::Index old = p.positions.rows();
  p.positions.conservativeResize(old + n, 3);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, r = std::sqrt(1 - z * z);
    const Eigen::Vector3d u(r * std::cos(golden * i), r * std::sin(golden * i), z);
    p.positions.row(old + i) = (centre + radius * u).transpose();
    p.area.push_back(4 * M_PI * radius * radius / n);
    p.label.push_back(label(u));
    p.labels = std::max(p.labels, p.label.back() + 1);
  }
}

PhaseLabels halves(int phase, double radius) {
  PhaseLabels p;
  p.phase = phase;
  add_sphere(p, Eigen::Vector3d::Zero(), radius, 3000,
             [](const Eigen::Vector3d& u) { return u.x() < 0 ? 0 : 1; });
  return p;
}

std::vector<TrackEvent> events_at(const Tracking& t, int phase, bool closing = false) {
  std::vector<TrackEvent> out;
  for (const TrackEvent& e : t.events)
    if (e.phase == phase && e.closing == closing) out.push_back(e);
  return out;
}

TEST(Track, SplitMergeAppearVanishOverACycle) {
  std::vector<PhaseLabels> phases;
  phases.push_back(halves(0, 20));
  phases.push_back(halves(1, 20.5));  // moved a little: both persist
  PhaseLabels split;                  // the x >= 0 half in two quarters
  split.phase = 2;
  add_sphere(split, Eigen::Vector3d::Zero(), 20.5, 3000,
             [](const Eigen::Vector3d& u) { return u.x() < 0 ? 0 : (u.y() < 0 ? 1 : 2); });
  phases.push_back(split);
  phases.push_back(halves(3, 20));   // merged again
  PhaseLabels lobe = halves(4, 20);  // and a lobe 35 mm away from the sphere
  add_sphere(lobe, Eigen::Vector3d(60, 0, 0), 6, 300, [](const Eigen::Vector3d&) { return 2; });
  phases.push_back(lobe);
  phases.push_back(halves(5, 20));  // the lobe is gone
  const Tracking t = track(phases);

  ASSERT_EQ(t.id.size(), 6u);
  EXPECT_EQ(t.id[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(t.id[1], (std::vector<int>{0, 1}));
  EXPECT_TRUE(events_at(t, 1).empty());
  // The split: id 1 goes on in one quarter, the other gets a new id.
  const auto split_events = events_at(t, 2);
  ASSERT_EQ(split_events.size(), 1u);
  EXPECT_EQ(split_events[0].kind, TrackEventKind::Split);
  EXPECT_EQ(split_events[0].from, std::vector<int>{1});
  EXPECT_EQ(t.id[2][0], 0);
  EXPECT_TRUE((t.id[2][1] == 1) != (t.id[2][2] == 1));
  EXPECT_EQ(std::max(t.id[2][1], t.id[2][2]), 2);
  const auto merge_events = events_at(t, 3);
  ASSERT_EQ(merge_events.size(), 1u);
  EXPECT_EQ(merge_events[0].kind, TrackEventKind::Merge);
  EXPECT_EQ(merge_events[0].from.size(), 2u);
  EXPECT_EQ(t.id[3], (std::vector<int>{0, 1}));
  const auto appear = events_at(t, 4);
  ASSERT_EQ(appear.size(), 1u);
  EXPECT_EQ(appear[0].kind, TrackEventKind::Appear);
  EXPECT_EQ(appear[0].to, std::vector<int>{3});
  EXPECT_EQ(t.id[4], (std::vector<int>{0, 1, 3}));
  const auto vanish = events_at(t, 5);
  ASSERT_EQ(vanish.size(), 1u);
  EXPECT_EQ(vanish[0].kind, TrackEventKind::Vanish);
  EXPECT_EQ(vanish[0].from, std::vector<int>{3});
  EXPECT_EQ(t.id[5], (std::vector<int>{0, 1}));
  EXPECT_EQ(t.ids, 4);
  // Closing the cycle: phase 5 is phase 0 again.
  EXPECT_TRUE(events_at(t, 0, true).empty());
  EXPECT_EQ(t.cycle, (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
}

TEST(Track, NoiseSizedLabelsAreFollowedButNameNoEvent) {
  std::vector<PhaseLabels> phases;
  for (int k = 0; k < 4; ++k) {
    PhaseLabels p;
    p.phase = k;
    // A speck (under 0.5 % of the area) near the pole in odd phases only.
    add_sphere(p, Eigen::Vector3d::Zero(), 20, 3000,
               [&](const Eigen::Vector3d& u) { return (k % 2 == 1 && u.z() > 0.995) ? 1 : 0; });
    phases.push_back(p);
  }
  const Tracking t = track(phases);
  EXPECT_TRUE(t.events.empty());
  for (const auto& ids : t.id) EXPECT_EQ(ids[0], 0);
  EXPECT_GE(t.id[1][1], 1);
  // With the threshold off, the speck's coming and going is named.
  TrackParams all;
  all.min_event_area = 0;
  EXPECT_FALSE(track(phases, all).events.empty());
}

TEST(Track, LabelWithoutAreaHasNoId) {
  PhaseLabels p = halves(0, 20);
  p.labels = 3;  // label 2 has no sample
  const Tracking t = track({p, halves(1, 20)});
  EXPECT_EQ(t.id[0], (std::vector<int>{0, 1, -1}));
}

// One correspondence serves several labellings of the same samples: handed in, it gives
// what the tracker finds by itself; matches of other samples are refused.
TEST(Track, SharedSampleMatchesGiveTheSameIds) {
  std::vector<PhaseLabels> phases{halves(0, 20), halves(1, 21)};
  PhaseLabels lobe = halves(2, 20);
  add_sphere(lobe, Eigen::Vector3d(60, 0, 0), 6, 300, [](const Eigen::Vector3d&) { return 2; });
  phases.push_back(lobe);
  const Tracking expected = track(phases);
  Tracker tracker;
  tracker.add(phases[0]);
  for (std::size_t k = 1; k < phases.size(); ++k) {
    const SampleMatches m = match_samples(phases[k - 1].positions, phases[k].positions, 5.0);
    ASSERT_EQ(m.forward.size(), 3000u);
    ASSERT_EQ(m.backward.size(), phases[k].label.size());
    tracker.add(phases[k], &m);
  }
  const SampleMatches closing = match_samples(phases[2].positions, phases[0].positions, 5.0);
  // The lobe's samples are 35 mm from any sample of phase 0: they match nothing.
  EXPECT_EQ(std::count(closing.forward.begin(), closing.forward.end(), -1), 300);
  const Tracking t = tracker.finish(&closing);
  EXPECT_EQ(t.id, expected.id);
  ASSERT_EQ(t.events.size(), expected.events.size());
  for (std::size_t k = 0; k < t.events.size(); ++k) {
    EXPECT_EQ(t.events[k].kind, expected.events[k].kind);
    EXPECT_EQ(t.events[k].to, expected.events[k].to);
  }
  Tracker other;
  other.add(phases[0]);
  const SampleMatches wrong = match_samples(phases[2].positions, phases[1].positions, 5.0);
  EXPECT_THROW(other.add(phases[1], &wrong), ParameterError);
  EXPECT_THROW(match_samples(phases[0].positions, phases[1].positions, 0), ParameterError);
}

// A correspondence half of which a cycle partition's walk found (nearest at any distance, cut
// at the limit here) equals one searched for whole: spheres whose gap straddles the limit,
// and a lattice whose samples lie exactly at the limit and tie.
TEST(Track, GivenNearestSamplesGiveTheSameMatches) {
  auto check = [](const RowMatrix3d& a, const RowMatrix3d& b, double limit) {
    const SampleMatches whole = match_samples(a, b, limit);
    const std::vector<int> ab = nearest_points(a, b), ba = nearest_points(b, a);
    using Given = std::pair<const std::vector<int>*, const std::vector<int>*>;
    for (const auto& [forward, backward] :
         {Given{&ab, &ba}, Given{&ab, nullptr}, Given{nullptr, &ba}}) {
      const SampleMatches given = match_samples(a, b, limit, forward, backward);
      EXPECT_EQ(given.forward, whole.forward);
      EXPECT_EQ(given.backward, whole.backward);
    }
    const auto misses = std::count(whole.forward.begin(), whole.forward.end(), -1);
    EXPECT_GT(misses, 0);  // both kept and cut samples are exercised
    EXPECT_LT(misses, static_cast<long>(whole.forward.size()));
  };
  // Samples 4.9 and 5.1 mm out, and a lobe 35 mm away.
  PhaseLabels small = halves(0, 20), large = halves(1, 24.9);
  add_sphere(small, Eigen::Vector3d(60, 0, 0), 6, 300, [](const Eigen::Vector3d&) { return 0; });
  add_sphere(large, Eigen::Vector3d(0, 0, 0), 25.1, 500, [](const Eigen::Vector3d&) { return 0; });
  check(small.positions, large.positions, 5.0);
  // Each lattice point between two shifted ones 1 mm either side (a tie at exactly the limit,
  // 1 mm: d^2 = 1 exactly), and one far point.
  RowMatrix3d lattice(126, 3), shifted(125, 3);
  for (int i = 0; i < 125; ++i) {
    lattice.row(i) << (i % 5) * 2.0, (i / 5 % 5) * 2.0, (i / 25) * 2.0;
    shifted.row(i) = lattice.row(i) + Eigen::RowVector3d(1, 0, 0);
  }
  lattice.row(125) << 50, 50, 50;
  check(lattice, shifted, 1.0);
  const std::vector<int> wrong(3, 0);
  EXPECT_THROW(match_samples(lattice, shifted, 1.0, &wrong, nullptr), InternalError);
}

TEST(Track, RejectsInconsistentInput) {
  PhaseLabels p = halves(0, 20);
  p.area.pop_back();
  EXPECT_THROW(track({p}), ParameterError);
  TrackParams bad;
  bad.min_share = 0;
  EXPECT_THROW(track({halves(0, 20)}, bad), ParameterError);
}

// Labels that are identities already (a cycle partition's parts): every label keeps its own
// id whatever the links; a part one phase cannot hold (label 1 absorbed into 0 in phase 1)
// merges into its neighbour there and splits from it where it comes back, and nothing else
// is an event.
TEST(Track, LabelsThatAreIdsKeepThem) {
  std::vector<PhaseLabels> phases;
  phases.push_back(halves(0, 20));
  PhaseLabels held;  // part 1's half taken by part 0
  held.phase = 1;
  add_sphere(held, Eigen::Vector3d::Zero(), 20, 3000, [](const Eigen::Vector3d&) { return 0; });
  held.labels = 2;
  phases.push_back(held);
  phases.push_back(halves(2, 20));
  TrackParams params;
  params.labels_are_ids = true;
  params.closed_cycle = false;
  const Tracking t = track(phases, params);
  EXPECT_EQ(t.ids, 2);
  EXPECT_EQ(t.id[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(t.id[1], (std::vector<int>{0, -1}));  // no area: no id in that phase
  EXPECT_EQ(t.id[2], (std::vector<int>{0, 1}));
  ASSERT_EQ(t.events.size(), 2u);
  EXPECT_EQ(t.events[0].kind, TrackEventKind::Merge);
  EXPECT_EQ(t.events[0].phase, 1);
  EXPECT_EQ(t.events[0].to, (std::vector<int>{0}));
  EXPECT_EQ(t.events[1].kind, TrackEventKind::Split);
  EXPECT_EQ(t.events[1].phase, 2);
  EXPECT_EQ(t.events[1].from, (std::vector<int>{0}));
}

}  // namespace
}  // namespace rvmedial
