#include "implab/run.h"

#include <cmath>
#include <sstream>

namespace implab {

long sampleStride(double sample, double step) {
  const double ratio = sample / step;
  const double stride = std::round(ratio);
  if (!std::isfinite(sample) || stride < 1.0 || std::abs(ratio - stride) > 1e-6 * stride) {
    std::ostringstream os;
    os << "--sample = " << sample << " s must be a positive whole multiple of sim.step = " << step
       << " s";
    throw ScenarioError("sample", os.str());
  }
  return static_cast<long>(stride);
}

long stepCount(double duration, double step) {
  return static_cast<long>(std::ceil(duration / step - 1e-9));
}

RunResult runToEnd(Simulator& sim, const RunOptions& opts) {
  const double h = sim.scenario().sim.step;
  const long stride = sampleStride(opts.sample, h);
  const long n = stepCount(sim.scenario().sim.duration, h);
  const long progress_every = std::max(1L, n / 100);
  RunResult r;
  auto emit = [&](const Snapshot& s) {
    if (opts.on_row) opts.on_row(s);
  };
  MetricsAccumulator acc(sim.scenario());
  acc.add(metricSample(sim.snapshot()));
  emit(sim.snapshot());
  for (long k = 1; k <= n; ++k) {
    const bool ok = sim.step();
    const Snapshot& s = sim.snapshot();
    if (!ok) {  // the diverged state is not written: the data stays finite up to there
      r.diverged = true;
      r.message = sim.statusMessage();
      break;
    }
    acc.add(metricSample(s));
    if (k % stride == 0 || k == n) emit(s);
    if (opts.cancel && k % 1024 == 0 && opts.cancel->load(std::memory_order_relaxed)) {
      r.cancelled = true;
      break;
    }
    if (opts.on_progress && k % progress_every == 0) opts.on_progress(double(k) / double(n));
  }
  r.steps = sim.snapshot().step;
  r.t_end = sim.snapshot().t;
  r.metrics = r.diverged ? acc.finish(RunStatus::kDiverged, r.message) : acc.finish();
  return r;
}

}  // namespace implab
