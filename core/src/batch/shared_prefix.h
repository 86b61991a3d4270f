// Runs that differ only in their contact parameters share their start. Before the arm first touches
// the wall nothing in MODEL.md's loop reads the target impedance (Mt, Dt, Kt: f = 0 and e = ė = 0
// give ë = 0 whatever they are) or the wall's Ke and Be (the wall force is zero out of contact),
// and the metrics read them only through the predicted force, zero while Pd is outside the wall.
// So the runs of a Kt × Ke map are the same run, bit for bit, up to the step before the first
// step that touches the wall at any RK4 stage: the batch engine computes that prefix once and
// starts every run of the group from its last step. Internal to core.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "batch/lane_arrays.h"
#include "implab/batch_engine.h"
#include "implab/scenario.h"

namespace implab::batch {

// A group's start is shared from this many runs on: it is computed in lanes of its own, where one
// run costs a whole vector pair's step, about as much as 16 runs' share of a full one.
constexpr std::size_t kMinSharedRuns = 24;

// The lane of a run at step k, shared by its group.
struct SharedPrefix {
  long k = 0;                              // the last step shared; 0: nothing worth sharing
  std::array<double, kFieldCount> lane{};  // after evaluating step k and feeding its metrics
};

// The key of a run's group: the bits of every field loadLane and loadLaneMetrics set in the lane,
// but the contact parameters' (and the series stiffness Kt·Ke/(Kt+Ke) of the metrics), and the
// run's step count n.
std::vector<std::uint64_t> prefixKey(const LaneArrays& a, std::size_t lane, long n);

// Runs sc (valid and batchEligible, n steps) alone in lanes of its own as long as every step
// leaves it independent of the contact parameters: no RK4 stage and no sample in contact, e, ė
// and ë +0, the predicted force +0, nothing suspect; stops at k = n − 1 at the latest, so that
// every run still takes one step of its own. on_step(a, lane) sees each shared step's sample
// (k = 0 .. prefix.k) in the lanes, after its metrics were fed (when `metrics`).
// `cancel`, when set, is polled every 1024 steps: a cancelled call shares nothing (k = 0).
SharedPrefix sharedPrefix(const Scenario& sc, long n, bool metrics,
                          const std::function<void(const LaneArrays&, std::size_t)>& on_step,
                          const std::atomic<bool>* cancel = nullptr);

// Lane `lane`, loaded with its own run (loadLane and, with metrics, loadLaneMetrics), continues
// from the prefix: its state and its metrics' figures become the prefix's, and the next stepLanes
// advances it from step prefix.k.
void loadPrefix(LaneArrays& a, std::size_t lane, const SharedPrefix& prefix);

}  // namespace implab::batch

namespace implab {
// The shared starts of a sweep, by group key, computed once each (the first caller computes, the
// others wait for it) once the key's runs, counted over every call so far, reach kMinSharedRuns:
// a map whose groups are small in each chunk (Kp × Kt with 12 values of Kt, say) shares too. At
// most kMaxEntries keys are kept (about 1.5 KB each); a key beyond that is shared only within a
// call, as without a cache.
class PrefixCache {
 public:
  static constexpr std::size_t kMaxEntries = 256;
  // The prefix for key, whose group has `runs` runs in this call: the kept one, or compute() run
  // once; nullptr while the key has had fewer than kMinSharedRuns runs in all.
  std::shared_ptr<const batch::SharedPrefix> get(
      const std::vector<std::uint64_t>& key, std::size_t runs,
      const std::function<batch::SharedPrefix()>& compute);

 private:
  struct Entry;
  std::mutex mu_;
  std::map<std::vector<std::uint64_t>, std::shared_ptr<Entry>> entries_;
};
}  // namespace implab
