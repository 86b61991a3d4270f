// The batch engine against a second implementation, the single-run Simulator: every sample of
// every eligible built-in scenario and of an extremes grid (each numeric key at its minimum,
// middle and maximum) within 1e-9 m, 1e-9 rad and 1e-6 N, the same divergences with the same
// messages, the same metrics; and the same bits whatever the grouping, the order, the lane and the
// SIMD target (the lanes even give the Simulator's own bits: the same reproducible sin, cos and
// atan2 on both sides).
#include "implab/batch_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

#include "implab/run.h"
#include "implab/scenario_io.h"

namespace implab {
namespace {

constexpr double kTolM = 1e-9;    // positions [m]
constexpr double kTolRad = 1e-9;  // joint angles [rad]
constexpr double kTolN = 1e-6;    // forces [N]

// What the Simulator gives for one run: every sample (k = 0 .. n, the diverged one excluded).
struct Reference {
  std::vector<BatchSample> samples;
  RunMetrics metrics;
};

Reference simulate(const Scenario& sc) {
  Simulator sim(sc);
  Reference ref;
  MetricsAccumulator acc(sc);
  RunOptions opts;
  opts.sample = sc.sim.step;
  opts.on_row = [&](const Snapshot& s) {
    BatchSample b;
    b.metric = metricSample(s);
    b.joints = s.joints;
    b.e = s.e;
    b.u = s.u;
    ref.samples.push_back(b);
    acc.add(b.metric);
  };
  const RunResult r = runToEnd(sim, opts);
  ref.metrics = r.diverged ? acc.finish(RunStatus::kDiverged, r.message) : acc.finish();
  return ref;
}

bool sameBits(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::memcmp(a.data(), b.data(), 2 * sizeof(double)) == 0;
}
bool sameBits(const BatchSample& a, const BatchSample& b) {
  return sameBits(a.metric.x, b.metric.x) && sameBits(a.metric.pd, b.metric.pd) &&
         sameBits(a.metric.pr, b.metric.pr) && sameBits(a.metric.f, b.metric.f) &&
         sameBits(a.joints.q, b.joints.q) && sameBits(a.joints.qd, b.joints.qd) &&
         sameBits(a.e, b.e) && sameBits(a.u, b.u) &&
         std::memcmp(&a.metric.penetration, &b.metric.penetration, sizeof(double)) == 0 &&
         a.metric.contact == b.metric.contact && a.metric.out_of_reach == b.metric.out_of_reach;
}

double dist(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Runs the scenarios through the batch engine and compares them with the Simulator, sample by
// sample.
void expectMatchesSimulatorAll(const std::vector<Scenario>& runs, const std::string& what) {
  std::vector<std::vector<BatchSample>> got(runs.size());
  BatchOptions opts;
  opts.on_sample = [&](std::size_t run, const BatchSample& s) { got[run].push_back(s); };
  const std::vector<RunMetrics> metrics = runBatch(runs, opts);
  ASSERT_EQ(metrics.size(), runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Reference ref = simulate(runs[r]);
    SCOPED_TRACE(what + " run " + std::to_string(r) + " (" + runs[r].description + ")");
    ASSERT_EQ(got[r].size(), ref.samples.size())
        << metrics[r].message << " vs " << ref.metrics.message;
    double worst_m = 0.0, worst_rad = 0.0, worst_n = 0.0;
    long bitwise_different = 0;
    for (std::size_t k = 0; k < got[r].size(); ++k) {
      const BatchSample& b = got[r][k];
      const BatchSample& s = ref.samples[k];
      bitwise_different += !sameBits(b, s);
      ASSERT_EQ(b.metric.step, s.metric.step);
      ASSERT_EQ(b.metric.t, s.metric.t);
      worst_m = std::max({worst_m, dist(b.metric.x, s.metric.x), dist(b.metric.pd, s.metric.pd),
                          dist(b.metric.pr, s.metric.pr),
                          std::abs(b.metric.penetration - s.metric.penetration)});
      worst_rad = std::max(worst_rad, dist(b.joints.q, s.joints.q));
      worst_n = std::max(worst_n, dist(b.metric.f, s.metric.f));
      // Contact and the reach clamp are thresholds: they may only differ where the reference
      // sits on the threshold to within the tolerance.
      if (b.metric.contact != s.metric.contact) {
        EXPECT_LT(std::abs(s.metric.penetration), kTolM) << "contact differs at k = " << k;
      }
      if (b.metric.out_of_reach != s.metric.out_of_reach) {
        ADD_FAILURE() << "out_of_reach differs at k = " << k;
      }
    }
    EXPECT_LE(worst_m, kTolM);
    EXPECT_LE(worst_rad, kTolRad);
    EXPECT_LE(worst_n, kTolN);
    // Stronger than the tolerances: both use the same reproducible sin, cos and atan2 and the
    // same order of operations, so the lanes give the Simulator's own bits.
    EXPECT_EQ(bitwise_different, 0) << "samples not bit-identical to the Simulator's";
    // The metrics: status and message identical, numbers within the tolerances.
    const RunMetrics& m = metrics[r];
    const RunMetrics& e = ref.metrics;
    EXPECT_EQ(m.status, e.status);
    EXPECT_EQ(m.message, e.message);
    EXPECT_EQ(m.first_contact_s.has_value(), e.first_contact_s.has_value());
    if (m.first_contact_s && e.first_contact_s) {
      EXPECT_EQ(*m.first_contact_s, *e.first_contact_s);
    }
    EXPECT_NEAR(m.peak_force_n, e.peak_force_n, kTolN);
    EXPECT_NEAR(m.impact_peak_n, e.impact_peak_n, kTolN);
    EXPECT_NEAR(m.final_force_n, e.final_force_n, kTolN);
    EXPECT_NEAR(m.predicted_force_n, e.predicted_force_n, kTolN);
    EXPECT_NEAR(m.final_error_n, e.final_error_n, kTolN);
    EXPECT_NEAR(m.overshoot_n, e.overshoot_n, kTolN);
    EXPECT_EQ(m.settling_time_s.has_value(), e.settling_time_s.has_value());
    if (m.settling_time_s && e.settling_time_s) {
      EXPECT_NEAR(*m.settling_time_s, *e.settling_time_s, 1e-12);
    }
    EXPECT_EQ(m.contact_losses, e.contact_losses);
    EXPECT_NEAR(m.max_penetration_m, e.max_penetration_m, kTolM);
    EXPECT_NEAR(m.out_of_reach_s, e.out_of_reach_s, 1e-12);
    EXPECT_EQ(m.max_tracking_error_m.has_value(), e.max_tracking_error_m.has_value());
    if (m.max_tracking_error_m && e.max_tracking_error_m) {
      EXPECT_NEAR(*m.max_tracking_error_m, *e.max_tracking_error_m, kTolM);
    }
    // Stronger again: the lanes accumulate the metrics with add()'s own operations, in SIMD
    // (lane_metrics.cpp), so every figure has the accumulator's bits.
    for (const MetricColumn& c : metricColumns()) {
      const double x = *metricValue(m, c.name), y = *metricValue(e, c.name);
      EXPECT_TRUE(std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y)))
          << c.name << ": " << x << " vs " << y;
    }
  }
}

// In calls of 40 runs, so that the samples kept for comparing stay a few megabytes.
void expectMatchesSimulator(const std::vector<Scenario>& runs, const std::string& what) {
  for (std::size_t start = 0; start < runs.size(); start += 40) {
    const std::vector<Scenario> part(runs.begin() + long(start),
                                     runs.begin() + long(std::min(start + 40, runs.size())));
    expectMatchesSimulatorAll(part, what);
  }
}

// Short runs for the grids: at most 0.3 s and 3000 steps each (the tests also run under ASan).
Scenario shortened(Scenario sc, double seconds = 0.3) {
  sc.sim.duration = std::min({sc.sim.duration, seconds, 3000.0 * sc.sim.step});
  return sc;
}

bool runnable(const Scenario& sc) {
  try {
    validate(sc);
  } catch (const ScenarioError&) {
    return false;
  }
  return batchEligible(sc);
}

TEST(BatchEngine, EligibleBuiltinsMatchTheSimulatorAtEverySample) {
  std::vector<Scenario> runs;
  for (const BuiltinScenario& b : builtinScenarios()) {
    Scenario sc = builtinScenario(b.name);
    if (!batchEligible(sc)) continue;
    sc.description = b.name;
    sc.sim.duration = std::min(sc.sim.duration, 6.0);  // the paper's contact begins near 5 s
    runs.push_back(sc);
  }
  ASSERT_GE(runs.size(), 4u);  // paper, paper-no-impedance, paper-no-wall, circle
  expectMatchesSimulator(runs, "built-in");
}

// The grid of tests/reliability/numerical_faults_test.cpp, from several bases so that every
// trajectory kind and contact from the first step are covered.
std::vector<Scenario> extremesGrid() {
  std::vector<Scenario> bases;
  bases.push_back(builtinScenario("paper"));
  bases.push_back(builtinScenario("paper"));
  bases.back().trajectory.x0 = 0.195;  // at the wall: in contact within the short run
  bases.push_back(builtinScenario("circle"));
  bases.push_back(builtinScenario("paper"));
  bases.back().trajectory.kind = TrajectoryKind::kHold;
  bases.back().trajectory.x0 = 0.205;  // held inside the wall
  bases.push_back(builtinScenario("paper-no-wall"));
  bases.back().trajectory.kind = TrajectoryKind::kSegment;
  bases.back().trajectory.speed = 0.5;
  std::vector<Scenario> runs;
  for (std::size_t b = 0; b < bases.size(); ++b) {
    for (const ParamKey& k : parameterKeys()) {
      if (k.type != KeyType::kNumber && k.type != KeyType::kAxes) continue;
      for (double v : {k.min, 0.5 * (k.min + k.max), k.max}) {
        Scenario sc = bases[b];
        setParameter(sc, k.key, v);
        sc = shortened(sc);
        sc.description = "base " + std::to_string(b) + ", " + k.key + " = " + std::to_string(v);
        if (runnable(sc)) runs.push_back(sc);
      }
    }
  }
  return runs;
}

TEST(BatchEngine, ExtremesGridMatchesTheSimulatorAtEverySample) {
  const std::vector<Scenario> runs = extremesGrid();
  ASSERT_GT(runs.size(), 200u);
  expectMatchesSimulator(runs, "extremes");
}

TEST(BatchEngine, DivergenceStopsAtTheSimulatorsStepWithItsMessage) {
  // A 1 g target inertia without damping pressed on a stiff wall, with soft gains at h = 0.2 ms:
  // the loop runs away some 2000 steps in, at a different step for each Ke (measured: t = 0.40,
  // 0.41, 0.44 s); beside them a soft wall that stays finite and runs on after they stopped.
  std::vector<Scenario> runs;
  for (double ke : {1e6, 3e5, 1e5, 2e3}) {
    Scenario sc = builtinScenario("paper");
    sc.trajectory.x0 = 0.195;
    sc.impedance.mt.setConstant(1e-3);
    sc.impedance.dt.setConstant(0.0);
    sc.wall.ke = ke;
    sc.sim.step = 2e-4;
    sc.control.kp = 400, sc.control.kv = 40;
    sc.sim.duration = 0.5;
    sc.description = "Ke = " + std::to_string(ke) + ", Mt = 1e-3";
    runs.push_back(sc);
  }
  std::vector<long> samples(runs.size(), 0);
  BatchOptions opts;
  opts.on_sample = [&](std::size_t run, const BatchSample&) { ++samples[run]; };
  const std::vector<RunMetrics> m = runBatch(runs, opts);
  int diverged = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    diverged += m[i].status == RunStatus::kDiverged;
    if (m[i].status == RunStatus::kDiverged) {
      EXPECT_GT(samples[i], 1000) << m[i].message;
    }
  }
  ASSERT_EQ(diverged, 3) << "the runaway cases changed; pick others";
  EXPECT_EQ(m[3].status, RunStatus::kOk);
  expectMatchesSimulator(runs, "divergence");
}

// Bits of every sample of every run, for comparing groupings, orders and targets.
struct Bits {
  std::vector<std::uint64_t> hash;  // per run, over all samples
  std::vector<RunMetrics> metrics;
};
void mix(std::uint64_t* h, double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  *h = (*h ^ b) * 1099511628211ull;
}
Bits bitsOf(const std::vector<Scenario>& runs) {
  Bits bits;
  bits.hash.assign(runs.size(), 14695981039346656037ull);
  BatchOptions opts;
  opts.on_sample = [&](std::size_t run, const BatchSample& s) {
    std::uint64_t* h = &bits.hash[run];
    for (double v : {s.metric.t, s.metric.x(0), s.metric.x(1), s.metric.pr(0), s.metric.pr(1),
                     s.metric.f(0), s.metric.f(1), s.metric.penetration, s.joints.q(0),
                     s.joints.q(1), s.joints.qd(0), s.joints.qd(1), s.e(0), s.e(1), s.u(0), s.u(1)})
      mix(h, v);
  };
  bits.metrics = runBatch(runs, opts);
  return bits;
}

void expectSameBits(const RunMetrics& a, const RunMetrics& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  for (const MetricColumn& c : metricColumns()) {
    const double x = *metricValue(a, c.name), y = *metricValue(b, c.name);
    EXPECT_TRUE(std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y))) << c.name;
  }
}

// Runs of different lengths and kinds, more than one batch's worth, so that runs land in other
// lanes and next to other runs in every arrangement.
std::vector<Scenario> mixedRuns() {
  const std::vector<Scenario> grid = extremesGrid();
  std::vector<Scenario> runs;
  for (std::size_t i = 0; i < grid.size() && runs.size() < batchLanes() + 13; i += 3)
    runs.push_back(shortened(grid[i], 0.05 + 0.01 * double(runs.size() % 7)));
  return runs;
}

TEST(BatchEngine, SameBitsForAnyOrderGroupingAndLane) {
  const std::vector<Scenario> runs = mixedRuns();
  const Bits all = bitsOf(runs);
  // Reversed order.
  std::vector<Scenario> reversed(runs.rbegin(), runs.rend());
  const Bits rev = bitsOf(reversed);
  // One at a time (each alone in a padded batch), and in groups of 5.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].description);
    const std::size_t j = runs.size() - 1 - i;
    EXPECT_EQ(all.hash[i], rev.hash[j]);
    expectSameBits(all.metrics[i], rev.metrics[j]);
    if (i % 4 == 0) {  // the single runs are the slow part: a quarter of them
      const Bits one = bitsOf({runs[i]});
      EXPECT_EQ(all.hash[i], one.hash[0]);
      expectSameBits(all.metrics[i], one.metrics[0]);
    }
  }
  for (std::size_t start = 0; start < runs.size(); start += 5) {
    const std::vector<Scenario> group(runs.begin() + long(start),
                                      runs.begin() + long(std::min(start + 5, runs.size())));
    const Bits g = bitsOf(group);
    for (std::size_t i = 0; i < group.size(); ++i) EXPECT_EQ(g.hash[i], all.hash[start + i]);
  }
  // The same run twice in one call: the same bits.
  const Bits twice = bitsOf({runs[3], runs[3]});
  EXPECT_EQ(twice.hash[0], twice.hash[1]);
}

TEST(BatchEngine, SameBitsOnEverySimdTarget) {
  const std::vector<std::string> targets = batchTargetsAvailable();
  ASSERT_FALSE(targets.empty());
  const std::string best = batchTarget();
  EXPECT_EQ(best, targets.front());
  const std::vector<Scenario> runs = mixedRuns();
  const Bits reference = bitsOf(runs);
  std::printf("batch engine targets:");
  for (const std::string& t : targets) std::printf(" %s", t.c_str());
  std::printf(" (default %s)\n", best.c_str());
  for (const std::string& t : targets) {
    SCOPED_TRACE(t);
    ASSERT_TRUE(forceBatchTarget(t));
    EXPECT_EQ(batchTarget(), t);
    const Bits b = bitsOf(runs);
    // SLEEF's deterministic functions and no contracted FMA: every target gives the same bits.
    for (std::size_t i = 0; i < runs.size(); ++i) {
      EXPECT_EQ(b.hash[i], reference.hash[i]) << runs[i].description;
      expectSameBits(b.metrics[i], reference.metrics[i]);
    }
  }
  EXPECT_TRUE(forceBatchTarget(""));
  EXPECT_EQ(batchTarget(), best);
  EXPECT_FALSE(forceBatchTarget("NO_SUCH_TARGET"));
}

TEST(BatchEngine, EveryTargetMatchesTheSimulator) {
  std::vector<Scenario> runs = mixedRuns();
  runs.resize(12);
  for (const std::string& t : batchTargetsAvailable()) {
    ASSERT_TRUE(forceBatchTarget(t));
    expectMatchesSimulator(runs, t);
  }
  forceBatchTarget("");
}

TEST(BatchEngine, EligibilityNamesWhatIsMissing) {
  std::string why;
  EXPECT_TRUE(batchEligible(builtinScenario("paper"), &why));
  Scenario sc = builtinScenario("paper");
  sc.sim.plant = PlantKind::kBox2D;
  EXPECT_FALSE(batchEligible(sc, &why));
  EXPECT_NE(why.find("sim.plant"), std::string::npos) << why;
  sc.wall.rigid = true;
  EXPECT_FALSE(batchEligible(sc, &why));
  sc = builtinScenario("waypoints-wall");
  EXPECT_FALSE(batchEligible(sc, &why));
  EXPECT_NE(why.find("waypoints"), std::string::npos) << why;
}

TEST(BatchEngine, IneligibleRunsGoThroughTheSimulatorAndInvalidOnesAreRefused) {
  Scenario waypoints = shortened(builtinScenario("waypoints-wall"), 0.2);
  Scenario box2d = shortened(builtinScenario("paper"), 0.2);
  box2d.sim.plant = PlantKind::kBox2D;
  Scenario invalid = builtinScenario("paper");
  invalid.sim.step = 1e-3;  // the sampled inner loop's spectral radius is 1: refused
  const Scenario paper = shortened(builtinScenario("paper"), 0.2);
  const std::vector<Scenario> runs = {waypoints, invalid, paper, box2d};
  const std::vector<RunMetrics> m = runBatch(runs);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[1].status, RunStatus::kRefused);
  EXPECT_NE(m[1].message.find("sim.step"), std::string::npos) << m[1].message;
  for (std::size_t i : {0u, 2u, 3u}) {
    SCOPED_TRACE(i);
    expectSameBits(m[i], simulate(runs[i]).metrics);
  }
}

TEST(BatchEngine, EmptyAndShortRuns) {
  EXPECT_TRUE(runBatch({}).empty());
  // 2.5 steps long: runToEnd's ceil gives n = 3 steps, samples k = 0 .. 3.
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 2.5 * sc.sim.step;
  long samples = 0;
  BatchOptions opts;
  opts.on_sample = [&](std::size_t, const BatchSample& s) {
    EXPECT_EQ(s.metric.step, samples);
    ++samples;
  };
  const std::vector<RunMetrics> m = runBatch({sc}, opts);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].status, RunStatus::kOk);
  EXPECT_EQ(samples, 4);
  // No sample reaches t = 0.5 s: the tracking error is empty in the lanes as in the accumulator.
  EXPECT_FALSE(m[0].max_tracking_error_m.has_value());
  expectSameBits(m[0], simulate(sc).metrics);
}

// Runs that differ only in Mt, Dt, Kt, Ke and Be: one group, enough runs to share its start
// (shared_prefix.h). The wall at X = 0.104 m: Xd reaches it at 0.2 s.
std::vector<Scenario> contactGroup(std::size_t count) {
  std::vector<Scenario> runs;
  for (std::size_t i = 0; i < count; ++i) {
    Scenario sc = builtinScenario("paper");
    sc.wall.x = 0.104;
    sc.sim.duration = 0.6;
    setParameter(sc, "impedance.kt", 10.0 * double(1 + i % 5) * double(1 + i % 3));
    setParameter(sc, "impedance.dt", 1.0 + double(i % 4));
    setParameter(sc, "impedance.mt", 1.0 + 0.5 * double(i % 3));
    sc.wall.ke = 500.0 * double(1 + i % 7);
    sc.wall.be = 0.1 * double(i % 2);
    sc.description = "contact group run " + std::to_string(i);
    runs.push_back(sc);
  }
  return runs;
}

// The shared start is the Simulator's own run: every sample of every member, before and after the
// fork, has the Simulator's bits, and so have the metrics.
TEST(BatchEngine, RunsSharingTheirStartMatchTheSimulatorAtEverySample) {
  const std::vector<Scenario> runs = contactGroup(30);
  expectMatchesSimulatorAll(runs, "contact group");
  // And the start was shared: Pd reaches the wall at 0.2 s, about 2000 steps in.
  long shared = 0;
  BatchOptions opts;
  opts.shared_steps = &shared;
  runBatch(runs, opts);
  EXPECT_GE(shared, 30 * 1990);
  EXPECT_LE(shared, 30 * 2000);
}

// An RK4 stage can touch the wall where no sample does: at a turning point just short of the wall,
// the stages between two samples reach past them. Such a step reads Ke, so the runs of a group
// must not share it. Pd on a circle whose far point grazes the wall; the wall just beyond the
// farthest sample of the free run, by less than the sag of the path between two samples. Without
// metrics (whose predicted force would end the sharing as Pd reaches the wall), only the contact
// itself ends it.
TEST(BatchEngine, AStageTouchingTheWallBetweenSamplesEndsTheSharedStart) {
  Scenario base = builtinScenario("paper");
  base.trajectory.kind = TrajectoryKind::kCircle;
  base.trajectory.cx = 0.2, base.trajectory.cy = -0.1, base.trajectory.radius = 0.05;
  base.trajectory.period = 2.0, base.trajectory.phase_deg = -90.0;  // farthest X at t = 0.5 s
  base.sim.duration = 0.6;
  base.wall.x = 1.0;  // far: the free run
  std::vector<double> free_x;
  const Reference free_run = simulate(base);
  double x_max = -1e300;
  for (const BatchSample& s : free_run.samples) x_max = std::max(x_max, s.metric.x(0));
  int stage_only = 0;  // offsets where a stage touched and no sample did
  for (double offset : {1e-12, 3e-12, 1e-11, 3e-11, 1e-10, 3e-10}) {
    std::vector<Scenario> runs;
    for (int i = 0; i < 24; ++i) {
      Scenario sc = base;
      sc.wall.x = x_max + offset;
      sc.wall.ke = 1e4 * (1 + i);
      runs.push_back(sc);
    }
    std::vector<std::vector<BatchSample>> got(runs.size());
    BatchOptions opts;
    opts.metrics = false;
    opts.on_sample = [&](std::size_t run, const BatchSample& s) { got[run].push_back(s); };
    runBatch(runs, opts);
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const Reference ref = simulate(runs[r]);
      ASSERT_EQ(got[r].size(), ref.samples.size());
      long different = 0;
      for (std::size_t k = 0; k < ref.samples.size(); ++k)
        different += !sameBits(got[r][k], ref.samples[k]);
      EXPECT_EQ(different, 0) << "offset " << offset << ", Ke = " << runs[r].wall.ke;
      if (r > 0) continue;
      bool sample_contact = false, left_free_run = false;
      for (std::size_t k = 0; k < ref.samples.size(); ++k) {
        sample_contact = sample_contact || ref.samples[k].metric.contact;
        left_free_run = left_free_run || !sameBits(ref.samples[k], free_run.samples[k]);
      }
      stage_only += !sample_contact && left_free_run;
    }
  }
  EXPECT_GT(stage_only, 0) << "no offset had a stage touch the wall without a sample: the test "
                              "did not reach the case it is about";
}

// Lanes freed by diverging runs take runs of a group from their shared start in the middle of a
// call: every run still gets each of its samples once, in order, with the Simulator's bits.
TEST(BatchEngine, RunsTakenFromASharedStartWhereOthersDivergedMatchTheSimulator) {
  std::vector<Scenario> runs;
  for (int i = 0; i < 8; ++i) {  // the runaway case of the divergence test: gone by t = 0.45 s
    Scenario sc = builtinScenario("paper");
    sc.trajectory.x0 = 0.195;
    sc.impedance.mt.setConstant(1e-3);
    sc.impedance.dt.setConstant(0.0);
    sc.wall.ke = 1e6 * (1.0 + 0.01 * i);
    sc.sim.step = 2e-4;
    sc.control.kp = 400, sc.control.kv = 40;
    sc.sim.duration = 0.5;
    sc.description = "runaway " + std::to_string(i);
    runs.push_back(sc);
  }
  for (Scenario& sc : contactGroup(40)) {
    sc.sim.duration = 1.2;  // longer than the runaways: some start after they diverged
    runs.push_back(sc);
  }
  std::vector<std::vector<long>> steps(runs.size());
  long shared = 0;
  BatchOptions opts;
  opts.on_sample = [&](std::size_t run, const BatchSample& s) {
    steps[run].push_back(s.metric.step);
  };
  opts.shared_steps = &shared;
  const std::vector<RunMetrics> m = runBatch(runs, opts);
  EXPECT_GE(shared, 40 * 1990);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    SCOPED_TRACE(runs[r].description);
    if (r < 8) {
      EXPECT_EQ(m[r].status, RunStatus::kDiverged);
    } else {
      ASSERT_EQ(long(steps[r].size()), stepCount(runs[r].sim.duration, runs[r].sim.step) + 1);
    }
    for (std::size_t k = 0; k < steps[r].size(); ++k) ASSERT_EQ(steps[r][k], long(k));
  }
  expectMatchesSimulatorAll(runs, "runaways and a group");
}

// Through a kept prefix (a sweep's chunks): the same bits as each run alone (a group of one, so
// nothing shared), for the call that computes the prefix and for a later call of a few runs that
// only takes it.
TEST(BatchEngine, AKeptSharedStartGivesTheBitsOfEachRunAlone) {
  const std::vector<Scenario> runs = contactGroup(32);
  const std::shared_ptr<PrefixCache> cache = makePrefixCache();
  long shared = 0;
  BatchOptions opts;
  opts.prefixes = cache.get();
  opts.shared_steps = &shared;
  const std::vector<RunMetrics> first = runBatch(runs, opts);
  EXPECT_GE(shared, 32 * 1990);
  const std::vector<Scenario> few(runs.begin(), runs.begin() + 5);
  shared = 0;
  const std::vector<RunMetrics> later = runBatch(few, opts);
  EXPECT_GE(shared, 5 * 1990);  // five runs alone take the kept start
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].description);
    const RunMetrics alone = runBatch({runs[i]}).front();
    ASSERT_TRUE(alone.first_contact_s.has_value());
    expectSameBits(first[i], alone);
    if (i < few.size()) expectSameBits(later[i], alone);
  }
}

}  // namespace
}  // namespace implab
