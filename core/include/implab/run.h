// Runs a scenario from t = 0 to sim.duration at full speed, emitting a row every `sample` seconds
// (t = 0 and the final time included). Shared by the CLI, the GUI's export and the tests.
//
// With events (event.h), this is the headless replay of an experiment: event k is applied after
// row k is emitted, so step k + 1 sees it; a reset event emits the row of the reset state too.
// A run that diverges stops there, unless a reset is recorded at that very step (the desktop
// program's Reset after a divergence): the run then starts over from the reset, as it did.
// The metrics are those of the run since the last reset, each step's f_pred with the Kt, Ke and
// wall in force at that step (a live change, or its ramp, moves it from there).
// Rows fall on the simulator's own step grid (its step index a multiple of the row stride), as the
// SimRunner's samples do, so a replay's CSV equals the GUI's export of the same experiment.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "implab/event.h"
#include "implab/metrics.h"
#include "implab/run_log.h"
#include "implab/simulator.h"

namespace implab {

struct RunOptions {
  double sample = 1e-3;                              // row interval [s], a multiple of sim.step
  std::function<void(const Snapshot&)> on_row;       // each emitted row
  std::function<void(double fraction)> on_progress;  // now and then, 0..1
  // Every step's snapshot, from k = 0, before its row (comparisons, video frames); returning
  // false stops the run there (a cancelled export).
  std::function<bool(const Snapshot&)> on_step;
  const std::atomic<bool>* cancel = nullptr;   // polled every 1024 steps: stops the run
  const std::vector<Event>* events = nullptr;  // sorted by step (Experiment::events)
};

struct RunResult {
  bool diverged = false;
  bool cancelled = false;  // stopped by RunOptions::cancel: the metrics cover only a part
  bool stopped = false;    // on_step asked to stop
  std::string message;     // the divergence, when there is one
  long steps = 0;          // steps run, across resets
  long resets = 0;         // reset events applied
  double t_end = 0.0;      // the run's clock at the end [s]: since the last reset, if any
  RunMetrics metrics;      // status kOk or kDiverged (with the message)
};

// Steps between rows; throws ScenarioError unless sample is a positive multiple of the step.
long sampleStride(double sample, double step);
// Steps to cover the duration (the last step ends at or just past it; a duration that is a whole
// number of steps to within round-off, as k·h written by a record, gives exactly k).
long stepCount(double duration, double step);

RunResult runToEnd(Simulator& sim, const RunOptions& opts);

}  // namespace implab
