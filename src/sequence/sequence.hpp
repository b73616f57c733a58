// The sequence stage: follows the pieces (or sheets) of a cardiac cycle's phases over time by
// the overlap of the surface regions they generate, gives each one id across the cycle and
// names the events (DESIGN.md, "sequence + surface map"). See docs/sequence.md.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace rvmedial {

struct TrackParams {
  // Correspondence between two phases: each surface sample maps to the nearest sample of the
  // other phase, if that one is within this distance (farther: the sample maps nowhere, so a
  // lobe that bulges out has no predecessor). mm.
  double max_distance_mm = 5.0;
  // Two labels of consecutive phases are linked when at least this fraction of either one's
  // region area maps onto the other (area-weighted, in both directions). Fraction.
  double min_share = 0.5;
  // A label left without links whose area still maps, in total, by min_share onto labels of
  // the other phase (a piece spread over several smaller ones) is linked to the one it maps
  // onto most. One that mostly maps nowhere (a new lobe) stays unlinked: it appears.
  // Labels whose region is below this fraction of their phase's surface area (sheets of a
  // few faces, slivers between cuts) are followed like the others but named in no event:
  // their coming and going is noise, not anatomy. Fraction.
  double min_event_area = 0.005;
  // The last phase is matched to the first (a cardiac cycle is periodic); its events are
  // reported with `closing` set and do not renumber anything.
  bool closed_cycle = true;
  // The labels are identities over the phases already (the parts of a cycle-consistent
  // partition, sequence/cycle_partition.hpp): a label's id is the label itself, and the links
  // name only the events (a part one phase cannot hold merges into its neighbour there, and
  // splits from it where it comes back).
  bool labels_are_ids = false;
};

// One phase as the tracker sees it: its surface samples, each with a label (piece or sheet).
struct PhaseLabels {
  int phase = 0;             // the phase's index in the sequence (for naming events)
  RowMatrix3d positions;     // surface samples, mm
  std::vector<double> area;  // per sample, mm^2
  std::vector<int> label;    // per sample, -1 for none
  int labels = 0;            // labels are 0 .. labels-1
};

// The sample-by-sample correspondence of two phases, both ways: what labels are linked by.
// It depends on the samples only, so one serves every labelling of them (pieces and sheets).
struct SampleMatches {
  std::vector<int> forward;   // per sample of the earlier phase: the nearest sample of the
                              // later one within max_distance_mm, else -1
  std::vector<int> backward;  // per sample of the later phase: the nearest of the earlier one
};

// The ids a Tracker with labels_are_ids gives a phase's labels: each label with an area its
// own, -1 for a label without one (known before the phase is tracked).
std::vector<int> label_ids(const PhaseLabels& phase);

// Nearest samples (NearestGrid) on each side. Throws ParameterError for a distance <= 0.
// Either side may be given as found already at any distance (nearest_points: per sample of
// the earlier phase its nearest of the later one, `earlier_nearest`; the other way,
// `later_nearest`; null or empty: searched here): it is then only cut at max_distance_mm,
// with the distance computed as the search computes it, so the result is the same.
SampleMatches match_samples(const RowMatrix3d& earlier, const RowMatrix3d& later,
                            double max_distance_mm,
                            const std::vector<int>* earlier_nearest = nullptr,
                            const std::vector<int>* later_nearest = nullptr);

enum class TrackEventKind { Split, Merge, Appear, Vanish };
const char* to_string(TrackEventKind kind);

struct TrackEvent {
  int phase = 0;  // the phase in which the new state is seen (the later of the two)
  TrackEventKind kind = TrackEventKind::Appear;
  std::vector<int> from, to;  // tracked ids before (earlier phase) and after
  bool closing = false;       // between the last phase and the first
};

struct Tracking {
  std::vector<std::vector<int>> id;  // per phase (as given), per label: tracked id, -1 for a
                                     // label with no surface area (nothing to follow)
  int ids = 0;                       // ids are 0 .. ids-1
  std::vector<TrackEvent> events;    // in phase order, the closing ones last
  // Closing the cycle: pairs (id in the last phase, id in the first) that are each other's
  // best match, so a reader can join the ends of the same piece.
  std::vector<std::pair<int, int>> cycle;
};

// Persistence is the default and not an event: a label linked to one label of the next phase,
// which is linked to it alone, keeps its id. A label's id passes to its best-linked successor
// (largest mapped area) if it is that successor's best-linked predecessor too; every other
// label gets a new id. Throws ParameterError for parameters out of range or inconsistent
// arrays.
Tracking track(const std::vector<PhaseLabels>& phases, const TrackParams& params = {});

// The same, one phase at a time, so that a phase's ids are known as soon as it and the phases
// before it are: what track() does, in steps. Keeps copies of the first and the latest phase.
class Tracker {
 public:
  explicit Tracker(const TrackParams& params = {});  // ParameterError when out of range
  // Adds the next phase; returns its labels' tracked ids. `with_last`: match_samples() of the
  // phase added before and this one, if the caller has it (else it is computed here).
  const std::vector<int>& add(const PhaseLabels& phase, const SampleMatches* with_last = nullptr);
  // Closes the cycle (closing events are the last events) and returns everything.
  // `last_to_first`: match_samples() of the last phase and the first, if the caller has it.
  Tracking finish(const SampleMatches* last_to_first = nullptr);

 private:
  // A phase as kept between calls: its labels, their region areas and whether each is large
  // enough to be named in events.
  struct Seen {
    PhaseLabels labels;
    std::vector<double> area;
    std::vector<char> named;
  };
  TrackParams params_;
  Tracking out_;
  std::unique_ptr<Seen> first_, last_;
};

}  // namespace rvmedial
