// Speed of the closed loop (Google Benchmark). Run: build/release/tests/bench/implab_bench
#include <benchmark/benchmark.h>

#include "implab/analytic_plant.h"
#include "implab/inverse_kinematics.h"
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

// The latency of the plant's step alone: each RK4 step (four dependent evaluations of the
// dynamics, in contact) starts from the state the last one gave, so nothing overlaps it. The
// Simulator's step has this chain inside it, and the sincos of the new angles after it.
void BM_PlantStepChain(benchmark::State& state) {
  Scenario sc = builtinScenario("paper");
  Simulator sim(sc);
  for (int i = 0; i < 60000; ++i) sim.step();  // pressing on the wall
  AnalyticPlant plant(sc.arm);
  plant.reset(sim.snapshot().joints);
  Environment env;
  env.setWall(sc.wall);
  const Eigen::Vector2d u = sim.snapshot().u;
  for (auto _ : state) {
    plant.advance(u, env, 1e-9);  // a tiny h keeps the arm where it is: in contact throughout
    benchmark::DoNotOptimize(plant.state());
  }
  state.counters["in_contact"] =
      plant.sense(env, forwardKinematics(sc.arm, plant.state().q), Eigen::Vector2d::Zero())
          .wall.in_contact;
}
BENCHMARK(BM_PlantStepChain);

// The latency of the sines and cosines of both joints (ArmTrig::of, one two-lane SLEEF call), each
// call's angles depending on the last one's result.
void BM_JointTrigChain(benchmark::State& state) {
  Eigen::Vector2d q(0.3, 0.7);
  for (auto _ : state) {
    const ArmTrig t = ArmTrig::of(q);
    q(0) += t.s1 * 1e-300;  // a dependency, not a change
    q(1) += t.c2 * 1e-300;
  }
  benchmark::DoNotOptimize(q);
}
BENCHMARK(BM_JointTrigChain);

// The latency of the reference's inverse kinematics (clamp, three atan2, J⁻¹ twice): each call's
// target moves by a vanishing amount of the last one's result, so the calls form one chain. In the
// step it runs from the filter's e and ė, beside the plant's chain, until the computed torque.
void BM_InverseKinematicsChain(benchmark::State& state) {
  const ArmParams arm;
  CartesianSample target;
  target.p = {0.5, 0.3};
  target.v = {0.1, 0.0};
  target.a = {0.0, 0.2};
  for (auto _ : state) {
    const JointReference ref = inverseKinematics(arm, target);
    target.p(0) += ref.qdd(0) * 1e-300;  // a dependency, not a change
  }
  benchmark::DoNotOptimize(target.p);
}
BENCHMARK(BM_InverseKinematicsChain);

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
  state.counters["ns_per_step"] = benchmark::Counter(
      150000 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_PaperRun15s(benchmark::State& state) { paperRun(state, "analytic"); }
BENCHMARK(BM_PaperRun15s)->Unit(benchmark::kMillisecond);
void BM_PaperRun15sBox2D(benchmark::State& state) { paperRun(state, "box2d"); }
BENCHMARK(BM_PaperRun15sBox2D)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace implab

BENCHMARK_MAIN();
