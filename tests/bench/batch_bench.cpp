// Throughput of the batch engine (Google Benchmark), single thread, in ns per run-step, beside the
// Simulator's step (step_bench.cpp). Run: build/release/tests/bench/implab_batch_bench
//
// The sweep of issue 9: 2,500 paper runs of 15 s (3.75e8 steps) in 5 s on 2 cores asks for about
// 25 ns per run-step per core, metrics included.
#include <benchmark/benchmark.h>

#include <cmath>

#include "implab/batch_engine.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/sweep.h"

namespace implab {
namespace {

// `count` paper runs on the sweep's grid (Kt from 10 to 1000 N/m, Ke from 100 to 1e5 N/m, log),
// `seconds` long; in_contact starts them at the wall, so every step is in contact.
std::vector<Scenario> paperRuns(int count, double seconds, bool in_contact) {
  std::vector<Scenario> runs;
  const int side = static_cast<int>(std::ceil(std::sqrt(double(count))));
  for (int i = 0; i < count; ++i) {
    Scenario sc = builtinScenario("paper");
    const double a = side > 1 ? double(i / side) / (side - 1) : 0.0;
    const double b = side > 1 ? double(i % side) / (side - 1) : 0.0;
    sc.impedance.kt.setConstant(10.0 * std::pow(100.0, a));
    sc.wall.ke = 100.0 * std::pow(1000.0, b);
    sc.sim.duration = seconds;
    if (in_contact) sc.trajectory.x0 = 0.2005, sc.trajectory.x1 = 0.25, sc.trajectory.y1 = -0.2;
    runs.push_back(sc);
  }
  return runs;
}

void batch(benchmark::State& state, bool in_contact, bool metrics) {
  const int count = static_cast<int>(state.range(0));
  const std::vector<Scenario> runs = paperRuns(count, in_contact ? 1.0 : 15.0, in_contact);
  long steps = 0;
  for (const Scenario& sc : runs)
    steps += static_cast<long>(std::ceil(sc.sim.duration / sc.sim.step));
  BatchOptions opts;
  opts.metrics = metrics;
  for (auto _ : state) {
    const std::vector<RunMetrics> m = runBatch(runs, opts);
    benchmark::DoNotOptimize(m.data());
  }
  state.counters["ns_per_run_step"] =
      benchmark::Counter(double(steps) * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(batchTarget() + ", " + std::to_string(batchLanes()) + " lanes");
}

void BM_BatchInContact(benchmark::State& s) { batch(s, true, true); }
// The same on the AVX2 target (where the CPU has AVX-512 too): the gain of the wider vectors.
void BM_BatchInContactAVX2(benchmark::State& s) {
  if (!forceBatchTarget("AVX2")) return s.SkipWithError("no AVX2 on this CPU");
  batch(s, true, true);
  forceBatchTarget("");
}
BENCHMARK(BM_BatchInContactAVX2)->Arg(64)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchInContact)->Arg(64)->Unit(benchmark::kMillisecond);
void BM_BatchInContactNoMetrics(benchmark::State& s) { batch(s, true, false); }
BENCHMARK(BM_BatchInContactNoMetrics)->Arg(64)->Unit(benchmark::kMillisecond);
// The sweep's own runs: 15 s from t = 0, free motion for the first 5 s, then contact.
void BM_BatchPaper15s(benchmark::State& s) { batch(s, false, true); }
BENCHMARK(BM_BatchPaper15s)->Arg(64)->Unit(benchmark::kMillisecond);

// The CLI's own path for the 50 × 50 sweep (`sweep --grid impedance.kt=log:10:1000:50 --grid
// wall.ke=log:100:100000:50`): runSweep on one thread (spec, chunks, scenarios, batch engine,
// metrics, rows in order), over the slice of runs [range(0), range(0) + range(1)) of its 2,500.
void BM_Sweep50x50Slice(benchmark::State& state) {
  SweepSpec spec;
  spec.base = builtinScenario("paper");
  spec.axes.push_back(parseGridSpec("impedance.kt=log:10:1000:50", spec.base));
  spec.axes.push_back(parseGridSpec("wall.ke=log:100:100000:50", spec.base));
  validateSweep(spec);
  SweepOptions opts;
  opts.jobs = 1;
  opts.begin = state.range(0);
  opts.end = state.range(0) + state.range(1);
  const long steps = state.range(1) * stepCount(spec.base.sim.duration, spec.base.sim.step);
  long rows = 0;
  opts.on_row = [&](const SweepRow& row) { rows += row.metrics.status == RunStatus::kOk; };
  for (auto _ : state) {
    runSweep(spec, opts);
    benchmark::DoNotOptimize(rows);
  }
  state.counters["ns_per_run_step"] =
      benchmark::Counter(double(steps) * double(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(batchTarget());
}
// 64 runs (one chunk) from the middle of the map: Kt ≈ 100 N/m, Ke from 100 to 1e5 N/m. The runs
// are on runSweep's worker thread: the CPU time is the process's.
BENCHMARK(BM_Sweep50x50Slice)
    ->Args({1225, 64})
    ->MeasureProcessCPUTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace implab

BENCHMARK_MAIN();
