// The shared start of runs that differ only in their contact parameters (core/src/batch/
// shared_prefix.h): which runs form a group, and where the shared part ends, against the
// Simulator's own record of the first contact.
#include "batch/shared_prefix.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "batch/lane_loader.h"
#include "batch/lane_metrics.h"
#include "implab/run.h"
#include "implab/scenario_io.h"
#include "implab/simulator.h"

namespace implab::batch {
namespace {

Scenario nearWall() {
  Scenario sc = builtinScenario("paper");
  sc.wall.x = 0.104;  // Xd reaches it at 0.2 s
  sc.sim.duration = 0.5;
  return sc;
}

std::vector<std::uint64_t> keyOf(const Scenario& sc) {
  auto a = std::make_unique<LaneArrays>();
  loadLane(*a, 0, sc);
  loadLaneMetrics(*a, 0, MetricsAccumulator(sc));
  return prefixKey(*a, 0, stepCount(sc.sim.duration, sc.sim.step));
}

TEST(SharedPrefix, RunsDifferingOnlyInContactParametersShareAKeyOthersDoNot) {
  const Scenario base = nearWall();
  const auto key = keyOf(base);
  for (const char* contact :
       {"impedance.kt", "impedance.dt", "impedance.mt", "wall.ke", "wall.be"}) {
    Scenario sc = base;
    setParameter(sc, contact, 3.0);
    EXPECT_EQ(keyOf(sc), key) << contact;
    if (findParameterKey(contact)->type != KeyType::kAxes) continue;
    setParameter(sc, contact, nlohmann::json::array({2.0, 7.0}));  // per axis
    EXPECT_EQ(keyOf(sc), key) << contact;
  }
  for (const char* other : {"control.kp", "control.kv", "arm.m2", "wall.x", "sim.step"}) {
    Scenario sc = base;
    const double v = getParameter(sc, *findParameterKey(other)).get<double>();
    setParameter(sc, other, v * 0.5);
    EXPECT_NE(keyOf(sc), key) << other;
  }
  Scenario longer = base;
  longer.sim.duration = 0.6;  // another step count
  EXPECT_NE(keyOf(longer), key);
}

// The first step whose sample depends on a contact parameter: the arm in contact, or Pd inside the
// wall (the predicted force Kt·Ke/(Kt+Ke)·δref is then no longer 0).
TEST(SharedPrefix, EndsJustBeforeTheContactParametersMatterAndIsTheSimulatorsRun) {
  const Scenario sc = nearWall();
  const long n = stepCount(sc.sim.duration, sc.sim.step);
  std::vector<Eigen::Vector2d> q;
  const SharedPrefix p = sharedPrefix(sc, n, true, [&](const LaneArrays& a, std::size_t lane) {
    q.emplace_back(a.at(kQ1, lane), a.at(kQ2, lane));
  });
  // The Simulator's first step in contact.
  Simulator sim(sc);
  std::vector<Eigen::Vector2d> sim_q;
  long first_contact = -1, pd_inside = -1;
  RunOptions opts;
  opts.sample = sc.sim.step;
  opts.on_row = [&](const Snapshot& s) {
    if (first_contact < 0 && s.contact) first_contact = s.step;
    if (pd_inside < 0 && s.pd(0) > sc.wall.x) pd_inside = s.step;  // the wall faces −X
    sim_q.push_back(s.joints.q);
  };
  runToEnd(sim, opts);
  ASSERT_GT(first_contact, 1000);  // about 0.2 s in
  ASSERT_GT(pd_inside, 1000);
  const long first_dependent = std::min(first_contact, pd_inside);
  // No shared sample depends on them; an RK4 stage reaches at most h ahead of its step, so the
  // stages can touch the wall at most a step or two before a sample does.
  EXPECT_LT(p.k, first_dependent);
  EXPECT_GE(p.k, first_dependent - 3);
  ASSERT_EQ(long(q.size()), p.k + 1);
  for (long k = 0; k <= p.k; ++k) ASSERT_EQ(q[size_t(k)], sim_q[size_t(k)]) << "k = " << k;
  EXPECT_EQ(p.lane[kK], double(p.k));
  EXPECT_EQ(p.lane[kMHasContact], 0.0);
}

TEST(SharedPrefix, ARunThatNeverTouchesTheWallSharesAllButItsLastStep) {
  Scenario sc = nearWall();
  sc.wall.enabled = false;
  const long n = stepCount(sc.sim.duration, sc.sim.step);
  EXPECT_EQ(sharedPrefix(sc, n, true, nullptr).k, n - 1);
}

TEST(SharedPrefix, ARunStartingInContactSharesNothing) {
  Scenario sc = nearWall();
  sc.wall.x = 0.099;  // Pd(0) = (0.1, 0) is inside the wall from the start
  const long n = stepCount(sc.sim.duration, sc.sim.step);
  EXPECT_EQ(sharedPrefix(sc, n, true, nullptr).k, 0);
}

// The cache counts a key's runs over every call: small groups in many chunks share too, once they
// reach kMinSharedRuns in all, and the start is computed once.
TEST(SharedPrefix, TheCacheSharesOnceAKeyHasHadEnoughRunsAndComputesOnce) {
  PrefixCache cache;
  int computed = 0;
  const auto compute = [&] {
    ++computed;
    SharedPrefix p;
    p.k = 42;
    return p;
  };
  const std::vector<std::uint64_t> key = {1, 2, 3};
  EXPECT_EQ(cache.get(key, kMinSharedRuns / 2, compute), nullptr);
  EXPECT_EQ(computed, 0);
  const auto p = cache.get(key, kMinSharedRuns - kMinSharedRuns / 2, compute);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->k, 42);
  EXPECT_EQ(cache.get(key, 1, compute), p);  // kept: the same start, not computed again
  EXPECT_EQ(computed, 1);
  // When full, a new key is shared only by a large enough group of its own call.
  for (std::uint64_t i = 0; i < PrefixCache::kMaxEntries; ++i) cache.get({100 + i}, 0, compute);
  EXPECT_EQ(cache.get({5000}, kMinSharedRuns - 1, compute), nullptr);
  EXPECT_EQ(cache.get({5000}, kMinSharedRuns - 1, compute), nullptr);  // not counted: no room
  EXPECT_NE(cache.get({5001}, kMinSharedRuns, compute), nullptr);
  EXPECT_EQ(computed, 2);
}

}  // namespace
}  // namespace implab::batch
