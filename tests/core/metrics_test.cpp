// The per-run metrics (metrics.h) against values worked out independently: the series-spring
// closed form of a held push, the ramp's contact time, hand-made sample sequences with known
// answers, and a brute-force recomputation over a full-rate CSV of real runs.
#include "implab/metrics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "implab/arm_model.h"
#include "implab/event.h"
#include "implab/inverse_kinematics.h"
#include "implab/run.h"
#include "implab/run_log.h"
#include "implab/scenario_io.h"
#include "implab/wall.h"
#include "test_support.h"

namespace implab {
namespace {

// A wall at X = 0.2 facing −X, Ke = 1000 N/m, the filter off: f_pred = Ke·δref = 1000 (Pd_x − 0.2).
Scenario handScenario(double h) {
  Scenario sc;
  sc.impedance.enabled = false;
  sc.wall.ke = 1000.0;
  sc.sim.step = h;
  return sc;
}

MetricSample sample(double t, double fx, bool contact, double pd_x = 0.201) {
  MetricSample s;
  s.t = t;
  s.f = Eigen::Vector2d(fx, 0.0);
  s.contact = contact;
  s.pd = Eigen::Vector2d(pd_x, 0.0);
  s.penetration = contact ? 1e-3 : -1e-3;
  return s;
}

TEST(Metrics, HandSequenceOvershootAndSettling) {
  // f_pred = 1000 · 0.001 = 1 N; band max(0.02 · 1, 0.05) = 0.05 N. Contact from t = 0.2 s.
  // |f| − f_pred: 0.5 → −0.5 (out), 1.5 (out, the overshoot 0.5), 1.2 (out), 0.9 (out),
  // then 1.01, 1.04, 0.97, 1.0, 1.0 all in band: the last stretch begins at 0.6 s → 0.4 s.
  MetricsAccumulator acc(handScenario(0.1));
  const double t[] = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  const double f[] = {0.0, 0.0, 0.5, 1.5, 1.2, 0.9, 1.01, 1.04, 0.97, 1.0, 1.0};
  for (int i = 0; i < 11; ++i) acc.add(sample(t[i], f[i], i >= 2));
  const RunMetrics m = acc.finish();
  ASSERT_TRUE(m.first_contact_s.has_value());
  EXPECT_DOUBLE_EQ(*m.first_contact_s, 0.2);
  EXPECT_NEAR(m.overshoot_n, 0.5, 1e-12);
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_NEAR(*m.settling_time_s, 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m.peak_force_n, 1.5);
  EXPECT_DOUBLE_EQ(m.final_force_n, 1.0);
  EXPECT_NEAR(m.predicted_force_n, 1.0, 1e-12);
  EXPECT_NEAR(m.final_error_n, 0.0, 1e-12);
  EXPECT_EQ(m.contact_losses, 0);
  EXPECT_EQ(m.status, RunStatus::kOk);
  EXPECT_TRUE(m.message.empty());
}

TEST(Metrics, DurationsAreDecimalsOfTheStepGrid) {
  // Contact at 5.0001 s, in band from 10.4823 s on (h = 1e-4): the settling time is 5.4822 s, the
  // decimal the rows' times differ by; the difference of the two doubles is 5.482200000000001.
  // Three out-of-reach samples are 0.0003 s (3 · 1e-4 is 0.00030000000000000003).
  MetricsAccumulator acc(handScenario(1e-4));
  acc.add(sample(5.0001, 3.0, true));
  MetricSample far = sample(10.4822, 3.0, true);
  for (int i = 0; i < 3; ++i) {
    far.out_of_reach = true;
    acc.add(far);
  }
  acc.add(sample(10.4823, 1.0, true));
  acc.add(sample(10.4824, 1.0, true));
  const RunMetrics m = acc.finish();
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_EQ(*m.settling_time_s, 5.4822);
  EXPECT_EQ(m.out_of_reach_s, 0.0003);
}

TEST(Metrics, NeverSettlesWhenTheLastSampleIsOutsideTheBand) {
  MetricsAccumulator acc(handScenario(0.1));
  acc.add(sample(0.0, 1.0, true));
  acc.add(sample(0.1, 1.0, true));
  acc.add(sample(0.2, 1.2, true));  // 0.2 N off at the end
  const RunMetrics m = acc.finish();
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_NEAR(m.final_error_n, 0.2, 1e-12);
}

TEST(Metrics, SettledFromTheStartGivesZero) {
  MetricsAccumulator acc(handScenario(0.1));
  for (int i = 0; i < 5; ++i) acc.add(sample(0.1 * i, 1.0, true));
  const RunMetrics m = acc.finish();
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_EQ(*m.settling_time_s, 0.0);
  EXPECT_EQ(m.overshoot_n, 0.0);  // |f| − f_pred ≤ 0 throughout: floored at 0
}

TEST(Metrics, BandFloorIsFiftyMillinewtons) {
  // f_pred = 0.1 N (Pd 0.1 mm inside): 2 % would be 2 mN; the floor 0.05 N rules.
  MetricsAccumulator acc(handScenario(0.1));
  acc.add(sample(0.0, 0.2, true, 0.2001));   // 0.1 N off: outside
  acc.add(sample(0.1, 0.14, true, 0.2001));  // 0.04 N off: inside
  const RunMetrics m = acc.finish();
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_NEAR(*m.settling_time_s, 0.1, 1e-12);
}

TEST(Metrics, ContactLossesCountBounces) {
  // Contact pattern 0 1 1 0 1 0 0 1: two contact-to-free transitions after first contact.
  MetricsAccumulator acc(handScenario(0.1));
  const bool c[] = {false, true, true, false, true, false, false, true};
  for (int i = 0; i < 8; ++i) acc.add(sample(0.1 * i, c[i] ? 1.0 : 0.0, c[i]));
  const RunMetrics m = acc.finish();
  EXPECT_EQ(m.contact_losses, 2);
  EXPECT_NEAR(*m.first_contact_s, 0.1, 1e-15);
}

TEST(Metrics, ImpactPeakIsTheHalfSecondAfterFirstContact) {
  // A force before contact (a push by hand) counts for the peak, not for the impact; the sample
  // exactly 0.5 s after contact is inside the window, the next one is not.
  MetricsAccumulator acc(handScenario(0.1));
  acc.add(sample(0.5, 8.0, false));
  acc.add(sample(1.0, 2.0, true));
  acc.add(sample(1.2, 5.0, true));
  acc.add(sample(1.5, 7.0, true));
  acc.add(sample(1.6, 9.0, true));
  acc.add(sample(1.7, 1.0, true));
  const RunMetrics m = acc.finish();
  EXPECT_EQ(m.impact_peak_n, 7.0);
  EXPECT_EQ(m.peak_force_n, 9.0);
  EXPECT_EQ(*m.first_contact_s, 1.0);
}

TEST(Metrics, NoContactLeavesContactMetricsEmpty) {
  MetricsAccumulator acc(handScenario(0.1));
  for (int i = 0; i < 4; ++i) acc.add(sample(0.1 * i, 0.3, false));
  const RunMetrics m = acc.finish();
  EXPECT_FALSE(m.first_contact_s.has_value());
  EXPECT_FALSE(m.settling_time_s.has_value());
  EXPECT_EQ(m.impact_peak_n, 0.0);
  EXPECT_EQ(m.overshoot_n, 0.0);
  EXPECT_EQ(m.max_penetration_m, 0.0);  // δ was −1 mm throughout: floored at 0
  EXPECT_TRUE(std::isnan(*metricValue(m, "first_contact_s")));
  EXPECT_TRUE(std::isnan(*metricValue(m, "settling_time_s")));
  EXPECT_EQ(*metricValue(m, "peak_force_n"), 0.3);
}

TEST(Metrics, OutOfReachIsSamplesTimesStep) {
  MetricsAccumulator acc(handScenario(1e-3));
  for (int k = 0; k < 100; ++k) {
    MetricSample s = sample(k * 1e-3, 0.0, false);
    s.out_of_reach = k >= 20 && k < 57;  // 37 samples
    acc.add(s);
  }
  EXPECT_NEAR(acc.finish().out_of_reach_s, 0.037, 1e-15);
}

TEST(Metrics, TrackingErrorCountsFromHalfASecond) {
  MetricsAccumulator acc(handScenario(0.1));
  auto tracking = [](double t, double err) {
    MetricSample s = sample(t, 0.0, false);
    s.x = Eigen::Vector2d(0.1, 0.0);
    s.pr = s.x + Eigen::Vector2d(0.6, 0.8) * err;  // |X − Pr| = err
    return s;
  };
  acc.add(tracking(0.0, 5.0));
  acc.add(tracking(0.4, 1.0));
  acc.add(tracking(5000 * 1e-4, 0.3));  // t = 0.5 s as the simulator computes it
  acc.add(tracking(0.6, 0.2));
  ASSERT_TRUE(acc.finish().max_tracking_error_m.has_value());
  EXPECT_NEAR(*acc.finish().max_tracking_error_m, 0.3, 1e-12);
}

TEST(Metrics, TrackingErrorIsEmptyForARunShorterThanHalfASecond) {
  // Samples before t = 0.5 s are outside the definition's window: a 0.4 s run has no value, not 0.
  MetricsAccumulator acc(handScenario(0.1));
  for (int k = 0; k <= 4; ++k) {
    MetricSample s = sample(k * 0.1, 0.0, false);
    s.pr = s.x + Eigen::Vector2d(0.0, 0.25);  // |X − Pr| = 0.25 m at every sample
    acc.add(s);
  }
  const RunMetrics m = acc.finish();
  EXPECT_FALSE(m.max_tracking_error_m.has_value());
  EXPECT_TRUE(std::isnan(*metricValue(m, "max_tracking_error_m")));
  // A Simulator run of 0.3 s: empty too, while the other figures have values.
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 0.3;
  Simulator sim(sc);
  const RunResult r = runToEnd(sim, RunOptions{});
  EXPECT_FALSE(r.metrics.max_tracking_error_m.has_value());
  EXPECT_FALSE(std::isnan(*metricValue(r.metrics, "peak_force_n")));
}

TEST(Metrics, StatusAndRefusedRunsHaveNoValues) {
  MetricsAccumulator acc(handScenario(0.1));
  acc.add(sample(0.0, 1.0, true));
  const RunMetrics d = acc.finish(RunStatus::kDiverged, "diverged at t = 0.1 s");
  EXPECT_EQ(d.status, RunStatus::kDiverged);
  EXPECT_EQ(d.message, "diverged at t = 0.1 s");
  EXPECT_EQ(*metricValue(d, "peak_force_n"), 1.0);  // the finite part of a diverged run counts
  RunMetrics r;
  r.status = RunStatus::kRefused;
  for (const auto& c : metricColumns()) EXPECT_TRUE(std::isnan(*metricValue(r, c.name))) << c.name;
  EXPECT_FALSE(metricValue(r, "no_such_metric").has_value());
  EXPECT_STREQ(runStatusName(RunStatus::kOk), "ok");
  EXPECT_STREQ(runStatusName(RunStatus::kDiverged), "diverged");
  EXPECT_STREQ(runStatusName(RunStatus::kRefused), "refused");
}

// A diverged run has no "rest of the run" for its force to stay in the band: its settling time is
// empty, however its last finite samples lay. The real one (Dt h / Mt = 50 > 2: the filter's Euler
// step is unstable) ended in band with 0 N on both sides, and reported that it had settled.
TEST(Metrics, ADivergedRunHasNotSettled) {
  MetricsAccumulator acc(handScenario(0.1));
  for (int i = 0; i < 5; ++i) acc.add(sample(0.1 * i, 1.0, true));  // in band throughout
  ASSERT_TRUE(acc.finish().settling_time_s.has_value());
  EXPECT_FALSE(acc.finish(RunStatus::kDiverged, "diverged").settling_time_s.has_value());

  Scenario sc = builtinScenario("paper");
  setParameter(sc, "impedance.mt", 0.01);
  setParameter(sc, "impedance.dt", 5000.0);
  sc.sim.duration = 6.0;
  Simulator sim(sc);
  RunOptions opts;
  const RunResult r = runToEnd(sim, opts);
  ASSERT_TRUE(r.diverged);
  EXPECT_EQ(r.metrics.status, RunStatus::kDiverged);
  EXPECT_FALSE(r.metrics.settling_time_s.has_value()) << *r.metrics.settling_time_s;
}

TEST(Metrics, ColumnsAreTheIssuesList) {
  const char* expected[] = {"first_contact_s",   "peak_force_n",      "impact_peak_n",
                            "final_force_n",     "predicted_force_n", "final_error_n",
                            "overshoot_n",       "settling_time_s",   "contact_losses",
                            "max_penetration_m", "out_of_reach_s",    "max_tracking_error_m"};
  ASSERT_EQ(metricColumns().size(), std::size(expected));
  for (size_t i = 0; i < std::size(expected); ++i)
    EXPECT_STREQ(metricColumns()[i].name, expected[i]);
}

TEST(Metrics, KtAlongAnObliqueNormal) {
  // Normal at 135°: n = (−1, 1)/√2. At rest the filter holds Kt e = f = −F n, so the reference
  // gives way along n by nᵀ Kt⁻¹ n · F = (0.5/50 + 0.5/150) F = F/75: Kt along n is 75 N/m (not
  // the mean of the axes, 100). With Ke = 100 N/m the series stiffness is 75·100/175 N/m, and Pd
  // 0.01 m inside along −n gives f_pred = 3/7 N.
  Scenario sc;
  sc.impedance.kt = Eigen::Vector2d(50.0, 150.0);
  sc.wall.ke = 100.0;
  sc.wall.normal_deg = 135.0;
  sc.wall.x = 0.2;
  sc.wall.y = 0.0;
  MetricsAccumulator acc(sc);
  MetricSample s;
  s.pd = Eigen::Vector2d(0.2, 0.0) - wallNormal(135.0) * 0.01;
  acc.add(s);
  EXPECT_NEAR(acc.finish().predicted_force_n, 3.0 / 7.0, 1e-12);
  // The Box2D plant's rigid wall has no spring (Ke → ∞): the filter alone, 75 N/m · 0.01 m.
  sc.sim.plant = PlantKind::kBox2D;
  sc.wall.rigid = true;
  MetricsAccumulator rigid(sc);
  rigid.add(s);
  EXPECT_NEAR(rigid.finish().predicted_force_n, 0.75, 1e-12);
  sc.impedance.enabled = false;  // and no filter: nothing gives way, no finite estimate
  MetricsAccumulator stiff(sc);
  stiff.add(s);
  EXPECT_EQ(stiff.finish().predicted_force_n, 0.0);
  sc.impedance.enabled = true;
  sc.wall.rigid = false;
  sc.sim.plant = PlantKind::kAnalytic;
  sc.impedance.kt = Eigen::Vector2d(50.0, 0.0);  // no stiffness along Y, which n has a part of
  MetricsAccumulator soft(sc);
  soft.add(s);
  EXPECT_EQ(soft.finish().predicted_force_n, 0.0);
  sc.wall.enabled = false;  // no wall: no estimate
  MetricsAccumulator none(sc);
  none.add(s);
  EXPECT_EQ(none.finish().predicted_force_n, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Closed forms on real runs

// The rest state of a push held at Pd against the wall, solved directly from the model's
// equations (not by simulating): the filter at rest Kt e = f, Pr = Pd − e, θd = IK(Pr); the inner
// loop at rest kp (θd − θ) = M(θ)⁻¹ J(θ)ᵀ f (computed torque does not cancel the contact torque
// −Jᵀf); the wall f = Ke·δ(X(θ)) along −n. For a trial |f| the rest pose follows by a
// fixed-point iteration in θ (its map is a contraction: M⁻¹Jᵀf/kp is small); then |f| is the root
// of |f| − Ke·δ(|f|), which increases with |f|, found by bisection on [0, Ke·δref].
double heldPushRestForce(const Scenario& sc, const Eigen::Vector2d& pd) {
  const Eigen::Vector2d n = wallNormal(sc.wall.normal_deg);
  const Eigen::Vector2d pw(sc.wall.x, sc.wall.y);
  auto excess = [&](double fmag) {
    const Eigen::Vector2d f = -n * fmag;
    const Eigen::Vector2d qd =
        inverseKinematicsPosition(sc.arm, pd - f.cwiseQuotient(sc.impedance.kt));
    Eigen::Vector2d q = qd;
    for (int it = 0; it < 100; ++it) {
      const Eigen::Matrix2d j = jacobian(sc.arm, q);
      q = qd - massMatrix(sc.arm, q).inverse() * j.transpose() * f / sc.control.kp;
    }
    const double delta = -n.dot(forwardKinematics(sc.arm, q) - pw);
    return fmag - sc.wall.ke * std::max(0.0, delta);
  };
  double lo = 0.0, hi = sc.wall.ke * -n.dot(pd - pw);
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0.0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Metrics, HeldPushSettlesAtTheSeriesSpringForce) {
  // Pd held δref = 1 cm inside the wall. If the inner loop were rigid (X = Pr) the rest force
  // would be the estimate Kt·Ke/(Kt+Ke)·δref exactly. It is not: at rest kp (θd − θ) = M⁻¹Jᵀf, a
  // third spring in series along n, compliance c = nᵀ J M⁻¹ Jᵀ n / kp, so to first order
  //   f = δref / (1/Kt + 1/Ke + c)   and   f − f_pred ≈ −f_pred·Kse·c/(1 + Kse·c),
  // the bound on the estimate's error. The exact rest force (heldPushRestForce, with the
  // kinematics' curvature) is what the run must reach. The transient: Dt = 400 N·s/m makes the
  // contact mode overdamped, slowest rate ≈ (Kt+Ke)/Dt ≈ 5 /s; the inner loop s² + kv s + kp has
  // its slow pole at ≈ kp/kv = 2 /s. After 10 s, e^(−20) ≈ 2e-9 of an initial error of at most
  // Ke·δref = 20 N: 1e-6 N leaves margin.
  Scenario sc = builtinScenario("paper");
  sc.trajectory.kind = TrajectoryKind::kHold;
  sc.trajectory.x0 = 0.21;
  sc.trajectory.y0 = 0.0;
  sc.impedance.dt = Eigen::Vector2d(400.0, 400.0);
  sc.sim.duration = 10.0;
  RunResult r;
  const auto rows = test::runRows(sc, 0.1, &r);
  ASSERT_FALSE(r.diverged) << r.message;
  const double kt = 90.0, ke = 2000.0, dref = 0.01;
  const double kse = kt * ke / (kt + ke);
  const Eigen::Vector2d n(-1.0, 0.0);
  const Eigen::Vector2d q = rows.back().joints.q;
  const Eigen::Matrix2d j = jacobian(sc.arm, q);
  const double c = n.dot(j * massMatrix(sc.arm, q).inverse() * j.transpose() * n) / sc.control.kp;
  const double first_order = dref / (1.0 / kt + 1.0 / ke + c);
  const double exact = heldPushRestForce(sc, Eigen::Vector2d(0.21, 0.0));
  const RunMetrics& m = r.metrics;
  EXPECT_NEAR(m.final_force_n, exact, 1e-6);
  EXPECT_NEAR(exact, first_order, 1e-2 * kse * c * exact);  // the curvature is second order
  EXPECT_NEAR(m.predicted_force_n, kse * dref, 1e-12);      // the estimate itself, exactly
  EXPECT_NEAR(m.final_error_n, exact - kse * dref, 1e-6);
  EXPECT_NEAR(m.final_error_n, -kse * dref * kse * c / (1.0 + kse * c), 1e-2 * kse * c * exact);
  EXPECT_LT(kse * c, 0.03);  // the estimate is within 3 % for the paper's arm and gains
  ASSERT_TRUE(m.first_contact_s.has_value());
  EXPECT_EQ(*m.first_contact_s, 0.0);  // starts inside the wall
  EXPECT_EQ(m.contact_losses, 0);
  // The band is max(2 % of f_pred ≈ 17 mN, 50 mN); the rest error of ≈ 15 mN lies inside it, so
  // the run settles once the transient has died.
  ASSERT_TRUE(m.settling_time_s.has_value());
  EXPECT_LT(*m.settling_time_s, 5.0);
}

TEST(Metrics, HeldPushOnATiltedWallWithPerAxisKtSettlesAtTheSeriesSpringForce) {
  // A wall facing 150° (n = (−√3/2, 1/2)), Kt = (90, 30) N/m: the filter's stiffness along n is
  // (nᵀ Kt⁻¹ n)⁻¹ = 1/(0.75/90 + 0.25/30) = 60 N/m, so f_pred = 60·2000/2060 · 0.01 m. The rest
  // force solved from the model's equations (heldPushRestForce) is what the run reaches; it lies
  // within the inner loop's compliance (3 %) of that estimate, and far (24 %) from the estimate
  // with nᵀ diag(Kt) n = 75 N/m. Dt = 20 N·s/m: every mode of the filter decays at ≈ Dt/(2 Mt)
  // = 5 /s or faster, so after 15 s e^(−75) of the start is left.
  Scenario sc = builtinScenario("paper");
  sc.wall.normal_deg = 150.0;
  sc.impedance.kt = Eigen::Vector2d(90.0, 30.0);
  sc.impedance.dt = Eigen::Vector2d(20.0, 20.0);
  const Eigen::Vector2d n = wallNormal(150.0);
  const Eigen::Vector2d pd = Eigen::Vector2d(sc.wall.x, sc.wall.y) - 0.01 * n;
  sc.trajectory.kind = TrajectoryKind::kHold;
  sc.trajectory.x0 = pd(0);
  sc.trajectory.y0 = pd(1);
  sc.sim.duration = 15.0;
  RunResult r;
  test::runRows(sc, 0.1, &r);
  ASSERT_FALSE(r.diverged) << r.message;
  const double kt_n = 60.0, ke = 2000.0;
  const double f_pred = kt_n * ke / (kt_n + ke) * 0.01;
  const double exact = heldPushRestForce(sc, pd);
  const RunMetrics& m = r.metrics;
  EXPECT_NEAR(m.predicted_force_n, f_pred, 1e-12);
  EXPECT_NEAR(m.final_force_n, exact, 1e-6);
  EXPECT_LT(std::abs(exact - f_pred), 0.03 * f_pred);
  const double old_estimate = 75.0 * ke / (75.0 + ke) * 0.01;
  EXPECT_GT(std::abs(exact - old_estimate), 0.2 * exact);
  ASSERT_TRUE(m.settling_time_s.has_value());
}

TEST(Metrics, RampMakesFirstContactAtFiveSeconds) {
  // Xd = 0.1 + 0.02 t reaches the face at (0.2 − 0.1)/0.02 = 5 s; the arm tracks Pd to far below
  // the 2 µm it moves per step, so contact starts within one step h = 1e-4 s after.
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 6.0;
  RunResult r;
  test::runRows(sc, 0.1, &r);
  ASSERT_TRUE(r.metrics.first_contact_s.has_value());
  EXPECT_GE(*r.metrics.first_contact_s, 5.0 - 1e-9);
  EXPECT_LE(*r.metrics.first_contact_s, 5.0 + 1e-4 + 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Brute force: every metric recomputed from a full-rate CSV (sample = h) of a real run

struct Row {
  double t, x, y, xd, yd, xr, yr, fx, fy, penetration;
  bool contact, out_of_reach;
};

std::vector<Row> parseCsv(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    const char* p = line.c_str();
    while (*p) {
      char* end = nullptr;
      v.push_back(std::strtod(p, &end));
      p = *end == ',' ? end + 1 : end;
    }
    // t,x,y,xd,yd,xr,yr,fx,fy,q1,q2,dq1,dq2,u1,u2,vx,vy,ex,ey,penetration,contact,out_of_reach,..
    rows.push_back(
        {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[19], v[20] != 0.0, v[21] != 0.0});
  }
  return rows;
}

void bruteForce(const Scenario& sc, RunMetrics* out = nullptr) {
  const double h = sc.sim.step;
  RunResult r;
  const std::vector<Snapshot> snaps = test::runRows(sc, h, &r);
  std::string csv(csvHeader());
  for (const Snapshot& s : snaps) appendCsvRow(&csv, s);
  const std::vector<Row> rows = parseCsv(csv);
  ASSERT_EQ(rows.size(), size_t(stepCount(sc.sim.duration, h) + 1));

  // The wall faces −X at X = 0.2 in these scenarios, Kt = 90 N/m along X.
  const double kseries = sc.wall.enabled ? 90.0 * sc.wall.ke / (90.0 + sc.wall.ke) : 0.0;
  auto fpred = [&](const Row& w) { return kseries * std::max(0.0, w.xd - 0.2); };
  auto fabs = [](const Row& w) { return std::sqrt(w.fx * w.fx + w.fy * w.fy); };

  long first = -1;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].contact) {
      first = long(i);
      break;
    }
  double peak = 0, impact = 0, overshoot = 0, pen = 0, track = 0;
  bool tracked = false;  // a sample at t ≥ 0.5 s exists
  long losses = 0, reach = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& w = rows[i];
    peak = std::max(peak, fabs(w));
    pen = std::max(pen, w.penetration);
    if (w.out_of_reach) ++reach;
    if (w.t >= 0.5 - 1e-9) tracked = true;
    if (w.t >= 0.5 - 1e-9)
      track = std::max(track, std::sqrt((w.x - w.xr) * (w.x - w.xr) + (w.y - w.yr) * (w.y - w.yr)));
    if (first >= 0 && long(i) >= first) {
      if (w.t <= rows[first].t + 0.5 + 1e-9) impact = std::max(impact, fabs(w));
      overshoot = std::max(overshoot, fabs(w) - fpred(w));
      if (long(i) > first && rows[i - 1].contact && !w.contact) ++losses;
    }
  }
  // Settling, scanning back from the end for the last sample outside the band.
  bool settled = false;
  double settling = 0;
  if (first >= 0) {
    long last_out = -1;
    for (long i = long(rows.size()) - 1; i >= first; --i) {
      const double fp = fpred(rows[i]);
      if (std::abs(fabs(rows[i]) - fp) > std::max(0.02 * fp, 0.05)) {
        last_out = i;
        break;
      }
    }
    if (last_out < long(rows.size()) - 1) {
      settled = true;
      settling = rows[last_out < 0 ? first : last_out + 1].t - rows[first].t;
    }
  }
  const RunMetrics& m = r.metrics;
  if (out) *out = m;
  EXPECT_EQ(m.first_contact_s.has_value(), first >= 0);
  if (first >= 0) {
    EXPECT_EQ(*m.first_contact_s, rows[first].t);
  }
  EXPECT_EQ(m.peak_force_n, peak);
  EXPECT_EQ(m.impact_peak_n, impact);
  EXPECT_EQ(m.final_force_n, fabs(rows.back()));
  EXPECT_NEAR(m.predicted_force_n, fpred(rows.back()), 1e-12);
  EXPECT_NEAR(m.final_error_n, fabs(rows.back()) - fpred(rows.back()), 1e-12);
  EXPECT_NEAR(m.overshoot_n, overshoot, 1e-12);
  EXPECT_EQ(m.settling_time_s.has_value(), settled);
  if (settled && m.settling_time_s) {
    EXPECT_NEAR(*m.settling_time_s, settling, 1e-12);
  }
  EXPECT_EQ(m.contact_losses, losses);
  EXPECT_EQ(m.max_penetration_m, pen);
  EXPECT_NEAR(m.out_of_reach_s, double(reach) * h, 1e-12);
  EXPECT_EQ(m.max_tracking_error_m.has_value(), tracked);
  if (tracked && m.max_tracking_error_m) {
    EXPECT_EQ(*m.max_tracking_error_m, track);
  }
}

TEST(Metrics, BruteForceOverThePaperRun) {
  // The paper's loop with the ramp starting 1 cm from the wall: contact at ≈ 0.7 s and the impact
  // within a short run. The ramp keeps pushing, so ||f| − f_pred| stays above the band: unsettled.
  Scenario sc = builtinScenario("paper");
  sc.trajectory.x0 = 0.19;
  sc.sim.duration = 2.0;
  RunMetrics m;
  bruteForce(sc, &m);
  EXPECT_TRUE(m.first_contact_s.has_value());
  EXPECT_FALSE(m.settling_time_s.has_value());
}

TEST(Metrics, BruteForceOverAStiffBouncyWall) {
  Scenario sc = builtinScenario("paper");
  sc.trajectory.x0 = 0.19;
  sc.wall.ke = 1e5;  // stiff and barely damped: bounces, a large impact
  sc.wall.be = 0.0;
  sc.impedance.dt = Eigen::Vector2d(0.5, 0.5);
  sc.sim.duration = 2.0;
  RunMetrics m;
  bruteForce(sc, &m);
  EXPECT_GT(m.contact_losses, 0);              // the cases are exercised: bounces,
  EXPECT_TRUE(m.settling_time_s.has_value());  // and a settled force
}

TEST(Metrics, BruteForceOutOfReach) {
  // No wall; Pd runs from X = 0.3 m out past the reach 0.32 m at 0.05 m/s: the clamp acts from
  // ≈ 0.4 s on, and the tracking error grows with it.
  Scenario sc = builtinScenario("paper-no-wall");
  sc.trajectory.kind = TrajectoryKind::kSegment;
  sc.trajectory.x0 = 0.3;
  sc.trajectory.y0 = 0.0;
  sc.trajectory.x1 = 0.35;
  sc.trajectory.y1 = 0.0;
  sc.trajectory.speed = 0.05;
  sc.sim.duration = 1.5;
  RunResult r;
  test::runRows(sc, 0.1, &r);
  EXPECT_GT(r.metrics.out_of_reach_s, 0.5);  // the case is exercised
  bruteForce(sc);
}

TEST(Metrics, BruteForceOverARunShorterThanTheTrackingWindow) {
  Scenario sc = builtinScenario("paper");
  sc.sim.duration = 0.3;
  RunMetrics m;
  bruteForce(sc, &m);
  EXPECT_FALSE(m.max_tracking_error_m.has_value());
}

}  // namespace
}  // namespace implab

namespace implab {
namespace {

// Pd held 1 cm inside the paper's wall (Ke = 2000 N/m along −x), as in the test above: f_pred =
// Kt·Ke/(Kt+Ke)·δref in closed form.
Scenario heldPush(double duration) {
  Scenario sc = builtinScenario("paper");
  sc.trajectory.kind = TrajectoryKind::kHold;
  sc.trajectory.x0 = 0.21;
  sc.trajectory.y0 = 0.0;
  sc.sim.duration = duration;
  return sc;
}

RunResult replay(const Scenario& sc, const std::vector<Event>& events) {
  Simulator sim(sc);
  RunOptions opts;
  opts.events = &events;
  return runToEnd(sim, opts);
}

TEST(Metrics, ALiveChangeOfKtMovesThePredictedForceFromItsStepOn) {
  const double ke = 2000.0, dref = 0.01;
  const double before = 90.0 * ke / (90.0 + ke) * dref, after = 45.0 * ke / (45.0 + ke) * dref;
  for (const char* policy : {"instant", "slew"}) {
    SCOPED_TRACE(policy);
    Scenario sc = heldPush(10.0);
    setParameter(sc, "live.policy", policy);
    setParameter(sc, "live.rate", 10.0);  // slew: 90 → 45 in 4.5 s, arrived at 6.5 s of 10
    Event e = Event::assign({{"impedance.kt", 45.0}});
    e.step = 20000;  // t = 2 s
    const RunResult r = replay(sc, {e});
    ASSERT_FALSE(r.diverged) << r.message;
    EXPECT_NEAR(r.metrics.predicted_force_n, after, 1e-12);
    EXPECT_GT(std::abs(before - after), 0.4);  // the old Kt's estimate would be far off
  }
}

TEST(Metrics, AResetStartsTheMetricsOver) {
  // Kt jumps to 2000 N/m at 3 s while pressing (a transient the fresh run never sees), then a
  // reset at 4 s: what follows is a fresh run of the scenario then in force, 6 s long, and the
  // metrics must be that run's, bit for bit (the same steps from the same start).
  Scenario sc = heldPush(10.0);
  Event stiff = Event::assign({{"impedance.kt", 2000.0}});
  stiff.step = 30000;
  Event reset = Event::reset();
  reset.step = 40000;
  const RunResult r = replay(sc, {stiff, reset});
  ASSERT_FALSE(r.diverged) << r.message;
  Scenario fresh = heldPush(6.0);
  fresh.impedance.kt = Eigen::Vector2d(2000.0, 2000.0);
  const RunResult f = replay(fresh, {});
  EXPECT_EQ(metricsJson(r.metrics).dump(), metricsJson(f.metrics).dump());
  EXPECT_NEAR(f.metrics.predicted_force_n, 2000.0 * 2000.0 / 4000.0 * 0.01, 1e-12);
}

}  // namespace
}  // namespace implab
