#include "sequence/sequence.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "sequence/nearest_grid.hpp"

namespace rvmedial {

const char* to_string(TrackEventKind kind) {
  switch (kind) {
    case TrackEventKind::Split:
      return "split";
    case TrackEventKind::Merge:
      return "merge";
    case TrackEventKind::Appear:
      return "appear";
    case TrackEventKind::Vanish:
      return "vanish";
  }
  return "?";
}

namespace {

// Links between the labels of two phases: weight = area of a mapped onto b plus area of b
// mapped onto a; 0 = not linked.
struct Links {
  int na = 0, nb = 0;
  std::vector<double> weight;  // na x nb
  double& at(int a, int b) { return weight[static_cast<std::size_t>(a * nb + b)]; }
  double at(int a, int b) const { return weight[static_cast<std::size_t>(a * nb + b)]; }
};

std::vector<double> label_areas(const PhaseLabels& p) {
  std::vector<double> area(static_cast<std::size_t>(p.labels), 0.0);
  for (std::size_t i = 0; i < p.label.size(); ++i)
    if (p.label[i] >= 0) area[static_cast<std::size_t>(p.label[i])] += p.area[i];
  return area;
}

// `area_a`, `area_b`: the labels' region areas (label_areas); `m`: match_samples(a, b).
Links link(const PhaseLabels& a, const PhaseLabels& b, const std::vector<double>& area_a,
           const std::vector<double>& area_b, const SampleMatches& m, const TrackParams& params) {
  Links flow{a.labels, b.labels,
             std::vector<double>(static_cast<std::size_t>(a.labels * b.labels), 0.0)};
  Links ab = flow, ba = flow;  // ab: a's area mapped onto b; ba: b's onto a
  if (m.forward.size() != a.label.size() || m.backward.size() != b.label.size())
    throw ParameterError("tracking: the sample matches of phases " + std::to_string(a.phase) +
                         " and " + std::to_string(b.phase) + " do not fit their samples");
  const std::vector<int>&to_b = m.forward, &to_a = m.backward;
  for (std::size_t i = 0; i < to_b.size(); ++i)
    if (a.label[i] >= 0 && to_b[i] >= 0 && b.label[static_cast<std::size_t>(to_b[i])] >= 0)
      ab.at(a.label[i], b.label[static_cast<std::size_t>(to_b[i])]) += a.area[i];
  for (std::size_t j = 0; j < to_a.size(); ++j)
    if (b.label[j] >= 0 && to_a[j] >= 0 && a.label[static_cast<std::size_t>(to_a[j])] >= 0)
      ba.at(a.label[static_cast<std::size_t>(to_a[j])], b.label[j]) += b.area[j];
  auto share = [&](int i, int j) {
    const double sa = area_a[static_cast<std::size_t>(i)] > 0
                          ? ab.at(i, j) / area_a[static_cast<std::size_t>(i)]
                          : 0;
    const double sb = area_b[static_cast<std::size_t>(j)] > 0
                          ? ba.at(i, j) / area_b[static_cast<std::size_t>(j)]
                          : 0;
    return std::max(sa, sb);
  };
  Links out = flow;
  for (int i = 0; i < a.labels; ++i)
    for (int j = 0; j < b.labels; ++j)
      if (share(i, j) >= params.min_share) out.at(i, j) = ab.at(i, j) + ba.at(i, j);
  // Labels left alone: their best partner, if they map onto the other phase's labels by
  // min_share in total.
  for (int i = 0; i < a.labels; ++i) {
    int best = -1;
    double total = 0;
    bool linked = false;
    for (int j = 0; j < b.labels; ++j) {
      linked = linked || out.at(i, j) > 0;
      total += area_a[static_cast<std::size_t>(i)] > 0
                   ? ab.at(i, j) / area_a[static_cast<std::size_t>(i)]
                   : 0;
      if (ab.at(i, j) > 0 && (best < 0 || ab.at(i, j) > ab.at(i, best))) best = j;
    }
    if (!linked && best >= 0 && total >= params.min_share)
      out.at(i, best) = ab.at(i, best) + ba.at(i, best);
  }
  for (int j = 0; j < b.labels; ++j) {
    int best = -1;
    double total = 0;
    bool linked = false;
    for (int i = 0; i < a.labels; ++i) {
      linked = linked || out.at(i, j) > 0;
      total += area_b[static_cast<std::size_t>(j)] > 0
                   ? ba.at(i, j) / area_b[static_cast<std::size_t>(j)]
                   : 0;
      if (ba.at(i, j) > 0 && (best < 0 || ba.at(i, j) > ba.at(best, j))) best = i;
    }
    if (!linked && best >= 0 && total >= params.min_share)
      out.at(best, j) = ab.at(best, j) + ba.at(best, j);
  }
  return out;
}

int best_child(const Links& l, int a) {
  int best = -1;
  for (int b = 0; b < l.nb; ++b)
    if (l.at(a, b) > 0 && (best < 0 || l.at(a, b) > l.at(a, best))) best = b;
  return best;
}

int best_parent(const Links& l, int b) {
  int best = -1;
  for (int a = 0; a < l.na; ++a)
    if (l.at(a, b) > 0 && (best < 0 || l.at(a, b) > l.at(best, b))) best = a;
  return best;
}

// Events of one transition, given both sides' ids.
// `major`: whether a label's area is enough to be named in events.
std::vector<char> major(const std::vector<double>& area, double min_fraction) {
  double total = 0;
  for (double a : area) total += a;
  std::vector<char> out;
  for (double a : area) out.push_back(a > 0 && a >= min_fraction * total);
  return out;
}

void add_events(const Links& l, const std::vector<int>& id_a, const std::vector<int>& id_b,
                const std::vector<char>& major_a, const std::vector<char>& major_b, int phase,
                bool closing, std::vector<TrackEvent>& events) {
  for (int b = 0; b < l.nb; ++b) {
    if (!major_b[static_cast<std::size_t>(b)]) continue;
    std::vector<int> parents;
    for (int a = 0; a < l.na; ++a)
      if (l.at(a, b) > 0 && major_a[static_cast<std::size_t>(a)])
        parents.push_back(id_a[static_cast<std::size_t>(a)]);
    if (parents.empty())
      events.push_back(
          {phase, TrackEventKind::Appear, {}, {id_b[static_cast<std::size_t>(b)]}, closing});
    else if (parents.size() > 1)
      events.push_back(
          {phase, TrackEventKind::Merge, parents, {id_b[static_cast<std::size_t>(b)]}, closing});
  }
  for (int a = 0; a < l.na; ++a) {
    if (!major_a[static_cast<std::size_t>(a)]) continue;
    std::vector<int> children;
    for (int b = 0; b < l.nb; ++b)
      if (l.at(a, b) > 0 && major_b[static_cast<std::size_t>(b)])
        children.push_back(id_b[static_cast<std::size_t>(b)]);
    if (children.empty())
      events.push_back(
          {phase, TrackEventKind::Vanish, {id_a[static_cast<std::size_t>(a)]}, {}, closing});
    else if (children.size() > 1)
      events.push_back(
          {phase, TrackEventKind::Split, {id_a[static_cast<std::size_t>(a)]}, children, closing});
  }
}

// `near` (per point of `from`, its nearest point of `to` at any distance) cut at
// max_distance: the squared distance is NearestGrid's expression (its packets compute
// (x - qx)^2 + (y - qy)^2 + (z - qz)^2 per entry), compared as its bounded search compares,
// so a point is kept exactly when that search would have found it.
std::vector<int> within(const std::vector<int>& near, const RowMatrix3d& from,
                        const RowMatrix3d& to, double max_distance) {
  if (near.size() != static_cast<std::size_t>(from.rows()))
    throw InternalError("match_samples: a given correspondence does not fit its phase");
  const double best = max_distance * max_distance;
  std::vector<int> out(near.size(), -1);
  for (std::size_t i = 0; i < near.size(); ++i) {
    const int j = near[i];
    if (j < 0) continue;
    const auto a = static_cast<Eigen::Index>(i), b = static_cast<Eigen::Index>(j);
    const double dx = to(b, 0) - from(a, 0), dy = to(b, 1) - from(a, 1), dz = to(b, 2) - from(a, 2);
    if (!(dx * dx + dy * dy + dz * dz > best)) out[i] = j;
  }
  return out;
}

}  // namespace

std::vector<int> label_ids(const PhaseLabels& p) {
  const std::vector<double> area = label_areas(p);
  std::vector<int> ids(area.size(), -1);
  for (std::size_t l = 0; l < ids.size(); ++l)
    if (area[l] > 0) ids[l] = static_cast<int>(l);
  return ids;
}

SampleMatches match_samples(const RowMatrix3d& earlier, const RowMatrix3d& later,
                            double max_distance_mm, const std::vector<int>* earlier_nearest,
                            const std::vector<int>* later_nearest) {
  if (!(max_distance_mm > 0)) throw ParameterError("tracking distance must be > 0 mm");
  auto side = [&](const RowMatrix3d& from, const RowMatrix3d& to, const std::vector<int>* known) {
    return known && !known->empty() ? within(*known, from, to, max_distance_mm)
                                    : nearest_points(from, to, max_distance_mm);
  };
  return {side(earlier, later, earlier_nearest), side(later, earlier, later_nearest)};
}

Tracker::Tracker(const TrackParams& params) : params_(params) {
  if (!(params.max_distance_mm > 0) || !(params.min_share > 0 && params.min_share <= 1) ||
      !(params.min_event_area >= 0 && params.min_event_area < 1))
    throw ParameterError("tracking parameters out of range");
}

const std::vector<int>& Tracker::add(const PhaseLabels& p, const SampleMatches* with_last) {
  if (p.positions.rows() != static_cast<Eigen::Index>(p.label.size()) ||
      p.area.size() != p.label.size() ||
      std::any_of(p.label.begin(), p.label.end(), [&](int l) { return l < -1 || l >= p.labels; }))
    throw ParameterError("tracking: phase " + std::to_string(p.phase) + " has inconsistent arrays");
  auto seen = std::make_unique<Seen>(Seen{p, label_areas(p), {}});
  seen->named = major(seen->area, params_.min_event_area);
  auto fresh = [&](int label) {
    return seen->area[static_cast<std::size_t>(label)] > 0 ? out_.ids++ : -1;
  };
  std::vector<int> ids(static_cast<std::size_t>(p.labels), -1);
  if (params_.labels_are_ids) {
    ids = label_ids(p);
    for (int id : ids) out_.ids = std::max(out_.ids, id + 1);
  }
  if (!first_) {
    if (!params_.labels_are_ids)
      for (int l = 0; l < p.labels; ++l) ids[static_cast<std::size_t>(l)] = fresh(l);
    first_ = std::make_unique<Seen>(*seen);
  } else {
    const std::vector<int>& before = out_.id.back();
    const SampleMatches m =
        with_last ? SampleMatches{}
                  : match_samples(last_->labels.positions, p.positions, params_.max_distance_mm);
    const Links l =
        link(last_->labels, p, last_->area, seen->area, with_last ? *with_last : m, params_);
    for (int b = 0; b < l.nb && !params_.labels_are_ids; ++b) {
      const int a = best_parent(l, b);
      if (a >= 0 && best_child(l, a) == b && before[static_cast<std::size_t>(a)] >= 0)
        ids[static_cast<std::size_t>(b)] = before[static_cast<std::size_t>(a)];
      else
        ids[static_cast<std::size_t>(b)] = fresh(b);
    }
    add_events(l, before, ids, last_->named, seen->named, p.phase, false, out_.events);
  }
  last_ = std::move(seen);
  out_.id.push_back(std::move(ids));
  return out_.id.back();
}

Tracking Tracker::finish(const SampleMatches* last_to_first) {
  if (params_.closed_cycle && out_.id.size() >= 3) {
    const SampleMatches m = last_to_first
                                ? SampleMatches{}
                                : match_samples(last_->labels.positions, first_->labels.positions,
                                                params_.max_distance_mm);
    const Links l = link(last_->labels, first_->labels, last_->area, first_->area,
                         last_to_first ? *last_to_first : m, params_);
    const std::vector<int>&last = out_.id.back(), &first = out_.id.front();
    add_events(l, last, first, last_->named, first_->named, first_->labels.phase, true,
               out_.events);
    for (int a = 0; a < l.na; ++a) {
      const int b = best_child(l, a);
      if (b >= 0 && best_parent(l, b) == a && last[static_cast<std::size_t>(a)] >= 0 &&
          first[static_cast<std::size_t>(b)] >= 0)
        out_.cycle.emplace_back(last[static_cast<std::size_t>(a)],
                                first[static_cast<std::size_t>(b)]);
    }
  }
  return std::move(out_);
}

Tracking track(const std::vector<PhaseLabels>& phases, const TrackParams& params) {
  Tracker tracker(params);
  for (const PhaseLabels& p : phases) tracker.add(p);
  return tracker.finish();
}

}  // namespace rvmedial
