// The live policy (live_policy.h, live_ramp.h): how a parameter changed during a run travels to its
// new value. The expected values are the closed forms of the issue, written out here: a filter's
// step from a to b is b + (a − b) e^(−t/τ), a slew is a straight line at the rate that arrives at
// |Δ| / rate. Beside them: the loop really runs on the applied values (a second implementation,
// instant changes made by hand at every step, gives the same bytes); instant is what it was; a
// recorded experiment with ramps replays byte for byte; a seek or a branch in the middle of a ramp
// is exactly the straight run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "implab/event.h"
#include "implab/live_ramp.h"
#include "implab/run.h"
#include "implab/run_log.h"
#include "implab/sim_runner.h"
#include "test_support.h"

namespace implab {
namespace {

constexpr double kH = 1e-4;  // the paper's step [s]

Scenario paperFor(double duration) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = duration;
  return sc;
}

Scenario withFilter(Scenario sc, double tau) {
  sc.live.policy = LivePolicy::kFilter;
  sc.live.tau = tau;
  return sc;
}

std::vector<Event> eventsOf(const std::string& json, const Scenario& sc) {
  return eventsFromJson(nlohmann::json::parse(json), sc);
}

// The CSV of a headless run with events.
std::string csvOf(const Scenario& sc, const std::vector<Event>& events) {
  Simulator sim(sc);
  std::string csv(csvHeader());
  RunOptions opts;
  opts.events = &events;
  opts.on_row = [&](const Snapshot& s) { appendCsvRow(&csv, s); };
  runToEnd(sim, opts);
  return csv;
}

std::string row(const Snapshot& s) {
  std::string out;
  appendCsvRow(&out, s);
  return out;
}

void runTo(SimRunner& r, long n) {
  r.stepBy(n);
  r.sync();
  r.sync();
}

// The issue's test: Dt stepped from 2 to 200 at t = 2 s under filter, τ = 0.2 s. The applied Dt at
// every step j after the event is 200 + (2 − 200) e^(−j h / τ), to 1e-9 N·s/m.
TEST(LivePolicy, FilterStepInDtFollowsTheExponentialTo1e9) {
  Scenario sc = withFilter(paperFor(4.0), 0.2);
  sc.impedance.dt = Eigen::Vector2d(2, 2);
  const auto events = eventsOf(R"([{"t": 2, "set": {"impedance.dt": 200}}])", sc);
  constexpr long k0 = 20000;
  Simulator sim(sc);
  RunOptions opts;
  double worst = 0.0;
  long checked = 0;
  opts.events = &events;
  opts.on_step = [&](const Snapshot& s) {  // before the events at s.step: the values in force
    if (s.step >= k0) {
      const double t = double(s.step - k0) * kH;
      const double expected = 200.0 - 198.0 * std::exp(-t / 0.2);
      for (int axis = 0; axis < 2; ++axis)
        worst = std::max(worst, std::abs(sim.applied().impedance.dt(axis) - expected));
      ++checked;
    } else {
      EXPECT_EQ(sim.applied().impedance.dt(0), 2.0);
    }
    return true;
  };
  runToEnd(sim, opts);
  EXPECT_EQ(checked, 20001);
  EXPECT_LT(worst, 1e-9);
  // The target is what was set; 2 s = 10 τ after the step the value is within 198 e^−10 of it.
  EXPECT_EQ(sim.scenario().impedance.dt(0), 200.0);
  EXPECT_NEAR(sim.applied().impedance.dt(0), 200.0 - 198.0 * std::exp(-10.0), 1e-9);
  EXPECT_TRUE(sim.ramping());
}

// A second implementation of the same experiment: instant changes made by hand, one per step, to
// the closed form's values. It gives the same bytes: the loop runs on the applied values (the
// filter's e, the torque, the energy's dissipation in Dt), and on nothing else.
TEST(LivePolicy, FilterRunEqualsInstantChangesByHandAtEveryStep) {
  Scenario sc = withFilter(paperFor(7.0), 0.2);
  sc.impedance.dt = Eigen::Vector2d(2, 2);
  const std::string ramped =
      csvOf(sc, eventsOf(R"([{"t": 5.5, "set": {"impedance.dt": 200}}])", sc));

  Scenario by_hand = sc;
  by_hand.live = LiveParams{};  // instant
  Simulator sim(by_hand);
  std::string csv(csvHeader());
  constexpr long k0 = 55000, last = 70000;
  for (long k = 0;; ++k) {
    if (k >= k0) {  // the value in force at step k: its row and its step are computed with it
      const double t = double(k - k0) * kH;
      by_hand.impedance.dt.setConstant(200.0 + (2.0 - 200.0) * std::exp(-t / 0.2));
      sim.setScenario(by_hand);
    }
    if (k % 10 == 0) appendCsvRow(&csv, sim.snapshot());
    if (k == last) break;
    sim.step();
  }
  EXPECT_TRUE(csv == ramped);
  // And the ramp changed the run: an instant step to 200 gives other bytes.
  Scenario instant = sc;
  instant.live = LiveParams{};
  EXPECT_FALSE(csvOf(instant, eventsOf(R"([{"t": 5.5, "set": {"impedance.dt": 200}}])", sc)) ==
               ramped);
}

// Slew: a straight line at the rate, arriving at exactly |Δ| / rate (here 198 / 990 = 0.2 s =
// 2000 steps), and downward too (Kt 90 → 45 at 990 /s: 45 / 990 s, not a whole number of steps:
// it arrives at the first step at or after, 455).
TEST(LivePolicy, SlewIsALinearRampThatArrivesAtDeltaOverRate) {
  Scenario sc = paperFor(3.0);
  sc.impedance.dt = Eigen::Vector2d(2, 2);
  sc.live.policy = LivePolicy::kSlew;
  sc.live.rate = 990.0;
  const auto events =
      eventsOf(R"([{"step": 10000, "set": {"impedance.dt": 200, "impedance.kt": 45}}])", sc);
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  long dt_arrived = -1, kt_arrived = -1;
  opts.on_step = [&](const Snapshot& s) {
    if (s.step < 10000) return true;
    const long j = s.step - 10000;
    const double t = double(j) * kH;
    const double dt = sim.applied().impedance.dt(1), kt = sim.applied().impedance.kt(0);
    if (j < 2000) {
      EXPECT_NEAR(dt, 2.0 + 990.0 * t, 1e-9) << j;
      EXPECT_LT(dt, 200.0) << j;
    } else {
      EXPECT_EQ(dt, 200.0) << j;
    }
    if (dt == 200.0 && dt_arrived < 0) dt_arrived = j;
    if (j < 455) {
      EXPECT_NEAR(kt, 90.0 - 990.0 * t, 1e-9) << j;
    } else {
      EXPECT_EQ(kt, 45.0) << j;
    }
    if (kt == 45.0 && kt_arrived < 0) kt_arrived = j;
    return true;
  };
  runToEnd(sim, opts);
  EXPECT_EQ(dt_arrived, 2000);  // 0.2 s = |Δ| / rate
  EXPECT_EQ(kt_arrived, 455);   // ceil(45 / 990 / 1e-4) = ceil(454.5)
  EXPECT_FALSE(sim.ramping());
  EXPECT_DOUBLE_EQ(LiveRamps::duration(sc, applySet(sc, events[0])), 198.0 / 990.0);
}

// A new target during a ramp starts from the value then in force: Dt 2 → 200 at k0, then → 50 at
// k1 follows 50 + (p(k1) − 50) e^(−(k − k1) h / τ) with p(k1) the first ramp's value at k1.
TEST(LivePolicy, ANewTargetMidRampStartsFromTheValueInForce) {
  Scenario sc = withFilter(paperFor(2.0), 0.1);
  sc.impedance.dt = Eigen::Vector2d(2, 2);
  const auto events = eventsOf(R"([{"step": 1000, "set": {"impedance.dt": 200}},
                                   {"step": 1500, "set": {"impedance.dt": 50}},
                                   {"step": 4000, "set": {"live.policy": "instant"}}])",
                               sc);
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  const double p1 = 200.0 - 198.0 * std::exp(-500 * kH / 0.1);
  double worst = 0.0;
  opts.on_step = [&](const Snapshot& s) {
    const double dt = sim.applied().impedance.dt(0);
    if (s.step > 1500 && s.step <= 4000)
      worst = std::max(
          worst, std::abs(dt - (50.0 + (p1 - 50.0) * std::exp(-double(s.step - 1500) * kH / 0.1))));
    if (s.step > 4000) {
      EXPECT_EQ(dt, 50.0);  // instant: the target at once
    }
    return true;
  };
  runToEnd(sim, opts);
  EXPECT_LT(worst, 1e-9);
}

// The wall's parameters take the policy too (a moved wall slides to its place); switches and the
// arm stay instant. A reset ends every ramp.
TEST(LivePolicy, WallRampsSwitchesAreInstantAndResetEndsTheRamps) {
  Scenario sc = paperFor(1.0);
  sc.live.policy = LivePolicy::kSlew;
  sc.live.rate = 0.1;  // m/s for wall.x; N/m per second for Ke
  Simulator sim(sc);
  Scenario next = sc;
  next.wall.x = 0.21;   // from 0.2 m: 0.1 s
  next.wall.ke = 2500;  // from 2000 N/m: 5000 s
  next.wall.enabled = false;
  next.arm.m2 = 2.0;
  sim.setScenario(next);
  for (int i = 0; i < 500; ++i) sim.step();
  EXPECT_NEAR(sim.applied().wall.x, 0.2 + 0.1 * 500 * kH, 1e-12);
  EXPECT_NEAR(sim.applied().wall.ke, 2000 + 0.1 * 500 * kH, 1e-9);
  EXPECT_FALSE(sim.applied().wall.enabled);
  EXPECT_EQ(sim.applied().arm.m2, 2.0);
  EXPECT_TRUE(LiveRamps::takesPolicy("wall.x"));
  EXPECT_TRUE(LiveRamps::takesPolicy("impedance.kt"));
  for (const char* key : {"wall.enabled", "sim.plant", "arm.m2", "trajectory.x0", "live.tau"})
    EXPECT_FALSE(LiveRamps::takesPolicy(key)) << key;
  sim.reset();
  EXPECT_FALSE(sim.ramping());
  EXPECT_EQ(sim.applied().wall.x, 0.21);
  EXPECT_EQ(sim.applied().wall.ke, 2500.0);
}

// Instant is what it always was: live.policy absent, or instant with any rate and τ, give the same
// bytes, with events too; and a slew or filter scenario without events runs as instant.
TEST(LivePolicy, InstantAndRunsWithoutEventsAreUnchanged) {
  const Scenario paper = builtinScenario("paper");
  EXPECT_EQ(paper.live.policy, LivePolicy::kInstant);
  const std::string events = R"([{"t": 6, "set": {"impedance.kt": 45, "wall.x": 0.21}},
                                 {"t": 9, "set": {"control.kp": 4000}}])";
  const std::string plain = csvOf(paper, eventsOf(events, paper));
  Scenario odd = paper;
  odd.live.rate = 3.0;
  odd.live.tau = 7.0;
  EXPECT_TRUE(csvOf(odd, eventsOf(events, odd)) == plain);
  nlohmann::json j = scenarioToJson(paper);
  j.erase("live");  // a file written before live.* existed
  const Scenario old = scenarioFromJson(j);
  EXPECT_TRUE(csvOf(old, eventsOf(events, old)) == plain);
  // No events: no ramps, whatever the policy.
  Scenario filtered = withFilter(paperFor(15.0), 0.3);
  EXPECT_TRUE(csvOf(filtered, {}) == csvOf(paper, {}));
}

// A recorded experiment with ramps (slider moves through the runner, as the GUI makes them)
// replays byte for byte: headless from the timeline, and from its JSON record.
TEST(LivePolicy, ARecordedExperimentWithRampsReplaysByteForByte) {
  const Scenario sc = withFilter(paperFor(8.0), 0.3);
  SimRunner r(sc, /*start_paused=*/true);
  runTo(r, 52000);
  Scenario s = r.scenario();
  for (double dt : {40.0, 90.0, 150.0}) {  // a drag: three changes 50 steps apart
    s.impedance.dt.setConstant(dt);
    r.setScenario(s);
    runTo(r, 50);
  }
  s.wall.x = 0.205;
  r.setScenario(s);
  runTo(r, 60000 - 52150);
  const Timeline tl = r.timeline();
  ASSERT_EQ(tl.events.size(), 4u);
  std::string recorded(csvHeader());  // the runner's samples, from k = 0: the GUI's export
  for (const RunnerSample& x : r.pull().samples) recorded += row(x.main);

  const Experiment e = tl.experiment(60000);
  EXPECT_TRUE(csvOf(e.scenario, e.events) == recorded);
  // The JSON record: the scenario at t = 0 (its live.* included) and the events.
  nlohmann::json record;
  record["scenario"] = scenarioToJson(e.scenario);
  record["events"] = nlohmann::json::parse(eventsToJson(e.events).dump());
  record["run"] = nlohmann::json::object();
  const ExperimentSource src = experimentSourceFromJson(record);
  EXPECT_EQ(src.scenario.live.policy, LivePolicy::kFilter);
  EXPECT_EQ(src.scenario.live.tau, 0.3);
  EXPECT_TRUE(csvOf(src.scenario, eventsFromJson(src.events, src.scenario)) == recorded);
}

// The ramp is part of the saved state: a keyframe in the middle of a ramp restores it, so a seek
// there and stepping on gives the original run's bits, and a branch mid-ramp equals the headless
// run with both events.
TEST(LivePolicy, SeekAndBranchInTheMiddleOfARampEqualTheStraightRun) {
  const Scenario sc = withFilter(paperFor(7.0), 1.0);
  SimRunner r(sc, /*start_paused=*/true);
  runTo(r, 30000);
  Scenario s = r.scenario();
  s.impedance.dt.setConstant(200);
  s.wall.x = 0.205;
  r.setScenario(s);  // k = 30000; keyframes at 40000 and 50000 fall mid-ramp
  runTo(r, 25000);
  const Snapshot at55 = r.latest();
  r.seek(43210);
  r.sync();
  r.sync();
  const Snapshot at43 = r.latest();
  r.seek(31);  // before the keyframes: from k = 0, the event re-applied
  r.sync();
  r.stepBy(43210 - 31);
  r.sync();
  r.sync();
  EXPECT_EQ(row(r.latest()), row(at43));
  r.stepBy(55000 - 43210);
  r.sync();
  r.sync();
  EXPECT_EQ(row(r.latest()), row(at55));

  // A branch at 4.5 s, mid-ramp, with Kt = 45: the headless run with both events.
  r.seek(45000);
  r.sync();
  r.drainSamples();
  s = r.scenario();
  s.impedance.kt.setConstant(45);
  r.setScenario(s);
  runTo(r, 70000 - 45000);
  std::string branch;
  for (const RunnerSample& x : r.pull().samples) branch += row(x.main);
  const auto events = eventsOf(R"([{"step": 30000, "set": {"impedance.dt": 200, "wall.x": 0.205}},
                                   {"step": 45000, "set": {"impedance.kt": 45}}])",
                               sc);
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  std::string headless;
  opts.on_row = [&](const Snapshot& x) {
    if (x.step > 45000) headless += row(x);
  };
  runToEnd(sim, opts);
  EXPECT_EQ(branch.size(), headless.size());
  EXPECT_TRUE(branch == headless);
}

// A simulator's save() in the middle of a ramp, restored into another, steps on bit for bit.
TEST(LivePolicy, SaveAndRestoreMidRampIsBitIdentical) {
  Scenario sc = paperFor(3.0);
  sc.live.policy = LivePolicy::kSlew;
  sc.live.rate = 50.0;
  Simulator a(sc);
  for (int i = 0; i < 1000; ++i) a.step();
  Scenario next = sc;
  next.impedance.dt.setConstant(100);  // 2 s of ramp
  a.setScenario(next);
  for (int i = 0; i < 3000; ++i) a.step();
  const SimState st = a.save();
  Simulator b(sc);
  b.restore(st);
  EXPECT_EQ(b.applied().impedance.dt, a.applied().impedance.dt);
  for (int i = 0; i < 20000; ++i) {
    a.step();
    b.step();
  }
  EXPECT_EQ(row(a.snapshot()), row(b.snapshot()));
  EXPECT_EQ(a.applied().impedance.dt(0), 100.0);
}

}  // namespace
}  // namespace implab
