// Computed torque: the inverse-dynamics identity, the sampled-loop stability figure against a
// general eigen-solver, and angle wrapping.
#include "implab/computed_torque.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "implab/analytic_plant.h"
#include "test_support.h"

namespace implab {
namespace {

using test::Random;

// With a perfect model the closed loop must produce θ̈ = θ̈d + Kv ė + Kp e exactly.
TEST(ComputedTorque, ProducesTheCommandedAccelerationThroughTheDynamics) {
  const ArmParams a;
  const ControlGains g;
  Environment free_space;
  free_space.wall.enabled = false;
  Random rng(31);
  for (int i = 0; i < 100; ++i) {
    JointState s;
    s.q = rng.vec(-3, 3);
    s.qd = rng.vec(-3, 3);
    JointReference ref;
    ref.q = s.q + rng.vec(-0.01, 0.01);
    ref.qd = rng.vec(-1, 1);
    ref.qdd = rng.vec(-5, 5);
    const Eigen::Vector2d u = computedTorque(a, g, s, ref);
    const Eigen::Vector2d qdd = forwardDynamics(a, s, u, free_space);
    const Eigen::Vector2d want = ref.qdd + g.kv * (ref.qd - s.qd) + g.kp * (ref.q - s.q);
    EXPECT_LT((qdd - want).norm(), 1e-9 * (1 + want.norm()));
  }
}

TEST(ComputedTorque, SpectralRadiusMatchesGeneralEigenSolver) {
  Random rng(37);
  for (int i = 0; i < 200; ++i) {
    const double kp = rng.uniform(0, 1e5), kv = rng.uniform(0, 5e3), h = rng.uniform(1e-5, 2e-3);
    Eigen::Matrix2d A;
    A << 1 - kp * h * h / 2, h - kv * h * h / 2, -kp * h, 1 - kv * h;
    const double rho = Eigen::EigenSolver<Eigen::Matrix2d>(A).eigenvalues().cwiseAbs().maxCoeff();
    EXPECT_NEAR(innerLoopSpectralRadius(kp, kv, h), rho, 1e-9 * (1 + rho));
  }
}

TEST(ComputedTorque, PaperGainsAreMarginalAtOneMillisecond) {
  // MODEL.md: at h = 1e-3 s with Kp = 4000, Kv = 2000 the radius is exactly 1.
  EXPECT_NEAR(innerLoopSpectralRadius(4000, 2000, 1e-3), 1.0, 1e-12);
  EXPECT_LT(innerLoopSpectralRadius(4000, 2000, 1e-4), 0.9999);
}

TEST(ComputedTorque, WrapAngle) {
  EXPECT_EQ(wrapAngle(0.5), 0.5);
  EXPECT_NEAR(wrapAngle(2 * M_PI + 0.25), 0.25, 1e-15);
  EXPECT_NEAR(wrapAngle(-M_PI - 0.25), M_PI - 0.25, 1e-15);
  EXPECT_EQ(wrapAngle(M_PI), M_PI);
}

}  // namespace
}  // namespace implab
