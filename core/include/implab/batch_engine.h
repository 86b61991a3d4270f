// The batch engine: many runs of the paper's loop advanced together, in structure-of-arrays lanes
// with SIMD across runs, for sweeps. Its results equal the single-run Simulator's within 1e-9 m and
// 1e-6 N at every sample, and are bit-identical whatever the number of threads or the lane a run
// lands in. Runs it cannot take (batchEligible() false) go through the Simulator instead.
#pragma once

#include <string>
#include <vector>

#include "implab/metrics.h"
#include "implab/scenario.h"

namespace implab {

// Whether the batch engine can run this (valid) scenario; when not, *why says what it lacks.
bool batchEligible(const Scenario& sc, std::string* why = nullptr);

// Runs every scenario (each valid and batchEligible) from t = 0 to its own sim.duration, with the
// same sequence of samples as runToEnd (k = 0 .. n), each fed to its own MetricsAccumulator.
// Single-threaded: the caller spreads calls over threads. Returns the metrics, in order.
std::vector<RunMetrics> runBatch(const std::vector<Scenario>& runs);

}  // namespace implab
