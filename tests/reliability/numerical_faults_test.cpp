// Every numeric parameter at its minimum, middle and maximum (one at a time), the paper's pairs
// Ke×Kt and Mt×Dt at their extremes, IK at and beyond its limits, and awkward wall placements.
// Each run either is refused at validation with a ScenarioError, or runs 1 s and then is finite
// throughout or stopped with the diverged status and a message. Never NaN in the output, never a
// crash; a run is bounded by its step count, so it cannot hang.
#include <gtest/gtest.h>

#include <cmath>

#include "implab/inverse_kinematics.h"
#include "implab/run.h"
#include "implab/scenario_io.h"

namespace implab {
namespace {

enum class Outcome { kRefused, kFinite, kDiverged };

struct Result {
  Outcome outcome;
  std::string message;
};

bool finite(const Snapshot& s) {
  return std::isfinite(s.t) && s.joints.q.allFinite() && s.joints.qd.allFinite() &&
         s.x.allFinite() && s.xd.allFinite() && s.pd.allFinite() && s.pr.allFinite() &&
         s.f.allFinite() && s.u.allFinite() && s.e.allFinite() && std::isfinite(s.kinetic) &&
         std::isfinite(s.potential) && std::isfinite(s.penetration);
}

Result runOneSecond(Scenario sc) {
  sc.sim.duration = 1.0;
  try {
    validate(sc);
  } catch (const ScenarioError& e) {
    EXPECT_FALSE(std::string(e.what()).empty());
    return {Outcome::kRefused, e.what()};
  }
  Simulator sim(sc);
  RunOptions opts;
  opts.sample = std::max(sc.sim.step, std::round(1e-2 / sc.sim.step) * sc.sim.step);
  bool all_finite = true;
  opts.on_row = [&](const Snapshot& s) { all_finite = all_finite && finite(s); };
  const RunResult r = runToEnd(sim, opts);
  EXPECT_TRUE(all_finite) << "NaN or Inf in the output";
  if (r.diverged) {
    EXPECT_NE(r.message.find("diverged at t = "), std::string::npos) << r.message;
    return {Outcome::kDiverged, r.message};
  }
  EXPECT_TRUE(finite(sim.snapshot()));
  return {Outcome::kFinite, ""};
}

std::vector<double> extremes(const ParamKey& k) { return {k.min, 0.5 * (k.min + k.max), k.max}; }

TEST(NumericalFaults, EveryParameterAtItsExtremes) {
  int refused = 0, finite_runs = 0, diverged = 0;
  for (const ParamKey& k : parameterKeys()) {
    if (k.type != KeyType::kNumber && k.type != KeyType::kAxes) continue;
    for (double v : extremes(k)) {
      Scenario sc = builtinScenario("paper");
      setParameter(sc, k.key, v);
      const Result r = runOneSecond(sc);
      (r.outcome == Outcome::kRefused  ? refused
       : r.outcome == Outcome::kFinite ? finite_runs
                                       : diverged)++;
    }
  }
  // Most settings run; the counts are printed so a change in behaviour is visible.
  std::printf("extremes: %d finite, %d diverged (stopped with a message), %d refused\n",
              finite_runs, diverged, refused);
  EXPECT_GT(finite_runs, refused + diverged);
}

TEST(NumericalFaults, PaperPairsAtTheirExtremes) {
  const ParamKey* ke = findParameterKey("wall.ke");
  const ParamKey* kt = findParameterKey("impedance.kt");
  const ParamKey* mt = findParameterKey("impedance.mt");
  const ParamKey* dt = findParameterKey("impedance.dt");
  for (auto [a, b] : {std::pair{ke, kt}, std::pair{mt, dt}}) {
    for (double va : extremes(*a)) {
      for (double vb : extremes(*b)) {
        for (const char* base : {"paper", "paper-no-wall"}) {
          Scenario sc = builtinScenario(base);
          setParameter(sc, a->key, va);
          setParameter(sc, b->key, vb);
          // Start at the wall, so the stiff pairs are in contact within the second.
          sc.trajectory.x0 = 0.195;
          runOneSecond(sc);
        }
      }
    }
  }
}

TEST(NumericalFaults, BothPlantsSurviveTheHarshestCorners) {
  for (PlantKind plant : {PlantKind::kAnalytic, PlantKind::kBox2D}) {
    Scenario sc = builtinScenario("paper");
    sc.sim.plant = plant;
    sc.trajectory.x0 = 0.195;
    sc.impedance.mt.setConstant(1e-3);
    sc.wall.ke = 1e8;
    // Finite or stopped with a message (checked inside). Measured: the analytic plant stays
    // finite over this second, the Box2D one stops at t ≈ 0.99 s on a runaway joint speed.
    const Result r = runOneSecond(sc);
    EXPECT_NE(r.outcome, Outcome::kRefused) << plantKindName(plant);
    std::printf("%s: %s\n", plantKindName(plant),
                r.outcome == Outcome::kDiverged ? r.message.c_str() : "finite");
  }
}

TEST(NumericalFaults, InverseKinematicsAtAndBeyondItsLimits) {
  const ArmParams arm;
  const double r_max = arm.l1 + arm.l2;
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(r_max, 0), Eigen::Vector2d(r_max - kReachMargin, 0), Eigen::Vector2d(0, 0),
        Eigen::Vector2d(1e-13, -1e-13), Eigen::Vector2d(kReachMargin, 0),
        Eigen::Vector2d(1e6, -1e6), Eigen::Vector2d(-3, 0.1), Eigen::Vector2d(0, -r_max)}) {
    CartesianSample target;
    target.p = p;
    target.v = Eigen::Vector2d(0.3, -0.2);
    target.a = Eigen::Vector2d(1, 1);
    const JointReference ref = inverseKinematics(arm, target);
    EXPECT_TRUE(ref.q.allFinite() && ref.qd.allFinite() && ref.qdd.allFinite()) << p.transpose();
  }
  // A trajectory that runs through the base and far out of reach: finite all the way.
  Scenario sc = builtinScenario("paper-no-wall");
  sc.trajectory.kind = TrajectoryKind::kSegment;
  sc.trajectory.x0 = 0.3, sc.trajectory.y0 = 0.0, sc.trajectory.x1 = -2.0, sc.trajectory.y1 = 0.0;
  sc.trajectory.speed = 2.3;
  EXPECT_NE(runOneSecond(sc).outcome, Outcome::kRefused);
}

TEST(NumericalFaults, AwkwardWallPlacements) {
  struct Case {
    const char* what;
    double x, y, normal_deg;
  };
  for (const Case& c :
       {Case{"through the base", 0.0, 0.0, 180.0}, Case{"behind the arm", -0.1, 0.0, 0.0},
        Case{"at the arm's start: in contact at t = 0", 0.1, 0.0, 180.0},
        Case{"the start deep inside it", 0.05, 0.0, 180.0},
        Case{"a tilted floor under the path", 0.0, -0.05, 80.0}}) {
    for (PlantKind plant : {PlantKind::kAnalytic, PlantKind::kBox2D}) {
      Scenario sc = builtinScenario("paper");
      sc.wall.x = c.x, sc.wall.y = c.y, sc.wall.normal_deg = c.normal_deg;
      sc.sim.plant = plant;
      const Result r = runOneSecond(sc);
      EXPECT_NE(r.outcome, Outcome::kRefused) << c.what << ": " << r.message;
    }
  }
}

}  // namespace
}  // namespace implab
