// The wall's force law: sign, one-sidedness, damping, orientation.
#include "implab/wall.h"

#include <gtest/gtest.h>

#include "implab/environment.h"

namespace implab {
namespace {

TEST(Wall, PaperNormalIsExactlyMinusX) {
  const Eigen::Vector2d n = wallNormal(180.0);
  EXPECT_EQ(n(0), -1.0);
  EXPECT_EQ(n(1), 0.0);
  EXPECT_EQ(wallNormal(-90.0), Eigen::Vector2d(0, -1));
  EXPECT_NEAR(wallNormal(30.0)(0), std::sqrt(3.0) / 2, 1e-15);
}

TEST(Wall, NoForceOnTheFreeSide) {
  const WallParams w;  // face X = 0.2, free side X < 0.2
  const WallContact c = wallContact(w, {0.19, 0.0}, {0.5, 0.0});
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(c.force, Eigen::Vector2d::Zero());
  EXPECT_NEAR(c.penetration, -0.01, 1e-15);
}

TEST(Wall, PushedWallFeelsForceIntoItAlongMinusNormal) {
  const WallParams w;
  // 1 mm in, moving in at 0.01 m/s: f = Ke δ + Be δ̇ = 2000·0.001 + 0.1·0.01 = 2.001 N along +X.
  const WallContact c = wallContact(w, {0.201, 0.3}, {0.01, 0.7});
  EXPECT_TRUE(c.in_contact);
  EXPECT_NEAR(c.penetration, 0.001, 1e-15);
  EXPECT_NEAR(c.penetration_rate, 0.01, 1e-15);
  EXPECT_NEAR(c.force(0), 2.001, 1e-12);
  EXPECT_EQ(c.force(1), 0.0);  // frictionless: sliding along the face adds nothing
}

TEST(Wall, NeverPulls) {
  WallParams w;
  w.be = 100.0;
  // Inside but leaving fast: Ke δ + Be δ̇ = 2000·0.001 − 100·0.5 < 0, so no force, not a pull.
  const WallContact c = wallContact(w, {0.201, 0.0}, {-0.5, 0.0});
  EXPECT_TRUE(c.in_contact);
  EXPECT_EQ(c.force, Eigen::Vector2d::Zero());
}

TEST(Wall, DisabledWallHasNoContact) {
  WallParams w;
  w.enabled = false;
  EXPECT_FALSE(wallContact(w, {0.3, 0.0}, {0, 0}).in_contact);
}

TEST(Wall, RotatedWallPushesAlongItsNormal) {
  WallParams w;  // a floor at Y = −0.1 facing +Y
  w.x = 0.0;
  w.y = -0.1;
  w.normal_deg = 90.0;
  w.be = 0.0;
  const WallContact c = wallContact(w, {0.15, -0.102}, {0.0, 0.0});
  EXPECT_NEAR(c.force(1), -2000 * 0.002, 1e-12);  // the arm pushes the floor down
  EXPECT_NEAR(c.force(0), 0.0, 1e-15);
}

TEST(Environment, PerturbationPullsTowardsTheAnchor) {
  Environment env;
  env.wall.enabled = false;
  env.perturbation = {true, {0.2, 0.1}, 100.0, 0.0};
  // The spring pulls the end effector towards the anchor (+X here); the sensed force of the arm
  // on its surroundings is the opposite.
  const EndEffectorForces f = endEffectorForces(env, {0.1, 0.1}, {0, 0});
  EXPECT_NEAR(f.perturbation(0), -10.0, 1e-12);
  EXPECT_NEAR(f.total()(0), -10.0, 1e-12);
}

}  // namespace
}  // namespace implab
