#include "batch/shared_prefix.h"

#include <cmath>
#include <cstring>
#include <memory>

#include "batch/lane_loader.h"
#include "batch/lane_metrics.h"
#include "implab/metrics.h"

namespace implab::batch {

namespace {
// What the contact parameters are: the lane's inputs that the loop reads only in contact.
bool isContactParameter(int f) {
  switch (f) {
    case kMt1:
    case kMt2:
    case kDt1:
    case kDt2:
    case kKt1:
    case kKt2:
    case kKe:
    case kBe:
    case kMKSeries: return true;
    default: return false;
  }
}

// A run's state and its metrics' figures: what loadPrefix copies (the parameters stay the run's).
bool isState(int f) { return (f >= kK && f <= kA2) || (f >= kMHasContact && f <= kMLastOutside); }

bool plusZero(double v) { return v == 0.0 && !std::signbit(v); }

// Whether the step that led to the sample now in the lane, and the sample's evaluation and
// metrics, read no contact parameter (shared_prefix.h).
bool independent(const LaneArrays& a, std::size_t lane) {
  if (a.at(kStageContact, lane) != 0.0 || a.at(kContact, lane) != 0.0 ||
      a.at(kSuspect, lane) != 0.0)
    return false;
  // The filter at rest and no force: ë = (f − Dt ė − Kt e) / Mt is +0 for every Mt > 0, Dt, Kt.
  for (Field f : {kE1, kE2, kEd1, kEd2, kEdd1, kEdd2, kF1, kF2})
    if (!plusZero(a.at(f, lane))) return false;
  // The predicted force k_series · max(0, −n·(Pd − p_w)) (lane_metrics.cpp): +0 for every finite
  // k_series while the max is +0.
  if (a.at(kMWall, lane) != 0.0) {
    const double dot = a.at(kMN1, lane) * (a.at(kPd1, lane) - a.at(kMPw1, lane)) +
                       a.at(kMN2, lane) * (a.at(kPd2, lane) - a.at(kMPw2, lane));
    if (0.0 < -dot) return false;
  }
  return true;
}
}  // namespace

std::vector<std::uint64_t> prefixKey(const LaneArrays& a, std::size_t lane, long n) {
  std::vector<std::uint64_t> key;
  key.reserve(kFieldCount + 1);
  for (int f = 0; f < kFieldCount; ++f) {
    if (isContactParameter(f)) continue;
    const double v = a.at(Field(f), lane);
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    key.push_back(bits);
  }
  key.push_back(static_cast<std::uint64_t>(n));
  return key;
}

SharedPrefix sharedPrefix(const Scenario& sc, long n, bool metrics,
                          const std::function<void(const LaneArrays&, std::size_t)>& on_step,
                          const std::atomic<bool>* cancel) {
  SharedPrefix prefix;
  const auto lanes = std::make_unique<LaneArrays>();  // 24 KB: not on the thread's stack
  LaneArrays& a = *lanes;
  padLanes(a, sc);  // lane 0 runs; the others are padding, as in the engine
  loadLane(a, 0, sc);
  if (metrics) loadLaneMetrics(a, 0, MetricsAccumulator(sc));
  for (long k = 0; k < n; ++k) {  // stepLanes evaluates step k (k = 0: the fresh lane)
    if (cancel && k % 1024 == 1023 && cancel->load(std::memory_order_relaxed)) return {};
    stepLanes(a);
    if (!independent(a, 0)) break;
    if (metrics) feedLaneMetrics(a);
    if (on_step) on_step(a, 0);
    prefix.k = k;
    for (int f = 0; f < kFieldCount; ++f)
      if (isState(f)) prefix.lane[std::size_t(f)] = a.at(Field(f), 0);
  }
  return prefix;
}

void loadPrefix(LaneArrays& a, std::size_t lane, const SharedPrefix& prefix) {
  for (int f = 0; f < kFieldCount; ++f)
    if (isState(f)) a.at(Field(f), lane) = prefix.lane[std::size_t(f)];
  a.at(kActive, lane) = 1.0;
  a.at(kFresh, lane) = 0.0;
}

}  // namespace implab::batch

namespace implab {

struct PrefixCache::Entry {
  std::size_t runs = 0;  // the key's runs over every call so far
  std::once_flag once;
  batch::SharedPrefix prefix;
};

std::shared_ptr<const batch::SharedPrefix> PrefixCache::get(
    const std::vector<std::uint64_t>& key, std::size_t runs,
    const std::function<batch::SharedPrefix()>& compute) {
  std::shared_ptr<Entry> e;
  {
    std::lock_guard lock(mu_);
    auto it = entries_.find(key);
    if (it == entries_.end() && entries_.size() < kMaxEntries)
      it = entries_.emplace(key, std::make_shared<Entry>()).first;
    if (it != entries_.end()) {
      e = it->second;
      e->runs += runs;
      if (e->runs < batch::kMinSharedRuns) return nullptr;
    } else {  // no room: this call's group alone
      if (runs < batch::kMinSharedRuns) return nullptr;
      e = std::make_shared<Entry>();
    }
  }
  std::call_once(e->once, [&] { e->prefix = compute(); });
  return {e, &e->prefix};  // aliasing: the entry stays alive while the prefix is used
}

std::shared_ptr<PrefixCache> makePrefixCache() { return std::make_shared<PrefixCache>(); }

}  // namespace implab
