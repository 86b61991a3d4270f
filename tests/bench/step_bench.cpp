// Speed of the closed loop (Google Benchmark). Run: build/release/tests/bench/implab_bench
#include <benchmark/benchmark.h>

#include "implab/run.h"
#include "implab/scenario_io.h"

namespace implab {
namespace {

// One full step (sense, filter, IK, computed torque, plant, filter update) of the paper scenario,
// measured in contact, where the wall force is evaluated at every integrator stage.
void stepInContact(benchmark::State& state, const char* plant) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 1e5;
  setParameter(sc, "sim.plant", plant);
  Simulator sim(sc);
  for (int i = 0; i < 60000; ++i) sim.step();  // t = 6 s: pressing on the wall
  for (auto _ : state) {
    sim.step();
    benchmark::DoNotOptimize(sim.snapshot().u);
  }
  state.counters["sim_time_s"] = sim.snapshot().t;
}

void BM_StepAnalytic(benchmark::State& state) { stepInContact(state, "analytic"); }
BENCHMARK(BM_StepAnalytic);
void BM_StepBox2D(benchmark::State& state) { stepInContact(state, "box2d"); }
BENCHMARK(BM_StepBox2D);

// The whole 15 s paper run (150 000 steps), no output.
void paperRun(benchmark::State& state, const char* plant) {
  Scenario sc = builtinScenario("paper");
  setParameter(sc, "sim.plant", plant);
  for (auto _ : state) {
    Simulator sim(sc);
    RunOptions opts;
    const RunResult r = runToEnd(sim, opts);
    benchmark::DoNotOptimize(r.metrics.peak_force_n);
  }
}
void BM_PaperRun15s(benchmark::State& state) { paperRun(state, "analytic"); }
BENCHMARK(BM_PaperRun15s)->Unit(benchmark::kMillisecond);
void BM_PaperRun15sBox2D(benchmark::State& state) { paperRun(state, "box2d"); }
BENCHMARK(BM_PaperRun15sBox2D)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace implab

BENCHMARK_MAIN();
