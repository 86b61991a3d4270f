// The timeline: a simulator's saved state restores bit for bit; the runner's history restores any
// step exactly (restoring k and simulating to k' gives what the original run had at k'); a branch
// with a new Kt equals a headless run of the scenario with that event; the memory budget.
#include "implab/history.h"

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "implab/run.h"
#include "implab/run_log.h"
#include "implab/sim_runner.h"
#include "test_support.h"

namespace implab {
namespace {

Scenario paperFor(double duration) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = duration;
  return sc;
}

std::string row(const Snapshot& s) {
  std::string out;
  appendCsvRow(&out, s);
  return out;
}

// Every field of the snapshot that a CSV row holds, and the joint state's bits.
void expectSameBits(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(row(a), row(b));
  EXPECT_EQ(std::memcmp(a.joints.q.data(), b.joints.q.data(), sizeof(double) * 2), 0);
  EXPECT_EQ(std::memcmp(a.joints.qd.data(), b.joints.qd.data(), sizeof(double) * 2), 0);
  EXPECT_EQ(a.step, b.step);
}

TEST(SimState, RestoreThenStepIsBitIdenticalToTheOriginal) {
  Scenario sc = paperFor(8);
  Simulator a(sc);
  for (int i = 0; i < 52000; ++i) a.step();  // in contact: filter and wall both active
  Perturbation p;
  p.active = true;
  p.anchor = Eigen::Vector2d(0.2, -0.05);
  a.setPerturbation(p);
  const SimState saved = a.save();
  EXPECT_TRUE(saved.exact);
  for (int i = 0; i < 3000; ++i) a.step();
  const Snapshot original = a.snapshot();

  // A different simulator (other scenario, other state) restored into the saved one.
  Scenario other = builtinScenario("circle");
  Simulator b(other);
  for (int i = 0; i < 123; ++i) b.step();
  b.restore(saved);
  EXPECT_EQ(b.snapshot().step, 52000);
  for (int i = 0; i < 3000; ++i) b.step();
  expectSameBits(b.snapshot(), original);
}

TEST(SimState, Box2DStateIsMarkedNotExact) {
  Scenario sc = paperFor(1);
  sc.sim.plant = PlantKind::kBox2D;
  Simulator s(sc);
  s.step();
  EXPECT_FALSE(s.save().exact);
}

TEST(History, KeepsKeyframesAtTheIntervalAndFindsTheOneBefore) {
  Simulator sim(paperFor(1));
  History h(100);
  h.start(sim.scenario(), Keyframe{0, sim.save(), {}});
  for (long k = 1; k <= 1000; ++k) {
    sim.step();
    if (h.wantsKeyframe(k)) h.addKeyframe(Keyframe{k, sim.save(), {}});
  }
  EXPECT_EQ(h.keyframeCount(), 11u);
  EXPECT_EQ(h.keyframeFor(0).k, 0);
  EXPECT_EQ(h.keyframeFor(99).k, 0);
  EXPECT_EQ(h.keyframeFor(100).k, 100);
  EXPECT_EQ(h.keyframeFor(555).k, 500);
  h.truncateAfter(420);
  EXPECT_EQ(h.keyframeCount(), 5u);
  EXPECT_EQ(h.keyframeFor(999).k, 400);
}

TEST(History, ThinsToItsBudgetAndStaysExact) {
  Simulator sim(paperFor(1));
  // The largest keyframe: once the energy account's 0.1 s passivity window is full (1000 steps).
  const size_t one = [] {
    Simulator full(paperFor(1));
    for (int k = 0; k < 1500; ++k) full.step();
    return Keyframe{1500, full.save(), {}}.bytes();
  }();
  History h(10, 20 * one);  // room for at least 20 keyframes
  h.start(sim.scenario(), Keyframe{0, sim.save(), {}});
  for (long k = 1; k <= 2000; ++k) {
    sim.step();
    if (h.wantsKeyframe(k)) h.addKeyframe(Keyframe{k, sim.save(), {}});
  }
  EXPECT_LE(h.bytes(), 20 * one + 4096);
  EXPECT_GE(h.keyframeCount(), 10u);
  EXPECT_GT(h.interval(), 10);
  EXPECT_EQ(h.keyframeFor(0).k, 0);
}

// The budget is in the heap's bytes: what the history counts is what the allocator hands out for
// it (glibc's own figure, mallinfo2: the bytes in use, headers included). Not under a sanitizer,
// whose allocator has other figures.
#define IMPLAB_SANITIZED 0
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)  // GCC
#undef IMPLAB_SANITIZED
#define IMPLAB_SANITIZED 1
#elif defined(__has_feature)  // Clang
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#undef IMPLAB_SANITIZED
#define IMPLAB_SANITIZED 1
#endif
#endif
#if defined(__GLIBC__) && __GLIBC_PREREQ(2, 33) && !IMPLAB_SANITIZED  // mallinfo2: glibc 2.33
TEST(History, CountsItsBytesAsTheHeapSpendsThem) {
  const auto heap = [] {
    const struct mallinfo2 m = mallinfo2();
    return double(m.uordblks + m.hblkhd);
  };
  Simulator sim(paperFor(10));
  for (int k = 0; k < 2000; ++k) sim.step();  // the passivity window full
  auto h = std::make_unique<History>(100);
  const double heap0 = heap();
  h->start(sim.scenario(), Keyframe{0, sim.save(), {}});
  const double bytes0 = double(h->bytes());
  for (long k = 1; k <= 50000; ++k) {  // 500 keyframes
    sim.step();
    if (h->wantsKeyframe(k)) h->addKeyframe(Keyframe{k, sim.save(), {}});
  }
  const double grown = heap() - heap0, counted = double(h->bytes());
  RecordProperty("heap_bytes", std::to_string(grown));
  RecordProperty("counted_bytes", std::to_string(counted));
  EXPECT_GT(counted - bytes0, 500 * 3000.0);  // the keyframes are there
  EXPECT_NEAR(counted, grown, 0.02 * grown)
      << "counted " << counted << " B, heap " << grown << " B";
}
#endif

// Runs the runner to step n at full speed, paused after.
void runTo(SimRunner& r, long n) {
  r.stepBy(n);
  r.sync();
  r.sync();
}

TEST(SimRunnerTimeline, SeekThenStepGivesTheOriginalStateBitForBit) {
  SimRunner r(paperFor(15), /*start_paused=*/true);
  runTo(r, 30000);
  Scenario soft = r.scenario();
  soft.impedance.kt = Eigen::Vector2d(45, 45);
  r.setScenario(soft);  // an event at k = 30000
  runTo(r, 25000);      // k = 55000, in contact
  const Snapshot at55 = r.latest();
  const Snapshot at53 = [&] {
    r.seek(53123);
    r.sync();
    r.sync();
    return r.latest();
  }();
  EXPECT_EQ(r.status().position_k, 53123);
  EXPECT_EQ(r.status().latest_k, 55000);
  EXPECT_TRUE(r.status().scrubbed());
  // Back before the event (restores a keyframe, re-simulates, re-applies the event), and forward
  // through the history by steps: what the run had.
  r.seek(12);
  r.sync();
  r.stepBy(53123 - 12);
  r.sync();
  r.sync();
  expectSameBits(r.latest(), at53);
  r.stepBy(55000 - 53123);
  r.sync();
  r.sync();
  expectSameBits(r.latest(), at55);
  EXPECT_FALSE(r.status().scrubbed());
  EXPECT_EQ(r.appliedScenario().impedance.kt(0), 45.0);
}

// Branching: at t = 6 s with Kt = 45, the continuation equals a headless run of the scenario with
// the event {"t": 6, "set": {"impedance.kt": 45}}: the runner's samples from the branch on are
// the CSV rows of runToEnd.
TEST(SimRunnerTimeline, BranchAtSixSecondsEqualsTheHeadlessRunWithThatEvent) {
  const Scenario sc = paperFor(7);
  SimRunner r(sc, /*start_paused=*/true);
  runTo(r, 70000);
  r.seek(60000);
  r.sync();
  r.drainSamples();
  Scenario soft = r.scenario();
  soft.impedance.kt = Eigen::Vector2d(45, 45);
  r.setScenario(soft);  // at a past time: a branch
  runTo(r, 10000);
  const RunnerFrame f = r.pull();
  EXPECT_EQ(f.branch_k, 60000);
  ASSERT_EQ(f.samples.size(), 1000u);
  std::string runner_rows;
  for (const RunnerSample& s : f.samples) runner_rows += row(s.main);

  const auto events =
      eventsFromJson(nlohmann::json::parse(R"([{"t": 6, "set": {"impedance.kt": 45}}])"), sc);
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  std::string headless_rows;
  opts.on_row = [&](const Snapshot& s) {
    if (s.step > 60000) headless_rows += row(s);
  };
  runToEnd(sim, opts);
  EXPECT_TRUE(runner_rows == headless_rows);
  EXPECT_EQ(runner_rows.size(), headless_rows.size());

  // The recorded timeline is that experiment.
  const Timeline tl = r.timeline();
  ASSERT_EQ(tl.events.size(), 1u);
  EXPECT_EQ(tl.events[0].step, 60000);
  EXPECT_EQ(tl.latest_k, 70000);
  const Experiment e = tl.experiment(70000);
  EXPECT_EQ(e.scenario.sim.duration, 7.0);
  // A duration as the user would write it: 587476 steps of 1e-4 s are 58.7476 s (the product in
  // floating point is 58.747600000000006), and it gives back exactly that many steps.
  const Experiment odd = tl.experiment(587476);
  EXPECT_EQ(odd.scenario.sim.duration, 58.7476);
  EXPECT_EQ(stepCount(odd.scenario.sim.duration, 1e-4), 587476);
}

TEST(SimRunnerTimeline, ResumingWhileScrubbedBackBranchesAndResetIsRecorded) {
  SimRunner r(paperFor(15), true);
  runTo(r, 2000);
  r.reset();
  runTo(r, 500);
  r.sync();
  Timeline tl = r.timeline();
  ASSERT_EQ(tl.events.size(), 1u);
  EXPECT_EQ(tl.events[0].kind, Event::Kind::kReset);
  EXPECT_EQ(tl.events[0].step, 2000);
  EXPECT_EQ(r.status().start_k, 2000);
  EXPECT_EQ(r.latest().step, 500);  // the simulator's own count restarted
  r.seek(0);                        // clamped to the reset
  r.sync();
  r.sync();
  EXPECT_EQ(r.status().position_k, 2000);
  const long gen = r.status().generation;
  r.setUnpaced(true);
  r.setPaused(false);
  r.setPaused(true);
  r.sync();
  r.sync();
  EXPECT_EQ(r.status().generation, gen + 1);
}

}  // namespace
}  // namespace implab
