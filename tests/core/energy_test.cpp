// The energy bookkeeping (energy.h): the balance closes to RK4's order, a conservative swing
// conserves, the dissipations are non-negative, the wall's account adds up, and the passivity
// observer fires for a sudden stiffening and not for the paper's run.
#include "implab/energy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "implab/analytic_plant.h"
#include "test_support.h"

namespace implab {
namespace {

// Largest |B| over a run of `duration` seconds at step h.
double maxBalance(Scenario sc, double h, double duration) {
  sc.sim.step = h;
  sc.sim.duration = duration;
  Simulator sim(sc);
  double worst = 0.0;
  const long n = stepCount(duration, h);
  for (long k = 0; k < n && sim.step(); ++k)
    worst = std::max(worst, std::abs(sim.snapshot().energy.balance));
  return worst;
}

// A fast circle (1 s per turn) that crosses the wall: soft enough gains that h = 2 ms is stable.
Scenario fastCircleIntoWall() {
  Scenario sc = builtinScenario("circle");
  sc.trajectory.period = 1.0;
  sc.control.kp = 400.0;
  sc.control.kv = 40.0;
  sc.wall.enabled = true;  // face at X = 0.2; the circle reaches X = 0.21
  return sc;
}

TEST(Energy, BalanceResidualIsFourthOrderInTheStep) {
  // RK4's global error is O(h⁴): halving h divides the residual by 2⁴ = 16. The run crosses
  // the wall's face four times in 2 s, so the kinks are included.
  const Scenario sc = fastCircleIntoWall();
  const double b1 = maxBalance(sc, 2e-3, 2.0), b2 = maxBalance(sc, 1e-3, 2.0),
               b3 = maxBalance(sc, 5e-4, 2.0);
  EXPECT_GT(b1, 1e-9) << "the residual must be above round-off for the order to show";
  EXPECT_GT(b1 / b2, 12.0) << b1 << " " << b2;
  EXPECT_LT(b1 / b2, 22.0) << b1 << " " << b2;
  EXPECT_GT(b2 / b3, 12.0) << b2 << " " << b3;
  EXPECT_LT(b2 / b3, 22.0) << b2 << " " << b3;
}

TEST(Energy, PaperRunBalanceClosesAndWallAccountAddsUp) {
  RunResult r;
  const std::vector<Snapshot> rows = test::runRows(builtinScenario("paper"), 1e-3, &r);
  ASSERT_FALSE(r.diverged);
  double prev_dt = 0.0, prev_be = 0.0, worst = 0.0;
  for (const Snapshot& s : rows) {
    const EnergyFigures& e = s.energy;
    worst = std::max(worst, std::abs(e.balance));
    // Dissipation is non-negative and never decreases.
    EXPECT_GE(e.dissipated_dt, prev_dt - 1e-18) << "t = " << s.t;
    EXPECT_GE(e.dissipated_be, prev_be - 1e-18) << "t = " << s.t;
    prev_dt = e.dissipated_dt;
    prev_be = e.dissipated_be;
    // Without perturbation the contact work is the wall's: stored plus dissipated (energy.h).
    EXPECT_NEAR(e.work_contact, e.wall_spring + e.dissipated_be, 1e-9) << "t = " << s.t;
    // Instantaneous terms from their definitions.
    EXPECT_NEAR(e.target_spring, 0.5 * 90.0 * s.e.squaredNorm(), 1e-15);
    EXPECT_DOUBLE_EQ(e.contact_power, s.f.dot(s.xd));
  }
  EXPECT_LT(worst, 1e-10);  // measured 5e-14 at h = 1e-4
  const Snapshot& last = rows.back();
  EXPECT_GT(last.energy.work_contact, 0.05);  // the arm pushed the wall in (≈ 0.073 J)
  EXPECT_GT(last.energy.dissipated_dt, 0.0);
  EXPECT_GT(last.energy.dissipated_be, 0.0);
}

struct SwingErrors {
  double energy = 0.0;  // max |T + V + ½Ke δ² − E₀| [J]
  double work = 0.0;    // max |W_f − (E_wall − E_wall,0)| [J]
  double dissipated = 0.0;
  bool touched = false;
};

// u = 0 for 1.5 s from a state that swings into a wall without damping (Be = 0).
SwingErrors conservativeSwing(double h) {
  const ArmParams arm;
  AnalyticPlant plant(arm);
  JointState s0;
  s0.q = Eigen::Vector2d(-0.9, 1.9);
  s0.qd = Eigen::Vector2d(4.0, -1.0);
  plant.reset(s0);
  Environment env;
  WallParams w;
  w.x = 0.19;
  w.be = 0.0;
  env.setWall(w);
  auto total = [&](const JointState& s, double* wall_energy) {
    const ArmTrig t = ArmTrig::of(s.q);
    const WallContact c = wallContact(w, forwardKinematics(arm, t), jacobian(arm, t) * s.qd);
    *wall_energy = c.in_contact ? 0.5 * w.ke * c.penetration * c.penetration : 0.0;
    return kineticEnergy(arm, t, s.qd) + potentialEnergy(arm, t) + *wall_energy;
  };
  SwingErrors err;
  double wall0 = 0.0, wall = 0.0, work = 0.0;
  const double e0 = total(s0, &wall0);
  const long n = std::lround(1.5 / h);
  for (long k = 0; k < n; ++k) {
    plant.advance(Eigen::Vector2d::Zero(), env, h);
    const StepWork sw = plant.lastStepWork();
    EXPECT_TRUE(sw.valid);
    work += sw.contact;
    err.dissipated += sw.wall_dissipated;
    const double e = total(plant.state(), &wall);
    err.touched = err.touched || wall > 0.0;
    err.energy = std::max(err.energy, std::abs(e - e0));
    err.work = std::max(err.work, std::abs(work - (wall - wall0)));
  }
  return err;
}

TEST(Energy, ConservativeSwingIntoASpringWallConservesEnergy) {
  // T + V + ½Ke δ² is conserved, and the stage-quadrature contact work equals the change of the
  // wall's spring energy, to the integrator's accuracy. The wall's kink at δ = 0 (force
  // continuous, its slope not) and the fast impact (≈ 0.5 m/s into Ke = 2000 N/m) keep it from
  // the full 16 per halving: measured 2.9e-6 J at h = 1e-4 and 2.3e-7 J at 5e-5 (×12.8); at
  // least third order (×8) is required.
  const SwingErrors a = conservativeSwing(1e-4), b = conservativeSwing(5e-5);
  ASSERT_TRUE(a.touched) << "the swing must reach the wall";
  EXPECT_LT(a.energy, 1e-5);
  EXPECT_LT(a.work, 1e-5);
  EXPECT_GT(a.energy / b.energy, 8.0) << a.energy << " " << b.energy;
  EXPECT_GT(a.work / b.work, 8.0) << a.work << " " << b.work;
  EXPECT_NEAR(a.dissipated, 0.0, 1e-12);
}

TEST(Energy, WallDissipationIsNonNegativeEvenWhenTheWallWouldPull) {
  WallParams w;
  const Eigen::Vector2d n = wallNormal(w.normal_deg);
  for (double rate : {-2.0, -0.5, -1e-3, 0.0, 1e-3, 0.5, 2.0}) {
    const WallContact c = wallContact(w, n, Eigen::Vector2d(0.201, 0.0), Eigen::Vector2d(rate, 0));
    ASSERT_TRUE(c.in_contact);
    const double p = wallDissipationPower(w, c);
    EXPECT_GE(p, 0.0) << "rate " << rate;
    // Pushing: Be δ̇²; clipped (Ke δ + Be δ̇ < 0): −Ke δ δ̇.
    const double push = w.ke * c.penetration + w.be * c.penetration_rate;
    const double expected = push > 0.0 ? w.be * c.penetration_rate * c.penetration_rate
                                       : -w.ke * c.penetration * c.penetration_rate;
    EXPECT_NEAR(p, expected, 1e-12) << "rate " << rate;
  }
}

TEST(Energy, PassivityFlagStaysDownForThePaperRun) {
  const std::vector<Snapshot> rows = test::runRows(builtinScenario("paper"), 1e-2);
  for (const Snapshot& s : rows) ASSERT_FALSE(s.energy.nonpassive) << "t = " << s.t;
  EXPECT_EQ(rows.back().energy.nonpassive_t, -1.0);
}

TEST(Energy, PassivityFlagFiresForASuddenStiffening) {
  // Pressed on the wall, e ≈ f/Kt ≈ 0.017 m; raising Kt tenfold at t = 8 s puts
  // ½ (900 − 90) e² ≈ 0.1 J into the target spring that the loop never took in, and the loop
  // gives it to the wall within the window.
  const Scenario sc = builtinScenario("paper");
  Simulator sim(sc);
  const double t_change = 8.0;
  while (sim.snapshot().t < t_change - 1e-9) ASSERT_TRUE(sim.step());
  EXPECT_FALSE(sim.snapshot().energy.nonpassive);
  EXPECT_EQ(sim.snapshot().energy.nonpassive_t, -1.0);
  Scenario stiff = sc;
  stiff.impedance.kt = Eigen::Vector2d(900.0, 900.0);
  sim.setScenario(stiff);
  while (sim.snapshot().t < t_change + 0.5) ASSERT_TRUE(sim.step());
  const double fired = sim.snapshot().energy.nonpassive_t;
  EXPECT_GT(fired, t_change);
  EXPECT_LT(fired, t_change + kPassivityWindow);
}

TEST(Energy, CsvCarriesTheEnergyColumnsAtTheEnd) {
  const std::string header(csvHeader());
  EXPECT_NE(header.find(",kinetic,potential,target_spring,target_kinetic,wall_spring,dissipated_dt,"
                        "dissipated_be,work_u,work_contact,contact_power,energy_balance,"
                        "port_released,nonpassive,nonpassive_t\n"),
            std::string::npos);
  Simulator sim(builtinScenario("paper"));
  for (int k = 0; k < 10; ++k) sim.step();
  std::string row;
  appendCsvRow(&row, sim.snapshot());
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(commas(row), commas(header));
  EXPECT_EQ(row.substr(row.size() - 6), ",0,-1\n");  // not flagged, never was
}

}  // namespace
}  // namespace implab
