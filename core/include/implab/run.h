// Runs a scenario from t = 0 to sim.duration at full speed, emitting a row every `sample` seconds
// (t = 0 and the final time included). Shared by the CLI, the GUI's export and the tests.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "implab/metrics.h"
#include "implab/run_log.h"
#include "implab/simulator.h"

namespace implab {

struct RunOptions {
  double sample = 1e-3;                              // row interval [s], a multiple of sim.step
  std::function<void(const Snapshot&)> on_row;       // each emitted row
  std::function<void(double fraction)> on_progress;  // now and then, 0..1
  const std::atomic<bool>* cancel = nullptr;         // polled every 1024 steps: stops the run
};

struct RunResult {
  bool diverged = false;
  bool cancelled = false;  // stopped by RunOptions::cancel: the metrics cover only a part
  std::string message;     // the divergence, when there is one
  long steps = 0;
  double t_end = 0.0;  // [s]
  RunMetrics metrics;  // status kOk or kDiverged (with the message)
};

// Steps between rows; throws ScenarioError unless sample is a positive multiple of the step.
long sampleStride(double sample, double step);
// Steps to cover the duration (the last step ends at or just past it).
long stepCount(double duration, double step);

RunResult runToEnd(Simulator& sim, const RunOptions& opts);

}  // namespace implab
