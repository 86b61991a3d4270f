// IK against FK (round trips), the Jacobian identities for velocity and acceleration, and the
// reach clamp of MODEL.md.
#include "implab/inverse_kinematics.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace implab {
namespace {

using test::paperArm;
using test::Random;

constexpr double kPosTol = 1e-12;  // [m]

TEST(InverseKinematics, PaperInitialAngles) {
  const Eigen::Vector2d q = inverseKinematicsPosition(paperArm(), Eigen::Vector2d(0.1, 0.0));
  // By hand: D = (0.1² − 2·0.16²) / (2·0.16²) = −0.8046875 exactly, θ2 = acos D, and with equal
  // links the triangle is isosceles, so θ1 = −θ2 / 2.
  EXPECT_NEAR(q(1), std::acos(-0.8046875), 1e-14);
  EXPECT_NEAR(q(0), -0.5 * std::acos(-0.8046875), 1e-14);
  // MODEL.md prints θ1 ≈ −1.2527, θ2 ≈ 2.5057: the exact values, −1.25297 and 2.50595, agree
  // with those to 3e-4 rad only (the printed values are about 0.05 mm of X off).
  EXPECT_NEAR(q(0), -1.2527, 5e-4);
  EXPECT_NEAR(q(1), 2.5057, 5e-4);
}

TEST(InverseKinematics, RoundTripAcrossTheWorkspace) {
  const ArmParams a = paperArm();
  const double r_min = kReachMargin, r_max = a.l1 + a.l2 - kReachMargin;
  // i = 0 and 40 lie exactly on the limits, where round-off may or may not clamp: the round
  // trip must hold there either way.
  for (int i = 0; i <= 40; ++i) {
    const double r = r_min + (r_max - r_min) * i / 40.0;
    for (int j = 0; j < 36; ++j) {
      const double phi = -M_PI + 2 * M_PI * j / 36.0;
      const Eigen::Vector2d p = r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      bool clamped = true;
      const Eigen::Vector2d q = inverseKinematicsPosition(a, p, &clamped);
      if (i > 0 && i < 40) {
        EXPECT_FALSE(clamped) << p.transpose();
      }
      EXPECT_GE(q(1), 0.0);  // elbow branch
      EXPECT_LT((forwardKinematics(a, q) - p).norm(), 1e-9) << "r = " << r << " phi = " << phi;
    }
  }
}

TEST(InverseKinematics, JointRoundTripOnTheElbowBranch) {
  const ArmParams a{0.2, 0.13, 1, 1, 9.81};  // unequal links: the inner hole is not a point
  Random rng(21);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d q(rng.uniform(-M_PI, M_PI), rng.uniform(0.05, M_PI - 0.05));
    const Eigen::Vector2d back = inverseKinematicsPosition(a, forwardKinematics(a, q));
    EXPECT_NEAR(std::remainder(back(0) - q(0), 2 * M_PI), 0.0, 1e-9);
    EXPECT_NEAR(back(1), q(1), 1e-9);
  }
}

TEST(InverseKinematics, VelocityAndAccelerationSatisfyJacobianIdentities) {
  const ArmParams a = paperArm();
  Random rng(23);
  for (int i = 0; i < 300; ++i) {
    const double r = rng.uniform(0.02, 0.3), phi = rng.uniform(-M_PI, M_PI);
    CartesianSample target;
    target.p = r * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    target.v = rng.vec(-0.5, 0.5);
    target.a = rng.vec(-2, 2);
    const JointReference ref = inverseKinematics(a, target);
    ASSERT_FALSE(ref.out_of_reach);
    const ArmTrig t = ArmTrig::of(ref.q);
    const Eigen::Matrix2d J = jacobian(a, t);
    EXPECT_LT((J * ref.qd - target.v).norm(), 1e-10);
    EXPECT_LT((J * ref.qdd + jacobianDot(a, t, ref.qd) * ref.qd - target.a).norm(), 1e-8);
  }
}

TEST(InverseKinematics, TargetBeyondReachIsClampedRadiallyKeepingTangentialMotion) {
  const ArmParams a = paperArm();
  const double r_max = a.l1 + a.l2 - kReachMargin;
  const Eigen::Vector2d dir = Eigen::Vector2d(0.4, -0.2).normalized();
  const Eigen::Vector2d tan(-dir(1), dir(0));
  CartesianSample target;
  target.p = 0.447 * dir;
  target.v = 0.3 * dir + 0.02 * tan;
  target.a = -0.1 * dir + 0.05 * tan;
  const JointReference ref = inverseKinematics(a, target);
  EXPECT_TRUE(ref.out_of_reach);
  EXPECT_LT((forwardKinematics(a, ref.q) - r_max * dir).norm(), kPosTol * 100);
  const ArmTrig t = ArmTrig::of(ref.q);
  const Eigen::Matrix2d J = jacobian(a, t);
  EXPECT_LT((J * ref.qd - 0.02 * tan).norm(), 1e-9);  // radial part dropped, tangential kept
  EXPECT_LT((J * ref.qdd + jacobianDot(a, t, ref.qd) * ref.qd - 0.05 * tan).norm(), 1e-7);
  EXPECT_TRUE(ref.qd.allFinite() && ref.qdd.allFinite());
}

TEST(InverseKinematics, TargetInsideInnerHoleIsPushedOutRadially) {
  const ArmParams a{0.2, 0.13, 1, 1, 9.81};
  const double r_min = 0.07 + kReachMargin;
  CartesianSample target;
  target.p = Eigen::Vector2d(0.0, 0.03);
  const JointReference ref = inverseKinematics(a, target);
  EXPECT_TRUE(ref.out_of_reach);
  EXPECT_LT((forwardKinematics(a, ref.q) - Eigen::Vector2d(0, r_min)).norm(), 1e-9);
}

TEST(InverseKinematics, TargetAtTheBaseGoesAlongPlusX) {
  const ArmParams a = paperArm();
  CartesianSample target;  // p = 0, radial direction undefined: MODEL.md takes +X
  target.v = Eigen::Vector2d(0.1, 0.2);
  const JointReference ref = inverseKinematics(a, target);
  EXPECT_TRUE(ref.out_of_reach);
  EXPECT_LT((forwardKinematics(a, ref.q) - Eigen::Vector2d(kReachMargin, 0)).norm(), 1e-9);
  EXPECT_TRUE(ref.q.allFinite() && ref.qd.allFinite() && ref.qdd.allFinite());
  // Only the tangential (Y) part of the velocity survives.
  EXPECT_LT((jacobian(a, ref.q) * ref.qd - Eigen::Vector2d(0, 0.2)).norm(), 1e-6);
}

TEST(InverseKinematics, ExactlyAtTheLimitsIsFinite) {
  const ArmParams a = paperArm();
  for (double r : {a.l1 + a.l2, a.l1 + a.l2 - kReachMargin, 1e3, 0.0, kReachMargin}) {
    CartesianSample target;
    target.p = Eigen::Vector2d(r, 0);
    target.v = Eigen::Vector2d(0.1, 0.1);
    const JointReference ref = inverseKinematics(a, target);
    EXPECT_TRUE(ref.q.allFinite() && ref.qd.allFinite() && ref.qdd.allFinite()) << r;
  }
}

}  // namespace
}  // namespace implab
