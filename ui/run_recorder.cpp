#include "run_recorder.h"

namespace implab::ui {

bool RunRecorder::append(const RunnerSample& s) {
  const bool reset = !rows_.empty() && s.main.step <= rows_.back().step;
  if (reset) clear();
  rows_.push_back(s.main);
  ks_.push_back(s.k);
  while (rows_.size() > kMaxRows) {
    rows_.pop_front();
    ks_.pop_front();
  }
  return reset;
}

void RunRecorder::truncateAfter(long k) {
  while (!ks_.empty() && ks_.back() > k) {
    rows_.pop_back();
    ks_.pop_back();
  }
}

void RunRecorder::clear() {
  rows_.clear();
  ks_.clear();
}

}  // namespace implab::ui
