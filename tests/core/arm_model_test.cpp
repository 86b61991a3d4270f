// The arm model against independent truths: finite differences of FK, the point masses' own
// kinetic and potential energy, and the Christoffel symbols of M.
#include "implab/arm_model.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "implab/analytic_plant.h"
#include "test_support.h"

namespace implab {
namespace {

using test::centralDiff;
using test::paperArm;
using test::Random;

constexpr double kFdTol = 1e-7;  // central differences at eps = 1e-6 are good to ~1e-10 here

TEST(ArmModel, ForwardKinematicsAtKnownPoses) {
  const ArmParams a = paperArm();
  EXPECT_TRUE(forwardKinematics(a, Eigen::Vector2d(0, 0)).isApprox(Eigen::Vector2d(0.32, 0)));
  const Eigen::Vector2d up = forwardKinematics(a, Eigen::Vector2d(M_PI / 2, -M_PI / 2));
  EXPECT_NEAR(up(0), 0.16, 1e-15);
  EXPECT_NEAR(up(1), 0.16, 1e-15);
}

TEST(ArmModel, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  const ArmParams a = paperArm();
  Random rng;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI);
    Eigen::Matrix2d fd;
    for (int j = 0; j < 2; ++j) {
      fd.col(j) = centralDiff(
          [&](double x) {
            Eigen::Vector2d qq = q;
            qq(j) = x;
            return forwardKinematics(a, qq);
          },
          q(j), 1e-6);
    }
    EXPECT_LT((jacobian(a, q) - fd).cwiseAbs().maxCoeff(), kFdTol) << q.transpose();
  }
}

TEST(ArmModel, JacobianDotMatchesFiniteDifferencesOfJacobianAlongMotion) {
  const ArmParams a = paperArm();
  Random rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI), qd = rng.vec(-5, 5);
    const Eigen::Matrix2d fd =
        centralDiff([&](double t) { return jacobian(a, Eigen::Vector2d(q + qd * t)); }, 0.0, 1e-6);
    EXPECT_LT((jacobianDot(a, ArmTrig::of(q), qd) - fd).cwiseAbs().maxCoeff(), 1e-6)
        << q.transpose();
  }
}

TEST(ArmModel, MassMatrixIsSymmetricPositiveDefinite) {
  const ArmParams a = paperArm();
  Random rng(3);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix2d M = massMatrix(a, rng.vec(-M_PI, M_PI));
    EXPECT_EQ(M(0, 1), M(1, 0));
    const Eigen::Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(M).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0.0) << M;
  }
}

// ½ θ̇ᵀ M θ̇ must equal the point masses' ½ m |v|², their velocities found by differencing
// the positions along the motion: an independent derivation of M.
TEST(ArmModel, KineticEnergyEqualsThatOfThePointMasses) {
  const ArmParams a = paperArm();
  Random rng(5);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI), qd = rng.vec(-4, 4);
    auto at = [&](double t) { return ArmTrig::of(Eigen::Vector2d(q + qd * t)); };
    const Eigen::Vector2d v1 =
        centralDiff([&](double t) { return elbowPosition(a, at(t)); }, 0, 1e-6);
    const Eigen::Vector2d v2 =
        centralDiff([&](double t) { return forwardKinematics(a, at(t)); }, 0, 1e-6);
    const double expected = 0.5 * a.m1 * v1.squaredNorm() + 0.5 * a.m2 * v2.squaredNorm();
    EXPECT_NEAR(kineticEnergy(a, ArmTrig::of(q), qd), expected, 1e-8 * (1 + expected));
  }
}

TEST(ArmModel, GravityTorqueIsTheGradientOfPotentialEnergy) {
  const ArmParams a = paperArm();
  Random rng(11);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI);
    Eigen::Vector2d grad;
    for (int j = 0; j < 2; ++j) {
      grad(j) = centralDiff(
          [&](double x) {
            Eigen::Vector2d qq = q;
            qq(j) = x;
            return Eigen::Matrix<double, 1, 1>(potentialEnergy(a, ArmTrig::of(qq)));
          },
          q(j), 1e-6)(0);
    }
    EXPECT_LT((gravityTorque(a, ArmTrig::of(q)) - grad).cwiseAbs().maxCoeff(), kFdTol);
  }
}

// C_i = Σ_jk Γ_ijk θ̇_j θ̇_k,  Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i), ∂M by differences.
TEST(ArmModel, CoriolisMatchesChristoffelSymbolsOfMassMatrix) {
  const ArmParams a = paperArm();
  Random rng(13);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI), qd = rng.vec(-5, 5);
    Eigen::Matrix2d dM[2];
    for (int k = 0; k < 2; ++k) {
      dM[k] = centralDiff(
          [&](double x) {
            Eigen::Vector2d qq = q;
            qq(k) = x;
            return massMatrix(a, qq);
          },
          q(k), 1e-6);
    }
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k)
          c(i) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd(j) * qd(k);
    EXPECT_LT((coriolis(a, ArmTrig::of(q), qd) - c).cwiseAbs().maxCoeff(), 1e-7)
        << "q = " << q.transpose() << " qd = " << qd.transpose();
  }
}

// With u = 0, no wall and no friction the total energy is conserved; RK4 at h = 1e-4 keeps the
// drift far below 1e-8 of it over 10 s.
TEST(ArmModel, ZeroTorqueFreeSwingConservesEnergy) {
  const ArmParams a = paperArm();
  AnalyticPlant plant(a);
  JointState s0;
  s0.q = Eigen::Vector2d(-M_PI / 2 + 0.5, 0.3);
  plant.reset(s0);
  Environment env;
  env.wall.enabled = false;
  auto energy = [&](const JointState& s) {
    const ArmTrig t = ArmTrig::of(s.q);
    return kineticEnergy(a, t, s.qd) + potentialEnergy(a, t);
  };
  const double e0 = energy(s0);
  double worst = 0.0, peak_ke = 0.0;
  for (int k = 0; k < 100000; ++k) {
    plant.advance(Eigen::Vector2d::Zero(), env, 1e-4);
    const JointState s = plant.state();
    worst = std::max(worst, std::abs(energy(s) - e0));
    peak_ke = std::max(peak_ke, kineticEnergy(a, ArmTrig::of(s.q), s.qd));
  }
  EXPECT_GT(peak_ke, 0.5);  // it really swung
  EXPECT_LT(worst / std::abs(e0), 1e-8) << "drift " << worst << " J of " << e0 << " J";
}

// The one-line typo of the paper (θ̇1² inside C1) would not conserve energy: the test above
// would catch it. Check directly that Cᵀθ̇ equals ½ θ̇ᵀ Ṁ θ̇ (skew-symmetry of Ṁ − 2C's matrix).
TEST(ArmModel, CoriolisPowerIsHalfTheRateOfMassMatrix) {
  const ArmParams a = paperArm();
  Random rng(17);
  for (int n = 0; n < 100; ++n) {
    const Eigen::Vector2d q = rng.vec(-M_PI, M_PI), qd = rng.vec(-5, 5);
    const Eigen::Matrix2d Md =
        centralDiff([&](double t) { return massMatrix(a, Eigen::Vector2d(q + qd * t)); }, 0, 1e-6);
    EXPECT_NEAR(coriolis(a, ArmTrig::of(q), qd).dot(qd), 0.5 * qd.dot(Md * qd), 1e-7);
  }
}

}  // namespace
}  // namespace implab
