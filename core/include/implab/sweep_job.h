// A sweep running in the background (the GUI's sweep panel): runSweep on a thread of its own,
// whose rows a frame timer drains. Cancel stops the workers promptly; the destructor cancels and
// joins, so a job never outlives its owner.
#pragma once

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "implab/sweep.h"

namespace implab {

class SweepJob {
 public:
  // Starts at once. opts.on_row / on_progress / cancel are the job's own (any given are ignored).
  SweepJob(SweepSpec spec, SweepOptions opts);
  ~SweepJob();
  SweepJob(const SweepJob&) = delete;
  SweepJob& operator=(const SweepJob&) = delete;

  void cancel() { cancel_ = true; }
  std::vector<SweepRow> drain();  // the rows finished since the last call, in run order
  long done() const { return done_; }
  long total() const { return total_; }
  bool finished() const { return finished_; }
  bool cancelled() const { return cancel_; }
  std::string error() const;  // what stopped the sweep, if it failed
  const SweepSpec& spec() const { return spec_; }

 private:
  SweepSpec spec_;
  std::atomic<bool> cancel_{false}, finished_{false};
  std::atomic<long> done_{0}, total_{0};
  mutable std::mutex mtx_;
  std::vector<SweepRow> rows_;
  std::string error_;
  std::thread thread_;
};

}  // namespace implab
