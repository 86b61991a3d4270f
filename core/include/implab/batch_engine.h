// The batch engine: many runs of the paper's loop advanced together, in structure-of-arrays lanes
// with SIMD across runs, for sweeps. Its results equal the single-run Simulator's within 1e-9 m and
// 1e-6 N at every sample, and are bit-identical whatever the number of threads or the lane a run
// lands in. Runs it cannot take (batchEligible() false) go through the Simulator instead.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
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
// Defensively, an invalid scenario comes back refused with validate()'s message and one that is
// not batchEligible runs through the Simulator (same samples, same metrics).
std::vector<RunMetrics> runBatch(const std::vector<Scenario>& runs);

// One sample of one run as the batch engine computed it: what the metrics read, and the joint
// state, the filter's e and the torque u (for comparing with the Simulator's Snapshot).
struct BatchSample {
  MetricSample metric;
  JointState joints;
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  // [m]
  Eigen::Vector2d u = Eigen::Vector2d::Zero();  // [N·m]
};

// Runs that differ only in their contact parameters (Mt, Dt, Kt, Ke, Be) are the same run, bit for
// bit, until the arm first touches the wall; the engine computes that start once per group and
// runs each member on from its last step (core/src/batch/shared_prefix.h). A PrefixCache keeps
// those starts across calls (a sweep's chunks, on any thread; thread-safe, bounded): without one,
// each call computes its own. The results are the same bits either way.
class PrefixCache;
std::shared_ptr<PrefixCache> makePrefixCache();

struct BatchOptions {
  // Called for every sample of every run (k = 0 .. n, the diverged one excluded), with the run's
  // index in `runs`; the samples of one run come in order, those of different runs interleave.
  std::function<void(std::size_t run, const BatchSample&)> on_sample;
  bool metrics = true;  // false: no MetricsAccumulator, only status and message are filled in
  PrefixCache* prefixes = nullptr;  // shared starts kept across calls (not with on_sample)
  // When set, the steps this call's runs took from shared starts instead of computing them are
  // added to it.
  long* shared_steps = nullptr;
  // When set, polled every 1024 steps: the call then returns soon with its runs partial (to be
  // dropped), as runToEnd does for one run.
  const std::atomic<bool>* cancel = nullptr;
};
std::vector<RunMetrics> runBatch(const std::vector<Scenario>& runs, const BatchOptions& opts);

// Runs advanced together (the lanes of one batch; a multiple of every SIMD width).
std::size_t batchLanes();
// The SIMD target the engine dispatches to on this CPU, e.g. "AVX3" or "AVX2".
std::string batchTarget();
// The SIMD targets this CPU supports among those compiled in, best first.
std::vector<std::string> batchTargetsAvailable();
// Restricts the dispatch to the named target (for tests comparing targets); "" restores the
// default. Returns false, changing nothing, when the target is not available. Not thread-safe.
bool forceBatchTarget(const std::string& name);

}  // namespace implab
