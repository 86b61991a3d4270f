// Concurrency: while the simulation runs paced for 10 s, one thread changes every parameter at
// 1 kHz (and switches plants now and then), another drags the wall, pulls the end effector and
// storms pause, resume, single steps and resets, a third reads like the UI at 60 Hz. Afterwards the
// running scenario is the last one set, every command posted was applied, and nothing deadlocked
// (the whole test is bounded; a hang aborts with a message).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <future>
#include <thread>

#include "implab/scenario_io.h"
#include "implab/sim_runner.h"

namespace implab {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr auto kRunFor = 10s;
constexpr auto kDeadline = 60s;

Scenario variant(long i) {
  Scenario sc = builtinScenario("paper");
  const double s = std::sin(0.001 * double(i)), c = std::cos(0.0013 * double(i));
  sc.impedance.mt.setConstant(2.0 + s);
  sc.impedance.dt.setConstant(3.0 + 2.0 * c);
  sc.impedance.kt = Eigen::Vector2d(100 + 50 * s, 100 - 50 * c);
  sc.impedance.enabled = i % 7 != 0;
  sc.wall.ke = 2000 + 1000 * c;
  sc.wall.be = 0.5 + 0.5 * s;
  sc.wall.enabled = i % 11 != 0;
  sc.control.kp = 4000 + 1000 * s;
  sc.control.kv = 2000 + 500 * c;
  sc.arm.m2 = 1.0 + 0.2 * s;
  sc.sim.plant = (i / 1000) % 2 ? PlantKind::kBox2D : PlantKind::kAnalytic;
  sc.trajectory.y1 = -0.2 + 1e-7 * double(i % 1000);  // a mark of which one this is
  return sc;
}

TEST(Stress, EverythingAtOnceFromSeveralThreads) {
  auto body = std::async(std::launch::async, [] {
    SimRunner runner(builtinScenario("paper"));
    std::atomic<bool> stop{false};
    std::atomic<long> sets{0}, reads{0};
    Scenario last;
    std::thread setter([&] {
      auto next = Clock::now();
      for (long i = 1; !stop; ++i) {
        last = variant(i);
        runner.setScenario(last);
        ++sets;
        next += 1ms;
        std::this_thread::sleep_until(next);
      }
    });
    std::thread storm([&] {
      for (long i = 0; !stop; ++i) {
        Perturbation p;
        p.active = i % 3 == 0;
        p.anchor = Eigen::Vector2d(0.15 + 0.01 * std::sin(i * 0.1), 0.0);
        runner.setPerturbation(p);
        if (i % 50 == 0) runner.setPaused(true);
        if (i % 50 == 5) runner.stepOnce();
        if (i % 50 == 10) runner.setPaused(false);
        if (i % 400 == 0) runner.reset();
        if (i % 90 == 0) runner.setGhost(i % 180 == 0);
        if (i % 120 == 0) runner.setSpeed(0.5 + (i % 7));
        std::this_thread::sleep_for(2ms);
      }
    });
    std::thread reader([&] {
      while (!stop) {
        const Snapshot s = runner.latest();
        for (const RunnerSample& r : runner.drainSamples())
          if (!r.main.joints.q.allFinite())
            ADD_FAILURE() << "non-finite sample at t = " << r.main.t;
        if (!s.joints.q.allFinite() && !runner.status().diverged)
          ADD_FAILURE() << "non-finite state";
        runner.latestGhost();
        ++reads;
        std::this_thread::sleep_for(16ms);
      }
    });
    std::this_thread::sleep_for(kRunFor);
    stop = true;
    setter.join();
    storm.join();
    reader.join();
    runner.sync();
    runner.sync();
    EXPECT_EQ(scenarioToText(runner.appliedScenario()), scenarioToText(last));
    EXPECT_EQ(runner.commandsApplied(), runner.commandsPosted());
    EXPECT_GT(sets.load(), 5000);  // about 1 kHz for 10 s on a loaded machine
    EXPECT_GT(reads.load(), 100);
    std::printf("%ld scenario changes, %ld commands in all, %ld UI reads, t = %.3f s\n",
                sets.load(), runner.commandsApplied(), reads.load(), runner.status().t);
  });
  if (body.wait_for(kDeadline) != std::future_status::ready) {
    std::fprintf(stderr, "Stress test did not finish in 60 s: a deadlock\n");
    std::abort();
  }
  body.get();
}

}  // namespace
}  // namespace implab
