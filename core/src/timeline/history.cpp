#include "implab/history.h"

#include <algorithm>
#include <cassert>

namespace implab {

namespace {
size_t eventHeap(const Event& e) {
  size_t n = e.set.capacity() * sizeof(e.set[0]);
  for (const auto& [key, value] : e.set) n += key.capacity() + value.dump().size();
  return n;
}
}  // namespace

// What the heap spends on a block beside the bytes asked for: glibc malloc's 8-byte header, the
// size rounded up to 16 (about 16 bytes a block).
constexpr size_t kHeapBlockOverhead = 16;

size_t Keyframe::bytes() const {
  // The keyframe is a node of the history's deque (one block each, at this size) with a pointer
  // in the deque's map; the ghost's state is one make_shared block with its control block.
  static_assert(sizeof(Keyframe) > 512, "a deque node holds one keyframe");
  size_t n =
      sizeof(Keyframe) + kHeapBlockOverhead + sizeof(void*) + main.bytes() - sizeof(SimState);
  if (ghost) n += ghost->bytes() + 2 * sizeof(void*) + kHeapBlockOverhead;
  return n;
}

size_t History::scenarioBytes(const Keyframe& kf) const {
  // A scenario is counted with the first keyframe that holds it (they come in runs).
  const Keyframe* prev = keyframes_.empty() ? nullptr : &keyframes_.back();
  size_t n = 0;
  if (kf.main.scenario && (!prev || prev->main.scenario != kf.main.scenario))
    n += SimState::scenarioBytes(*kf.main.scenario);
  if (kf.ghost && kf.ghost->scenario &&
      (!prev || !prev->ghost || prev->ghost->scenario != kf.ghost->scenario))
    n += SimState::scenarioBytes(*kf.ghost->scenario);
  return n;
}

History::History(long interval, size_t budget)
    : interval_(std::max(1L, interval)), budget_(budget) {}

void History::start(const Scenario& initial, Keyframe first) {
  initial_ = initial;
  keyframes_.clear();
  events_.clear();
  bytes_ = event_heap_ = 0;
  first.k = 0;
  bytes_ += first.bytes() + scenarioBytes(first);
  keyframes_.push_back(std::move(first));
}

bool History::wantsKeyframe(long k) const {
  return k % interval_ == 0 && (keyframes_.empty() || k > keyframes_.back().k);
}

void History::addKeyframe(Keyframe kf) {
  assert(keyframes_.empty() || kf.k > keyframes_.back().k);
  bytes_ += kf.bytes() + scenarioBytes(kf);
  keyframes_.push_back(std::move(kf));
  if (bytes() > budget_) thin();
}

void History::addEvent(const Event& e) {
  assert(events_.empty() || e.step >= events_.back().step);
  event_heap_ += eventHeap(e);
  events_.push_back(e);
}

void History::truncateAfter(long k) {
  while (keyframes_.size() > 1 && keyframes_.back().k > k) {
    Keyframe last = std::move(keyframes_.back());
    keyframes_.pop_back();
    bytes_ -= last.bytes() + scenarioBytes(last);
  }
  while (!events_.empty() && events_.back().step > k) {
    event_heap_ -= eventHeap(events_.back());
    events_.pop_back();
  }
}

// Every other keyframe goes (the first stays), and new ones come half as often.
void History::thin() {
  std::deque<Keyframe> all;
  all.swap(keyframes_);
  bytes_ = 0;
  interval_ *= 2;
  for (Keyframe& kf : all) {
    if (kf.k != 0 && kf.k % interval_ != 0) continue;
    bytes_ += kf.bytes() + scenarioBytes(kf);
    keyframes_.push_back(std::move(kf));
  }
}

const Keyframe& History::keyframeFor(long k) const {
  auto it = std::upper_bound(keyframes_.begin(), keyframes_.end(), k,
                             [](long v, const Keyframe& kf) { return v < kf.k; });
  while (it != keyframes_.begin()) {
    --it;
    if (it->k == 0 || (it->main.exact && (!it->ghost || it->ghost->exact))) return *it;
  }
  return keyframes_.front();
}

std::pair<size_t, size_t> History::eventsAt(long k) const {
  auto lo = std::lower_bound(events_.begin(), events_.end(), k,
                             [](const Event& e, long v) { return e.step < v; });
  auto hi =
      std::upper_bound(lo, events_.end(), k, [](long v, const Event& e) { return v < e.step; });
  return {size_t(lo - events_.begin()), size_t(hi - events_.begin())};
}

}  // namespace implab
