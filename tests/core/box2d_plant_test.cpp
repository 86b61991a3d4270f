// The Box2D plant against the analytic plant (the truth): whole scenarios, single steps, a free
// swing and the order of its integrator.
#include "implab/box2d_plant.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "implab/analytic_plant.h"
#include "test_support.h"

namespace implab {
namespace {

using test::Random;
using test::runRows;

// ---------------------------------------------------------------------------------------------
// The paper's scenarios: the same path within 0.1 mm and the same force within 1% of its peak,
// at every sample.

class Box2DScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(Box2DScenario, AgreesWithTheAnalyticPlant) {
  Scenario sc = builtinScenario(GetParam());
  const auto analytic = runRows(sc);
  sc.sim.plant = PlantKind::kBox2D;
  const auto box2d = runRows(sc);
  ASSERT_EQ(analytic.size(), box2d.size());
  double peak = 0.0;
  for (const Snapshot& s : analytic) peak = std::max(peak, s.f.norm());
  double worst_path = 0.0, worst_force = 0.0;
  for (size_t i = 0; i < analytic.size(); ++i) {
    worst_path = std::max(worst_path, (analytic[i].x - box2d[i].x).norm());
    worst_force = std::max(worst_force, (analytic[i].f - box2d[i].f).norm());
  }
  EXPECT_LT(worst_path, 1e-4) << GetParam();
  if (peak > 0) {
    EXPECT_LT(worst_force, 0.01 * peak) << GetParam() << ", peak " << peak << " N";
  }
  RecordProperty("worst_path_m", std::to_string(worst_path));
}

INSTANTIATE_TEST_SUITE_P(Paper, Box2DScenario,
                         ::testing::Values("paper", "paper-no-impedance", "paper-no-wall"));

// ---------------------------------------------------------------------------------------------
// One step: θ̇ changes by h M'⁻¹(u − Jᵀf − C − G), M' = M + [[2I, I], [I, I]].

struct StepCase {
  JointState s;
  Eigen::Vector2d u;
  Environment env;
};

// Joint speeds up to 1 rad/s (the paper's run stays below 0.3 rad/s): with faster joints the
// velocity-level lag described below adds a few 1e-5 (2.3e-5 measured at 3 rad/s).
StepCase randomCase(Random& rng, const ArmParams& arm) {
  StepCase c;
  c.s.q = Eigen::Vector2d(rng.uniform(-3, 3), rng.uniform(0.3, 2.8));  // away from θ2 = 0
  c.s.qd = rng.vec(-1, 1);
  // Large torques, so that the velocity change of one step is well above float resolution.
  c.u = rng.vec(-40, 40);
  c.env.setWall(WallParams{});
  c.env.wall.enabled = false;
  // An end-effector force: a spring towards a random nearby anchor.
  c.env.perturbation = {true, forwardKinematics(arm, c.s.q) + rng.vec(-0.05, 0.05), 200.0, 0.0};
  return c;
}

Eigen::Vector2d modelAccel(const ArmParams& arm, const JointState& s, const Eigen::Vector2d& u,
                           const Environment& env, bool with_coriolis) {
  const ArmTrig t = ArmTrig::of(s.q);
  const Eigen::Matrix2d J = jacobian(arm, t);
  const Eigen::Vector2d f = endEffectorForces(env, forwardKinematics(arm, t), J * s.qd).total();
  Eigen::Vector2d rhs = u - J.transpose() * f - gravityTorque(arm, t);
  if (with_coriolis) rhs -= coriolis(arm, t, s.qd);
  return box2dMassMatrix(arm, s.q).lu().solve(rhs);
}

// In a running simulation Box2D's step gives MODEL.md's accelerations, Coriolis included.
TEST(Box2DPlant, StepAccelerationsMatchTheModel) {
  const ArmParams arm;
  constexpr double h = 1e-4;
  Random rng(41);
  for (int i = 0; i < 50; ++i) {
    const StepCase c = randomCase(rng, arm);
    Box2DPlant plant(arm, false);
    plant.reset(c.s);
    plant.advance(c.u, c.env, h);  // a step of Box2D's own: see the next test
    const JointState s1 = plant.state();
    plant.advance(c.u, c.env, h);
    const Eigen::Vector2d measured = (plant.state().qd - s1.qd) / h;
    const Eigen::Vector2d want = modelAccel(arm, s1, c.u, c.env, true);
    EXPECT_LT((measured - want).norm(), 1e-5 * want.norm())
        << "case " << i << ": " << measured.transpose() << " vs " << want.transpose();
  }
}

// Box2D solves its joints at the velocity level, at the pose at the start of a step, so the
// velocity-dependent (Coriolis, centripetal) terms of a step appear in the next one. Right after
// a reset the first step therefore lacks C; every built-in scenario starts at rest, where C = 0.
TEST(Box2DPlant, FirstStepAfterResetLacksTheCoriolisTerm) {
  const ArmParams arm;
  constexpr double h = 1e-4;
  Random rng(43);
  for (int i = 0; i < 20; ++i) {
    const StepCase c = randomCase(rng, arm);
    Box2DPlant plant(arm, false);
    plant.reset(c.s);
    plant.advance(c.u, c.env, h);
    const Eigen::Vector2d measured = (plant.state().qd - c.s.qd) / h;
    const Eigen::Vector2d no_c = modelAccel(arm, c.s, c.u, c.env, false);
    EXPECT_LT((measured - no_c).norm(), 1e-5 * no_c.norm()) << "case " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Free swing from θ = (−π/2 + 0.5, 0.3), u = 0.

struct Swing {
  double worst_angle = 0.0;  // max |θ_box2d − θ_analytic| [rad]
  double energy_loss = 0.0;  // E(0) − E(3 s) of the Box2D arm [J]
};

Swing freeSwing(double h) {
  const ArmParams arm;
  JointState s0;
  s0.q = Eigen::Vector2d(-M_PI / 2 + 0.5, 0.3);
  Box2DPlant box(arm, false);
  AnalyticPlant exact(arm);
  box.reset(s0);
  exact.reset(s0);
  Environment env;
  env.wall.enabled = false;
  auto energy = [&](const JointState& s) {  // with the Box2D bodies' extra inertia
    return 0.5 * s.qd.dot(box2dMassMatrix(arm, s.q) * s.qd) +
           potentialEnergy(arm, ArmTrig::of(s.q));
  };
  Swing out;
  const long n = std::lround(3.0 / h);
  for (long k = 0; k < n; ++k) {
    box.advance(Eigen::Vector2d::Zero(), env, h);
    exact.advance(Eigen::Vector2d::Zero(), env, h);
    out.worst_angle =
        std::max(out.worst_angle, (box.state().q - exact.state().q).cwiseAbs().maxCoeff());
  }
  out.energy_loss = energy(s0) - energy(box.state());
  return out;
}

TEST(Box2DPlant, FreeSwingFollowsTheAnalyticPlant) { EXPECT_LT(freeSwing(1e-4).worst_angle, 2e-3); }

// Semi-implicit Euler is first order: its energy error shrinks in proportion to the step. Fit the
// order p of loss ∝ h^p over a factor of 8 in h; it must be near 1 (RK4 would give 4).
TEST(Box2DPlant, FreeSwingEnergyLossIsFirstOrderInTheStep) {
  const double coarse = freeSwing(4e-4).energy_loss, fine = freeSwing(5e-5).energy_loss;
  ASSERT_GT(fine, 0.0);  // it loses energy, never gains
  const double order = std::log(coarse / fine) / std::log(8.0);
  EXPECT_GT(order, 0.7) << coarse << " J vs " << fine << " J";
  EXPECT_LT(order, 1.3) << coarse << " J vs " << fine << " J";
}

// ---------------------------------------------------------------------------------------------
// The rigid Box2D wall: the end effector stops at the face and, with the impedance filter, the
// force is that of the target spring alone (the series estimate with Ke → ∞): Kt (Xd − Xe).

TEST(Box2DPlant, RigidWallHoldsTheFaceAndTheTargetSpringSetsTheForce) {
  Scenario sc = builtinScenario("paper");
  sc.sim.plant = PlantKind::kBox2D;
  sc.wall.rigid = true;
  // The end effector rests exactly at Box2D's touching distance, so float rounding drops the
  // contact manifold for a single step now and then (Box2D 2.4 has no contact hysteresis); the
  // sensed force is zero in those steps, and the next step's impact rings for some 50 ms. Every
  // step is looked at: a dropout between two millisecond rows would go unseen, and its ringing
  // be taken for the settled force. Measured: 133 of 99501 steps, in short clusters.
  long samples = 0, touching = 0, checked = 0, after_dropout = 0;
  double last_dropout = -1.0;
  RunOptions opts;
  opts.sample = sc.sim.step;
  opts.on_row = [&](const Snapshot& s) {
    if (s.t < 5.05) return;
    ++samples;
    EXPECT_NEAR(s.x(0), 0.2, 1e-4) << s.t;
    if (!s.contact) {
      last_dropout = s.t;
      return;
    }
    ++touching;
    if (s.t < 8.0) return;
    if (last_dropout >= 0 && s.t - last_dropout < 0.1) {
      ++after_dropout;
      return;
    }
    ++checked;
    const double estimate = 90.0 * (s.pd(0) - 0.2);
    EXPECT_NEAR(s.f(0), estimate, 0.02 * estimate) << s.t;
  };
  Simulator sim(sc);
  const RunResult r = runToEnd(sim, opts);
  EXPECT_NEAR(r.metrics.first_contact_s.value_or(-1.0), 5.0, 0.01);
  EXPECT_GT(double(touching) / double(samples), 0.99) << touching << " of " << samples;
  EXPECT_LT(double(after_dropout), 0.05 * double(checked + after_dropout));
}

// Switched on while the end effector presses 8.5 mm into the compliant wall (the paper on Box2D at
// t = 20 s), the rigid wall puts the end effector on its face, and the force settles to the same
// Kt (Xd − Xe) as a rigid wall from the start. Left to Box2D, the overlap was pushed out only to
// its 5 mm slop, and the contact impulse alternated between 0 and twice the force from one step to
// the next: millisecond rows showed 0 N while the filter felt 17 N.
TEST(Box2DPlant, ARigidWallSwitchedOnInsideTheArmPutsTheArmOnItsFace) {
  Scenario sc = builtinScenario("paper");
  sc.sim.plant = PlantKind::kBox2D;
  Simulator sim(sc);
  while (sim.snapshot().t < 20.0) ASSERT_TRUE(sim.step());
  ASSERT_GT(sim.snapshot().penetration, 0.008);  // 17 N on Ke = 2000 N/m
  sc.wall.rigid = true;
  sim.setScenario(sc);
  // On the face before the first step, to the float resolution of Box2D's angles (6e-8 rad).
  EXPECT_NEAR(sim.snapshot().x(0), 0.2, 5e-8);
  long checked = 0, after_dropout = 0, off_estimate = 0;
  double last_dropout = -1.0, worst_depth = 0.0, worst_jump = 0.0, last_f = -1.0;
  while (sim.snapshot().t < 30.0) {
    ASSERT_TRUE(sim.step());
    const Snapshot& s = sim.snapshot();
    worst_depth = std::max(worst_depth, std::abs(s.x(0) - 0.2));
    if (!s.contact) {
      last_dropout = s.t;
      last_f = -1.0;
      continue;
    }
    if (s.t < 25.0) continue;  // the filter's ring from 17.1 N to 18 N (decay time 2Mt/Dt = 2 s)
    if (last_f >= 0.0) worst_jump = std::max(worst_jump, std::abs(s.f(0) - last_f));
    last_f = s.f(0);
    if (last_dropout >= 0 && s.t - last_dropout < 0.1) {
      ++after_dropout;
      continue;
    }
    ++checked;
    const double estimate = 90.0 * (s.pd(0) - 0.2);  // 18 N: Pd rests at X = 0.4 m
    off_estimate += std::abs(s.f(0) - estimate) > 0.02 * estimate;
  }
  EXPECT_LT(worst_depth, 1e-4);
  EXPECT_GT(checked, 40000);
  EXPECT_EQ(off_estimate, 0) << "steps off Kt (Xd - Xe) by more than 2 %, of " << checked;
  EXPECT_LT(double(after_dropout), 0.05 * double(checked + after_dropout));
  EXPECT_LT(worst_jump, 0.1 * 18.0) << "the force alternates from step to step";
}

TEST(Box2DPlant, RunsAreBitIdenticalAfterReset) {
  Scenario sc = builtinScenario("paper");
  sc.sim.plant = PlantKind::kBox2D;
  sc.sim.duration = 6.0;
  Simulator sim(sc);
  auto run = [&] {
    std::string out;
    for (int k = 0; k < 60000; ++k) {
      sim.step();
      if (k % 100 == 0) appendCsvRow(&out, sim.snapshot());
    }
    return out;
  };
  const std::string first = run();
  sim.reset();
  EXPECT_EQ(first, run());
}

TEST(Box2DPlant, SwitchingPlantsLiveKeepsTheState) {
  Simulator sim(builtinScenario("paper"));
  for (int k = 0; k < 30000; ++k) sim.step();
  const JointState before = sim.snapshot().joints;
  Scenario sc = sim.scenario();
  sc.sim.plant = PlantKind::kBox2D;
  sim.setScenario(sc);
  EXPECT_EQ(sim.plantKind(), PlantKind::kBox2D);
  EXPECT_LT((sim.snapshot().joints.q - before.q).norm(), 1e-6);  // float round trip
  EXPECT_LT((sim.snapshot().joints.qd - before.qd).norm(), 1e-5);
  for (int k = 0; k < 30000; ++k) ASSERT_TRUE(sim.step());
}

}  // namespace
}  // namespace implab
