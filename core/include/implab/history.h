// The history of an experiment, for scrubbing and branching: keyframes (the simulator's full
// state every `interval` steps) plus the events (event.h). Any step k is restored exactly by
// restoring the last exact keyframe at or before k and re-simulating to k with the recorded
// events (SimRunner::seek does that on its thread).
//
// Memory budget: kBudgetBytes (200 MB), counted as the heap spends it (the blocks and their
// headers; 13.93 MB counted against 13.98 MB of heap for an hour of keyframes). A keyframe is
// about 4 KB, held in one block: the energy account keeps its passivity window (some 100 samples)
// in a ring of its own, and the scenario is shared by all the keyframes saved while it ran. At
// the default interval of 10,000 steps (1 s of sim time at h = 1e-4) an hour is 3,600 keyframes,
// about 14 MB; a restore re-simulates at most 10,000 steps (a few ms).
// Past the budget the history
// drops every other keyframe and doubles its interval: restores get slower, never inexact.
// Events are kept whole (a slider drag is some 60 events a second, about 100 bytes each).
#pragma once

#include <cstddef>
#include <deque>
#include <memory>
#include <vector>

#include "implab/event.h"
#include "implab/simulator.h"

namespace implab {

struct Keyframe {
  long k = 0;  // the experiment's step index: the state after step k, before the events at k
  SimState main;
  std::shared_ptr<const SimState> ghost;  // when the ghost ran
  size_t bytes() const;                   // without the scenarios, which keyframes share
};

class History {
 public:
  static constexpr long kDefaultInterval = 10000;     // steps between keyframes
  static constexpr size_t kBudgetBytes = 200u << 20;  // keyframes and events [bytes]

  explicit History(long interval = kDefaultInterval, size_t budget = kBudgetBytes);

  // A new experiment: its scenario at t = 0 and the keyframe at k = 0.
  void start(const Scenario& initial, Keyframe first);
  const Scenario& initial() const { return initial_; }

  bool wantsKeyframe(long k) const;
  void addKeyframe(Keyframe kf);  // k greater than every keyframe's; may thin to the budget
  void addEvent(const Event& e);  // e.step at or after every recorded event's
  // Forgets everything after step k (a branch): keyframes with k' > k, events with step > k.
  void truncateAfter(long k);

  // The last keyframe at or before k whose state restores exactly (the one at k = 0 always
  // does: it is the experiment's start, rebuilt from the initial scenario).
  const Keyframe& keyframeFor(long k) const;
  const std::vector<Event>& events() const { return events_; }
  // The events at step k, in order: [first, last).
  std::pair<size_t, size_t> eventsAt(long k) const;

  long interval() const { return interval_; }
  size_t keyframeCount() const { return keyframes_.size(); }
  size_t bytes() const { return bytes_ + events_.capacity() * sizeof(Event) + event_heap_; }

 private:
  void thin();

  long interval_;
  size_t budget_;
  Scenario initial_;
  size_t scenarioBytes(const Keyframe& kf) const;  // of the scenarios kf does not share
  std::deque<Keyframe> keyframes_;  // sorted by k, keyframes_[0].k == 0 (no reallocation spikes)
  std::vector<Event> events_;       // sorted by step
  size_t bytes_ = 0, event_heap_ = 0;
};

}  // namespace implab
