// The rows the desktop program keeps for export: the runner's samples (one per millisecond of sim
// time) of the current branch, with their step index k, bounded to the latest kMaxRows. A reset
// starts over (the export holds the run since it); a branch drops the rows after its step.
#pragma once

#include <deque>
#include <vector>

#include "implab/sim_runner.h"

namespace implab::ui {

class RunRecorder {
 public:
  static constexpr size_t kMaxRows = 180000;  // 3 min at one row per ms

  // Appends, in order; a sample whose simulator step went back is a reset: start over.
  // Returns true when that happened.
  bool append(const RunnerSample& s);
  void truncateAfter(long k);  // a branch at k
  void clear();

  const std::deque<Snapshot>& rows() const { return rows_; }
  long lastStep() const { return ks_.empty() ? 0 : ks_.back(); }  // k of the last row
  bool empty() const { return rows_.empty(); }

 private:
  std::deque<Snapshot> rows_;
  std::deque<long> ks_;  // the experiment's step index of each row
};

}  // namespace implab::ui
