// The closed loop: the paper's experiment against MODEL.md's expectations and the series-spring
// estimate, free-space tracking, live changes, divergence and determinism.
#include "implab/simulator.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace implab {
namespace {

using test::rowAt;
using test::runRows;

constexpr double kWallX = 0.2;

TEST(Simulator, PaperContactBeginsWhenTheRampReachesTheWall) {
  // Xd(t) = 0.1 + 0.02 t reaches the face X = 0.2 at t = 5 s; the arm tracks Pd to well below a
  // micrometre by then, so contact starts within a step or two of 5 s.
  RunResult r;
  runRows(builtinScenario("paper"), 1e-3, &r);
  EXPECT_NEAR(r.metrics.first_contact_s.value_or(-1.0), 5.0, 1e-3);
  EXPECT_FALSE(r.diverged);
}

TEST(Simulator, PaperWithImpedanceKeepsTheForceSmall) {
  const auto rows = runRows(builtinScenario("paper"));
  // One second after contact: of the order of Kt (Xd − 0.2) = 90 · 0.02 = 1.8 N.
  const double f6 = rowAt(rows, 6.0).f(0);
  EXPECT_GT(f6, 1.0);
  EXPECT_LT(f6, 2.0);
  for (const Snapshot& s : rows) {
    EXPECT_EQ(s.f(1), 0.0);  // a frictionless wall facing −X pushes only along X
    if (s.t > 5.5) {
      EXPECT_GT(s.x(0), kWallX - 1e-3) << "left the wall at t = " << s.t;  // stays at the wall
      EXPECT_LT(s.penetration, 0.01);  // within millimetres: f/Ke ≤ 18 N / 2000 N/m = 9 mm
    }
  }
}

// Once the in-contact mode (ζ ≈ 0.016, decay time 2 s) has settled, the force is that of the
// target and wall springs in series: Kt Ke / (Kt + Ke) (Xd − Xe). The estimate leaves out the
// filter's damping force Dt ẋd (about 2%) and the inner loop's own compliance.
TEST(Simulator, PaperSettledForceFollowsTheSeriesSpringEstimate) {
  const auto rows = runRows(builtinScenario("paper"));
  const double kt = 90, ke = 2000, k_series = kt * ke / (kt + ke);
  double worst = 0.0;
  for (const Snapshot& s : rows) {
    if (s.t < 10.0) continue;
    const double estimate = k_series * (s.pd(0) - kWallX);
    worst = std::max(worst, std::abs(s.f(0) - estimate) / estimate);
  }
  EXPECT_LT(worst, 0.03) << "worst relative deviation " << worst;
}

TEST(Simulator, PaperWithoutImpedanceForceExceedsOneHundredNewtons) {
  RunResult r;
  runRows(builtinScenario("paper-no-impedance"), 1e-3, &r);
  EXPECT_GT(r.metrics.peak_force_n, 100.0);
}

TEST(Simulator, PaperWithoutWallTracksUntilTheTargetLeavesTheWorkspace) {
  const auto rows = runRows(builtinScenario("paper-no-wall"));
  const double reach = 0.32 - kReachMargin;
  for (const Snapshot& s : rows) {
    if (s.pd.norm() < reach) {
      EXPECT_LT((s.x - s.pd).norm(), 1e-3) << "t = " << s.t;
      if (s.t > 3.0 && s.pd.norm() < reach - 1e-3) {
        EXPECT_LT((s.x - s.pd).norm(), 1e-6) << s.t;
      }
      EXPECT_FALSE(s.out_of_reach);
    } else {
      EXPECT_TRUE(s.out_of_reach) << s.t;
    }
  }
  // |Pd| reaches l1 + l2 − ε at t ≈ 9.65 s (MODEL.md); afterwards the arm stays stretched
  // towards it.
  const Snapshot& end = rows.back();
  EXPECT_NEAR(end.x.norm(), reach, 1e-4);
  EXPECT_LT(std::abs(std::atan2(end.x(1), end.x(0)) - std::atan2(end.pd(1), end.pd(0))), 0.01);
  double t_leave = -1;
  for (const Snapshot& s : rows)
    if (t_leave < 0 && s.out_of_reach) t_leave = s.t;
  EXPECT_NEAR(t_leave, 9.65, 0.01);
}

TEST(Simulator, ComputedTorqueTracksAFreeSpaceCircleToAMicrometre) {
  const auto rows = runRows(builtinScenario("circle"));
  // The start from rest (θ̇ = 0 while ṗd ≠ 0) decays with the slow pole s ≈ −Kp/Kv = −2 s⁻¹; after
  // 3 s only the discretisation error is left.
  double worst = 0.0;
  for (const Snapshot& s : rows)
    if (s.t >= 3.0) worst = std::max(worst, (s.x - s.pd).norm());
  EXPECT_LT(worst, 1e-6);
}

TEST(Simulator, TheFirstRowIsTheInitialStateOfTheModel) {
  Simulator sim(builtinScenario("paper"));
  const Snapshot& s = sim.snapshot();
  EXPECT_EQ(s.t, 0.0);
  EXPECT_NEAR(s.joints.q(1), std::acos(-0.8046875), 1e-14);  // see inverse_kinematics_test
  EXPECT_NEAR(s.joints.q(0), -0.5 * std::acos(-0.8046875), 1e-14);
  EXPECT_EQ(s.joints.qd, Eigen::Vector2d::Zero());
  EXPECT_LT((s.x - Eigen::Vector2d(0.1, 0.0)).norm(), 1e-12);
}

TEST(Simulator, RunsAreBitIdentical) {
  auto csv = [] {
    std::string out;
    for (const Snapshot& s : runRows(builtinScenario("paper"), 1e-2)) appendCsvRow(&out, s);
    return out;
  };
  EXPECT_EQ(csv(), csv());
}

TEST(Simulator, ResetReturnsToTheInitialState) {
  Simulator sim(builtinScenario("paper"));
  std::string first;
  appendCsvRow(&first, sim.snapshot());
  for (int i = 0; i < 60000; ++i) sim.step();
  EXPECT_TRUE(sim.snapshot().contact);
  sim.reset();
  std::string again;
  appendCsvRow(&again, sim.snapshot());
  EXPECT_EQ(first, again);
}

TEST(Simulator, LiveChangeTakesEffectAtTheNextStepAndKeepsTheState) {
  Simulator sim(builtinScenario("paper"));
  for (int i = 0; i < 70000; ++i) sim.step();
  const Snapshot before = sim.snapshot();
  Scenario sc = sim.scenario();
  sc.impedance.kt = Eigen::Vector2d(45, 45);
  sim.setScenario(sc);
  EXPECT_EQ(sim.snapshot().joints.q, before.joints.q);  // state untouched
  EXPECT_EQ(sim.snapshot().t, before.t);
  EXPECT_EQ(sim.scenario().impedance.kt(0), 45.0);
  // Settles at the new series estimate with the softer target spring.
  for (int i = 0; i < 70000; ++i) sim.step();
  const double est = 45 * 2000 / 2045.0 * (sim.snapshot().pd(0) - kWallX);
  EXPECT_NEAR(sim.snapshot().f(0), est, 0.05 * est);
}

TEST(Simulator, InvalidLiveChangeChangesNothing) {
  Simulator sim(builtinScenario("paper"));
  for (int i = 0; i < 100; ++i) sim.step();
  Scenario bad = sim.scenario();
  bad.impedance.mt(0) = -3;
  EXPECT_THROW(sim.setScenario(bad), ScenarioError);
  EXPECT_EQ(sim.scenario().impedance.mt(0), 2.0);
  EXPECT_TRUE(sim.step());
}

TEST(Simulator, ChangingTheStepKeepsTimeContinuous) {
  Simulator sim(builtinScenario("paper"));
  for (int i = 0; i < 1000; ++i) sim.step();
  Scenario sc = sim.scenario();
  sc.sim.step = 5e-5;
  sim.setScenario(sc);
  for (int i = 0; i < 1000; ++i) sim.step();
  EXPECT_NEAR(sim.snapshot().t, 0.1 + 0.05, 1e-12);
}

TEST(Simulator, DivergenceStopsWithWhenAndWhy) {
  Scenario sc = builtinScenario("paper");
  // A feather-light target mass against a very stiff wall: the filter's in-contact mode has
  // ω h = √(Ke/Mt) h ≈ 30 ≫ 2, beyond what semi-implicit Euler can follow.
  sc.impedance.mt = Eigen::Vector2d(1e-3, 1e-3);
  sc.wall.ke = 1e8;
  RunResult r;
  const auto rows = runRows(sc, 1e-3, &r);
  ASSERT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("diverged at t = "), std::string::npos) << r.message;
  EXPECT_GT(r.t_end, 4.9);
  for (const Snapshot& s : rows) {
    EXPECT_TRUE(s.joints.q.allFinite() && s.f.allFinite() && s.u.allFinite()) << s.t;
  }
}

TEST(Simulator, EnergyOfTheWallFreeArmOnlyChangesThroughTheTorques) {
  // Power balance: d(KE + PE)/dt = uᵀθ̇ (no wall, no friction). Integrate uᵀθ̇ by the trapezoid
  // rule over the circle run and compare with the change of energy.
  Scenario sc = builtinScenario("circle");
  sc.sim.duration = 2.0;
  Simulator sim(sc);
  double work = 0.0;
  const double e0 = sim.snapshot().kinetic + sim.snapshot().potential;
  double p_prev = sim.snapshot().u.dot(sim.snapshot().joints.qd);
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector2d u_held = sim.snapshot().u;
    sim.step();
    // u is held over the step, so the power at the step's end uses the held u.
    const double p_end = u_held.dot(sim.snapshot().joints.qd);
    work += 0.5 * (p_prev + p_end) * sc.sim.step;
    p_prev = sim.snapshot().u.dot(sim.snapshot().joints.qd);
  }
  const double e1 = sim.snapshot().kinetic + sim.snapshot().potential;
  EXPECT_NEAR(e1 - e0, work, 1e-6 * (1 + std::abs(work)));
}

// appliedRevision changes whenever the values in force may have: a live change, every step of a
// ramp (Kt slewing from 90 to 190 at 1000 N/m/s takes 0.1 s, 1000 steps), not once it arrived.
TEST(Simulator, TheRevisionOfTheValuesInForceFollowsARamp) {
  Scenario sc = builtinScenario("paper");
  setParameter(sc, "live.policy", "slew");
  setParameter(sc, "live.rate", 1000.0);
  Simulator sim(sc);
  const long r0 = sim.appliedRevision();
  sim.step();
  EXPECT_EQ(sim.appliedRevision(), r0);  // nothing changed
  Scenario next = sc;
  next.impedance.kt.setConstant(190.0);
  sim.setScenario(next);
  EXPECT_NE(sim.appliedRevision(), r0);
  long changes = 0;
  for (int i = 0; i < 1500; ++i) {
    const long before = sim.appliedRevision();
    const double kt = sim.applied().impedance.kt(0);
    sim.step();
    if (sim.applied().impedance.kt(0) != kt) {
      ++changes;
      EXPECT_NE(sim.appliedRevision(), before) << "Kt moved at step " << i << " unseen";
    }
  }
  EXPECT_GE(changes, 999);
  EXPECT_EQ(sim.applied().impedance.kt(0), 190.0);
  const long arrived = sim.appliedRevision();
  sim.step();
  EXPECT_EQ(sim.appliedRevision(), arrived);  // arrived: no more changes
}

}  // namespace
}  // namespace implab
