// The impedance measurement (impedance_measurement.h): the fitter against a closed-form
// second-order system, and the measured closed loop against its linearised model, for the
// paper's gains and for a soft inner loop.
#include "implab/impedance_measurement.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "implab/inverse_kinematics.h"
#include "test_support.h"

namespace implab {
namespace {

TEST(ImpedanceFitter, RecoversAClosedFormSecondOrderSystem) {
  // x(t) a sum of sines with exact derivatives; F = M ẍ + D ẋ + K x exactly.
  const double M = 2.5, D = 3.25, K = 140.0;
  ImpedanceFitter fitter;
  for (int i = 0; i < 20000; ++i) {
    const double t = 1e-3 * i;
    double x = 0.0, v = 0.0, a = 0.0;
    for (const auto& [amp, w] : {std::pair{0.01, 2.0}, {0.002, 17.0}, {0.0005, 90.0}}) {
      x += amp * std::sin(w * t);
      v += amp * w * std::cos(w * t);
      a += -amp * w * w * std::sin(w * t);
    }
    fitter.add(M * a + D * v + K * x, x, v, a);
  }
  const ImpedanceFit f = fitter.fit();
  EXPECT_NEAR(f.m / M, 1.0, 1e-6);
  EXPECT_NEAR(f.d / D, 1.0, 1e-6);
  EXPECT_NEAR(f.k / K, 1.0, 1e-6);
  EXPECT_NEAR(f.r2, 1.0, 1e-9);
  EXPECT_EQ(f.samples, 20000);
}

TEST(ImpedanceFitter, RefusesDataWithoutMotion) {
  ImpedanceFitter fitter;
  for (int i = 0; i < 10; ++i) fitter.add(1.0, 0.0, 0.0, 0.0);
  EXPECT_THROW(fitter.fit(), std::runtime_error);
}

// The linearised closed loop about the held point (why: the computed torque's joint error obeys
// ε̈ + Kv ε̇ + Kp ε = −M⁻¹JᵀF, so the inner loop adds the compliance c/(s² + Kv s + Kp) with
// c = dᵀ J M⁻¹ Jᵀ d in series with the target's 1/(Mt s² + Dt s + Kt)).
struct Linearised {
  double c;  // [1/kg]
  std::complex<double> at(const Scenario& sc, double f_hz) const {
    const std::complex<double> s(0.0, 2.0 * M_PI * f_hz);
    return massSpringDamperAdmittance(sc.impedance.mt(0), sc.impedance.dt(0), sc.impedance.kt(0),
                                      f_hz) +
           c / (s * s + sc.control.kv * s + sc.control.kp);
  }
  double staticStiffness(const Scenario& sc) const {
    return 1.0 / (1.0 / sc.impedance.kt(0) + c / sc.control.kp);
  }
};

Linearised linearise(const Scenario& sc) {
  const Eigen::Vector2d q =
      inverseKinematicsPosition(sc.arm, Trajectory(sc.trajectory).sample(0).p);
  const Eigen::Matrix2d J = jacobian(sc.arm, q), M = massMatrix(sc.arm, q);
  return {(J * M.inverse() * J.transpose())(0, 0)};
}

MeasureOptions shortChirp() {
  MeasureOptions o;  // along X, 0.2 N, 0.1 to 50 Hz
  o.duration = 12.0;
  o.points = 40;
  return o;
}

TEST(ImpedanceMeasurement, PaperGainsAchieveTheTarget) {
  const Scenario sc = builtinScenario("paper");
  const ImpedanceMeasurement m = measureImpedance(sc, shortChirp());
  ASSERT_FALSE(m.diverged) << m.message;
  EXPECT_EQ(m.target_k, 90.0);
  // The stiff inner loop leaves a little series compliance: K̂ ≈ 1/(1/Kt + c/Kp) (1.1 % soft).
  const Linearised lin = linearise(sc);
  EXPECT_NEAR(m.fit.k, lin.staticStiffness(sc), 0.01 * 90.0);
  EXPECT_NEAR(m.fit.m / 2.0, 1.0, 0.03);
  EXPECT_NEAR(m.fit.d / 2.0, 1.0, 0.05);
  EXPECT_GT(m.fit.r2, 0.99);
  // The empirical response follows the linearised loop, within 3 % up to 20 Hz.
  for (const BodePoint& p : m.bode) {
    if (p.frequency_hz > 20.0) break;
    EXPECT_NEAR(std::abs(p.achieved) / std::abs(lin.at(sc, p.frequency_hz)), 1.0, 0.03)
        << p.frequency_hz << " Hz";
  }
}

TEST(ImpedanceMeasurement, SoftInnerLoopMeasurablySoftensTheImpedance) {
  Scenario sc = builtinScenario("paper");
  sc.control.kp = 100.0;
  sc.control.kv = 20.0;
  const Linearised lin = linearise(sc);
  // Derived: the series stiffness is 1/(1/90 + c/100) with c ≈ 0.9 /kg, about 45 % below Kt.
  const double k_series = lin.staticStiffness(sc);
  const double predicted_drop = 1.0 - k_series / 90.0;
  ASSERT_GT(predicted_drop, 0.3);
  const ImpedanceMeasurement m = measureImpedance(sc, shortChirp());
  ASSERT_FALSE(m.diverged) << m.message;
  // K̂ falls by at least half the predicted drop; the low-frequency magnitude exceeds the
  // target's by at least half the predicted ratio.
  EXPECT_LT(m.fit.k, 90.0 * (1.0 - 0.5 * predicted_drop)) << m.fit.k;
  const BodePoint& low = m.bode.front();
  EXPECT_GT(std::abs(low.achieved) / std::abs(low.target), 1.0 + 0.5 * (90.0 / k_series - 1.0));
  for (const BodePoint& p : m.bode) {
    if (p.frequency_hz > 20.0) break;
    EXPECT_NEAR(std::abs(p.achieved) / std::abs(lin.at(sc, p.frequency_hz)), 1.0, 0.05)
        << p.frequency_hz << " Hz";
  }
}

TEST(ImpedanceMeasurement, StepProbeFitsTheTargetAndALargeStepDoesNot) {
  const Scenario sc = builtinScenario("paper");
  MeasureOptions o;
  o.probe = ProbeKind::kStep;
  o.tail = 8.0;
  const ImpedanceMeasurement small = measureImpedance(sc, o);
  EXPECT_NEAR(small.fit.k / 90.0, 1.0, 0.03);
  EXPECT_NEAR(small.fit.m / 2.0, 1.0, 0.05);
  // 20 N would move the target 20/90 = 0.22 m: past the reach limit, the fit breaks down.
  o.amplitude = 20.0;
  const ImpedanceMeasurement large = measureImpedance(sc, o);
  EXPECT_GT(std::abs(large.fit.m / 2.0 - 1.0), 0.5) << large.fit.m;
  // And the measurement says why: the reference was clamped onto the reach limit for part of the
  // record (Pd held at X = 0.1 m, plus 0.22 m, is beyond l1 + l2 − 1e-4 = 0.3199 m), never in the
  // small step's.
  EXPECT_EQ(small.out_of_reach_s, 0.0);
  EXPECT_TRUE(measurementWarning(small).empty());
  EXPECT_GT(large.out_of_reach_s, 0.0);
  EXPECT_LE(large.out_of_reach_s, large.record + 1e-9);
  EXPECT_NE(measurementWarning(large).find("beyond the arm's reach"), std::string::npos)
      << measurementWarning(large);
}

TEST(ImpedanceMeasurement, BadOptionsNameTheField) {
  const Scenario sc = builtinScenario("paper");
  MeasureOptions o;
  o.amplitude = -1.0;
  try {
    measureImpedance(sc, o);
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.field(), "amplitude");
    EXPECT_NE(std::string(e.what()).find("amplitude = -1"), std::string::npos) << e.what();
  }
  auto message = [&](const MeasureOptions& bad) {
    try {
      measureImpedance(sc, bad);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  o = MeasureOptions{};
  o.f1 = 1000.0;  // above a tenth of Nyquist at h = 1e-4: 0.05 / 1e-4 = 500 Hz
  EXPECT_NE(message(o).find("f1 = 1000 is out of range (above f0 = "), std::string::npos)
      << message(o);
  EXPECT_NE(message(o).find("up to 500 Hz"), std::string::npos) << message(o);
  o = MeasureOptions{};
  o.f0 = 2.0 * o.f1;  // f0 above f1: both are named, either may be the one the user set
  EXPECT_NE(message(o).find("f0 = 100 Hz is not below f1 = 50 Hz"), std::string::npos)
      << message(o);
  o = MeasureOptions{};
  o.duration = 0.0;
  EXPECT_NE(message(o).find("sweep duration = 0 is out of range (1 to 600 s)"), std::string::npos)
      << message(o);
}

TEST(ImpedanceMeasurement, CancelStopsItAndProgressIsReported) {
  MeasureOptions o = shortChirp();
  double last = -1.0;
  int calls = 0;
  o.on_progress = [&](double f) {
    EXPECT_GE(f, last);
    last = f;
  };
  o.cancelled = [&] { return ++calls > 10; };
  const ImpedanceMeasurement m = measureImpedance(builtinScenario("paper"), o);
  EXPECT_TRUE(m.cancelled);
  EXPECT_TRUE(m.bode.empty());
  EXPECT_GT(last, 0.05);
  EXPECT_LT(last, 0.2);
}

TEST(ForceProbe, ChirpStartsAndEndsAtZeroAndStepHolds) {
  ForceProbe p;
  p.kind = ProbeKind::kChirp;
  p.start = 1.0;
  p.duration = 10.0;
  EXPECT_EQ(probeForce(p, 0.5).norm(), 0.0);
  EXPECT_NEAR(probeForce(p, 1.0 + 1e-9).norm(), 0.0, 1e-12);
  EXPECT_NEAR(probeForce(p, 11.0 - 1e-9).norm(), 0.0, 1e-9);
  EXPECT_EQ(probeForce(p, 11.5).norm(), 0.0);
  double peak = 0.0;
  for (double t = 1.0; t < 11.0; t += 1e-4) peak = std::max(peak, probeForce(p, t).norm());
  EXPECT_NEAR(peak, p.amplitude, 1e-3);
  p.kind = ProbeKind::kStep;
  EXPECT_EQ(probeForce(p, 0.999), Eigen::Vector2d::Zero());
  EXPECT_EQ(probeForce(p, 1.0), Eigen::Vector2d(0.2, 0.0));
}

TEST(ForceProbe, EntersThePlantAndTheSensedForce) {
  // Held on the arm at rest at the start pose: the sensed f is −F, and the arm moves along F.
  Simulator sim(builtinScenario("paper-no-wall"));
  ForceProbe p;
  p.kind = ProbeKind::kStep;
  p.start = 0.0;
  p.amplitude = 1.0;
  p.direction = Eigen::Vector2d(0.0, 1.0);
  Scenario hold = builtinScenario("paper-no-wall");
  hold.trajectory.kind = TrajectoryKind::kHold;
  sim.setScenario(hold);
  sim.setProbe(p);
  EXPECT_EQ(sim.snapshot().f, Eigen::Vector2d(0.0, -1.0));
  const double y0 = sim.snapshot().x(1);
  for (int k = 0; k < 2000; ++k) sim.step();
  EXPECT_GT(sim.snapshot().x(1) - y0, 1e-3);  // 0.2 s of 1 N on Mt = 2 kg: ≈ 1 cm
}

}  // namespace
}  // namespace implab
