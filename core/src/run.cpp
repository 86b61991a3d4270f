#include "implab/run.h"

#include <algorithm>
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
  const double ratio = duration / step;
  const double nearest = std::round(ratio);
  if (std::abs(ratio - nearest) <= 1e-9 * std::max(1.0, nearest)) return static_cast<long>(nearest);
  return static_cast<long>(std::ceil(ratio));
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
  auto stop = [&](const Snapshot& s) {
    r.stopped = opts.on_step && !opts.on_step(s);
    return r.stopped;
  };
  static const std::vector<Event> kNone;
  const std::vector<Event>& events = opts.events ? *opts.events : kNone;
  size_t next = 0;
  // The metrics follow the values in force (a live change of Kt, Ke or the wall moves the
  // predicted force from its step on, ramps included), and a reset starts them over: they describe
  // the run since the last reset, as the plots and the export do.
  bool params_changed = false;
  auto applyEventsAt = [&](long k) {  // after row k, before step k + 1
    for (; next < events.size() && events[next].step <= k; ++next) {
      applyEvent(sim, events[next]);
      if (events[next].kind == Event::Kind::kReset) {
        ++r.resets;
        acc = MetricsAccumulator(sim.applied());
        acc.add(metricSample(sim.snapshot()));
        emit(sim.snapshot());
      } else {
        params_changed = true;
      }
    }
  };
  acc.add(metricSample(sim.snapshot()));
  if (!stop(sim.snapshot())) {
    emit(sim.snapshot());
    applyEventsAt(0);
  }
  for (long k = 1; k <= n && !r.stopped; ++k) {
    const bool ok = sim.step();
    const Snapshot& s = sim.snapshot();
    r.steps = k;
    if (!ok) {  // the diverged state is not written: the data stays finite up to there
      // A reset recorded at this step (the desktop program's Reset after a divergence, which the
      // window records where the run stopped) starts the run over, as it did in the window.
      bool reset_here = false;
      for (size_t i = next; i < events.size() && events[i].step <= k; ++i)
        reset_here = reset_here || events[i].kind == Event::Kind::kReset;
      if (reset_here) {
        applyEventsAt(k);
        continue;
      }
      r.diverged = true;
      r.message = sim.statusMessage();
      break;
    }
    if (params_changed || sim.ramping()) {
      acc.setParameters(sim.applied());
      params_changed = sim.ramping();  // once more when the ramp arrives
    }
    acc.add(metricSample(s));
    if (stop(s)) break;
    if (s.step % stride == 0 || k == n) emit(s);
    applyEventsAt(k);
    if (opts.cancel && k % 1024 == 0 && opts.cancel->load(std::memory_order_relaxed)) {
      r.cancelled = true;
      break;
    }
    if (opts.on_progress && k % progress_every == 0) opts.on_progress(double(k) / double(n));
  }
  r.t_end = sim.snapshot().t;
  r.metrics = r.diverged ? acc.finish(RunStatus::kDiverged, r.message) : acc.finish();
  return r;
}

}  // namespace implab
