// The threaded runner: commands in order, pausing and single steps, the same physics as the
// headless Simulator, divergence reporting, the ghost. Timing checks use generous bounds: this
// is about pacing logic, not speed.
#include "implab/sim_runner.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "test_support.h"

namespace implab {
namespace {

using namespace std::chrono_literals;

Scenario paper() { return builtinScenario("paper"); }

TEST(SimRunner, PausedRunnerDoesNotAdvanceAndStepsOnceOnRequest) {
  SimRunner runner(paper(), /*start_paused=*/true);
  std::this_thread::sleep_for(50ms);
  runner.sync();
  EXPECT_EQ(runner.latest().step, 0);
  runner.stepOnce();
  runner.stepOnce();
  runner.sync();
  runner.sync();  // the second sync waits for a full wake, so the copy is published
  EXPECT_EQ(runner.status().steps, 2);
  EXPECT_TRUE(runner.status().paused);
}

TEST(SimRunner, FollowsTheWallClock) {
  SimRunner runner(paper());
  std::this_thread::sleep_for(300ms);
  const double t = runner.status().t;
  EXPECT_GT(t, 0.1);  // generous: a loaded CI machine may fall into slow motion
  EXPECT_LT(t, 0.5);  // but it never runs ahead of the wall clock
}

TEST(SimRunner, CommandsApplyInOrderAndNoneIsLost) {
  SimRunner runner(paper());
  Scenario sc = paper();
  for (int i = 1; i <= 500; ++i) {
    sc.impedance.kt = Eigen::Vector2d(i, i);
    runner.setScenario(sc);
  }
  runner.sync();
  runner.sync();
  EXPECT_EQ(runner.appliedScenario().impedance.kt(0), 500.0);
}

// A scenario file's event, once reached, is what the window's controls show and edit: scenario()
// holds it, the serial tells the window to show it, and a later change of another key keeps it.
TEST(SimRunner, AScheduledEventBecomesTheScenarioTheWindowEdits) {
  SimRunner runner(paper(), /*start_paused=*/true);
  Event e = Event::assign({{"impedance.kt", 900.0}});
  e.step = 10;
  runner.restart(paper(), {e});
  runner.sync();
  const long serial = runner.status().scenario_serial;
  runner.stepBy(20);
  runner.sync();
  runner.sync();
  EXPECT_EQ(runner.scenario().impedance.kt(0), 900.0);
  EXPECT_GT(runner.status().scenario_serial, serial);
  Scenario edited = runner.scenario();
  edited.impedance.dt = Eigen::Vector2d(7.0, 7.0);
  runner.setScenario(edited);
  runner.stepBy(1);
  runner.sync();
  runner.sync();
  EXPECT_EQ(runner.appliedScenario().impedance.kt(0), 900.0);
  EXPECT_EQ(runner.appliedScenario().impedance.dt(0), 7.0);
}

TEST(SimRunner, InvalidScenarioThrowsAndQueuesNothing) {
  SimRunner runner(paper(), true);
  Scenario bad = paper();
  bad.wall.ke = -1;
  EXPECT_THROW(runner.setScenario(bad), ScenarioError);
  runner.sync();
  runner.sync();
  EXPECT_EQ(runner.appliedScenario().wall.ke, 2000.0);
  EXPECT_EQ(runner.scenario().wall.ke, 2000.0);
}

TEST(SimRunner, UnpacedRunIsTheSameAsAHeadlessRun) {
  Scenario sc = paper();
  sc.sim.duration = 6.0;
  const auto rows = test::runRows(sc);
  SimRunner runner(sc, true);
  runner.setUnpaced(true);
  runner.setPaused(false);
  std::vector<RunnerSample> got;  // starts with the t = 0 sample, as rows does
  while (got.size() < rows.size()) {
    for (auto& s : runner.drainSamples()) got.push_back(s);
    std::this_thread::sleep_for(1ms);
  }
  runner.setPaused(true);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) {
      ASSERT_EQ(got[i - 1].main.step + 10, got[i].main.step);  // one per millisecond
    }
    std::string a, b;
    appendCsvRow(&a, rows[i]);
    appendCsvRow(&b, got[i].main);
    ASSERT_EQ(a, b) << "row " << i;
  }
}

TEST(SimRunner, DivergencePausesAndSaysWhy) {
  Scenario sc = paper();
  sc.impedance.mt = Eigen::Vector2d(1e-3, 1e-3);
  sc.wall.ke = 1e8;
  SimRunner runner(sc, true);
  runner.setUnpaced(true);
  runner.setPaused(false);
  for (int i = 0; i < 2000 && !runner.status().diverged; ++i) std::this_thread::sleep_for(5ms);
  const RunnerStatus st = runner.status();
  ASSERT_TRUE(st.diverged);
  EXPECT_TRUE(st.paused);
  EXPECT_NE(st.message.find("diverged at t = "), std::string::npos);
  runner.reset();
  runner.sync();
  runner.sync();
  EXPECT_FALSE(runner.status().diverged);
  EXPECT_EQ(runner.status().t, 0.0);
}

TEST(SimRunner, GhostRunsInLockstepWithoutTheFilter) {
  Scenario sc = paper();
  SimRunner runner(sc, true);
  for (int i = 0; i < 80000; ++i) runner.stepOnce();  // t = 8 s
  runner.setGhost(true);
  runner.sync();
  runner.sync();
  const auto ghost = runner.latestGhost();
  ASSERT_TRUE(ghost.has_value());
  EXPECT_EQ(ghost->step, runner.latest().step);
  // Without the filter the arm is pushed in by position control: tens of newtons against ~5 N.
  EXPECT_GT(ghost->f.norm(), 10 * runner.latest().f.norm());
  runner.setGhost(false);
  runner.sync();
  runner.sync();
  EXPECT_FALSE(runner.latestGhost().has_value());
}

TEST(SimRunner, SpeedIsClampedAndPauseToggles) {
  SimRunner runner(paper(), true);
  runner.setSpeed(1e6);
  runner.togglePause();
  runner.sync();
  runner.sync();
  EXPECT_EQ(runner.status().speed, SimRunner::kMaxSpeed);
  EXPECT_FALSE(runner.status().paused);
}

}  // namespace
}  // namespace implab
